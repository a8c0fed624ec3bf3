// The motion-state layout of fixed_wing_6dof, shared with its controller (fixed_wing_pid), which reads
// body rates and air data from it the way an autopilot reads its gyros and air-data probe.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "engine/math.h"

namespace swarm {
namespace fixed_wing {

// motion_state column: [0,3) position NED, m; [3,6) body velocity (u, v, w) FRD, m/s, relative to the
// ground; [6,10) attitude quaternion body->NED; [10,13) body rates (p, q, r), rad/s; [13,16) wind NED, m/s.
constexpr int kPos = 0, kVel = 3, kQuat = 6, kRate = 10, kWind = 13;
constexpr int kIntegrated = 13;  // the RK4 state; the wind is held over a step
constexpr int kStateSize = 16;

// Control rows: throttle in [0, 1]; aileron, elevator, rudder deflections in rad (Beard & McLain signs:
// +aileron rolls right wing down, +elevator pitches nose down, +rudder yaws nose left).
constexpr int kThrottle = 0, kAileron = 1, kElevator = 2, kRudder = 3;
constexpr int kControlSize = 4;

struct AirData {
  double airspeed, alpha, beta;
  Eigen::Vector3d air_body;  // air-relative velocity in FRD
};

// Airspeed, angle of attack and sideslip (Beard & McLain §2.4): alpha = atan2(w_r, u_r),
// beta = asin(v_r / Va). Below 1e-6 m/s the angles are undefined and reported as 0.
inline AirData air_data(const Eigen::Vector3d& v_body, const Eigen::Matrix3d& r_body_to_ned,
                        const Eigen::Vector3d& wind_ned) {
  AirData a;
  a.air_body = v_body - r_body_to_ned.transpose() * wind_ned;
  a.airspeed = a.air_body.norm();
  a.alpha = a.airspeed > 1e-6 ? std::atan2(a.air_body.z(), a.air_body.x()) : 0.0;
  a.beta = a.airspeed > 1e-6 ? std::asin(clamp(a.air_body.y() / a.airspeed, -1.0, 1.0)) : 0.0;
  return a;
}

}  // namespace fixed_wing
}  // namespace swarm
