// _core.Model, _core.Data and _core.Rollout: the MuJoCo-style boundary. A Model is compiled once and
// immutable; a Data is one episode's state, reset per seed, stepped in two phases, with read-only
// zero-copy numpy views of its columns; a Rollout runs many episodes in lockstep with the GIL released.
#include "model.h"

#include <algorithm>
#include <cstring>
#include <memory>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "convert.h"
#include "pickle.h"
#include "engine/mlp.h"
#include "swarm/engine.h"
#include "swarm/registry.h"
#include "swarm/tuning.h"

namespace py = pybind11;

namespace swarm::bindings {
namespace {

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

int net_index(const Model& m, const std::string& name) {
  const int p = find_policy(m, name);
  if (p >= 0) return p;
  std::string names;
  for (const PolicyNet& net : m.policy_nets) names += (names.empty() ? "" : ", ") + net.name;
  throw std::invalid_argument("mission has no policy '" + name + "' (policies: " + (names.empty() ? "none" : names) + ")");
}

FloatArray flat_params(const py::handle& value) {
  FloatArray values = value.cast<FloatArray>();
  if (values.ndim() != 1) throw std::invalid_argument("policy parameters must be a flat vector");
  return values;
}

// A view of `count` elements of `T` from `ptr` with the given shape and strides, owned by `owner`,
// read-only unless `writeable`.
template <typename T>
py::array view(const T* ptr, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides, py::handle owner,
               bool writeable = false) {
  py::array out(py::dtype::of<T>(), shape, strides, ptr, owner);
  if (!writeable) out.attr("setflags")(py::arg("write") = false);
  return out;
}

// A read-only view of `n` flags stored one byte each (0 or 1), as numpy bools.
py::array bool_view(const uint8_t* ptr, py::ssize_t n, py::handle owner) {
  py::array out(py::dtype("bool"), {n}, {1}, ptr, owner);
  out.attr("setflags")(py::arg("write") = false);
  return out;
}

// Gives each distinct parameter vector of one network an id, by content: episodes whose vectors are
// equal share one product per layer in a rollout.
class WeightIds {
 public:
  uint64_t id_of(const float* values, size_t count) {
    for (const auto& [seen, id] : seen_)
      if (seen == values || std::memcmp(seen, values, count * sizeof(float)) == 0) return id;
    seen_.emplace_back(values, seen_.size() + 1);
    return seen_.back().second;
  }

 private:
  std::vector<std::pair<const float*, uint64_t>> seen_;
};

// The plugin slots of an entity group (GroupConfig's plugin fields), which a gain may name; the safety
// chain's plugins as safety (the first), safety[1], safety[2], ...
constexpr PluginKind kSlots[] = {PluginKind::Motion, PluginKind::Controller, PluginKind::Autonomy,
                                 PluginKind::Safety, PluginKind::Weapon};

std::vector<TunedParam> tuned_params(const std::vector<Gain>& gains) {
  std::vector<TunedParam> out;
  for (const auto& [entity, slot, name, value] : gains) {
    TunedParam p{entity, PluginKind::Motion, 0, name, value};
    bool known = false;
    std::string slots;
    const std::string chain = std::string(plugin_kind_name(PluginKind::Safety)) + "[";
    if (slot.size() > chain.size() + 1 && slot.compare(0, chain.size(), chain) == 0 && slot.back() == ']') {
      const std::string digits = slot.substr(chain.size(), slot.size() - chain.size() - 1);
      if (digits.size() <= 6 && std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
        p.slot = PluginKind::Safety, p.index = std::stoi(digits), known = true;
    }
    for (PluginKind kind : kSlots) {
      if (slot == plugin_kind_name(kind)) p.slot = kind, known = true;
      slots += (slots.empty() ? "" : ", ") + std::string(plugin_kind_name(kind));
    }
    if (!known)
      throw std::invalid_argument("entities[" + std::to_string(entity) + "]." + slot + "." + name + ": '" + slot +
                                  "' is not a plugin slot (" + slots + ", safety[1], ...)");
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace

const Model& ModelHandle::get() const { return *model; }

ModelHandle::ModelHandle(const py::dict& config) : model(compile(to_config(config))), config(config) {
  // precision: bf16 on a machine with neither AMX nor AVX-512 BF16 runs in fp32 (issue #21).
  for (const PolicyNet& net : model->policy_nets)
    if (net.precision_fallback) {
      const std::string message = "policy '" + net.name +
                                  "' asks for precision bf16, but this CPU has neither AMX nor AVX-512 BF16: "
                                  "it runs in fp32";
      if (PyErr_WarnEx(PyExc_RuntimeWarning, message.c_str(), 1) != 0) throw py::error_already_set();
    }
}

int ModelHandle::net(const std::string& name) const { return net_index(*model, name); }

py::list ModelHandle::policies() const {
  py::list out;
  for (const PolicyNet& net : model->policy_nets) {
    py::dict d;
    d["name"] = net.name;
    d["layers"] = net.layers;
    d["activation"] = activation_name(net.activation);
    d["n_params"] = net.n_params;
    d["copies"] = net.copies;
    d["precision"] = kPrecisionNames[is_int8(net.kernel) ? 2 : is_bf16(net.kernel) ? 1 : 0];  // as run
    d["kernel"] = dense_kernel_name(net.kernel);
    std::vector<std::string> teams;
    for (int t : net.teams) teams.push_back(model->teams[t].name);
    d["teams"] = teams;
    d["n_agents"] = net.rows.size();
    out.append(d);
  }
  return out;
}

py::array_t<float> ModelHandle::initial_policy(const std::string& name) const {
  const PolicyNet& net = model->policy_nets[net_index(*model, name)];
  py::array_t<float> a(net.n_params);
  std::copy(net.init_params.begin(), net.init_params.end(), a.mutable_data());
  return a;
}

py::array_t<float> ModelHandle::policy_forward(const std::string& name, const py::handle& params_in,
                                               const py::handle& obs_in) const {
  const PolicyNet& net = model->policy_nets[net_index(*model, name)];
  FloatArray params = flat_params(params_in);
  FloatArray obs = obs_in.cast<FloatArray>();
  if (net.copies > 1)  // which copy would be ambiguous; a copy's own network is its slice of the vector
    throw std::invalid_argument("policy '" + name + "' has " + std::to_string(net.copies) +
                                " per-agent copies; forward one copy through a network of its shape");
  if (params.shape(0) != net.n_params)
    throw std::invalid_argument("policy '" + name + "' takes " + std::to_string(net.n_params) + " parameters");
  if (obs.ndim() != 2 || obs.shape(0) != net.layers.front())
    throw std::invalid_argument("obs must have shape (" + std::to_string(net.layers.front()) + ", n)");
  const int n = static_cast<int>(obs.shape(1)), n_out = net.layers.back();
  PolicyBuffers b = standalone_policy(net, params.data(), n);
  Eigen::MatrixXf x(net.layers.front(), n), y(panels_for(n_out) * kPanel, n);
  for (int k = 0; k < x.rows(); ++k)
    for (int j = 0; j < n; ++j) x(k, j) = obs.at(k, j);
  std::vector<const float*> xs(n);
  std::vector<float*> ys(n);
  for (int j = 0; j < n; ++j) xs[j] = x.col(j).data(), ys[j] = y.col(j).data();
  mlp_forward(net, b.layers.data(), xs.data(), ys.data(), n, b.scratch);
  py::array_t<float> out({static_cast<py::ssize_t>(n_out), static_cast<py::ssize_t>(n)});
  for (int k = 0; k < n_out; ++k)
    for (int j = 0; j < n; ++j) out.mutable_at(k, j) = y(k, j);
  return out;
}

std::vector<std::string> ModelHandle::agent_kind() const {
  std::vector<std::string> kinds;
  for (int g : model->agent_group) kinds.push_back(model->groups[g].motion_name);
  return kinds;
}

std::vector<std::string> ModelHandle::team_names() const {
  std::vector<std::string> names;
  for (const Team& t : model->teams) names.push_back(t.name);
  return names;
}

// -- Data ------------------------------------------------------------------------------------------

DataHandle::DataHandle(const py::object& m)
    : model(m.cast<const ModelHandle&>().model), model_object(m), data(make_data(*model)) {}

void DataHandle::set_policy(const std::string& name, const py::handle& params) {
  const int p = net_index(*model, name);
  FloatArray values = flat_params(params);
  set_policy_params(*model, data, p, values.data(), values.shape(0));
}

void DataHandle::reset_policies() {
  for (size_t p = 0; p < model->policy_nets.size(); ++p) {
    const PolicyNet& net = model->policy_nets[p];
    set_policy_params(*model, data, static_cast<int>(p), net.init_params.data(), net.n_params);
  }
}

void DataHandle::set_gains(const std::vector<Gain>& values) {
  set_tuned_params(*model, data, tuned_params(values));
  gains = values;
}

void DataHandle::reset(uint64_t seed) { swarm::reset(*model, data, seed); }

// Observing an ended episode is allowed (it changes no state the episode's result depends on): an RL
// wrapper's final observation is then that of the final state.
void DataHandle::step_observe() { swarm::step_observe(*model, data); }

void DataHandle::step_advance() {
  check_running();
  swarm::step_advance(*model, data);
}

void DataHandle::check_running() const {
  if (data.done) throw std::invalid_argument("the episode has ended; reset it first");
}

py::dict DataHandle::score() {
  score_episode(*model, data);
  return stats_as_python(*model, data);
}

py::dict DataHandle::run(uint64_t seed, bool record, bool profile) {
  data.profile = profile;
  Recorder recorder;
  {
    py::gil_scoped_release release;
    run_episode(*model, data, seed, record ? &recorder : nullptr);
  }
  data.profile = false;
  py::dict out = summary(*model, data);
  if (record) out["replay"] = replay_as_python(*model, recorder);
  if (profile) {
    py::dict seconds;
    for (int s = 0; s < kStageCount; ++s) seconds[kStageNames[s]] = data.stage_seconds[s];
    out["stage_seconds"] = seconds;
  }
  return out;
}

py::dict summary(const Model& m, const Data& d) {
  py::dict out;
  out["steps"] = d.steps;
  out["sim_time"] = d.time;
  out["teams"] = stats_as_python(m, d);
  out["groups"] = group_stats_as_python(m, d);
  out["spawn_crowded"] = d.spawn_crowded;
  return out;
}

// -- Rollout ---------------------------------------------------------------------------------------

RolloutHandle::RolloutHandle(const ModelHandle& m) : model(m.model) {}

py::list RolloutHandle::run(const std::vector<uint64_t>& seeds, const py::list& members, bool record,
                            const std::vector<std::vector<Gain>>& gains) {
  const Model& m = *model;
  const size_t count = seeds.size();
  if (members.size() != count)
    throw std::invalid_argument(std::to_string(members.size()) + " members for " + std::to_string(count) + " seeds");
  if (!gains.empty() && gains.size() != count)
    throw std::invalid_argument(std::to_string(gains.size()) + " gain lists for " + std::to_string(count) + " seeds");
  while (episodes_.size() < count) episodes_.push_back(std::make_unique<Data>(make_data(m)));
  // Every episode's plugins: the Model's, or rebuilt with its gains.
  for (size_t e = 0; e < count; ++e)
    set_tuned_params(m, *episodes_[e], gains.empty() ? std::vector<TunedParam>{} : tuned_params(gains[e]));
  // Every episode's parameters: the given ones, else the network's seeded initial ones.
  std::vector<WeightIds> ids(m.policy_nets.size());
  std::vector<FloatArray> held;  // keeps the given arrays alive while their contents are compared
  for (size_t e = 0; e < count; ++e) {
    Data& d = *episodes_[e];
    std::vector<uint8_t> given(m.policy_nets.size(), 0);
    for (auto item : members[e].cast<py::dict>()) {
      const int p = net_index(m, item.first.cast<std::string>());
      held.push_back(flat_params(item.second));
      const FloatArray& values = held.back();
      set_policy_params(m, d, p, values.data(), values.shape(0));
      d.policy[p].weights_id = ids[p].id_of(values.data(), values.shape(0));
      given[p] = 1;
    }
    for (size_t p = 0; p < m.policy_nets.size(); ++p) {
      if (given[p]) continue;
      const PolicyNet& net = m.policy_nets[p];
      set_policy_params(m, d, static_cast<int>(p), net.init_params.data(), net.n_params);
      d.policy[p].weights_id = ids[p].id_of(net.init_params.data(), net.init_params.size());
    }
  }
  std::vector<Data*> episodes(count);
  std::vector<Recorder> recorders(record ? count : 0);
  std::vector<Recorder*> recorder_of(count, nullptr);
  for (size_t e = 0; e < count; ++e) {
    episodes[e] = episodes_[e].get();
    if (record) recorder_of[e] = &recorders[e];
  }
  {
    py::gil_scoped_release release;
    rollout(m, episodes.data(), seeds.data(), static_cast<int>(count), recorder_of.data(), scratch_);
  }
  py::list out;
  for (size_t e = 0; e < count; ++e) {
    py::dict result = summary(m, *episodes[e]);
    if (record) result["replay"] = replay_as_python(m, recorders[e]);
    out.append(result);
  }
  return out;
}

// -- bindings --------------------------------------------------------------------------------------

void bind_model(py::module_& m) {
  py::class_<ModelHandle>(m, "Model", "A compiled mission: immutable, shared by every episode.")
      .def(py::init<const py::dict&>(), py::arg("config"))
      .def_property_readonly("policies", &ModelHandle::policies)
      .def_property_readonly("n_agent", [](const ModelHandle& h) { return h.get().n_agent; })
      .def_property_readonly("agent_team", [](const ModelHandle& h) { return h.get().agent_team; })
      .def_property_readonly("agent_kind", &ModelHandle::agent_kind)
      .def_property_readonly("team_names", &ModelHandle::team_names)
      .def_property_readonly("agent_group", [](const ModelHandle& h) { return h.get().agent_group; })
      .def_property_readonly("group_names", [](const ModelHandle& h) {
        std::vector<std::string> names;
        for (const Group& g : h.get().groups) names.push_back(g.name);
        return names;
      })
      .def_property_readonly("obs_size", [](const ModelHandle& h) { return h.get().obs_size; })
      .def_property_readonly("dt", [](const ModelHandle& h) { return h.get().dt; })
      .def_property_readonly("max_steps", [](const ModelHandle& h) { return h.get().max_steps; })
      .def("initial_policy", &ModelHandle::initial_policy, py::arg("name"))
      .def("policy_forward", &ModelHandle::policy_forward, py::arg("name"), py::arg("params"), py::arg("obs"))
      .def_property_readonly("config", [](const ModelHandle& h) { return h.config; },
                             "the engine configuration it was compiled from")
      .def(py::pickle([](const ModelHandle& h) { return py::make_tuple(h.config); },
                      [](const py::tuple& state) { return ModelHandle(state[0].cast<py::dict>()); }));

  py::class_<DataHandle>(m, "Data", "One episode's state: reset per seed, stepped in two phases.")
      .def(py::init([](const py::object& model) { return DataHandle(model); }), py::arg("model"))
      .def("set_policy", &DataHandle::set_policy, py::arg("name"), py::arg("params"))
      .def("reset_policies", &DataHandle::reset_policies)
      .def("set_gains", &DataHandle::set_gains, py::arg("gains"),
           "[(entity, slot, parameter, value)]: this episode's tunable plugin parameters; [] runs the Model's")
      .def("reset", &DataHandle::reset, py::arg("seed"))
      .def("step_observe", &DataHandle::step_observe)
      .def("step_advance", &DataHandle::step_advance)
      .def("score", &DataHandle::score)
      .def("group_stats", [](const DataHandle& h) { return group_stats_as_python(*h.model, h.data); },
           "the statistics per entity group, as score() left them")
      .def("run", &DataHandle::run, py::arg("seed"), py::arg("record") = false, py::arg("profile") = false)
      // A pickled Data is its Model, its gains and the bytes of its state (pickle.h): the copy continues
      // the episode to the same bits as the original.
      .def(py::pickle(
          [](const DataHandle& h) {
            return py::make_tuple(h.model_object, py::cast(h.gains), py::bytes(save_state(h.data)));
          },
          [](const py::tuple& state) {
            DataHandle h(state[0]);
            h.set_gains(state[1].cast<std::vector<Gain>>());
            load_state(*h.model, h.data, state[2].cast<std::string>());
            return h;
          }))
      .def_property_readonly("time", [](const DataHandle& h) { return h.data.time; })
      .def_property_readonly("steps", [](const DataHandle& h) { return h.data.steps; })
      .def_property_readonly("done", [](const DataHandle& h) { return h.data.done; })
      .def_property_readonly("events", [](const DataHandle& h) { return events_as_python(h.data.events); })
      .def_property_readonly("pos", [](py::object self) { return self.cast<DataHandle&>().columns3(self, 0); })
      .def_property_readonly("vel", [](py::object self) { return self.cast<DataHandle&>().columns3(self, 1); })
      .def_property_readonly("att", [](py::object self) { return self.cast<DataHandle&>().columns3(self, 2); })
      .def_property_readonly("alive", [](py::object self) {
        const DataHandle& h = self.cast<const DataHandle&>();
        return bool_view(h.data.alive.data(), static_cast<py::ssize_t>(h.data.alive.size()), self);
      })
      .def_property_readonly("team", [](py::object self) {
        const DataHandle& h = self.cast<const DataHandle&>();
        return view(h.model->agent_team.data(), {h.model->n_agent}, {sizeof(int)}, self);
      })
      .def_property_readonly("obs", [](py::object self) {
        const DataHandle& h = self.cast<const DataHandle&>();
        const py::ssize_t rows = h.data.obs.rows();
        return view(h.data.obs.data(), {h.model->n_agent, rows}, {rows * 4, 4}, self);
      })
      .def_property_readonly("policy_out", [](py::object self) {
        const DataHandle& h = self.cast<const DataHandle&>();
        const py::ssize_t rows = h.data.policy_out.rows();
        return view(h.data.policy_out.data(), {h.model->n_agent, std::min<py::ssize_t>(rows, 3)}, {rows * 4, 4}, self);
      })
      .def_property_readonly("action", [](py::object self) {
        DataHandle& h = self.cast<DataHandle&>();
        return view(h.data.action.data(), {h.model->n_agent, 3}, {24, 8}, self, /*writeable=*/true);
      })
      .def_property_readonly("commands", [](py::object self) {
        const DataHandle& h = self.cast<const DataHandle&>();
        const Commands& c = h.data.cmd;
        const py::ssize_t n = h.model->n_agent;
        py::dict out;
        out["heading"] = view(c.heading.data(), {n}, {8}, self);
        out["altitude"] = view(c.altitude.data(), {n}, {8}, self);
        out["speed"] = view(c.speed.data(), {n}, {8}, self);
        out["target"] = view(c.target.data(), {n, 3}, {24, 8}, self);
        out["has_target"] = bool_view(c.has_target.data(), n, self);
        out["fire"] = bool_view(c.fire.data(), n, self);
        return out;
      });

  py::class_<RolloutHandle>(m, "Rollout", "Many episodes of one model in lockstep, batched per network.")
      .def(py::init<const ModelHandle&>(), py::arg("model"), py::keep_alive<1, 2>())
      .def("run", &RolloutHandle::run, py::arg("seeds"), py::arg("members"), py::arg("record") = false,
           py::arg("gains") = std::vector<std::vector<Gain>>{});
}

py::array DataHandle::columns3(py::handle self, int which) const {
  const Eigen::Matrix3Xd& m = which == 0 ? data.pos : which == 1 ? data.vel : data.att;
  return view(m.data(), {model->n_agent, 3}, {24, 8}, self);
}

}  // namespace swarm::bindings
