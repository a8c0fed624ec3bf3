// Inverse trigonometry, and cos and sin of 2 pi u, on lanes. Eigen 3.4 vectorizes exp and sqrt for
// doubles but not atan2, asin, cos or sin, and a libm call per lane would undo the packing, so each
// lane runs the branch-free kernels of engine/fast_math.h, in one loop over the lanes (which GCC 12
// compiles scalar for atan2, docs/performance.md: vectorizing it changes the episodes' bits).
// Accuracy (tests/physics/test_lane_math.py): atan2 within 4 ulp of the exact angle, asin within 6,
// cos(2 pi u) and sin(2 pi u) within 1.9e-16 absolute (derived in engine/fast_math.h), with FMA or
// without.
#pragma once

#include "engine/fast_math.h"
#include "plugins/motion/lanes.h"

namespace swarm {

inline Lane lane_atan2(const Lane& y, const Lane& x) {
  Lane a;
  for (int l = 0; l < kLanes; ++l) a[l] = atan2_kernel(y[l], x[l]);
  return a;
}

// asin(s) = atan2(s, sqrt(1 - s^2)); s is clamped to [-1, 1] first, since rounding can push a
// computed sine just past it.
inline Lane lane_asin(const Lane& s) {
  const Lane c = s.max(-1.0).min(1.0);
  return lane_atan2(c, ((1.0 - c) * (1.0 + c)).sqrt());
}

// cos(2 pi u) and sin(2 pi u) for u in [-1/2, 1).
inline void lane_sincos_2pi(const Lane& u, Lane& c, Lane& s) {
  for (int l = 0; l < kLanes; ++l) sincos_2pi_kernel(u[l], c[l], s[l]);
}

}  // namespace swarm
