// Eigen's matrix product takes its packing buffers from the stack only below this limit and from the
// heap above it; the buffers for policy-sized layers are a few hundred KiB (bounded by Eigen's 1.5 MiB
// blocking heuristic), so raising the limit keeps the policy stage free of allocation. It must come
// before any Eigen include, and only this file instantiates float matrix products.
#define EIGEN_STACK_ALLOCATION_LIMIT (2 * 1024 * 1024)

#include "engine/mlp.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/observation.h"
#include "swarm/rng.h"

namespace swarm {

const char* const kDefaultPolicyName = "default";

namespace {

Activation parse_activation(const PolicyConfig& c) {
  if (c.activation == "tanh") return Activation::Tanh;
  if (c.activation == "relu") return Activation::Relu;
  if (c.activation == "linear") return Activation::Linear;
  throw std::invalid_argument("policy '" + c.name + "' has unknown activation '" + c.activation +
                              "' (tanh, relu or linear)");
}

// The name, not the block's position, keys the stream: reordering a mission's policies block must not
// change anyone's initial weights.
uint64_t fnv1a(const std::string& s) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char ch : s) {
    h ^= ch;
    h *= 1099511628211ULL;
  }
  return h;
}

std::string shape(const std::vector<int>& layers) {
  std::string out;
  for (size_t i = 0; i < layers.size(); ++i) out += (i ? "-" : "") + std::to_string(layers[i]);
  return out;
}

}  // namespace

int policy_param_count(const std::vector<int>& layers) {
  long long n = 0;
  for (size_t l = 1; l < layers.size(); ++l) n += static_cast<long long>(layers[l]) * layers[l - 1] + layers[l];
  if (n > (1LL << 31) - 1) throw std::invalid_argument("policy has too many parameters (" + shape(layers) + ")");
  return static_cast<int>(n);
}

std::vector<float> lecun_uniform(const std::vector<int>& layers, uint64_t mission_seed, const std::string& name) {
  std::vector<float> out;
  out.reserve(policy_param_count(layers));
  Rng rng(stream_key(mission_seed, kPolicyInitStream, fnv1a(name), 0));
  for (size_t l = 1; l < layers.size(); ++l) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(layers[l - 1]));
    const long long count = static_cast<long long>(layers[l]) * layers[l - 1] + layers[l];
    for (long long i = 0; i < count; ++i) out.push_back(static_cast<float>(rng.uniform(-bound, bound)));
  }
  return out;
}

PolicyNet make_policy_net(const PolicyConfig& c, uint64_t mission_seed) {
  if (c.layers.size() < 2) throw std::invalid_argument("policy '" + c.name + "' needs at least two layer sizes");
  for (int size : c.layers)
    if (size < 1) throw std::invalid_argument("policy '" + c.name + "' has a layer of size " + std::to_string(size));
  PolicyNet net;
  net.name = c.name;
  net.layers = c.layers;
  net.activation = parse_activation(c);
  net.n_params = policy_param_count(c.layers);
  net.init_params = lecun_uniform(c.layers, mission_seed, c.name);
  return net;
}

int find_policy(const Model& m, const std::string& name) {
  for (size_t p = 0; p < m.policy_nets.size(); ++p)
    if (m.policy_nets[p].name == name) return static_cast<int>(p);
  return -1;
}

int resolve_policy(Model& m, const std::string& name) {
  const std::string wanted = name.empty() ? kDefaultPolicyName : name;
  int p = find_policy(m, wanted);
  if (p >= 0) return p;
  if (wanted != kDefaultPolicyName) throw std::invalid_argument("an entity group names unknown policy '" + wanted + "'");
  PolicyConfig def{kDefaultPolicyName, {kObsSize, 200, 200, 50, kPolicyOutputs}, "tanh"};
  m.policy_nets.push_back(make_policy_net(def, m.seed));
  return static_cast<int>(m.policy_nets.size()) - 1;
}

void link_policies(Model& m) {
  m.team_rows.assign(m.teams.size(), {});
  for (int i = 0; i < m.n_agent; ++i) m.team_rows[m.agent_team[i]].push_back(i);
  for (const Group& g : m.groups) {
    if (g.policy < 0) continue;
    PolicyNet& net = m.policy_nets[g.policy];
    if (net.layers.front() != kObsSize)
      throw std::invalid_argument("policy '" + net.name + "' has layers " + shape(net.layers) + ": its input must be " +
                                  std::to_string(kObsSize) + " (observation version " + std::to_string(kObsVersion) +
                                  ")");
    if (net.layers.back() != kPolicyOutputs)
      throw std::invalid_argument("policy '" + net.name + "' has layers " + shape(net.layers) + ": its output must be " +
                                  std::to_string(kPolicyOutputs) + " (a target point)");
    for (int i = g.begin; i < g.end; ++i) net.rows.push_back(i);
    if (std::find(net.teams.begin(), net.teams.end(), g.team) == net.teams.end()) net.teams.push_back(g.team);
    m.needs_sensing = m.needs_sensing || g.end > g.begin;
  }
  for (PolicyNet& net : m.policy_nets) {
    std::sort(net.rows.begin(), net.rows.end());
    std::sort(net.teams.begin(), net.teams.end());
  }
}

void set_policy_params(const Model& m, Data& d, int net, const float* values, long long count) {
  const PolicyNet& p = m.policy_nets.at(net);
  if (count != p.n_params)
    throw std::invalid_argument("policy '" + p.name + "' (" + shape(p.layers) + ") takes " + std::to_string(p.n_params) +
                                " parameters, got " + std::to_string(count));
  d.policy[net].params = Eigen::Map<const Eigen::VectorXf>(values, count);
}

void mlp_forward(const PolicyNet& net, const float* params, const Eigen::MatrixXf& obs, int n,
                 std::vector<Eigen::MatrixXf>& act) {
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const float* p = params;
  for (size_t l = 1; l < net.layers.size(); ++l) {
    const int in = net.layers[l - 1], out = net.layers[l];
    Eigen::Map<const RowMajor> w(p, out, in);
    p += static_cast<size_t>(out) * in;
    Eigen::Map<const Eigen::VectorXf> b(p, out);
    p += out;
    auto y = act[l - 1].leftCols(n);
    if (l == 1) y.noalias() = w * obs.leftCols(n);
    else y.noalias() = w * act[l - 2].leftCols(n);
    y.colwise() += b;
    switch (net.activation) {
      case Activation::Tanh: y = y.array().tanh().matrix(); break;
      case Activation::Relu: y = y.cwiseMax(0.0f); break;
      case Activation::Linear: break;
    }
  }
}

void policy_stage(const Model& m, Data& d) {
  for (size_t p = 0; p < m.policy_nets.size(); ++p) {
    PolicyBuffers& b = d.policy[p];
    if (b.n_live > 0) mlp_forward(m.policy_nets[p], b.params.data(), b.obs, b.n_live, b.act);
  }
}

}  // namespace swarm
