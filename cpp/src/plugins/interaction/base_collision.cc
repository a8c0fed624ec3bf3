// `base_collision`: an agent whose path enters an enemy base sphere scores a base hit for its team and
// dies (the paper's rule). Entering the own base, or an ally's, does nothing.
#include <algorithm>

#include "engine/geometry.h"
#include "swarm/data.h"
#include "swarm/engine.h"
#include "swarm/registry.h"

namespace swarm {
namespace {

// Whether the box around the segment a0-a1, grown by r, holds c: a test by comparisons alone that
// passes every segment within r of c, so segment_distance runs only for the few near a base.
bool box_reaches(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, const Eigen::Vector3d& c, double r) {
  for (int k = 0; k < 3; ++k)
    if (c[k] < std::min(a0[k], a1[k]) - r || c[k] > std::max(a0[k], a1[k]) + r) return false;
  return true;
}

class BaseCollision final : public Interaction {
 public:
  explicit BaseCollision(const Params&) {}

  void apply(const Model& m, Data& d) const override {
    for (int i = 0; i < m.n_agent; ++i) {
      if (!d.alive[i]) continue;
      for (int t : m.teams[m.agent_team[i]].enemies) {
        const Team& team = m.teams[t];
        if (!box_reaches(d.prev_pos.col(i), d.pos.col(i), team.base, team.base_radius)) continue;
        if (segment_distance(d.prev_pos.col(i), d.pos.col(i), team.base) <= team.base_radius) {
          record_base_hit(m, d, i, t);
          break;
        }
      }
    }
  }
};

}  // namespace

PluginInfo base_collision_info() {
  return {PluginKind::Interaction,
          "base_collision",
          "Agents entering an enemy base sphere score a base hit and die.",
          {},
          [](const Params& p) { return std::make_unique<BaseCollision>(p); },
          {}};
}

}  // namespace swarm
