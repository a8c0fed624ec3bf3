#include "swarm/tuning.h"

#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "engine/instantiate.h"

namespace swarm {
namespace {

// A number as messages write it: 6 significant digits, no trailing zeros (1e+06, nan).
std::string number(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

// entities[group].slot, and .name after it when given: how messages name a plugin or one of its values.
std::string where(int group, PluginKind slot, const std::string& name = "") {
  return "entities[" + std::to_string(group) + "]." + plugin_kind_name(slot) + (name.empty() ? "" : "." + name);
}

const PluginConfig& config_of(const Group& g, PluginKind slot, const std::string& at) {
  switch (slot) {
    case PluginKind::Controller: return g.controller_config;
    case PluginKind::Autonomy: return g.autonomy_config;
    case PluginKind::Safety: return g.safety_config;
    case PluginKind::Weapon: return g.weapon_config;
    default: throw std::invalid_argument(at + ": only controller, autonomy, safety and weapon plugins are tunable");
  }
}

void check_tunable(const PluginConfig& config, PluginKind slot, const TunedParam& p, const std::string& at) {
  if (config.name.empty()) throw std::invalid_argument(at + ": the group has no " + plugin_kind_name(slot) + " plugin");
  for (const ParamDef& def : find_plugin(slot, config.name).params) {
    if (def.name != p.name) continue;
    if (!def.tunable) throw std::invalid_argument(at + ": parameter '" + p.name + "' of " + config.name + " is not tunable");
    if (!(std::isfinite(p.value) && p.value >= def.min && p.value <= def.max))
      throw std::invalid_argument(at + " is " + number(p.value) + "; expected a finite value in [" + number(def.min) +
                                  ", " + number(def.max) + "]");
    return;
  }
  throw std::invalid_argument(at + ": plugin " + config.name + " has no parameter '" + p.name + "'");
}

// A plugin that refuses the combination of values (its constructor's own checks) is named like a value.
template <typename Kind>
std::shared_ptr<const Kind> build(PluginKind slot, const PluginConfig& config, const std::string& at) {
  try {
    return instantiate<Kind>(slot, config);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(at + ": " + error.what());
  }
}

// The Model was compiled from the original plugin's shape (state sizes, sensing, the policy it runs);
// a value that changed it would need another Model.
void check_shape(bool same, const std::string& group_slot) {
  if (!same) throw std::invalid_argument(group_slot + ": these values change what the Model was compiled for");
}

}  // namespace

void set_tuned_params(const Model& m, Data& d, const std::vector<TunedParam>& params) {
  if (params.empty() && d.tuned.empty()) return;  // the usual episode: nothing to undo
  std::map<std::pair<int, PluginKind>, ParamValues> values;  // per tuned plugin: its configuration's values
  for (const TunedParam& p : params) {
    const std::string at = where(p.group, p.slot, p.name);
    if (p.group < 0 || p.group >= static_cast<int>(m.groups.size()))
      throw std::invalid_argument(at + ": the mission has " + std::to_string(m.groups.size()) + " entity groups");
    const PluginConfig& config = config_of(m.groups[p.group], p.slot, at);
    check_tunable(config, p.slot, p, at);
    ParamValues& given = values[{p.group, p.slot}];
    if (given.empty()) given = config.params;
    given[p.name] = {p.value};
  }
  // Everything is built before anything is replaced, so that a refused value leaves `d` as it was.
  std::vector<GroupPlugins> plugins = model_plugins(m);
  std::vector<std::shared_ptr<const Plugin>> tuned;
  for (auto& [key, given] : values) {
    const auto [group, slot] = key;
    const Group& g = m.groups[group];
    const PluginConfig config{config_of(g, slot, "").name, std::move(given)};
    const std::string at = where(group, slot);
    GroupPlugins& out = plugins[group];
    if (slot == PluginKind::Controller) {
      std::shared_ptr<const Controller> c = build<Controller>(slot, config, at);
      check_shape(c->state_size() == g.controller->state_size(), at);
      out.controller = c.get();
      tuned.push_back(std::move(c));
    } else if (slot == PluginKind::Autonomy) {
      std::shared_ptr<const Autonomy> a = build<Autonomy>(slot, config, at);
      check_shape(a->state_size() == g.autonomy->state_size() && a->runs_policy() == g.autonomy->runs_policy() &&
                      a->observes() == g.autonomy->observes() && a->sensor_range() == g.autonomy->sensor_range() &&
                      a->uses_neighbours() == g.autonomy->uses_neighbours(),
                  at);
      out.autonomy = a.get();
      tuned.push_back(std::move(a));
    } else if (slot == PluginKind::Safety) {
      std::shared_ptr<const Safety> s = build<Safety>(slot, config, at);
      check_shape(s->uses_neighbours() == g.safety->uses_neighbours(), at);
      out.safety = s.get();
      tuned.push_back(std::move(s));
    } else {
      std::shared_ptr<const Weapon> w = build<Weapon>(slot, config, at);
      check_shape(w->state_size() == g.weapon->state_size() && w->uses_neighbours() == g.weapon->uses_neighbours(), at);
      out.weapon = w.get();
      tuned.push_back(std::move(w));
    }
  }
  d.plugins = std::move(plugins);
  d.tuned = std::move(tuned);
}

}  // namespace swarm
