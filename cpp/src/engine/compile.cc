// compile(): MissionConfig -> immutable Model. All checks that need the registry happen here once.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "engine/instantiate.h"
#include "engine/math.h"
#include "engine/mlp.h"
#include "engine/observation.h"
#include "swarm/model.h"
#include "swarm/registry.h"

namespace swarm {
namespace {

Eigen::Vector3d vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

int team_index(const std::vector<Team>& teams, const std::string& name) {
  for (size_t t = 0; t < teams.size(); ++t)
    if (teams[t].name == name) return static_cast<int>(t);
  throw std::invalid_argument("entity group names unknown team '" + name + "'");
}

// The step at whose start an agent due at `time` s enters: the first whose start time is not earlier.
int entry_step(double time, double dt) { return static_cast<int>(std::ceil(time / dt - 1e-9)); }

void add_group(Model& model, const GroupConfig& g) {
  Group group;
  group.team = team_index(model.teams, g.team);
  int of_team = 0;
  for (const Group& other : model.groups) of_team += other.team == group.team;
  group.name = g.name.empty() ? g.team + "." + std::to_string(of_team) : g.name;
  for (const Group& other : model.groups)
    if (other.name == group.name) throw std::invalid_argument("two entity groups are named '" + group.name + "'");
  if (!(g.enter_time >= 0 && std::isfinite(g.enter_time)) || !(g.enter_rate >= 0 && std::isfinite(g.enter_rate)))
    throw std::invalid_argument("entity group '" + group.name + "' has a negative or non-finite enter_time or enter_rate");
  group.begin = model.n_agent;
  group.end = model.n_agent + g.count;
  group.spawn_lo = {g.spawn.x[0], g.spawn.y[0], g.spawn.z[0]};
  group.spawn_hi = {g.spawn.x[1], g.spawn.y[1], g.spawn.z[1]};
  // A box whose width is not finite (e.g. +-1e308) draws non-finite positions and breaks every grid.
  if (!(group.spawn_hi - group.spawn_lo).allFinite() || !(group.spawn_lo.array() <= group.spawn_hi.array()).all())
    throw std::invalid_argument("entity group of team '" + g.team + "' has a spawn box that is not finite or not lo <= hi");
  // x * (pi / 180), as Python's math.radians rounds it where the mission layer converted before, not
  // deg2rad's (x * pi) / 180: the same initial headings to the bit (tests/engine/test_determinism.py).
  group.heading = g.heading_deg * (kPi / 180.0);
  group.speed = g.speed;
  group.min_spacing = g.min_spacing;
  group.motion_name = g.motion.name;
  group.motion = instantiate<MotionModel>(PluginKind::Motion, g.motion);
  const PluginInfo& controller_info = find_plugin(PluginKind::Controller, g.controller.name);
  const auto& pairs = controller_info.pairs_with;
  if (std::find(pairs.begin(), pairs.end(), g.motion.name) == pairs.end())
    throw std::invalid_argument("controller '" + g.controller.name + "' cannot drive motion model '" + g.motion.name + "'");
  group.controller = instantiate<Controller>(PluginKind::Controller, g.controller);
  group.autonomy = instantiate<Autonomy>(PluginKind::Autonomy, g.autonomy);
  group.observes = group.autonomy->observes();
  group.sensor_range = group.autonomy->sensor_range();
  if (group.autonomy->runs_policy()) group.policy = resolve_policy(model, g.policy);
  for (const PluginConfig& s : g.safety.plugins) group.safety.push_back(instantiate<Safety>(PluginKind::Safety, s));
  if (!g.weapon.name.empty()) group.weapon = instantiate<Weapon>(PluginKind::Weapon, g.weapon);
  group.controller_config = g.controller;
  group.autonomy_config = g.autonomy;
  group.safety_config = g.safety.plugins;
  group.weapon_config = g.weapon;

  model.n_agent = group.end;
  model.motion_state_size = std::max(model.motion_state_size, group.motion->state_size());
  model.control_size = std::max(model.control_size, group.motion->control_size());
  model.controller_state_size = std::max(model.controller_state_size, group.controller->state_size());
  model.autonomy_state_size = std::max(model.autonomy_state_size, group.autonomy->state_size());
  if (group.weapon) model.weapon_state_size = std::max(model.weapon_state_size, group.weapon->state_size());
  const int group_index = static_cast<int>(model.groups.size());
  for (int i = group.begin; i < group.end; ++i) {
    const double due = g.enter_time + (g.enter_rate > 0 ? (i - group.begin) / g.enter_rate : 0.0);
    // Past the last step is never: clamp before the int cast, which would overflow.
    model.enter_step.push_back(due / model.dt > model.max_steps ? model.max_steps + 1 : entry_step(due, model.dt));
    model.agent_team.push_back(group.team);
    model.agent_group.push_back(group_index);
    model.agent_radius.push_back(group.motion->radius());
  }
  model.groups.push_back(std::move(group));
}

// Alliances are mutual: a team naming another as ally makes both friends. Everyone else is an enemy.
void link_teams(Model& model, const MissionConfig& config) {
  const size_t n = model.teams.size();
  std::vector<uint8_t> hostile(n * n, 1);  // (n x n) 1 where two teams fight
  for (size_t t = 0; t < n; ++t) {
    hostile[t * n + t] = 0;
    for (const std::string& ally : config.teams[t].allies) {
      const size_t a = static_cast<size_t>(team_index(model.teams, ally));
      hostile[t * n + a] = hostile[a * n + t] = 0;
    }
  }
  for (size_t t = 0; t < n; ++t)
    for (size_t u = 0; u < n; ++u) {
      if (u == t) continue;
      (hostile[t * n + u] ? model.teams[t].enemies : model.teams[t].friends).push_back(static_cast<int>(u));
    }
}

// The rows that enter after reset, ordered by entry step, then row: the entry stage walks them once.
void order_entries(Model& model) {
  for (int i = 0; i < model.n_agent; ++i)
    if (model.enter_step[i] > 0) model.entry_order.push_back(i);
  std::stable_sort(model.entry_order.begin(), model.entry_order.end(),
                   [&](int a, int b) { return model.enter_step[a] < model.enter_step[b]; });
}

}  // namespace

const Team* Model::nearest_enemy_base(int team, const Eigen::Vector3d& p) const {
  const Team* best = nullptr;
  double best_distance = 0.0;
  for (int t : teams[team].enemies) {
    const double distance = (teams[t].base - p).squaredNorm();
    if (!best || distance < best_distance) {
      best = &teams[t];
      best_distance = distance;
    }
  }
  return best;
}

std::shared_ptr<const Model> compile(const MissionConfig& config) {
  auto model = std::make_shared<Model>();
  model->name = config.name;
  if (!(config.dt > 0)) throw std::invalid_argument("run.dt must be positive");
  if (!(config.duration > 0)) throw std::invalid_argument("run.duration must be positive");
  model->dt = config.dt;
  const double steps = std::ceil(config.duration / config.dt - 1e-9);
  // Casting a count past INT_MAX to int is undefined (a release build ran one step and reported success).
  if (!(steps <= std::numeric_limits<int>::max()))
    throw std::invalid_argument("run.duration / run.dt is more than 2^31 - 1 steps");
  model->max_steps = static_cast<int>(steps);
  model->seed = config.seed;
  model->obs_size = kObsSize;
  if (config.teams.empty() || config.teams.size() > kMaxTeams)
    throw std::invalid_argument("a mission needs between 1 and " + std::to_string(kMaxTeams) + " teams");
  for (const auto& t : config.teams) {
    Team team;
    team.name = t.name;
    for (int k = 0; k < 3; ++k) team.colour[k] = static_cast<uint8_t>(std::clamp(t.colour[k], 0, 255));
    team.base = vec(t.base);
    team.base_radius = t.base_radius;
    model->teams.push_back(team);
  }
  link_teams(*model, config);
  // Networks first, so groups can resolve their policy by name.
  for (const auto& p : config.policies) {
    if (find_policy(*model, p.name) >= 0) throw std::invalid_argument("policy '" + p.name + "' is defined twice");
    model->policy_nets.push_back(make_policy_net(p, model->seed));
  }
  for (const auto& g : config.groups) add_group(*model, g);
  order_entries(*model);
  link_policies(*model);
  for (const Group& g : model->groups) {
    const bool queries = g.autonomy->uses_neighbours() || std::any_of(g.safety.begin(), g.safety.end(), [](const auto& s) { return s->uses_neighbours(); }) ||
                         (g.weapon && g.weapon->uses_neighbours());
    model->needs_sensing = model->needs_sensing || (queries && g.end > g.begin);
  }
  if (model->n_agent == 0) throw std::invalid_argument("a mission needs at least one agent");
  for (const auto& c : config.interactions) model->interactions.push_back(instantiate<Interaction>(PluginKind::Interaction, c));
  for (const auto& c : config.end_conditions)
    model->end_conditions.push_back(instantiate<EndCondition>(PluginKind::EndCondition, c));
  model->metric = instantiate<Metric>(PluginKind::Metric, config.metric);
  model->policies = config.policies;
  return model;
}

}  // namespace swarm
