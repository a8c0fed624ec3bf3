// `avoidance`: the paper's safety logic (docs/weapons.md), run between autonomy and controller, editing the
// command columns in place, in this priority:
//   1. ground: altitude below ground_altitude, or projected below it within ground_horizon seconds
//      (z + horizon * vz < ground_altitude) -> climb to at least climb_altitude, holding the current heading;
//   2. otherwise, any live agent (ally or enemy) within avoid_distance -> steer directly away from the
//      nearest one: head for the point avoid_distance beyond us along the line from it to us, its
//      altitude clamped to at least min_altitude (so a neighbour below pushes us up, one above pushes us
//      down no lower than min_altitude);
//   3. otherwise the autonomy's command stands.
// When it overrides it clears has_target, so target-seeking controllers (simple_quadrotor_lqr) follow
// heading and altitude. Firing (cmd.fire) is never touched: the paper's firing decisions are not affected by it.
//
// Neighbour search: one range scan per agent on the sense stage's spatial index, O(1) at fixed density.
#include <algorithm>
#include <cmath>

#include "engine/sensing.h"
#include "swarm/data.h"
#include "swarm/registry.h"

namespace swarm {
namespace {

class Avoidance final : public Safety {
 public:
  explicit Avoidance(const Params& p)
      : ground_altitude_(p.get("ground_altitude")),
        ground_horizon_(p.get("ground_horizon")),
        climb_altitude_(p.get("climb_altitude")),
        avoid_distance_(p.get("avoid_distance")),
        min_altitude_(p.get("min_altitude")) {}

  bool uses_neighbours() const override { return true; }

  void filter(const Model& m, Data& d, int begin, int end) const override {
    for (int i = begin; i < end; ++i) {
      if (!d.alive[i]) continue;
      const Eigen::Vector3d p = d.pos.col(i);
      if (p.z() < ground_altitude_ || p.z() + ground_horizon_ * d.vel(2, i) < ground_altitude_) {
        d.cmd.altitude[i] = std::max(climb_altitude_, d.cmd.altitude[i]);
        d.cmd.heading[i] = d.att(2, i);
        d.cmd.has_target[i] = 0;
        continue;
      }
      const int j = nearest_neighbour(m, d, i);
      if (j < 0) continue;
      const Eigen::Vector3d away = p - d.pos.col(j);
      const double gap = away.norm();
      // Coincident agents have no "away"; keep the heading and only enforce the altitude floor.
      const Eigen::Vector3d goal = gap > 1e-9 ? Eigen::Vector3d(p + avoid_distance_ / gap * away) : p;
      if (away.head<2>().norm() > 1e-9) d.cmd.heading[i] = std::atan2(away.y(), away.x());
      else d.cmd.heading[i] = d.att(2, i);
      d.cmd.altitude[i] = std::max(min_altitude_, goal.z());
      d.cmd.target.col(i) = goal;
      d.cmd.has_target[i] = 0;
    }
  }

 private:
  // Nearest live agent of any team other than i within avoid_distance (3-D), or -1; the lower row wins
  // ties. The sense stage's spatial index holds this step's positions (safety runs before motion).
  // A scan of the few cells within avoid_distance (for_each_within), cheaper for so short a range than
  // query_grid's nearest-first walk.
  int nearest_neighbour(const Model& m, const Data& d, int i) const {
    int best = -1;
    double best2 = 0.0;
    for (const TeamGrid& grid : d.grids) {
      for_each_within(grid, d.pos.col(i), avoid_distance_, [&](int j, double d2) {
        if (j != i && (best < 0 || goes_before(d2, j, best2, best))) best = j, best2 = d2;
        return best >= 0 && best2 == 0.0 && best <= j;  // the cell's later rows are higher: none goes before
      });
    }
    return best;
  }

  double ground_altitude_, ground_horizon_, climb_altitude_, avoid_distance_, min_altitude_;
};

}  // namespace

PluginInfo avoidance_info() {
  return {PluginKind::Safety,
          "avoidance",
          "Safety logic (the paper's): climb away from the ground, else steer away from the nearest agent within range.",
          {
              float_param("ground_altitude", 5.0, "m", -1e5, 1e5, "climb when below this altitude, or projected below it"),
              tunable(float_param("ground_horizon", 3.0, "s", 0.0, 1e4, "projection time for the ground check (z + horizon * vz)"), 3.0),
              float_param("climb_altitude", 10.0, "m", -1e5, 1e5, "altitude commanded by the ground rule (at least)"),
              tunable(float_param("avoid_distance", 10.0, "m", 0.0, 1e5, "steer away from the nearest agent within this distance"), 10.0),
              float_param("min_altitude", 10.0, "m", -1e5, 1e5, "lowest altitude commanded while steering away"),
          },
          [](const Params& p) { return std::make_unique<Avoidance>(p); },
          {}};
}

}  // namespace swarm
