// Rigid-body helpers on packs of agents (lanes.h), in the frames and conventions of rigid_body.h:
// quaternion DCM, kinematics, renormalization and Euler angles (Beard & McLain, Small Unmanned
// Aircraft, appendix B), written per component so each is one vector expression.
#pragma once

#include <cmath>

#include "plugins/motion/lane_math.h"
#include "plugins/motion/lanes.h"
#include "swarm/data.h"

namespace swarm {

struct LaneVec3 {
  Lane x, y, z;
};

// State rows [first, first + 3) of the pack's agents (e.g. the wind) as a vector of lanes.
inline LaneVec3 load_vec3(const Data& d, const int* rows, int first) {
  const LaneState<3> v = load_pack<3>(d, rows, first);
  return {v.col(0), v.col(1), v.col(2)};
}

// The body -> NED rotation matrix of unit quaternions (e0, e1, e2, e3), scalar first.
struct LaneDcm {
  LaneDcm(const Lane& e0, const Lane& e1, const Lane& e2, const Lane& e3)
      : r00(e1 * e1 + e0 * e0 - e2 * e2 - e3 * e3), r01(2.0 * (e1 * e2 - e3 * e0)), r02(2.0 * (e1 * e3 + e2 * e0)),
        r10(2.0 * (e1 * e2 + e3 * e0)), r11(e2 * e2 + e0 * e0 - e1 * e1 - e3 * e3), r12(2.0 * (e2 * e3 - e1 * e0)),
        r20(2.0 * (e1 * e3 - e2 * e0)), r21(2.0 * (e2 * e3 + e1 * e0)), r22(e3 * e3 + e0 * e0 - e1 * e1 - e2 * e2) {}

  // R v: body -> NED.
  LaneVec3 to_ned(const Lane& x, const Lane& y, const Lane& z) const {
    return {r00 * x + r01 * y + r02 * z, r10 * x + r11 * y + r12 * z, r20 * x + r21 * y + r22 * z};
  }
  // R^T v: NED -> body.
  LaneVec3 to_body(const Lane& x, const Lane& y, const Lane& z) const {
    return {r00 * x + r10 * y + r20 * z, r01 * x + r11 * y + r21 * z, r02 * x + r12 * y + r22 * z};
  }

  Lane r00, r01, r02, r10, r11, r12, r20, r21, r22;
};

// Quaternion kinematics e' = 1/2 Omega(p, q, r) e into columns [kQuat, kQuat + 4) of `ds`.
template <typename State>
void lane_quat_rate(const State& s, int kQuat, const Lane& p, const Lane& q, const Lane& r, State& ds) {
  const auto e0 = s.col(kQuat), e1 = s.col(kQuat + 1), e2 = s.col(kQuat + 2), e3 = s.col(kQuat + 3);
  ds.col(kQuat) = 0.5 * (-p * e1 - q * e2 - r * e3);
  ds.col(kQuat + 1) = 0.5 * (p * e0 + r * e2 - q * e3);
  ds.col(kQuat + 2) = 0.5 * (q * e0 - r * e1 + p * e3);
  ds.col(kQuat + 3) = 0.5 * (r * e0 + q * e1 - p * e2);
}

// Renormalizes each lane's quaternion after an integration step; a collapsed one is left as is so the
// engine's non-finite check, not a silent reset, deals with it.
template <typename State>
void lane_quat_normalize(State& s, int kQuat) {
  const Lane n = (s.col(kQuat).square() + s.col(kQuat + 1).square() + s.col(kQuat + 2).square() +
                  s.col(kQuat + 3).square())
                     .sqrt();
  const Lane scale = where_above(n, 0.0, 1.0 / n, Lane::Ones());
  for (int k = 0; k < 4; ++k) s.col(kQuat + k) *= scale;
}

// Quaternion -> NED Euler angles (phi, theta, psi); the asin argument is clamped inside lane_asin. On
// atan2's loop form, which the episodes' bits depend on (plugins/motion/lane_math.h).
inline LaneVec3 lane_quat_to_euler(const Lane& e0, const Lane& e1, const Lane& e2, const Lane& e3) {
  return {lane_atan2_loop(2.0 * (e0 * e1 + e2 * e3), e0 * e0 + e3 * e3 - e1 * e1 - e2 * e2),
          lane_asin(2.0 * (e0 * e2 - e1 * e3)),
          lane_atan2_loop(2.0 * (e0 * e3 + e1 * e2), e0 * e0 + e1 * e1 - e2 * e2 - e3 * e3)};
}

// Writes lane l's NED position, velocity and Euler angles as the engine's ENU pos, vel and att
// (the conventions of rigid_body.h) for the pack's first n agents.
void publish_pack(Data& d, const int* rows, int n, const LaneVec3& pos_ned, const LaneVec3& vel_ned,
                  const LaneVec3& euler);

}  // namespace swarm
