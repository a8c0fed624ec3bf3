// `defender`: the paper's hand-crafted base defenders (docs/weapons.md).
// Each defender gets a station near its team's base, drawn at reset from its own stream: horizontal
// offset (dx, dy) inside the square |dx|, |dy| <= station_radius, altitude station_altitude + U(0, spread).
// Without an enemy within engage_range it flies to and holds the station, facing the nearest enemy base
// (where attackers come from). With one, it targets the closest live enemy, turns to face it, matches its
// altitude (at least min_altitude) and requests fire every step; the weapon applies range, cone and
// rate rules (docs/weapons.md).
//
// Spread: defender k of a group of n takes the k-th of n equal-length arcs of the square's perimeter,
// a uniform point s on that arc, and the station sqrt(u) * s. The n wedges from the base to the arcs
// have equal area and tile the square, so the group covers every side of the base; with n = 1 the
// station is uniform over the square, i.e. dx, dy ~ U(-R, R) as the paper's stations are drawn. (Each wedge is made of
// triangles with apex at the base and far side on an edge at distance R; in (scale l, arc position s)
// their area element is R * l dl ds, so l = sqrt(u) with s uniform is uniform in area.)
//
// Flight: the command sets cmd.target (has_target = 1) so simple_quadrotor_lqr flies to it and, inside
// its stop radius, yaws to cmd.heading (= bearing to the enemy when engaged). With pursue = false the
// target stays the station while engaged: the defender turns and fires without leaving its post.
// State (autonomy_state column): station x, y, z.
#include <algorithm>
#include <cmath>

#include "engine/math.h"
#include "engine/sensing.h"
#include "swarm/data.h"
#include "swarm/registry.h"

namespace swarm {
namespace {

class Defender final : public Autonomy {
 public:
  bool uses_neighbours() const override { return true; }

  explicit Defender(const Params& p)
      : station_radius_(p.get("station_radius")),
        station_altitude_(p.get("station_altitude")),
        altitude_spread_(p.get("station_altitude_spread")),
        engage_range_(p.get("engage_range")),
        min_altitude_(p.get("min_altitude")),
        hold_radius_(p.get("hold_radius")),
        speed_(p.get("speed")),
        pursue_(p.get_bool("pursue")) {}

  int state_size() const override { return 3; }

  void reset(const Model& m, Data& d, int row) const override {
    const Group& g = m.groups[m.agent_group[row]];
    const int k = row - g.begin, n = g.end - g.begin;
    Rng& rng = d.agent_rng[row];
    const double along = 4.0 * (k + rng.uniform()) / n;  // position on the perimeter, in sides
    const double scale = std::sqrt(rng.uniform());
    const double lift = rng.uniform();
    // Perimeter from corner (R, -R) counter-clockwise: east side, north, west, south.
    static const double corner[5][2] = {{1, -1}, {1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
    const int side = std::min(3, static_cast<int>(along));
    const double f = along - side;
    const double ux = corner[side][0] + f * (corner[side + 1][0] - corner[side][0]);
    const double uy = corner[side][1] + f * (corner[side + 1][1] - corner[side][1]);
    const Eigen::Vector3d& base = m.teams[m.agent_team[row]].base;
    d.autonomy_state(0, row) = base.x() + station_radius_ * scale * ux;
    d.autonomy_state(1, row) = base.y() + station_radius_ * scale * uy;
    d.autonomy_state(2, row) = station_altitude_ + altitude_spread_ * lift;
  }

  void decide(const Model& m, Data& d, int begin, int end) const override {
    const double engage2 = engage_range_ * engage_range_;
    for (int i = begin; i < end; ++i) {
      if (!d.alive[i]) continue;
      const Eigen::Vector3d p = d.pos.col(i);
      const Eigen::Vector3d station = d.autonomy_state.col(i).head<3>();
      const int enemy = nearest_enemy(m, d, i, engage2);
      d.cmd.speed[i] = speed_;
      d.cmd.has_target[i] = 1;
      if (enemy >= 0) {
        const Eigen::Vector3d e = d.pos.col(enemy);
        d.cmd.heading[i] = std::atan2(e.y() - p.y(), e.x() - p.x());
        d.cmd.altitude[i] = std::max(min_altitude_, e.z());
        d.cmd.target.col(i) = pursue_ ? e : station;
        d.cmd.fire[i] = 1;
        continue;
      }
      d.cmd.heading[i] = idle_heading(m, d, i, station);
      d.cmd.altitude[i] = station.z();
      d.cmd.target.col(i) = station;
      d.cmd.fire[i] = 0;
    }
  }

 private:
  // Closest live agent of an enemy team within sqrt(range2) (the lower row wins ties), or -1, from the
  // sense stage's spatial index.
  static int nearest_enemy(const Model& m, const Data& d, int i, double range2) {
    Neighbours best;
    for (int t : m.teams[m.agent_team[i]].enemies) query_grid(d.grids[t], d.pos.col(i), i, range2, 1, best);
    return best.count ? best.idx[0] : -1;
  }

  // Away from the station: towards it (controllers that ignore cmd.target still get there). At the
  // station: face the nearest enemy base, or outward from the own base when there is none.
  double idle_heading(const Model& m, const Data& d, int i, const Eigen::Vector3d& station) const {
    const Eigen::Vector2d to_station = station.head<2>() - d.pos.col(i).head<2>();
    if (to_station.norm() > hold_radius_) return std::atan2(to_station.y(), to_station.x());
    const Team* enemy_base = m.nearest_enemy_base(m.agent_team[i], d.pos.col(i));
    const Eigen::Vector3d from = m.teams[m.agent_team[i]].base;
    const Eigen::Vector3d to = enemy_base ? enemy_base->base : station;
    if ((to - from).head<2>().norm() < 1e-9) return d.att(2, i);
    return std::atan2(to.y() - from.y(), to.x() - from.x());
  }

  double station_radius_, station_altitude_, altitude_spread_, engage_range_, min_altitude_, hold_radius_, speed_;
  bool pursue_;
};

}  // namespace

PluginInfo defender_info() {
  return {PluginKind::Autonomy,
          "defender",
          "Base defender (the paper's): hold a random station around the own base; engage and fire at the closest enemy.",
          {
              tunable(float_param("station_radius", 200.0, "m", 0.0, 1e6, "station offsets dx, dy within +-station_radius of the base"), 200.0),
              float_param("station_altitude", 10.0, "m", 0.0, 1e5, "lowest station altitude"),
              float_param("station_altitude_spread", 100.0, "m", 0.0, 1e5, "station altitude = station_altitude + U(0, spread)"),
              tunable(float_param("engage_range", 300.0, "m", 0.0, 1e7, "engage the closest enemy within this distance"), 300.0),
              float_param("min_altitude", 10.0, "m", 0.0, 1e5, "lowest altitude commanded while matching an enemy's"),
              float_param("hold_radius", 10.0, "m", 0.0, 1e5, "within this horizontal distance of the station, face the enemy base"),
              tunable(float_param("speed", 10.0, "m/s", 0.0, 1e3, "commanded speed (for controllers that fly cmd.speed)"), 10.0),
              bool_param("pursue", true, "while engaged fly at the enemy; false: stay on station, turn and fire"),
          },
          [](const Params& p) { return std::make_unique<Defender>(p); },
          {}};
}

}  // namespace swarm
