// Policy networks: compiling their shapes, seeded initialization, and the batched forward pass of the
// policy stage (SPEC §5). Parameters are one flat float32 vector, layer by layer: the weight matrix
// (out x in, row-major), then the bias (out).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "swarm/config.h"
#include "swarm/data.h"
#include "swarm/model.h"

namespace swarm {

// Used by neural groups that name no policy: SPEC §5's 102-200-200-50-3 tanh, shared by all of them.
extern const char* const kDefaultPolicyName;

int policy_param_count(const std::vector<int>& layers);

// Checks the layer sizes and activation and draws the initial parameters from the mission seed.
PolicyNet make_policy_net(const PolicyConfig& config, uint64_t mission_seed);

// LeCun-uniform U(+-1/sqrt(fan_in)) for weights and biases alike, from the stream
// (mission seed, kPolicyInitStream, FNV-1a hash of the policy name, 0), in parameter order.
std::vector<float> lecun_uniform(const std::vector<int>& layers, uint64_t mission_seed, const std::string& name);

// The index of the named network in model.policy_nets, or -1.
int find_policy(const Model& model, const std::string& name);

// compile(): the network a policy-running group uses (adding the implicit default on first use).
int resolve_policy(Model& model, const std::string& name);

// compile(), after all groups: fills each network's rows and teams, team_rows and needs_sensing, and
// checks that every network in use takes the observations and gives the commands.
void link_policies(Model& model);

// Copies an episode's parameters for network `net`; throws std::invalid_argument on a size mismatch.
void set_policy_params(const Model& model, Data& data, int net, const float* values, long long count);

// Runs `net` on the first n columns of obs (layers.front() x >= n); act[l] (layers[l+1] x >= n) receives
// layer l's output. One matrix product per layer, float32; allocates nothing.
void mlp_forward(const PolicyNet& net, const float* params, const Eigen::MatrixXf& obs, int n,
                 std::vector<Eigen::MatrixXf>& act);

// The policy stage: every network with live agents, on this step's observations.
void policy_stage(const Model& model, Data& data);

}  // namespace swarm
