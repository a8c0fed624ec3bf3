// How a policy's three outputs become commands (docs/observations.md), shared by `neural` (outputs from the engine's
// network) and `external` (outputs written from Python), so the two fly an agent identically.
#pragma once

#include <cmath>

#include "engine/fast_math.h"
#include "engine/math.h"
#include "swarm/data.h"
#include "swarm/params.h"

namespace swarm {

enum OutputMapping { kTargetPoint = 0, kPublicCode = 1 };

constexpr double kTargetReach = 100.0;    // m: o in [-1, 1]^3 spans a 200 m cube around the agent
constexpr double kSpeedReach = 10.0;      // m/s: public-code mapping, speed = |v| + 10 o2
constexpr double kAltitudeReach = 100.0;  // m: public-code mapping, altitude = z + 100 o1

struct OutputCommands {
  double speed;        // m/s, commanded with a target point
  int mapping;         // OutputMapping
  double hold_radius;  // m

  // The parameters both plugins publish, in their tables.
  static OutputCommands from(const Params& p) {
    return {p.get("speed"), p.get_int("output_mapping"), p.get("hold_radius")};
  }

  // Agent i's commands from its outputs o (each clamped to [-1, 1]). The heading frame is the one its
  // observations were taken in (data.obs_frame). Keeps the held heading and altitude in
  // autonomy_state rows 0 and 1.
  void apply(Data& d, int i, const double (&raw)[3]) const {
    // tanh already bounds a network's outputs; the clamp keeps relu/linear networks and outside code
    // from commanding targets kilometres away.
    Eigen::Vector3d o;
    for (int k = 0; k < 3; ++k) o[k] = clamp(raw[k], -1.0, 1.0);
    const double yaw = d.att(2, i);
    if (mapping == kTargetPoint) {
      const Eigen::Vector3d ref = kTargetReach * o;  // heading frame
      const double c = d.obs_frame(0, i), s = d.obs_frame(1, i);
      const Eigen::Vector3d world(c * ref.x() - s * ref.y(), s * ref.x() + c * ref.y(), ref.z());
      // A point within hold_radius of the agent gives no direction (atan2(0, 0) is arbitrary, and
      // "the current yaw" would let noise and wind walk the heading away): the previous command
      // holds instead, so an all-zero policy flies straight and level on its spawn heading.
      if (ref.head<2>().norm() >= hold_radius) d.autonomy_state(0, i) = wrap_angle(yaw + atan2_kernel(ref.y(), ref.x()));
      if (std::fabs(ref.z()) >= hold_radius) d.autonomy_state(1, i) = d.pos(2, i) + ref.z();
      d.cmd.heading[i] = d.autonomy_state(0, i);
      d.cmd.altitude[i] = d.autonomy_state(1, i);
      d.cmd.speed[i] = speed;
      d.cmd.target.col(i) = d.pos.col(i) + world;
      d.cmd.has_target[i] = 1;
    } else {
      d.cmd.heading[i] = wrap_angle(kPi * o[0]);
      d.cmd.altitude[i] = d.pos(2, i) + kAltitudeReach * o[1];
      d.cmd.speed[i] = std::max(0.0, d.vel.col(i).norm() + kSpeedReach * o[2]);
      d.cmd.has_target[i] = 0;
    }
  }
};

// The held heading and altitude: what a target point at the agent itself means.
inline void reset_held_commands(Data& d, int row) {
  d.autonomy_state(0, row) = d.att(2, row);
  d.autonomy_state(1, row) = d.pos(2, row);
}

// The table entries of the mapping, in both plugins' tables.
inline ParamTable output_command_params() {
  return {
      float_param("speed", 25.0, "m/s", 0.0, 1e3, "cruise speed commanded with a target point"),
      choice_param("output_mapping", {"target_point", "public_code"}, kTargetPoint,
                   "target_point: o is a point 100 m * o in the heading frame (the paper's); "
                   "public_code: heading pi*o0, altitude z+100*o1, speed |v|+10*o2"),
      float_param("hold_radius", 1.0, "m", 0.0, 100.0,
                  "target_point: a target this close (horizontally / vertically) holds the previous "
                  "heading / altitude command"),
  };
}

}  // namespace swarm
