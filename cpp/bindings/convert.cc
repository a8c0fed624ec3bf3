#include "convert.h"

#include <algorithm>
#include <array>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "swarm/registry.h"

namespace py = pybind11;

namespace swarm::bindings {
namespace {

template <typename T>
py::array_t<T> as_array(const std::vector<T>& v, std::vector<py::ssize_t> shape) {
  py::array_t<T> a(shape);
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

}  // namespace

const char* const kEventTypeNames[5] = {"shot", "kill", "ground_collision", "midair_collision", "base_hit"};
const char* const kStageNames[kStageCount] = {"sense", "policy", "autonomy", "safety", "control", "motion",
                                              "interactions"};

const char* activation_name(Activation a) { return kActivationNames[static_cast<int>(a)]; }

py::list registry_as_python() {
  py::list out;
  for (const auto& info : plugin_registry()) {
    py::list params;
    for (const auto& p : info.params) {
      py::dict entry;
      entry["name"] = p.name;
      entry["type"] = param_type_name(p.type);
      entry["default"] = p.default_value;
      entry["unit"] = p.unit;
      entry["min"] = p.min;
      entry["max"] = p.max;
      entry["doc"] = p.doc;
      entry["choices"] = p.choices;
      entry["required"] = p.required;
      entry["tunable"] = p.tunable;
      entry["scale"] = p.scale;
      params.append(entry);
    }
    py::dict d;
    d["kind"] = plugin_kind_name(info.kind);
    d["name"] = info.name;
    d["doc"] = info.doc;
    d["params"] = params;
    d["pairs_with"] = info.pairs_with;
    out.append(d);
  }
  return out;
}

const std::array<std::pair<const char*, int TeamStats::*>, kCountStatCount> kCountStats = {{
    {"kills", &TeamStats::kills},
    {"losses", &TeamStats::losses},
    {"base_hits", &TeamStats::base_hits},
    {"ground_collisions", &TeamStats::ground_collisions},
    {"midair_collisions", &TeamStats::midair_collisions},
    {"shots", &TeamStats::shots},
    {"hits", &TeamStats::hits},
    {"survivors", &TeamStats::survivors},
    {"nonfinite", &TeamStats::nonfinite},
}};

const std::array<std::pair<const char*, double TeamStats::*>, kPositionStatCount> kPositionStats = {{
    {"final_x", &TeamStats::final_x},
    {"final_y", &TeamStats::final_y},
    {"final_z", &TeamStats::final_z},
}};

py::tuple stat_names() {
  py::tuple names(kStatCount);
  names[0] = "score";
  for (size_t i = 0; i < kCountStats.size(); ++i) names[i + 1] = kCountStats[i].first;
  for (size_t i = 0; i < kPositionStats.size(); ++i) names[i + 1 + kCountStats.size()] = kPositionStats[i].first;
  return names;
}

py::tuple position_stat_names() {
  py::tuple names(kPositionStatCount);
  for (size_t i = 0; i < kPositionStats.size(); ++i) names[i] = kPositionStats[i].first;
  return names;
}

namespace {

py::dict stats_entry(const TeamStats& s) {
  py::dict entry;
  entry["score"] = s.score;
  for (const auto& [name, member] : kCountStats) entry[name] = s.*member;
  for (const auto& [name, member] : kPositionStats) entry[name] = s.*member;
  return entry;
}

}  // namespace

py::dict stats_as_python(const Model& m, const Data& d) {
  py::dict teams;
  for (size_t t = 0; t < m.teams.size(); ++t) teams[py::str(m.teams[t].name)] = stats_entry(d.stats[t]);
  return teams;
}

py::dict group_stats_as_python(const Model& m, const Data& d) {
  py::dict groups;
  for (size_t g = 0; g < m.groups.size(); ++g) groups[py::str(m.groups[g].name)] = stats_entry(d.group_stats[g]);
  return groups;
}

py::list events_as_python(const std::vector<Event>& events) {
  py::list out;
  for (const Event& e : events) out.append(py::make_tuple(static_cast<int>(e.type), e.time, e.a, e.b, e.team, e.hit));
  return out;
}

py::dict replay_as_python(const Model& m, const Recorder& r) {
  const py::ssize_t frames = static_cast<py::ssize_t>(r.t.size()), n = m.n_agent;
  py::dict out;
  out["t"] = as_array(r.t, {frames});
  out["pos"] = as_array(r.pos, {frames, n, 3});
  out["vel"] = as_array(r.vel, {frames, n, 3});
  out["att"] = as_array(r.att, {frames, n, 3});
  py::array_t<bool> alive({frames, n});
  std::transform(r.alive.begin(), r.alive.end(), alive.mutable_data(), [](uint8_t a) { return a != 0; });
  out["alive"] = alive;
  out["score"] = as_array(r.score, {frames, static_cast<py::ssize_t>(m.teams.size())});
  out["events"] = events_as_python(r.events);
  return out;
}

}  // namespace swarm::bindings
