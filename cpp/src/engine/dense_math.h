// The dense layers' vector arithmetic, shared by the fp32 kernel (dense.cc) and the bf16 kernels
// (dense_bf16.cc): GCC vector extensions, and the kernels' own tanh, so that every precision applies
// bias and activation the same way. Both files are compiled with -ffp-contract=fast (CMakeLists.txt), so
// `a * b + c` is one FMA wherever the target has FMA.
//
// Two widths: Vec, one panel of kPanel floats (a 512-bit register, for the AVX-512 kernels), and
// NativeVec, the widest vector this build's target has (16, 8 or 4 floats). The fp32 kernel computes in
// NativeVec: GCC keeps a vector wider than the target's registers in memory and moves it through the
// stack for every operation. The arithmetic is elementwise, so both widths give the same bits.
#pragma once

#include <cstring>

#include "engine/native_vector.h"
#include "swarm/dense.h"

namespace swarm {
namespace dense_math {

typedef float Vec __attribute__((vector_size(kPanel * sizeof(float))));
typedef int IntVec __attribute__((vector_size(kPanel * sizeof(int))));
constexpr int kNativeLanes = kNativeVectorBytes / sizeof(float);  // 16, 8 or 4
typedef float NativeVec __attribute__((vector_size(kNativeLanes * sizeof(float))));
typedef int NativeIntVec __attribute__((vector_size(kNativeLanes * sizeof(int))));
static_assert(kPanel % kNativeLanes == 0, "a panel is a whole number of native vectors");

// The integer vector of a float vector's width, for bit manipulation.
template <typename V> struct IntOf;
template <> struct IntOf<Vec> { using type = IntVec; };
#if !defined(__AVX512F__)
template <> struct IntOf<NativeVec> { using type = NativeIntVec; };
#endif

template <typename V = Vec>
inline __attribute__((always_inline)) V load(const float* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

template <typename V>
inline __attribute__((always_inline)) void store(float* p, V v) { std::memcpy(p, &v, sizeof v); }

template <typename V = Vec>
inline __attribute__((always_inline)) V splat(float x) { return V{} + x; }

// exp(t) for t in [-18, 0]: t log2(e) = n + f with n an integer and |f| <= 1/2; 2^f = e^(f ln 2) from
// its Taylor series to degree 7 (truncation below 5e-9 relative at |f ln 2| <= 0.347); 2^n from the
// exponent bits.
template <typename V>
inline __attribute__((always_inline)) V exp_nonpositive(V t) {
  constexpr float kLog2e = 1.44269504088896341f, kLn2 = 0.693147180559945309f;
  constexpr float kRound = 12582912.0f;  // 1.5 * 2^23: adding and subtracting it rounds to an integer
  using IV = typename IntOf<V>::type;
  const V scaled = t * kLog2e;
  const V n = (scaled + kRound) - kRound;
  const V z = (scaled - n) * kLn2;
  V p = splat<V>(1.0f / 5040);
  p = p * z + 1.0f / 720;
  p = p * z + 1.0f / 120;
  p = p * z + 1.0f / 24;
  p = p * z + 1.0f / 6;
  p = p * z + 0.5f;
  p = p * z + 1.0f;
  p = p * z + 1.0f;
  const IV bits = (__builtin_convertvector(n, IV) + 127) << 23;
  V two_n;
  std::memcpy(&two_n, &bits, sizeof two_n);
  return p * two_n;
}

// tanh, odd: for |x| < 1/8 its Taylor series to x^9 (truncation below 1e-11 relative); above,
// (1 - e) / (1 + e) with e = exp(-2|x|), where 1 - e keeps a relative error of a few ulp; |x| is capped
// at 9, beyond which tanh rounds to 1. NaN stays NaN.
template <typename V>
inline __attribute__((always_inline)) V tanh_vec(V x) {
  using IV = typename IntOf<V>::type;
  const IV sign_mask = IV{} + static_cast<int>(0x80000000u);
  IV x_bits;
  std::memcpy(&x_bits, &x, sizeof x);
  const IV sign = x_bits & sign_mask;
  const IV abs_bits = x_bits & ~sign_mask;
  V a;
  std::memcpy(&a, &abs_bits, sizeof a);
  a = a > 9.0f ? splat<V>(9.0f) : a;
  const V a2 = a * a;
  V series = splat<V>(62.0f / 2835);
  series = series * a2 - 17.0f / 315;
  series = series * a2 + 2.0f / 15;
  series = series * a2 - 1.0f / 3;
  series = (series * a2) * a + a;
  const V e = exp_nonpositive(-2.0f * a);
  const V ratio = (1.0f - e) / (1.0f + e);
  const V magnitude = a < 0.125f ? series : ratio;
  IV out_bits;
  std::memcpy(&out_bits, &magnitude, sizeof magnitude);
  out_bits |= sign;
  V out;
  std::memcpy(&out, &out_bits, sizeof out);
  return out;
}

template <typename V>
inline __attribute__((always_inline)) V activate(V v, Activation activation) {
  switch (activation) {
    case Activation::Tanh: return tanh_vec(v);
    case Activation::Relu: return v > 0.0f ? v : V{};
    case Activation::Linear: return v;
  }
  return v;
}

}  // namespace dense_math
}  // namespace swarm
