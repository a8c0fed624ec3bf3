// Rigid-body helpers shared by fixed_wing_6dof and quadrotor: unit quaternions, Euler angles and the
// NED/FRD <-> ENU boundary. Both models integrate in the textbook frames (NED world, FRD body; Beard &
// McLain, Small Unmanned Aircraft, ch. 2-3 and appendix B) and publish in the engine's ENU world.
//
// Published attitude (data.att), the convention of simple_aircraft (whose yaw' = (V/L) tan(roll)):
//   roll  = -phi   (positive = left wing down, so a positive roll turns the vehicle CCW and yaw grows)
//   pitch =  theta (positive = nose up)
//   yaw   =  pi/2 - psi, wrapped (0 = +x east, CCW positive)
// where (phi, theta, psi) are the NED/FRD Euler angles (roll right-wing-down positive, heading from north).
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

#include "engine/math.h"

namespace swarm {

using Quat = Eigen::Vector4d;  // (e0, e1, e2, e3), scalar first, rotates FRD body vectors into NED

// NED <-> ENU swaps the horizontal axes and flips the vertical; it is its own inverse.
inline Eigen::Vector3d ned_enu(const Eigen::Vector3d& v) { return Eigen::Vector3d(v.y(), v.x(), -v.z()); }

// Body -> NED rotation matrix of a unit quaternion (Beard & McLain, appendix B).
inline Eigen::Matrix3d quat_to_dcm(const Quat& e) {
  const double e0 = e(0), e1 = e(1), e2 = e(2), e3 = e(3);
  Eigen::Matrix3d r;
  r << e1 * e1 + e0 * e0 - e2 * e2 - e3 * e3, 2.0 * (e1 * e2 - e3 * e0), 2.0 * (e1 * e3 + e2 * e0),
      2.0 * (e1 * e2 + e3 * e0), e2 * e2 + e0 * e0 - e1 * e1 - e3 * e3, 2.0 * (e2 * e3 - e1 * e0),
      2.0 * (e1 * e3 - e2 * e0), 2.0 * (e2 * e3 + e1 * e0), e3 * e3 + e0 * e0 - e1 * e1 - e2 * e2;
  return r;
}

// Euler (phi, theta, psi) -> quaternion (Beard & McLain, appendix B; ZYX order).
inline Quat euler_to_quat(double phi, double theta, double psi) {
  const double cp = std::cos(0.5 * phi), sp = std::sin(0.5 * phi);
  const double ct = std::cos(0.5 * theta), st = std::sin(0.5 * theta);
  const double cs = std::cos(0.5 * psi), ss = std::sin(0.5 * psi);
  Quat e;
  e << cs * ct * cp + ss * st * sp, cs * ct * sp - ss * st * cp, cs * st * cp + ss * ct * sp,
      ss * ct * cp - cs * st * sp;
  return e;
}

// Published ENU (roll, pitch, yaw) -> NED Euler angles (the inverse of the convention above).
inline Eigen::Vector3d att_to_euler_ned(const Eigen::Vector3d& att) {
  return Eigen::Vector3d(-att(0), att(1), wrap_angle(0.5 * kPi - att(2)));
}

}  // namespace swarm
