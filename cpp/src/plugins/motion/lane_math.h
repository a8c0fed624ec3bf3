// Inverse trigonometry, and cos and sin of 2 pi u, on lanes. Eigen 3.4 vectorizes exp and sqrt for
// doubles but not atan2, asin, cos or sin, and a libm call per lane would undo the packing, so the lanes
// run the branch-free kernels of engine/fast_math.h: atan2 on register-wide vectors for the air data
// and in a loop over the lanes for the Euler angles, cos and sin in a loop. Accuracy
// (tests/physics/test_lane_math.py): atan2 within 4 ulp of the exact angle, asin within 6, cos(2 pi u)
// and sin(2 pi u) within 1.9e-16 absolute (derived in engine/fast_math.h), with FMA or without.
#pragma once

#include <cstring>

#include "engine/fast_math.h"
#include "plugins/motion/lanes.h"

namespace swarm {

// atan2 on vectors of as many lanes as a register holds (8, 4 or 2): the fixed wing's air data, which its RK4 evaluates 4 times a
// substep, the largest cost of its step (docs/performance.md, "The other stages, function by function").
// It gives the bits of the loop below on every input (tests/physics/test_lane_math.py).
inline Lane lane_atan2(const Lane& y, const Lane& x) {
  static_assert(kLanes % kNativeDoubles == 0, "a pack is whole vectors");
  Lane a;
  for (int l = 0; l < kLanes; l += kNativeDoubles) {
    NativeDoubles yv, xv;
    std::memcpy(&yv, y.data() + l, sizeof yv);
    std::memcpy(&xv, x.data() + l, sizeof xv);
    const NativeDoubles av = atan2_kernel(yv, xv);
    std::memcpy(a.data() + l, &av, sizeof av);
  }
  return a;
}

// atan2 in a loop of the double form over the lanes, which GCC 12 compiles scalar on AVX2. The Euler
// angles the motion models publish (once a step) keep it: inlined there, the loop rounds otherwise than
// the vector form (GCC's FMA contraction depends on the code a kernel is inlined into), and the vector
// form moved the published pitch of some agents by an ulp at the first step, and with it every
// fixed-wing and quadrotor episode (21 of the 24 episodes of missions/*.xml, 3 seeds each), to speed up
// a once-a-step call.
inline Lane lane_atan2_loop(const Lane& y, const Lane& x) {
  Lane a;
  for (int l = 0; l < kLanes; ++l) a[l] = atan2_kernel(y[l], x[l]);
  return a;
}

// asin(s) = atan2(s, sqrt(1 - s^2)), for the published pitch (so on the loop form); s is clamped to
// [-1, 1] first, since rounding can push a computed sine just past it.
inline Lane lane_asin(const Lane& s) {
  const Lane c = s.max(-1.0).min(1.0);
  return lane_atan2_loop(c, ((1.0 - c) * (1.0 + c)).sqrt());
}

// cos(2 pi u) and sin(2 pi u) for u in [-1/2, 1).
inline void lane_sincos_2pi(const Lane& u, Lane& c, Lane& s) {
  for (int l = 0; l < kLanes; ++l) sincos_2pi_kernel(u[l], c[l], s[l]);
}

}  // namespace swarm
