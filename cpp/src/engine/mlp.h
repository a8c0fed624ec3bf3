// Policy networks: compiling their shapes, seeded initialization, and the batched forward pass of the
// policy stage (docs/observations.md, The network). Parameters are one flat float32 vector, layer by layer: the weight matrix
// (out x in, row-major), then the bias (out).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "swarm/config.h"
#include "swarm/data.h"
#include "swarm/model.h"

namespace swarm {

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

// Sizes one network's buffers in an episode (make_data), and scratch for running it over `columns` agents.
void size_policy_buffers(const PolicyNet& net, PolicyBuffers& buffers);
void size_policy_scratch(const PolicyNet& net, int columns, PolicyScratch& scratch);

// The network with parameters `values` (docs/observations.md's layout, of its size), packed and with scratch for `columns`
// columns: a forward outside any episode (Model.policy_forward, the timing hook).
PolicyBuffers standalone_policy(const PolicyNet& net, const float* values, int columns);

// Packs a network's parameters (docs/observations.md's layout, checked size) into its sized layers.
void pack_policy(std::vector<PackedLayer>& layers, const float* values);

// Packs an episode's parameters for network `net`; throws std::invalid_argument on a size mismatch.
void set_policy_params(const Model& model, Data& data, int net, const float* values, long long count);

// Runs one copy of a network, its packed layers from `layers` on, on n columns: x[j] (layers.front() floats) in, y[j]
// (panels_for(layers.back()) * kPanel floats) out. One fixed-order product per layer (swarm/dense.h), so
// a column's outputs do not depend on n or on the other columns; allocates nothing within capacity.
void mlp_forward(const PolicyNet& net, const PackedLayer* layers, const float* const* x, float* const* y, int n,
                 PolicyScratch& scratch);

// The policy stage of one episode: every network with live agents, on this step's observations, into
// data.policy_out.
void policy_stage(const Model& model, Data& data);

// The policy stage of a batch of episodes in lockstep: per network, one product per layer over the live
// agents of all episodes whose parameters share a weights_id, and per copy for per-agent copies. scratch[p] holds the columns of all of them.
void batched_policy_stage(const Model& model, Data* const* episodes, int count, std::vector<PolicyScratch>& scratch);

}  // namespace swarm
