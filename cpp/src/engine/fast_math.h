// Kernels for atan2 and the cos and sin of 2 pi u, built from arithmetic and selects only. atan2 is
// written once, for a double and for a register of doubles (NativeDoubles): the controllers, `neural`
// and the Euler angles of the motion models' lanes call it on doubles, the fixed wing's air data on
// vectors (plugins/motion/lane_math.h). GCC 12 compiles a loop of the double form over the lanes scalar,
// with a branch per select (docs/performance.md, "The other stages, function by function"). The cos and
// sin kernel runs on doubles, in loops over lanes (the observations' heading frames, the motion noise).
//
// atan2 (within 4 ulp of the exact angle; tests/physics/test_lane_math.py):
//  1. Octant: with hi = max(|x|, |y|), lo = min(|x|, |y|), the angle a = atan(lo / hi) is in [0, pi/4].
//  2. Sector: a is within pi/24 of the nearest centre c_k = k pi/12 (k = 0..3), and
//     atan(lo / hi) = c_k + atan(t), t = (lo - tan(c_k) hi) / (hi + tan(c_k) lo), |t| <= tan(pi/24).
//     One division, since the octant's lo / hi is folded into t.
//  3. Series: atan(t) = t (1 - t^2/3 + t^4/5 - ...); with t^2 <= 0.01734, nine terms leave a relative
//     truncation error below 1e-17.
//  4. Unfold the octant and quadrant by symmetry.
// atan2(0, 0) is 0 (t's denominator is then replaced by 1), and y = -0 is treated as +0 (atan2(-0, -1)
// gives +pi).
#pragma once

#include <cmath>
#include <cstdint>

#include "engine/native_vector.h"

namespace swarm {

// The vector form runs on NativeDoubles, one register: on AVX2 a GCC vector of 8 doubles, wider than a
// register, ran slower than the scalar loop (docs/performance.md).
namespace fast_math {

// |x|, clearing the sign bit as std::fabs does.
inline double abs(double x) { return std::fabs(x); }
inline NativeDoubles abs(NativeDoubles x) {
  using Bits = decltype(x < x);
  return reinterpret_cast<NativeDoubles>(reinterpret_cast<Bits>(x) & (Bits{} + INT64_MAX));
}

// The constant c as a T: a double, or c in every element of a vector (0 + c, so not for c = -0).
template <typename T>
T constant(double c) {
  return T{} + c;
}

// A product rounded on its own, never absorbed into an FMA, in a vector: the air data's loop over the
// lanes, which the vectors replace, rounded the products tan_c lo and tan_c hi before adding them (its
// selects were compiled as branches, which no FMA spans), so the vectors keep its bits. A double's
// contraction is left to the compiler, as it always was.
inline double rounded_in_lanes(double product) { return product; }
inline NativeDoubles rounded_in_lanes(NativeDoubles product) { return __builtin_assoc_barrier(product); }

}  // namespace fast_math

// atan2(y, x), for a double or element-wise for NativeDoubles.
template <typename T>
inline T atan2_kernel(T y, T x) {
  using fast_math::constant;
  constexpr double kPiHalf = 1.57079632679489661923, kPiFull = 3.14159265358979323846;
  // Sector boundaries tan(pi/24), tan(3 pi/24), tan(5 pi/24); centres k pi/12 and their tangents.
  constexpr double kB1 = 0.131652497587395853, kB2 = 0.414213562373095049, kB3 = 0.767326987978960343;
  constexpr double kC1 = 0.261799387799149437, kC2 = 0.523598775598298873, kC3 = 0.785398163397448310;
  constexpr double kT1 = 0.267949192431122706, kT2 = 0.577350269189625765;
  const T ax = fast_math::abs(x), ay = fast_math::abs(y);
  const T hi = ax > ay ? ax : ay, lo = ax > ay ? ay : ax;
  const auto s1 = lo > kB1 * hi, s2 = lo > kB2 * hi, s3 = lo > kB3 * hi;
  const T tan_c = s3 ? constant<T>(1.0) : s2 ? constant<T>(kT2) : s1 ? constant<T>(kT1) : constant<T>(0.0);
  const T centre = s3 ? constant<T>(kC3) : s2 ? constant<T>(kC2) : s1 ? constant<T>(kC1) : constant<T>(0.0);
  const T den = hi + fast_math::rounded_in_lanes(tan_c * lo);
  const T t = (lo - fast_math::rounded_in_lanes(tan_c * hi)) / (den > 0.0 ? den : constant<T>(1.0));
  // The series in z = t^2 by Estrin's scheme (pairs, then pairs of pairs): a dependency chain of 5
  // multiply-adds instead of Horner's 9, which is most of this function's latency.
  const T z = t * t, z2 = z * z, z4 = z2 * z2;
  const T p01 = 1.0 + z * (-1.0 / 3), p23 = 1.0 / 5 + z * (-1.0 / 7);
  const T p45 = 1.0 / 9 + z * (-1.0 / 11), p67 = 1.0 / 13 + z * (-1.0 / 15);
  const T series = (p01 + z2 * p23) + z4 * ((p45 + z2 * p67) + z4 * (1.0 / 17));
  T a = centre + t * series;
  a = ay > ax ? kPiHalf - a : a;
  a = x < 0.0 ? kPiFull - a : a;
  return y < 0.0 ? -a : a;
}

// cos(2 pi u) and sin(2 pi u), branch-free like atan2_kernel. For u in [-1/2, 1) the reduction is exact:
// v = u - round(u) in [-1/2, 1/2) and w = v - q/4 with q = round(4 v) are exact in binary floating
// point, leaving cos and sin of t = 2 pi w with |t| <= pi/4, where the Taylor series below stop at a
// term below 1e-17. (Rounding is done by comparisons: std::floor would keep the loop from vectorizing.)
//
// Error bound, absolute, first order in the unit roundoff 2^-53 (tests/physics/test_lane_math.py), for
// |t| near pi/4 where every term is largest (z = t^2 <= 0.617):
//  - t: kTwoPi is 2 pi - 2.45e-16, times |w| <= 1/8: 3.1e-17; the product's rounding, half an ulp of
//    t in [1/2, 1): 5.6e-17. |dt| <= 8.6e-17, times |cos'| or |sin'| <= sin(pi/4): 6.1e-17.
//  - z = t * t, rounded: 5.6e-17, times |d cos t / dz| <= 0.45: 2.5e-17 (for sin, 0.13: 0.7e-17).
//  - cos: the last step 1 - z p (p = 1/2 - z (...) in [0.47, 0.5]) rounds once, 5.6e-17, to which
//    p's own rounding adds z * 2.8e-17 = 1.7e-17; without FMA the product z p rounds too (in [1/4, 1/2):
//    2.8e-17). 1.6e-16 with FMA, 1.9e-16 without.
//  - sin: t (1 - z p') (p' in [0.16, 1/6]): the final product's rounding, 5.6e-17, plus t times the
//    bracket's, 0.79 * (5.6e-17 + z * 1.4e-17 for p') = 5.1e-17; without FMA the product z p' rounds
//    too, 0.79 * 6.9e-18. 1.7e-16 with FMA, 1.8e-16 without.
// Each output is cos t or sin t with a sign, so both are within 1.9e-16 of the exact value, with FMA or
// without (a SWARM_PORTABLE build has none). Measured on 2e7 uniform u: 1.65e-16 with FMA, 1.83e-16
// without.
inline void sincos_2pi_kernel(double u, double& cos_out, double& sin_out) {
  constexpr double kTwoPi = 6.283185307179586477;
  const double v = u >= 0.5 ? u - 1.0 : u;
  const double v4 = 4.0 * v;
  const double q =
      (v4 >= 1.5 ? 1.0 : 0.0) + (v4 >= 0.5 ? 1.0 : 0.0) + (v4 >= -0.5 ? 1.0 : 0.0) + (v4 >= -1.5 ? 1.0 : 0.0) - 2.0;
  const double t = kTwoPi * (v - 0.25 * q);
  const double z = t * t;
  // Taylor series with the constants 1/n!, n = 2 .. 17, by Horner's rule in z = t^2.
  const double cos_t =
      1.0 - z * (1.0 / 2 - z * (1.0 / 24 - z * (1.0 / 720 - z * (1.0 / 40320 - z * (1.0 / 3628800 -
      z * (1.0 / 479001600 - z * (1.0 / 87178291200 - z * (1.0 / 20922789888000))))))));
  const double sin_t =
      t * (1.0 - z * (1.0 / 6 - z * (1.0 / 120 - z * (1.0 / 5040 - z * (1.0 / 362880 - z * (1.0 / 39916800 -
      z * (1.0 / 6227020800 - z * (1.0 / 1307674368000 - z * (1.0 / 355687428096000)))))))));
  // The angle is t + q pi/2: q = 0: (cos t, sin t); q = 1: (-sin t, cos t); q = -1: (sin t, -cos t);
  // q = +-2: (-cos t, -sin t).
  const bool odd = std::fabs(q) == 1.0;
  const double c = odd ? sin_t : cos_t, s = odd ? cos_t : sin_t;
  cos_out = q >= 1.0 || q <= -2.0 ? -c : c;
  sin_out = q == -1.0 || q == 2.0 || q == -2.0 ? -s : s;
}

}  // namespace swarm
