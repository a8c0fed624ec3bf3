// The mission between Python and C++, by the field tables of swarm/config.h: MissionSpec.engine_config()'s
// dict -> MissionConfig, the tables -> _core.MISSION_SCHEMA, and a config's tabled values back to a dict
// (for the tests: what the engine received). No field is named here: a field added to a table is filled,
// exported and read back by the same walks.
#include <cmath>

#include <pybind11/stl.h>

#include "convert.h"
#include "swarm/registry.h"

namespace py = pybind11;

namespace swarm::bindings {
namespace {

static_assert(std::size(kFieldKinds) == std::variant_size_v<FieldMember<GroupConfig>>, "a kind per member type");

template <typename Config>
void fill(Config& config, const py::handle& from);

PluginConfig to_plugin(const py::handle& h) {
  py::dict d = py::reinterpret_borrow<py::dict>(h);
  return {d["name"].cast<std::string>(), d["params"].cast<ParamValues>()};
}

std::vector<PluginConfig> to_plugins(const py::handle& h) {
  std::vector<PluginConfig> out;
  for (auto item : h.cast<py::list>()) out.push_back(to_plugin(item));
  return out;
}

// One value of a field, by its member's type: plugins as {name, params}, plugin names as a list of names
// (their parameters at their defaults), plugin chains as lists of plugins, sections by their own table, everything else as pybind11 casts it.
template <typename T>
void read(const py::handle& h, T& out) {
  out = h.cast<T>();
}
void read(const py::handle& h, PluginConfig& out) { out = to_plugin(h); }
void read(const py::handle& h, std::vector<PluginConfig>& out) {
  out.clear();
  for (const std::string& name : h.cast<std::vector<std::string>>()) out.push_back({name, {}});
}
void read(const py::handle& h, PluginChain& out) {
  out.plugins.clear();
  for (auto item : py::reinterpret_borrow<py::iterable>(h)) out.plugins.push_back(to_plugin(item));
}
void read(const py::handle& h, SpawnConfig& out) { fill(out, h); }

// A key left out keeps the member's default; a required one must be there (Python always passes every key,
// so this guards direct callers of the engine).
template <typename Config>
void fill(Config& config, const py::handle& from) {
  py::dict d = py::reinterpret_borrow<py::dict>(from);
  for (const Field<Config>& f : fields<Config>()) {
    if (!d.contains(f.name)) {
      if (f.is_required) throw std::invalid_argument("mission config: missing '" + f.name + "'");
      continue;
    }
    const py::object given = d[f.name.c_str()];
    std::visit([&](auto member) { read(given, config.*member); }, f.member);
  }
}

template <typename Config>
Config filled(const py::handle& from) {
  Config config;
  fill(config, from);
  return config;
}

template <typename Config>
std::vector<Config> filled_list(const py::handle& from) {
  std::vector<Config> out;
  for (auto item : from.cast<py::list>()) out.push_back(filled<Config>(item));
  return out;
}

// A value for Python: sequences as tuples (the spec's immutable form, equal to what the validator builds),
// an optional plugin slot left empty as None, plugin names as their names, a plugin chain as a tuple of
// plugins, sections as dicts.
template <typename Config>
py::dict as_python(const Config& config);

template <typename T>
py::object value(const T& v) {
  return py::cast(v);
}
template <typename T, size_t N>
py::object value(const std::array<T, N>& v) {
  return py::tuple(py::cast(v));
}
template <typename T>
py::object value(const std::vector<T>& v) {
  return py::tuple(py::cast(v));
}
py::object value(const PluginConfig& v) {
  if (v.name.empty()) return py::none();
  py::dict d;
  d["name"] = v.name;
  d["params"] = v.params;
  return d;
}
py::object value(const std::vector<PluginConfig>& v) {
  py::tuple names(v.size());
  for (size_t i = 0; i < v.size(); ++i) names[i] = v[i].name;
  return names;
}
py::object value(const PluginChain& v) {
  py::tuple plugins(v.plugins.size());
  for (size_t i = 0; i < v.plugins.size(); ++i) plugins[i] = value(v.plugins[i]);
  return plugins;
}
py::object value(const SpawnConfig& v) { return as_python(v); }

template <typename Config>
py::dict as_python(const Config& config) {
  py::dict out;
  for (const Field<Config>& f : fields<Config>())
    std::visit([&](auto member) { out[f.name.c_str()] = value(config.*member); }, f.member);
  return out;
}

template <typename Config>
py::list as_python(const std::vector<Config>& configs) {
  py::list out;
  for (const Config& c : configs) out.append(as_python(c));
  return out;
}

py::object bound(double b) { return std::abs(b) >= kUnbounded ? py::none() : py::cast(b); }

template <typename Config>
py::list schema_of();

// A row's nested table, for section fields.
template <typename Member>
py::list sub_rows(Member) {
  return py::list();
}
template <typename Config>
py::list sub_rows(SpawnConfig Config::*) {
  return schema_of<SpawnConfig>();
}

template <typename Config>
py::list schema_of() {
  const Config defaults{};
  py::list rows;
  for (const Field<Config>& f : fields<Config>()) {
    py::dict row;
    row["name"] = f.name;
    row["kind"] = kFieldKinds[f.member.index()];
    row["default"] = std::visit([&](auto member) { return value(defaults.*member); }, f.member);
    row["required"] = f.is_required;
    row["min"] = bound(f.min);
    row["max"] = bound(f.max);
    row["doc"] = f.doc;
    row["choices"] = py::tuple(py::cast(f.choices));
    const bool names_plugins = std::holds_alternative<PluginConfig Config::*>(f.member) ||
                               std::holds_alternative<std::vector<PluginConfig> Config::*>(f.member) ||
                               std::holds_alternative<PluginChain Config::*>(f.member);
    row["plugin_kind"] = names_plugins ? plugin_kind_name(f.plugin_kind) : "";
    row["in_file"] = f.in_file;
    row["sub"] = std::visit([](auto member) { return sub_rows(member); }, f.member);
    rows.append(row);
  }
  return rows;
}

}  // namespace

MissionConfig to_config(const py::dict& d) {
  MissionConfig c;
  c.name = d["name"].cast<std::string>();
  fill(c, d["run"]);
  c.teams = filled_list<TeamConfig>(d["teams"]);
  c.groups = filled_list<GroupConfig>(d["groups"]);
  c.interactions = to_plugins(d["interactions"]);
  c.metric = to_plugin(d["metric"]);
  c.policies = filled_list<PolicyConfig>(d["policies"]);
  return c;
}

py::dict config_as_python(const MissionConfig& c) {
  py::dict out;
  out["run"] = as_python(c);
  out["teams"] = as_python(c.teams);
  out["groups"] = as_python(c.groups);
  out["policies"] = as_python(c.policies);
  return out;
}

py::dict mission_schema() {
  py::dict out;
  out["run"] = schema_of<MissionConfig>();
  out["team"] = schema_of<TeamConfig>();
  out["entity"] = schema_of<GroupConfig>();
  out["policy"] = schema_of<PolicyConfig>();
  return out;
}

}  // namespace swarm::bindings
