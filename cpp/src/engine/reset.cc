// reset(): a new episode from a seed. Each agent's stream is keyed by (group, index in group), so its
// spawn and noise do not depend on how many agents other groups have.
#include <cmath>

#include "swarm/engine.h"

namespace swarm {
namespace {

constexpr int kSpawnTries = 100;  // after this many re-draws the last draw is kept

bool too_close(const Data& d, int row, double spacing) {
  const double limit = spacing * spacing;
  for (int j = 0; j < row; ++j)
    if ((d.pos.col(j) - d.pos.col(row)).squaredNorm() < limit) return true;
  return false;
}

void spawn(const Group& g, Data& d, int row) {
  Rng& rng = d.agent_rng[row];
  for (int attempt = 0; attempt < kSpawnTries; ++attempt) {
    for (int k = 0; k < 3; ++k) d.pos(k, row) = rng.uniform(g.spawn_lo[k], g.spawn_hi[k]);
    if (!too_close(d, row, g.min_spacing)) break;
  }
  d.att.col(row) << 0.0, 0.0, g.heading;
  d.vel.col(row) << g.speed * std::cos(g.heading), g.speed * std::sin(g.heading), 0.0;
}

}  // namespace

void reset(const Model& m, Data& d, uint64_t seed) {
  d.time = 0.0;
  d.steps = 0;
  d.done = false;
  d.grids_steps = d.grids_removals = -1;  // the grids index the last episode's agents
  for (double& seconds : d.stage_seconds) seconds = 0.0;
  d.events.clear();
  for (auto& s : d.stats) s = TeamStats{};
  d.motion_state.setZero();
  d.controller_state.setZero();
  d.autonomy_state.setZero();
  d.weapon_state.setZero();
  d.health.setConstant(1.0);  // SPEC §8: one hit point unless a weapon plugin sets otherwise
  d.controls.setZero();
  for (size_t gi = 0; gi < m.groups.size(); ++gi) {
    const Group& g = m.groups[gi];
    for (int i = g.begin; i < g.end; ++i) {
      d.agent_rng[i].seed(stream_key(seed, kAgentStream, gi, i - g.begin));
      d.alive[i] = 1;
      d.failed[i] = 0;
      spawn(g, d, i);
      g.motion->reset(m, d, i);
      g.controller->reset(m, d, i);
      g.autonomy->reset(m, d, i);
      if (g.weapon) g.weapon->reset(m, d, i);
    }
  }
  d.prev_pos = d.pos;
}

}  // namespace swarm
