#include "swarm/data.h"

#include "engine/observation.h"

namespace swarm {

Data make_data(const Model& m) {
  const int n = m.n_agent;
  Data d;
  d.pos.setZero(3, n);
  d.vel.setZero(3, n);
  d.att.setZero(3, n);
  d.prev_pos.setZero(3, n);
  d.alive.assign(n, 0);
  d.failed.assign(n, 0);
  d.motion_state.setZero(m.motion_state_size, n);
  d.controller_state.setZero(m.controller_state_size, n);
  d.autonomy_state.setZero(m.autonomy_state_size, n);
  d.weapon_state.setZero(m.weapon_state_size, n);
  d.health.setZero(n);
  d.controls.setZero(m.control_size, n);
  d.cmd.heading.setZero(n);
  d.cmd.altitude.setZero(n);
  d.cmd.speed.setZero(n);
  d.cmd.target.setZero(3, n);
  d.cmd.has_target.assign(n, 0);
  d.cmd.fire.assign(n, 0);
  d.agent_rng.resize(n);
  // Every agent can take part in a few events per step (a shot, a kill, a collision); reserving for
  // that keeps push_back inside step() free of allocation.
  d.events.reserve(4 * static_cast<size_t>(n) + 16);
  d.stats.assign(m.teams.size(), TeamStats{});
  d.group_stats.assign(m.groups.size(), TeamStats{});
  d.spawn_crowded.assign(m.groups.size(), 0);
  d.sweep.order.assign(n, 0);
  d.sweep.lo.assign(n, 0.0);
  d.sweep.hi.assign(n, 0.0);
  make_sense_buffers(m, d);
  d.plugins = model_plugins(m);
  return d;
}

std::vector<GroupPlugins> model_plugins(const Model& m) {
  std::vector<GroupPlugins> plugins;
  for (const Group& g : m.groups) {
    GroupPlugins p{g.controller.get(), g.autonomy.get(), {}, g.weapon.get()};
    for (const auto& s : g.safety) p.safety.push_back(s.get());
    plugins.push_back(std::move(p));
  }
  return plugins;
}

}  // namespace swarm
