// `gun`: the paper's nose-cone weapon (docs/weapons.md). An agent whose autonomy set cmd.fire fires at the
// nearest live enemy (an agent of a team its own fights: allies are never targets) inside range R and inside a cone of half-angle `cone_half_angle_deg` about its
// nose, at most `rate` shots per second and `ammo` rounds per episode. The hit is drawn from the
// SHOOTER's stream (data.agent_rng), so adding agents elsewhere never changes another agent's luck.
//
// Hit models:
//   presented_area (paper): the target's wireframe (engine/vehicle_mesh.h) posed in the world and
//     projected onto the plane perpendicular to the line of sight; A = its convex-hull area. A shot's
//     dispersion is a cone of half-angle sigma_d, whose footprint at range d is A_disp = pi (d tan sigma_d)^2,
//     and p_hit = 1 - exp(-A / A_disp) (a Poisson-style saturation: p ~ A / A_disp for small targets).
//   noisy_cone (the paper's public code): aim = shooter (pitch, yaw) + N(0, aim_noise^2) each; the shot
//     hits when the line of sight lies within half of the full width w(d) = cone_width * exp(-d / decay)
//     of the noisy aim in azimuth AND in elevation. Comparing the two axes separately is what reproduces
//     The public code's quoted hit rates for a target dead ahead (0.98 at 10 m, 0.56 at 50 m, 0.11 at 100 m).
//
// Per-agent state (weapon_state column): 0 = rounds left, 1 = earliest time of the next shot (s).
// The weapon stage runs after motion, on this step's poses. Groups fire in group order and a kill removes
// its victim at once, so within one step an earlier group's kill pre-empts a later group's shot.
#include <cmath>

#include "engine/math.h"
#include "engine/sensing.h"
#include "engine/vehicle_mesh.h"
#include "swarm/data.h"
#include "swarm/engine.h"
#include "swarm/registry.h"

namespace swarm {
namespace {

enum HitModel { kPresentedArea = 0, kNoisyCone = 1 };
enum Slot { kAmmo = 0, kReadyTime = 1 };

class Gun final : public Weapon {
 public:
  explicit Gun(const Params& p)
      : range_(p.get("range")),
        cos_half_angle_(std::cos(deg2rad(p.get("cone_half_angle_deg")))),
        period_(1.0 / p.get("rate")),
        ammo_(p.get_int("ammo")),
        damage_(p.get("damage")),
        hit_points_(p.get("hit_points")),
        hit_model_(p.get_int("hit_model")),
        tan_dispersion_(std::tan(deg2rad(p.get("dispersion_deg")))),
        aim_noise_(p.get("aim_noise")),
        cone_width_(p.get("cone_width")),
        cone_decay_(p.get("cone_decay")) {}

  int state_size() const override { return 2; }

  void reset(const Model&, Data& d, int row) const override {
    d.weapon_state(kAmmo, row) = ammo_;
    d.weapon_state(kReadyTime, row) = 0.0;
    d.health[row] = hit_points_;  // the hit points of the agents that carry this weapon
  }

  void fire(const Model& m, Data& d, int begin, int end) const override {
    // d.time accumulates dt, so "ready at t" compares with a tolerance far below any step.
    const double tolerance = 1e-9;
    for (int i = begin; i < end; ++i) {
      if (!d.alive[i] || !d.cmd.fire[i]) continue;
      if (d.weapon_state(kAmmo, i) < 1.0 || d.time + tolerance < d.weapon_state(kReadyTime, i)) continue;
      double distance = 0.0;
      const int target = find_target(m, d, i, distance);
      if (target < 0) continue;  // nothing in the cone: no round spent
      const bool hit = hit_model_ == kNoisyCone ? noisy_cone_hit(d, i, target, distance)
                                                : presented_area_hit(m, d, i, target, distance);
      d.weapon_state(kAmmo, i) -= 1.0;
      // At most one shot per step even when 1/rate < dt.
      d.weapon_state(kReadyTime, i) = d.time + period_;
      record_shot(m, d, i, target, hit, damage_);
    }
  }


 private:
  bool uses_neighbours() const override { return true; }

  // Nearest live enemy within range and inside the nose cone (the lower row wins ties), from the
  // spatial index the engine rebuilt after motion: the cost per shooter is the enemies within range.
  int find_target(const Model& m, const Data& d, int i, double& best_distance) const {
    const Eigen::Vector3d p = d.pos.col(i);
    // The nose (a sincos of pitch and of yaw) only once an enemy is in range, which most steps none is.
    Eigen::Vector3d nose;
    bool have_nose = false;
    const int team = m.agent_team[i];
    int best = -1;
    double best2 = 0.0;
    for (int t : m.teams[team].enemies) {
      for_each_within(d.grids[t], p, range_, [&](int j, double r2) {
        if (!d.alive[j] || r2 <= 0.0) return;  // killed earlier in this weapon stage, or coincident
        if (!have_nose) nose = nose_direction(d.att(0, i), d.att(1, i), d.att(2, i)), have_nose = true;
        if ((d.pos.col(j) - p).dot(nose) < cos_half_angle_ * std::sqrt(r2)) return;
        if (best < 0 || goes_before(r2, j, best2, best)) {
          best = j;
          best2 = r2;
        }
      });
    }
    best_distance = std::sqrt(best2);
    return best;
  }

  bool presented_area_hit(const Model& m, Data& d, int i, int j, double distance) const {
    const Eigen::Vector3d los = (d.pos.col(j) - d.pos.col(i)) / distance;
    const VehicleMesh mesh = vehicle_mesh(m.groups[m.agent_group[j]].motion_name, m.agent_radius[j]);
    const double area = presented_area(mesh, body_to_world(d.att(0, j), d.att(1, j), d.att(2, j)), los);
    const double spread = distance * tan_dispersion_;
    const double p_hit = 1.0 - std::exp(-area / (kPi * spread * spread));
    return d.agent_rng[i].uniform() < p_hit;
  }

  bool noisy_cone_hit(Data& d, int i, int j, double distance) const {
    Rng& rng = d.agent_rng[i];
    const double aim_pitch = d.att(1, i) + aim_noise_ * rng.normal();
    const double aim_yaw = d.att(2, i) + aim_noise_ * rng.normal();
    const Eigen::Vector3d r = d.pos.col(j) - d.pos.col(i);
    const double azimuth = std::atan2(r.y(), r.x());
    const double elevation = std::atan2(r.z(), r.head<2>().norm());
    const double half_width = 0.5 * cone_width_ * std::exp(-distance / cone_decay_);
    return std::fabs(wrap_angle(azimuth - aim_yaw)) <= half_width && std::fabs(elevation - aim_pitch) <= half_width;
  }

  double range_, cos_half_angle_, period_;
  int ammo_;
  double damage_, hit_points_;
  int hit_model_;
  double tan_dispersion_, aim_noise_, cone_width_, cone_decay_;
};

}  // namespace

PluginInfo gun_info() {
  return {PluginKind::Weapon,
          "gun",
          "Nose-cone gun (the paper's): fires at the nearest enemy in range and cone; presented-area or noisy-cone hits.",
          {
              float_param("range", 100.0, "m", 0.0, 1e6, "maximum range R"),
              float_param("cone_half_angle_deg", 7.5, "deg", 0.0, 180.0, "half-angle of the firing cone about the nose"),
              float_param("rate", 2.0, "1/s", 1e-6, 1e6, "maximum shots per second (at most one per step)"),
              int_param("ammo", 500, 0, 1e9, "rounds per episode"),
              float_param("damage", 1.0, "hit points", 0.0, 1e9, "hit points a hit removes"),
              float_param("hit_points", 1.0, "hit points", 1e-9, 1e18, "hit points of the agents carrying this weapon"),
              choice_param("hit_model", {"presented_area", "noisy_cone"}, kPresentedArea,
                           "presented_area: p = 1 - exp(-A/A_disp) (paper); noisy_cone: the public code's rule"),
              float_param("dispersion_deg", 0.5, "deg", 1e-6, 45.0, "presented_area: dispersion half-angle sigma_d"),
              float_param("aim_noise", 0.5, "rad", 0.0, 10.0, "noisy_cone: standard deviation of the aim on pitch and yaw"),
              float_param("cone_width", kPi, "rad", 0.0, 2.0 * kPi, "noisy_cone: full width at zero range"),
              float_param("cone_decay", 50.0, "m", 1e-6, 1e6, "noisy_cone: width = cone_width * exp(-d / cone_decay)"),
          },
          [](const Params& p) { return std::make_unique<Gun>(p); },
          {}};
}

}  // namespace swarm
