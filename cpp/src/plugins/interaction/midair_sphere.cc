// `midair_sphere`: two agents whose collision spheres meet during the step both die. Swept test
// (closest approach of the linear paths), with a sort-and-sweep broadphase along the swarm's wider
// horizontal axis so the cost is O(n log n) rather than O(n^2).
#include <algorithm>

#include "engine/geometry.h"
#include "engine/sweep.h"
#include "swarm/data.h"
#include "swarm/engine.h"
#include "swarm/registry.h"

namespace swarm {
namespace {

class MidairSphere final : public Interaction {
 public:
  explicit MidairSphere(const Params& p) : same_team_(p.get_bool("same_team")) {}

  void apply(const Model& m, Data& d) const override {
    // Each live agent's x-extent over the step, padded by its radius; the scratch buffer is sized by
    // make_data, and std::sort works in place, so nothing is allocated here.
    auto& order = d.scratch_index;
    int count = 0;
    for (int i = 0; i < m.n_agent; ++i)
      if (d.alive[i]) order[count++] = i;
    const int ax = sweep_axis(m, d);
    auto lo = [&](int i) { return std::min(d.prev_pos(ax, i), d.pos(ax, i)) - m.agent_radius[i]; };
    auto hi = [&](int i) { return std::max(d.prev_pos(ax, i), d.pos(ax, i)) + m.agent_radius[i]; };
    std::sort(order.begin(), order.begin() + count, [&](int a, int b) { return lo(a) < lo(b) || (lo(a) == lo(b) && a < b); });
    for (int u = 0; u < count; ++u) {
      const int a = order[u];
      if (!d.alive[a]) continue;
      for (int v = u + 1; v < count && lo(order[v]) <= hi(a); ++v) {
        const int b = order[v];
        if (!d.alive[b]) continue;
        if (!same_team_ && m.agent_team[a] == m.agent_team[b]) continue;
        const double gap = closest_approach(d.prev_pos.col(a), d.pos.col(a), d.prev_pos.col(b), d.pos.col(b));
        if (gap <= m.agent_radius[a] + m.agent_radius[b]) {
          record_midair_collision(m, d, std::min(a, b), std::max(a, b));
          break;  // a is gone
        }
      }
    }
  }

 private:
  bool same_team_;
};

}  // namespace

PluginInfo midair_sphere_info() {
  return {PluginKind::Interaction,
          "midair_sphere",
          "Agents whose collision spheres meet during a step (swept test) both die.",
          {bool_param("same_team", true, "also collide agents of the same team")},
          [](const Params& p) { return std::make_unique<MidairSphere>(p); },
          {}};
}

}  // namespace swarm
