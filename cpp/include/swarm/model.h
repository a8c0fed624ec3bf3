// The compiled, immutable description of a mission: sizes, per-agent constants and plugin instances.
// Built once by compile(); shared read-only by every episode and thread.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "swarm/config.h"
#include "swarm/dense.h"
#include "swarm/plugin.h"

namespace swarm {

// Plugins keep per-team scratch in fixed-size arrays of this many (no allocation per step); compile
// rejects missions with more teams.
constexpr int kMaxTeams = 64;

struct Team {
  std::string name;
  std::array<uint8_t, 3> colour{0, 0, 0};
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  double base_radius = 25.0;
  // The teams it fights and its friends (allies, itself excluded), ascending: the gun, the sense stage
  // and every plugin that looks for enemies iterate these. Without alliances every other team is an enemy.
  std::vector<int> enemies;
  std::vector<int> friends;
};

// A group of agents of one team sharing spawn rules and plugins; its rows are [begin, end).
struct Group {
  std::string name;  // statistics label (GroupConfig::name, or "<team>.<k>")
  int team = 0;
  int begin = 0;
  int end = 0;
  Eigen::Vector3d spawn_lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d spawn_hi = Eigen::Vector3d::Zero();
  double heading = 0.0;
  double speed = 0.0;
  double min_spacing = 5.0;
  std::string motion_name;
  std::unique_ptr<const MotionModel> motion;
  std::unique_ptr<const Controller> controller;
  std::unique_ptr<const Autonomy> autonomy;
  std::vector<std::unique_ptr<const Safety>> safety;  // applied in this order; may be empty
  std::unique_ptr<const Weapon> weapon;  // may be null
  // What the per-step plugins above were built from: an episode given a member's tunable values
  // rebuilds one of them with those values, for itself alone (swarm/tuning.h).
  PluginConfig controller_config, autonomy_config, weapon_config;
  std::vector<PluginConfig> safety_config;  // one per safety plugin, in order
  // Set for autonomies that observe (Autonomy::observes): the sense stage writes their agents'
  // observations, seen to sensor_range (m; 0 = unlimited); and for those that run a network, which one.
  bool observes = false;
  double sensor_range = 0.0;
  int policy = -1;
};

// A policy network as compiled: its shape, the agents that run it (across groups and teams, so one
// matrix product per layer serves them all) and its seeded initial parameters.
struct PolicyNet {
  std::string name;
  std::vector<int> layers;  // sizes, input first
  Activation activation = Activation::Tanh;
  // The precision the mission asked for, and the kernel that runs it on this machine (swarm/dense.h):
  // bf16 gets Bf16Amx or Bf16Avx512 where present, else Fp32 and precision_fallback (a warning); int8
  // gets the best int8 kernel this CPU runs (the scalar one at least).
  std::string precision = "fp32";
  DenseKernel kernel = DenseKernel::Fp32;
  bool precision_fallback = false;
  // Per-agent copies (issue #15): `copies` networks of this shape, the k-th of `rows` running copy k.
  // The parameters are the copies' vectors end to end, so one member vector trains them all.
  int copies = 1;
  int copy_params = 0;      // one copy's: sum over layers of out*in + out
  int n_params = 0;         // copies * copy_params
  std::vector<int> rows;    // agent rows that run it, ascending
  std::vector<int> teams;   // teams with agents that run it, ascending
  std::vector<float> init_params;  // (n_params) LeCun-uniform from the mission seed, the same for every copy
};

struct Model {
  std::string name;
  double dt = 0.1;
  int max_steps = 0;
  uint64_t seed = 0;
  int n_agent = 0;
  std::vector<Team> teams;
  std::vector<Group> groups;
  std::vector<int> agent_team;    // (n_agent)
  std::vector<int> agent_group;   // (n_agent)
  std::vector<double> agent_radius;  // (n_agent) collision sphere radius, m
  // Spawn waves: the step at whose start each agent enters (0: present at reset), and the rows that
  // enter later, in entry order (step, then row). Before its step an agent is neither alive nor lost.
  std::vector<int> enter_step;    // (n_agent)
  std::vector<int> entry_order;
  // Widest per-agent state over all groups, so Data can hold one column per agent.
  int motion_state_size = 0;
  int controller_state_size = 0;
  int autonomy_state_size = 0;
  int weapon_state_size = 0;
  int control_size = 0;
  std::vector<std::unique_ptr<const Interaction>> interactions;
  std::vector<std::unique_ptr<const EndCondition>> end_conditions;
  std::unique_ptr<const Metric> metric;
  std::vector<PolicyConfig> policies;
  std::vector<PolicyNet> policy_nets;  // every declared policy, plus the implicit "default" if used
  std::vector<std::vector<int>> team_rows;  // (n_team) agent rows of each team, ascending
  bool needs_sensing = false;  // some group observes or queries neighbours: build the spatial index
  int obs_size = 0;            // observations per observing agent (engine/observation.h's layout)
  int policy_out_rows = 0;     // rows of Data::policy_out: the widest network output, padded to kPanel

  // The enemy base nearest to `p` for an agent of `team`, or nullptr when the team has no enemy.
  const Team* nearest_enemy_base(int team, const Eigen::Vector3d& p) const;
};

// Throws std::invalid_argument naming the offending part of the configuration.
std::shared_ptr<const Model> compile(const MissionConfig& config);

}  // namespace swarm
