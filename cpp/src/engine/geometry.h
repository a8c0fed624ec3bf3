// Swept-sphere tests over one step: positions move linearly from their previous to their current
// value, so fast agents cannot tunnel through each other or a base between checks.
#pragma once

#include <Eigen/Core>

namespace swarm {

// Smallest distance between two points moving linearly over the step (a0->a1, b0->b1).
inline double closest_approach(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, const Eigen::Vector3d& b0,
                               const Eigen::Vector3d& b1) {
  const Eigen::Vector3d p = a0 - b0;
  const Eigen::Vector3d d = (a1 - a0) - (b1 - b0);
  const double dd = d.squaredNorm();
  double t = dd > 0 ? -p.dot(d) / dd : 0.0;
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  return (p + t * d).norm();
}

// Smallest distance from a fixed point c to the segment a0->a1.
inline double segment_distance(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, const Eigen::Vector3d& c) {
  return closest_approach(a0, a1, c, c);
}

}  // namespace swarm
