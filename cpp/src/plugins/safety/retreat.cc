// `retreat`: a damaged agent breaks off and flies home. Once its hit points fall below `health_below`
// the agent's commands are replaced, whatever its autonomy decided: fly to the own base at `altitude`
// and `speed`, and hold fire. It is a safety filter, run after the autonomy, so every autonomy (neural or
// scripted) gets the same rule without knowing of it. It rewrites every command column it touches, so
// after `avoidance` in a group's safety list it has the last word; before it, avoidance edits the flight
// home (docs/plugins.md). Hit points (Data::health) are set by the weapon plugin the agent
// carries (gun: hit_points) and lowered by hits; unarmed agents have 1.
#include <cmath>

#include "swarm/data.h"
#include "swarm/registry.h"

namespace swarm {
namespace {

class Retreat final : public Safety {
 public:
  explicit Retreat(const Params& p)
      : health_below_(p.get("health_below")), altitude_(p.get("altitude")), speed_(p.get("speed")) {}

  void filter(const Model& m, Data& d, int begin, int end) const override {
    for (int i = begin; i < end; ++i) {
      if (!d.alive[i] || !(d.health[i] < health_below_)) continue;
      const Eigen::Vector3d& home = m.teams[m.agent_team[i]].base;
      d.cmd.heading[i] = std::atan2(home.y() - d.pos(1, i), home.x() - d.pos(0, i));
      d.cmd.altitude[i] = altitude_;
      d.cmd.speed[i] = speed_;
      d.cmd.target.col(i) << home.x(), home.y(), altitude_;
      d.cmd.has_target[i] = 1;
      d.cmd.fire[i] = 0;
    }
  }

 private:
  double health_below_, altitude_, speed_;
};

}  // namespace

PluginInfo retreat_info() {
  return {PluginKind::Safety,
          "retreat",
          "Damaged agents (hit points below health_below) stop firing and fly home to the own base.",
          {
              tunable(float_param("health_below", 1.0, "hit points", 0.0, 1e18, "retreat once hit points fall below this"), 1.0),
              float_param("altitude", 100.0, "m", 0.0, 1e5, "altitude of the flight home"),
              float_param("speed", 25.0, "m/s", 0.0, 1e3, "speed of the flight home"),
          },
          [](const Params& p) { return std::make_unique<Retreat>(p); },
          {}};
}

}  // namespace swarm
