// `ground_collision`: an agent whose collision sphere touches the ground (z <= radius) dies.
#include "swarm/data.h"
#include "swarm/engine.h"
#include "swarm/registry.h"

namespace swarm {
namespace {

class GroundCollision final : public Interaction {
 public:
  explicit GroundCollision(const Params&) {}

  void apply(const Model& m, Data& d) const override {
    for (int i = 0; i < m.n_agent; ++i)
      if (d.alive[i] && d.pos(2, i) <= m.agent_radius[i]) record_ground_collision(m, d, i);
  }
};

}  // namespace

PluginInfo ground_collision_info() {
  return {PluginKind::Interaction,
          "ground_collision",
          "Agents whose collision sphere touches the ground (z <= radius) die.",
          {},
          [](const Params& p) { return std::make_unique<GroundCollision>(p); },
          {}};
}

}  // namespace swarm
