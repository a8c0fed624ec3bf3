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
    // Each live agent's extent along the sweep axis over the step, padded by its radius.
    auto lo = [&](int i, int ax) { return std::min(d.prev_pos(ax, i), d.pos(ax, i)) - m.agent_radius[i]; };
    auto hi = [&](int i, int ax) { return std::max(d.prev_pos(ax, i), d.pos(ax, i)) + m.agent_radius[i]; };
    sweep_midair(m, d, same_team_, lo, hi, [&](int a, int b) {
      const double gap = closest_approach(d.prev_pos.col(a), d.pos.col(a), d.prev_pos.col(b), d.pos.col(b));
      return gap <= m.agent_radius[a] + m.agent_radius[b];
    });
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
