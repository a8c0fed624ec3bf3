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

#include <immintrin.h>

#include <cstring>

#include "engine/native_vector.h"
#include "swarm/dense.h"

namespace swarm {
namespace dense_math {

typedef float Vec __attribute__((vector_size(kPanel * sizeof(float))));
constexpr int kNativeLanes = kNativeVectorBytes / sizeof(float);  // 16, 8 or 4
typedef float NativeVec __attribute__((vector_size(kNativeLanes * sizeof(float))));
static_assert(kFp32Panel % kNativeLanes == 0, "an fp32 panel is a whole number of native vectors");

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

// tanh as an odd rational function, x P(x^2) / Q(x^2) with P and Q of degree 4 in x^2, on |x| <= 9;
// beyond, x is clamped to +-9, where tanh is within 1 ulp of +-1 (1 - tanh 9 = 3.05e-8, and a float
// rounds to 1 above 1 - 2^-25). The coefficients are this project's fit: a minimax fit of the relative
// error of tanh(x) / x as a rational function of x^2 on [0, 81] (Lawson's iteratively reweighted least
// squares on a dense grid: 2.1e-8 relative before rounding), then rounded to float and moved by a few
// ulp where that lowered the largest error of the float arithmetic below. Measured against float64
// tanh on 2e7 evenly spaced points of [0, 10]: within 6 ulp (5.4 at most, near |x| = 6.3, 0.8 on
// average, with FMA; 5.9 without, as a portable build computes it), an absolute error below 3.6e-7
// (tests/policy/test_policy_mlp.py checks the bound).
// Cost: 10 multiply-adds, 2 multiplies, 2 comparisons and one division; the Taylor and exp branches
// this replaces took about twice that, a fifth of the policy stage (docs/performance.md). Every lane
// runs the same operations whatever the vector width (and, with FMA, the same contractions), so an
// AVX-512 build gives the AVX2 build's bits. NaN stays NaN.
// a * b + c on native vectors: one FMA where the target has FMA, else a product and a sum. Written as an
// instruction, not left to -ffp-contract: GCC's tuning for AMD Zen (-march=native there) does not form
// an FMA on a loop-carried chain such as a dense tile's single accumulator (its "avoid FMA chains"
// heuristic), so a one-column tile would sum with two roundings per term while wider tiles fuse them,
// and a column's result would depend on how many columns share the product.
inline __attribute__((always_inline)) NativeVec mul_add(NativeVec a, NativeVec b, NativeVec c) {
#if defined(__AVX512F__)
  return _mm512_fmadd_ps(a, b, c);
#elif defined(__FMA__)
  return _mm256_fmadd_ps(a, b, c);
#else
  return a * b + c;  // no FMA instruction: nothing to contract
#endif
}

// x in every lane of a native vector, as one broadcast (splat's V{} + x is a real addition: -0 + 0 is +0).
inline __attribute__((always_inline)) NativeVec broadcast(float x) {
#if defined(__AVX512F__)
  return _mm512_set1_ps(x);
#elif defined(__AVX__)
  return _mm256_set1_ps(x);
#else
  return _mm_set1_ps(x);
#endif
}

// x clamped to [-9, 9] on native vectors by MINPS and MAXPS, which return their second operand when
// either is NaN (Intel SDM Vol. 2B, MINPS), so NaN passes. (Written as selects, GCC emits a compare and
// a blend for each bound, twice the instructions.)
inline __attribute__((always_inline)) NativeVec clamp9(NativeVec x) {
#if defined(__AVX512F__)
  return _mm512_max_ps(_mm512_set1_ps(-9.0f), _mm512_min_ps(_mm512_set1_ps(9.0f), x));
#elif defined(__AVX__)
  return _mm256_max_ps(_mm256_set1_ps(-9.0f), _mm256_min_ps(_mm256_set1_ps(9.0f), x));
#else
  return _mm_max_ps(_mm_set1_ps(-9.0f), _mm_min_ps(_mm_set1_ps(9.0f), x));
#endif
}

inline __attribute__((always_inline)) NativeVec tanh_vec(NativeVec x) {
  using V = NativeVec;
  const V xc = clamp9(x);
  const V t = xc * xc;
  V p = splat<V>(0x1.cadaaap-27f);
  p = p * t + 0x1.59c29ap-16f;
  p = p * t + 0x1.ca2c2p-9f;
  p = p * t + 0x1.120b1p-3f;
  p = p * t + 1.0f;
  V q = splat<V>(0x1.a17ed4p-21f);
  q = q * t + 0x1.5885a2p-12f;
  q = q * t + 0x1.a7f7c4p-6f;
  q = q * t + 0x1.de5ad2p-2f;
  q = q * t + 1.0f;
  return (xc * p) / q;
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
