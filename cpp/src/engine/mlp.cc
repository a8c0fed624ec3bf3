// Policy networks: shapes, seeded initialization, and the policy stage over one episode or a batch of
// them, through the fixed-order dense kernel (swarm/dense.h).
#include "engine/mlp.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/observation.h"
#include "swarm/rng.h"

namespace swarm {

namespace {

Activation parse_activation(const PolicyConfig& c) {
  for (int a = 0; a < 3; ++a)
    if (c.activation == kActivationNames[a]) return static_cast<Activation>(a);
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
  if (std::find(std::begin(kPrecisionNames), std::end(kPrecisionNames), c.precision) == std::end(kPrecisionNames))
    throw std::invalid_argument("policy '" + c.name + "' has unknown precision '" + c.precision +
                                "' (fp32, bf16 or int8)");
  net.precision = c.precision;
  if (c.precision == kPrecisionNames[1]) {
    net.kernel = bf16_kernel_available();
    net.precision_fallback = net.kernel == DenseKernel::Fp32;
  }
  if (c.precision == kPrecisionNames[2]) {
    for (size_t l = 0; l + 1 < c.layers.size(); ++l)
      if (c.layers[l] > kInt8MaxInputs)
        throw std::invalid_argument("policy '" + c.name + "' has precision int8 and a layer of " +
                                    std::to_string(c.layers[l]) + " inputs: at most " +
                                    std::to_string(kInt8MaxInputs) + " (its int32 sums)");
    net.kernel = int8_kernel_available();
  }
  if (c.copies < 1) throw std::invalid_argument("policy '" + c.name + "' has " + std::to_string(c.copies) + " copies");
  net.copies = c.copies;
  net.copy_params = policy_param_count(c.layers);
  if (static_cast<long long>(net.copy_params) * c.copies > (1LL << 31) - 1)
    throw std::invalid_argument("policy '" + c.name + "' has too many parameters (" + std::to_string(c.copies) +
                                " copies of " + shape(c.layers) + ")");
  net.n_params = net.copy_params * c.copies;
  // Every copy starts from the one network's initialisation, as per-team and per-group copies do.
  const std::vector<float> one = lecun_uniform(c.layers, mission_seed, c.name);
  net.init_params.reserve(net.n_params);
  for (int k = 0; k < c.copies; ++k) net.init_params.insert(net.init_params.end(), one.begin(), one.end());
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
  PolicyConfig def;
  def.name = kDefaultPolicyName;
  def.layers = {m.obs_size, kDefaultPolicyHidden[0], kDefaultPolicyHidden[1], kDefaultPolicyHidden[2], kPolicyOutputs};
  m.policy_nets.push_back(make_policy_net(def, m.seed));
  return static_cast<int>(m.policy_nets.size()) - 1;
}

void link_policies(Model& m) {
  m.team_rows.assign(m.teams.size(), {});
  for (int i = 0; i < m.n_agent; ++i) m.team_rows[m.agent_team[i]].push_back(i);
  for (const Group& g : m.groups) {
    if (g.policy < 0) continue;
    PolicyNet& net = m.policy_nets[g.policy];
    if (net.layers.front() != m.obs_size)
      throw std::invalid_argument("policy '" + net.name + "' has layers " + shape(net.layers) + ": its input must be " +
                                  std::to_string(m.obs_size) + " (observation version " + std::to_string(kObsVersion) +
                                  ")");
    if (net.layers.back() != kPolicyOutputs)
      throw std::invalid_argument("policy '" + net.name + "' has layers " + shape(net.layers) + ": its output must be " +
                                  std::to_string(kPolicyOutputs) + " (a target point)");
    for (int i = g.begin; i < g.end; ++i) net.rows.push_back(i);
    if (std::find(net.teams.begin(), net.teams.end(), g.team) == net.teams.end()) net.teams.push_back(g.team);
  }
  for (const PolicyNet& net : m.policy_nets)
    if (net.copies > 1 && net.copies != static_cast<int>(net.rows.size()))
      throw std::invalid_argument("policy '" + net.name + "' has " + std::to_string(net.copies) + " copies, but " +
                                  std::to_string(net.rows.size()) + " agents run it: one copy per agent");
  for (const Group& g : m.groups) m.needs_sensing = m.needs_sensing || (g.observes && g.end > g.begin);
  m.policy_out_rows = 0;
  for (PolicyNet& net : m.policy_nets) {
    std::sort(net.rows.begin(), net.rows.end());
    std::sort(net.teams.begin(), net.teams.end());
    m.policy_out_rows = std::max(m.policy_out_rows, panels_for(net.layers.back()) * kPanel);
  }
}

// The fp32 layers take the columns in blocks of at most this many, each through the whole network before
// the next: a block's hidden activations (2 x 208 floats a column for the paper's network, 80 KiB for 48)
// then stay in L2 beside the weights (305 KiB), which every column tile streams. Layer by layer, the
// 400 columns of a 16-episode rollout had 0.7 MB of them, which pushed the weights out to L3.
constexpr int kBlockColumns = 48;

void size_policy_scratch(const PolicyNet& net, int columns, PolicyScratch& s) {
  s.columns = columns;
  s.hidden.resize(net.layers.size() - 2);
  const int block = std::min(columns, kBlockColumns);
  for (size_t l = 0; l + 2 < net.layers.size(); ++l) s.hidden[l].setZero(panels_for(net.layers[l + 1]) * kPanel, block);
  // bf16 kernels: each layer's input rows in bf16 (row 0: the observations, converted), one row per
  // column, whole 16-row AMX tiles; zeroed here, so the padding past each layer's inputs stays zero.
  s.bf16.clear();
  if (is_bf16(net.kernel)) {
    const int rows = (columns + 15) / 16 * 16;
    for (size_t l = 0; l + 1 < net.layers.size(); ++l)
      s.bf16.emplace_back(static_cast<size_t>(rows) * bf16_k_pad(net.layers[l]), uint16_t{0});
  }
  // int8 kernels: each layer's input rows of 7-bit codes (row 0: the observations, quantised) and their
  // scales, zeroed here, so the padding past each layer's inputs stays zero.
  s.int8_rows.clear();
  s.int8_scales.clear();
  s.int8_sums.clear();
  s.int8_values.clear();
  if (is_int8(net.kernel)) {
    int widest = 0;
    for (size_t l = 0; l + 1 < net.layers.size(); ++l) {
      s.int8_rows.emplace_back(static_cast<size_t>(columns) * int8_k_quad(net.layers[l]), uint8_t{0});
      s.int8_scales.emplace_back(columns, 0.0f);
      widest = std::max(widest, panels_for(net.layers[l + 1]) * kPanel);
    }
    s.int8_sums.assign(static_cast<size_t>(kInt8TileColumns) * widest, 0);
    s.int8_values.assign(widest, 0.0f);
  }
  s.in.assign(columns, nullptr);
  s.out.assign(columns, nullptr);
  s.result.assign(columns, nullptr);
}

PolicyBuffers standalone_policy(const PolicyNet& net, const float* values, int columns) {
  PolicyBuffers b;
  size_policy_buffers(net, b);
  size_policy_scratch(net, columns, b.scratch);
  pack_policy(b.layers, values);
  return b;
}

void size_policy_buffers(const PolicyNet& net, PolicyBuffers& b) {
  const size_t depth = net.layers.size() - 1;
  b.layers.resize(depth * net.copies);
  for (size_t l = 0; l < b.layers.size(); ++l) {
    size_layer(b.layers[l], net.layers[l % depth], net.layers[l % depth + 1]);
    if (is_bf16(net.kernel)) size_layer_bf16(b.layers[l]);
    if (is_int8(net.kernel)) size_layer_int8(b.layers[l]);
  }
  b.live.assign(net.rows.size(), -1);
  b.live_copy.assign(net.rows.size(), 0);
  b.n_live = 0;
  size_policy_scratch(net, static_cast<int>(net.rows.size()), b.scratch);
}

void set_policy_params(const Model& m, Data& d, int net, const float* values, long long count) {
  const PolicyNet& p = m.policy_nets.at(net);
  if (count != p.n_params)
    throw std::invalid_argument("policy '" + p.name + "' (" + shape(p.layers) + ") takes " + std::to_string(p.n_params) +
                                " parameters, got " + std::to_string(count));
  pack_policy(d.policy[net].layers, values);
}

void pack_policy(std::vector<PackedLayer>& layers, const float* values) {
  for (PackedLayer& layer : layers) {
    pack_layer(layer, values);
    values += static_cast<size_t>(layer.out) * layer.in + layer.out;
  }
}

void mlp_forward(const PolicyNet& net, const PackedLayer* layers, const float* const* x, float* const* y, int n,
                 PolicyScratch& s) {
  const size_t last = net.layers.size() - 2;
  if (is_int8(net.kernel)) {
    // int8: the observations quantised to rows, then every layer from rows to rows, the last to y.
    const Int8Buffers buffers{s.int8_sums.data(), s.int8_values.data()};
    quantize_columns_int8(x, n, layers[0].in, s.int8_rows[0].data(), layers[0].k_quad, s.int8_scales[0].data());
    for (size_t l = 0; l <= last; ++l) {
      const bool hidden = l < last;
      dense_forward_int8(net.kernel, layers[l], net.activation, s.int8_rows[l].data(), layers[l].k_quad,
                         s.int8_scales[l].data(), n, hidden ? s.int8_rows[l + 1].data() : nullptr,
                         hidden ? layers[l + 1].k_quad : 0, hidden ? s.int8_scales[l + 1].data() : nullptr, y,
                         buffers);
    }
    return;
  }
  if (is_bf16(net.kernel)) {
    // bf16: the observations rounded to bf16 rows, then every layer from rows to rows, the last to y.
    to_bf16_rows(net.kernel, x, n, layers[0].in, layers[0].k_pad, s.bf16[0].data(), layers[0].k_pad);
    for (size_t l = 0; l <= last; ++l) {
      const bool hidden = l < last;
      dense_forward_bf16(net.kernel, layers[l], net.activation, s.bf16[l].data(), layers[l].k_pad, n,
                         hidden ? s.bf16[l + 1].data() : nullptr, hidden ? layers[l + 1].k_pad : 0, y);
    }
    return;
  }
  // Blocks of as equal sizes as kBlockColumns allows, each in the hidden matrices' first columns.
  const int blocks = (n + kBlockColumns - 1) / kBlockColumns;
  for (int b = 0, j0 = 0; b < blocks; ++b) {
    const int nb = (n - j0) / (blocks - b);
    for (size_t l = 0; l <= last; ++l) {
      // x may be s.in itself: a block's entries are read by its layer 0 before being reused, and later
      // blocks' entries are not touched.
      const float* const* in = x + j0;
      if (l > 0) {
        const Eigen::MatrixXf& h = s.hidden[l - 1];
        for (int j = 0; j < nb; ++j) s.in[j0 + j] = h.col(j).data();
        in = s.in.data() + j0;
      }
      float* const* out = y + j0;
      if (l < last) {
        Eigen::MatrixXf& h = s.hidden[l];
        for (int j = 0; j < nb; ++j) s.out[j0 + j] = h.col(j).data();
        out = s.out.data() + j0;
      }
      dense_forward(layers[l], net.activation, in, out, nb);
    }
    j0 += nb;
  }
}

namespace {

// The columns of network p's live agents running `copy` in episodes[first] and in every later episode
// that shares its parameters, as kernel pointers into each episode's observations and outputs.
int gather_columns(int p, int copy, Data* const* episodes, int count, int first, const float** x, float** y) {
  const uint64_t id = episodes[first]->policy[p].weights_id;
  int n = 0;
  for (int e = first; e < count; ++e) {
    Data& d = *episodes[e];
    const PolicyBuffers& b = d.policy[p];
    if (b.weights_id != id) continue;
    for (int c = 0; c < b.n_live; ++c) {
      if (b.live_copy[c] != copy) continue;
      x[n] = d.obs.col(b.live[c]).data();
      y[n] = d.policy_out.col(b.live[c]).data();
      ++n;
    }
  }
  return n;
}

// True when an episode before `e` runs network p with the same parameters: e's agents went with it.
bool shares_earlier(int p, Data* const* episodes, int e) {
  for (int f = 0; f < e; ++f)
    if (episodes[f]->policy[p].n_live > 0 && episodes[f]->policy[p].weights_id == episodes[e]->policy[p].weights_id)
      return true;
  return false;
}

// One product per layer and copy for each set of episodes that share network p's parameters. The first
// layer's column pointers go in s.in (mlp_forward reuses it for the hidden layers once they are read), the
// last layer's in s.result. A per-agent copy's product spans that agent in every episode sharing them.
void run_network(const Model& m, int p, Data* const* episodes, int count, PolicyScratch& s) {
  const PolicyNet& net = m.policy_nets[p];
  const size_t depth = net.layers.size() - 1;
  for (int e = 0; e < count; ++e) {
    if (episodes[e]->policy[p].n_live == 0 || shares_earlier(p, episodes, e)) continue;
    for (int copy = 0; copy < net.copies; ++copy) {
      const int n = gather_columns(p, copy, episodes, count, e, s.in.data(), s.result.data());
      if (n == 0) continue;  // a per-agent copy whose agent is down in all of these episodes
      mlp_forward(net, episodes[e]->policy[p].layers.data() + copy * depth, s.in.data(), s.result.data(), n, s);
    }
  }
}

}  // namespace

void batched_policy_stage(const Model& m, Data* const* episodes, int count, std::vector<PolicyScratch>& scratch) {
  for (size_t p = 0; p < m.policy_nets.size(); ++p) {
    run_network(m, static_cast<int>(p), episodes, count, scratch[p]);
  }
}

void policy_stage(const Model& m, Data& d) {
  Data* self = &d;
  for (size_t p = 0; p < m.policy_nets.size(); ++p) {
    run_network(m, static_cast<int>(p), &self, 1, d.policy[p].scratch);
  }
}

}  // namespace swarm
