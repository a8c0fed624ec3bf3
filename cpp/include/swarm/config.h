// What the Python mission layer hands to `compile`: a validated, typed description of one mission.
// C++ never parses mission files; these structs are filled by the bindings.
//
// Each struct's fields, beside it, are the mission schema (swarm/fields.h): the keys a mission writes,
// their kinds, bounds and docs, in the mission's order; the default is the member's initializer. The
// structs take the values as the mission writes them (degrees, spawn intervals); compile converts.
#pragma once

#include <cstdint>
#include <iterator>
#include <string>
#include <vector>

#include "swarm/fields.h"
#include "swarm/params.h"

namespace swarm {

// Every position is within this many metres of the origin: far beyond any mission, and small enough that
// distances, box widths and grid cell counts computed from positions stay finite and exact enough.
constexpr double kPositionLimit = 1e6;

// The names PolicyConfig::activation takes, in the order of Activation (dense.h).
constexpr const char* kActivationNames[3] = {"tanh", "relu", "linear"};
// The policy precisions a mission may ask for (issue #21; docs/performance.md).
constexpr const char* kPrecisionNames[3] = {"fp32", "bf16", "int8"};
// What a neural group that names no policy runs, shared by all such groups: the paper's network,
// obs-200-200-50-outputs, tanh (the activation's default).
constexpr const char* kDefaultPolicyName = "default";
constexpr int kDefaultPolicyHidden[3] = {200, 200, 50};

struct PluginConfig {
  std::string name;  // empty: none (an optional slot left out)
  ParamValues params;
};

// Plugins of one kind applied in order, each to what the one before produced (SCRIMMAGE stacks autonomies
// so): a slot a mission fills with one plugin or a list of them. Empty: none.
struct PluginChain {
  std::vector<PluginConfig> plugins;
};

struct TeamConfig {
  std::string name;
  Rgb colour{128, 128, 128};
  Vec3 base{0, 0, 0};
  double base_radius = 25.0;
  std::vector<std::string> allies;  // teams this one does not fight; an alliance is mutual (compile)
};

template <>
inline const FieldTable<TeamConfig>& fields<TeamConfig>() {
  using F = Field<TeamConfig>;
  static const FieldTable<TeamConfig> table = {
      F("name", &TeamConfig::name).required(),
      F("colour", &TeamConfig::colour, "r g b, 0-255").range(0, 255),
      F("base", &TeamConfig::base, "base centre x y z, m").range(-kPositionLimit, kPositionLimit).required(),
      F("base_radius", &TeamConfig::base_radius, "m").range(0, 1e6),
      F("allies", &TeamConfig::allies, "teams this one does not fight; mutual: naming it on one side is enough"),
  };
  return table;
}

struct SpawnConfig {
  Interval x{0, 0};  // m
  Interval y{0, 0};
  Interval z{0, 0};
};

template <>
inline const FieldTable<SpawnConfig>& fields<SpawnConfig>() {
  using F = Field<SpawnConfig>;
  static const FieldTable<SpawnConfig> table = {
      F("x", &SpawnConfig::x, "spawn box x range, m").range(-kPositionLimit, kPositionLimit).required(),
      F("y", &SpawnConfig::y, "spawn box y range, m").range(-kPositionLimit, kPositionLimit).required(),
      F("z", &SpawnConfig::z, "spawn box z range, m").range(-kPositionLimit, kPositionLimit).required(),
  };
  return table;
}

struct GroupConfig {
  std::string name;  // label of the group's statistics; empty: "<team>.<k>", its k-th group of the team
  std::string team;
  int count = 0;
  SpawnConfig spawn;
  double heading_deg = 0.0;  // ENU, 0 = +x
  double speed = 0.0;        // m/s
  double min_spacing = 5.0;  // m; spawns closer than this to an earlier agent are re-drawn
  // Spawn waves (SCRIMMAGE's generate_start_time / generate_rate): agent k of the group enters at
  // enter_time + k / enter_rate s (enter_rate 0: all at enter_time). Defaults: all present at reset.
  double enter_time = 0.0;  // s
  double enter_rate = 0.0;  // agents/s
  PluginConfig motion;
  PluginConfig controller;
  PluginConfig autonomy;
  PluginChain safety;  // applied in order; empty: none
  PluginConfig weapon;  // empty name: unarmed
  std::string policy;  // name of a policy block, for autonomies that run one
};

template <>
inline const FieldTable<GroupConfig>& fields<GroupConfig>() {
  using F = Field<GroupConfig>;
  static const FieldTable<GroupConfig> table = {
      F("name", &GroupConfig::name, "label of the group's statistics; default: <team>.<k>, the team's k-th group"),
      F("team", &GroupConfig::team).required(),
      F("count", &GroupConfig::count).range(0, 1e6).required(),
      F("spawn", &GroupConfig::spawn).required(),
      F("heading_deg", &GroupConfig::heading_deg, "initial heading, deg, 0 = +x (east)").range(-360, 360),
      F("speed", &GroupConfig::speed, "initial speed, m/s").range(0, 1e3),
      F("min_spacing", &GroupConfig::min_spacing, "spawns closer than this are re-drawn, m").range(0, 1e6),
      F("enter_time", &GroupConfig::enter_time, "spawn wave: when the group's first agent enters, s").range(0, 1e7),
      F("enter_rate", &GroupConfig::enter_rate,
        "spawn wave: agents entering per second after the first; 0: all at enter_time").range(0, 1e6),
      F("motion", &GroupConfig::motion).plugin(PluginKind::Motion).required(),
      F("controller", &GroupConfig::controller, "default: the motion model's own").plugin(PluginKind::Controller),
      F("autonomy", &GroupConfig::autonomy).plugin(PluginKind::Autonomy).required(),
      F("safety", &GroupConfig::safety, "one plugin or a list, applied in order; default: none").plugin(PluginKind::Safety),
      F("weapon", &GroupConfig::weapon, "default: unarmed").plugin(PluginKind::Weapon),
      F("policy", &GroupConfig::policy, "name of a policy block"),
  };
  return table;
}

struct PolicyConfig {
  std::string name;
  std::vector<int> layers;
  std::string activation = kActivationNames[0];
  std::string precision = kPrecisionNames[0];
  int copies = 1;  // 1, or one network per agent that runs it (issue #15): the parameters, copy by copy
};

template <>
inline const FieldTable<PolicyConfig>& fields<PolicyConfig>() {
  using F = Field<PolicyConfig>;
  static const FieldTable<PolicyConfig> table = {
      F("name", &PolicyConfig::name).required(),
      F("layers", &PolicyConfig::layers, "layer sizes, input first").required(),
      F("activation", &PolicyConfig::activation).one_of({std::begin(kActivationNames), std::end(kActivationNames)}),
      F("precision", &PolicyConfig::precision,
        "bf16: weights and activations in bf16, fp32 sums, on AMX or AVX-512 BF16; int8: weights per output "
        "row in int8, activations per column in 7 bits, exact integer sums (docs/performance.md)")
          .one_of({std::begin(kPrecisionNames), std::end(kPrecisionNames)}),
      F("copies", &PolicyConfig::copies, "networks, one per agent that runs it, or 1").set_by_layout(),
  };
  return table;
}

struct MissionConfig {
  std::string name;
  double dt = 0.1;
  double duration = 200.0;
  uint64_t seed = 0;
  std::vector<PluginConfig> end_conditions{{"time_limit", {}}, {"team_eliminated", {}}};
  std::vector<TeamConfig> teams;
  std::vector<GroupConfig> groups;
  std::vector<PluginConfig> interactions;
  PluginConfig metric;
  std::vector<PolicyConfig> policies;
};

// The mission's `run` section: MissionConfig's own values. Its name and lists are the mission's structure,
// which the bindings and Python's schema spell out.
template <>
inline const FieldTable<MissionConfig>& fields<MissionConfig>() {
  using F = Field<MissionConfig>;
  static const FieldTable<MissionConfig> table = {
      F("dt", &MissionConfig::dt, "step length, s").range(1e-6, 10.0).required(),
      F("duration", &MissionConfig::duration, "episode length, s (always an end condition)").range(1e-6, 1e7).required(),
      F("seed", &MissionConfig::seed, "default episode seed"),
      F("end_conditions", &MissionConfig::end_conditions).plugin(PluginKind::EndCondition),
  };
  return table;
}

}  // namespace swarm
