#include "swarm/tuning.h"

#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>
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
// The safety chain's first plugin is plain `safety`, as a mission with one safety plugin names it.
std::string where(int group, PluginKind slot, int index, const std::string& name = "") {
  return "entities[" + std::to_string(group) + "]." + plugin_kind_name(slot) +
         (index > 0 ? "[" + std::to_string(index) + "]" : "") + (name.empty() ? "" : "." + name);
}

const PluginConfig& config_of(const Group& g, PluginKind slot, int index, const std::string& at) {
  static const PluginConfig none;
  if (slot != PluginKind::Safety && index != 0)
    throw std::invalid_argument(at + ": only the safety slot holds several plugins");
  switch (slot) {
    case PluginKind::Controller: return g.controller_config;
    case PluginKind::Autonomy: return g.autonomy_config;
    case PluginKind::Safety:
      if (index < 0 || index >= static_cast<int>(g.safety_config.size())) {
        if (index == 0) return none;  // check_tunable names it: the group has no safety plugin
        const size_t held = g.safety_config.size();
        throw std::invalid_argument(at + ": the group has " + std::to_string(held) + " safety plugin" +
                                    (held == 1 ? "" : "s") + " (safety, safety[1], ...)");
      }
      return g.safety_config[index];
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
  std::map<std::tuple<int, PluginKind, int>, ParamValues> values;  // per tuned plugin: its configuration's values
  for (const TunedParam& p : params) {
    const std::string at = where(p.group, p.slot, p.index, p.name);
    if (p.group < 0 || p.group >= static_cast<int>(m.groups.size()))
      throw std::invalid_argument(at + ": the mission has " + std::to_string(m.groups.size()) + " entity groups");
    const PluginConfig& config = config_of(m.groups[p.group], p.slot, p.index, at);
    check_tunable(config, p.slot, p, at);
    ParamValues& given = values[{p.group, p.slot, p.index}];
    if (given.empty()) given = config.params;
    given[p.name] = {p.value};
  }
  // Everything is built before anything is replaced, so that a refused value leaves `d` as it was.
  std::vector<GroupPlugins> plugins = model_plugins(m);
  std::vector<std::shared_ptr<const Plugin>> tuned;
  for (auto& [key, given] : values) {
    const auto [group, slot, index] = key;
    const Group& g = m.groups[group];
    const PluginConfig config{config_of(g, slot, index, "").name, std::move(given)};
    const std::string at = where(group, slot, index);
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
      check_shape(s->uses_neighbours() == g.safety[index]->uses_neighbours(), at);
      out.safety[index] = s.get();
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
