// `neural`: the shared policy network of the paper. The sense stage has written this group's
// observations and the policy stage has run the network over every agent that shares it; this plugin
// only turns each agent's three outputs into commands (SPEC §5).
#include <algorithm>
#include <cmath>

#include "engine/fast_math.h"
#include "engine/math.h"
#include "engine/observation.h"
#include "swarm/data.h"
#include "swarm/registry.h"

namespace swarm {
namespace {

enum Mapping { kTargetPoint = 0, kPublicCode = 1 };

constexpr double kTargetReach = 100.0;   // m: o in [-1, 1]^3 spans a 200 m cube around the agent
constexpr double kSpeedReach = 10.0;     // m/s: public-code mapping, speed = |v| + 10 o2
constexpr double kAltitudeReach = 100.0;  // m: public-code mapping, altitude = z + 100 o1

class Neural final : public PolicyAutonomy {
 public:
  explicit Neural(const Params& p)
      : speed_(p.get("speed")),
        mapping_(p.get_int("output_mapping")),
        sensor_range_(p.get("sensor_range")),
        auto_fire_(p.get_bool("auto_fire")),
        hold_radius_(p.get("hold_radius")) {}

  double sensor_range() const override { return sensor_range_; }

  // The held heading and altitude commands: what a target point at the agent itself means.
  int state_size() const override { return 2; }

  void reset(const Model&, Data& d, int row) const override {
    d.autonomy_state(0, row) = d.att(2, row);
    d.autonomy_state(1, row) = d.pos(2, row);
  }

  void decide(const Model& m, Data& d, int begin, int end) const override {
    if (begin >= end) return;
    const Group& g = m.groups[m.agent_group[begin]];
    const PolicyBuffers& buffers = d.policy[g.policy];
    const Eigen::MatrixXf& out = buffers.act.back();
    for (int i = begin; i < end; ++i) {
      const int col = d.policy_col[i];
      if (!d.alive[i] || col < 0) continue;
      // tanh already bounds the outputs; the clamp keeps relu/linear networks from commanding
      // targets kilometres away.
      Eigen::Vector3d o;
      for (int k = 0; k < 3; ++k) o[k] = clamp(static_cast<double>(out(k, col)), -1.0, 1.0);
      const double yaw = d.att(2, i);
      if (mapping_ == kTargetPoint) {
        const Eigen::Vector3d ref = kTargetReach * o;  // heading frame
        const double c = buffers.heading(0, col), s = buffers.heading(1, col);  // the observation's frame
        const Eigen::Vector3d world(c * ref.x() - s * ref.y(), s * ref.x() + c * ref.y(), ref.z());
        // A point within hold_radius of the agent gives no direction (atan2(0, 0) is arbitrary, and
        // "the current yaw" would let noise and wind walk the heading away): the previous command
        // holds instead, so an all-zero policy flies straight and level on its spawn heading.
        if (ref.head<2>().norm() >= hold_radius_)
          d.autonomy_state(0, i) = wrap_angle(yaw + atan2_kernel(ref.y(), ref.x()));
        if (std::fabs(ref.z()) >= hold_radius_) d.autonomy_state(1, i) = d.pos(2, i) + ref.z();
        d.cmd.heading[i] = d.autonomy_state(0, i);
        d.cmd.altitude[i] = d.autonomy_state(1, i);
        d.cmd.speed[i] = speed_;
        d.cmd.target.col(i) = d.pos.col(i) + world;
        d.cmd.has_target[i] = 1;
      } else {
        d.cmd.heading[i] = wrap_angle(kPi * o[0]);
        d.cmd.altitude[i] = d.pos(2, i) + kAltitudeReach * o[1];
        d.cmd.speed[i] = std::max(0.0, d.vel.col(i).norm() + kSpeedReach * o[2]);
        d.cmd.has_target[i] = 0;
      }
      d.cmd.fire[i] = auto_fire_ ? 1 : 0;
    }
  }

 private:
  double speed_;
  int mapping_;
  double sensor_range_;
  bool auto_fire_;
  double hold_radius_;
};

}  // namespace

PluginInfo neural_info() {
  return {PluginKind::Autonomy,
          "neural",
          "The shared MLP policy on the 102 observations (docs/observations.md); the entity's `policy` "
          "names its network (default: 102-200-200-50-3 tanh, shared by every neural entity without one).",
          {
              float_param("speed", 25.0, "m/s", 0.0, 1e3, "cruise speed commanded with a target point"),
              choice_param("output_mapping", {"target_point", "public_code"}, kTargetPoint,
                           "target_point: o is a point 100 m * o in the heading frame (SPEC §5); "
                           "public_code: heading pi*o0, altitude z+100*o1, speed |v|+10*o2"),
              float_param("sensor_range", 0.0, "m", 0.0, 1e9,
                          "neighbours farther than this are not observed; 0 = unlimited"),
              bool_param("auto_fire", true,
                         "request fire every step; the weapon still decides whether a shot is possible"),
              float_param("hold_radius", 1.0, "m", 0.0, 100.0,
                          "target_point: a target this close (horizontally / vertically) holds the previous "
                          "heading / altitude command"),
          },
          [](const Params& p) { return std::make_unique<Neural>(p); },
          {}};
}

}  // namespace swarm
