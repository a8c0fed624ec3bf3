// The int8 dense layers (swarm/dense.h, issue #30): weights quantised per output row once per episode,
// each layer's inputs quantised per column to 7 bits, integer products summed exactly in int32, then
// the scales, bias and activation applied in fp32 by the same vector code as the fp32 kernel
// (engine/dense_math.h: mul_add, tanh_vec), so tanh is the fp32 path's rational tanh.
//
// The scheme (symmetric per-row weight scales, per-column activation scales with an unsigned zero
// point) follows Jacob et al., "Quantization and Training of Integer-Arithmetic-Only Inference"
// (CVPR 2018), eq. 7: sum_k Q_ok (u_k - z) = sum_k Q_ok u_k - z sum_k Q_ok, the second term fixed per
// row (row_offset) and computed when the weights are packed.
//
// Why 7 bits: VPMADDUBSW (Intel SDM Vol. 2B, PMADDUBSW) multiplies unsigned by signed bytes and adds
// adjacent pairs into int16 with signed saturation. With codes u in [1, 127] and weights in [-127, 127]
// a pair is at most 2 * 127 * 127 = 32,258 < 32,767 in magnitude, so it never saturates, and VPMADDWD
// against ones (pairs of int16 into int32, exact) then gives the exact sum of four products per lane:
// what VPDPBUSD (SDM Vol. 2C, VPDPBUSD) computes in one instruction. With 8-bit codes (up to 255) two
// products could reach 64,770 and saturate.
//
// Determinism: integer sums are exact whatever their order, so every kernel (scalar, AVX2, AVX-VNNI,
// AVX-512 VNNI) gives the same int32 sums, and all of them hand those sums to one epilogue compiled
// for this build's baseline target: the same bits on every kernel, and a column's result depends only on
// its own inputs, never on the batch. The kernels carry their instruction sets as function attributes
// and are picked at run time from CPUID, as the bf16 kernels are.
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include <cpuid.h>
#include <immintrin.h>

#include "engine/cpu_features.h"
#include "engine/dense_math.h"
#include "swarm/dense.h"

#define SWARM_TARGET_AVX2 __attribute__((target("avx2")))
#define SWARM_TARGET_AVX_VNNI __attribute__((target("avx2,avxvnni")))
#define SWARM_TARGET_AVX512_VNNI __attribute__((target("avx2,avx512f,avx512vl,avx512vnni")))

namespace swarm {
namespace {

using namespace dense_math;

constexpr int kQuad = 4;                              // inputs per int32 lane of one product step
constexpr int kPanelBytes = kInt8Panel * kQuad;       // one panel's weights for one quad: 32 bytes
constexpr float kWeightLevels = 127.0f;               // weights in [-127, 127]
constexpr float kCodeLevels = 63.0f;                  // activations in [-63, 63] before the zero point
// Below this a column's largest input is taken as zero: 63 / m would overflow float (m < 3.7e-37).
constexpr float kSmallestScaled = 0x1p-100f;
static_assert(kInt8TileColumns == 8, "the kernels' tiles are one panel by up to 8 columns");

// ---- CPU detection --------------------------------------------------------------------------------

// AVX2: CPUID.(EAX=7,ECX=0):EBX[5], with the OS saving the YMM state.
bool has_avx2() {
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (!os_saves(0x6) || !__get_cpuid_count(7, 0, &a, &b, &c, &d)) return false;
  return b & (1u << 5);
}

// AVX-VNNI: CPUID.(EAX=7,ECX=1):EAX[4].
bool has_avx_vnni() {
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (!has_avx2() || !__get_cpuid_count(7, 0, &a, &b, &c, &d) || a < 1) return false;
  __get_cpuid_count(7, 1, &a, &b, &c, &d);
  return a & (1u << 4);
}

// AVX-512 VNNI on 256-bit vectors: CPUID.(7,0):ECX[11] AVX512_VNNI with EBX[16] AVX512F and EBX[31]
// AVX512VL, and the OS saving the ZMM state (the EVEX encoding needs it even for YMM operands).
bool has_avx512_vnni() {
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (!has_avx2() || !os_saves(0xE6) || !__get_cpuid_count(7, 0, &a, &b, &c, &d)) return false;
  return (b & (1u << 16)) && (b & (1u << 31)) && (c & (1u << 11));
}

DenseKernel detect() {
  if (has_avx512_vnni()) return DenseKernel::Int8Avx512Vnni;
  if (has_avx_vnni()) return DenseKernel::Int8AvxVnni;
  if (has_avx2()) return DenseKernel::Int8Avx2;
  return DenseKernel::Int8Scalar;
}

std::atomic<int> forced_kernel{-1};

// ---- Products: int32 sums of one column tile -----------------------------------------------------
//
// sums[c * stride + o] = sum_k Q(o, k) u_c(k) for columns c < C and rows o < int8_panels(out) * 8.

using ProductFn = void (*)(const PackedLayer& layer, const uint8_t* x, int x_stride, int columns, int32_t* sums,
                           int stride);

void product_scalar(const PackedLayer& layer, const uint8_t* x, int x_stride, int columns, int32_t* sums,
                    int stride) {
  const int quads = layer.k_quad / kQuad, panels = int8_panels(layer.out);
  for (int c = 0; c < columns; ++c) {
    const uint8_t* xc = x + static_cast<size_t>(c) * x_stride;
    for (int p = 0; p < panels; ++p) {
      const int8_t* w = layer.weights_i8.data() + static_cast<size_t>(p) * quads * kPanelBytes;
      int32_t sum[kInt8Panel] = {};
      for (int q = 0; q < quads; ++q) {
        const uint8_t* xq = xc + q * kQuad;
        const int8_t* wq = w + q * kPanelBytes;
        for (int r = 0; r < kInt8Panel; ++r)  // one row's quad: a dot product GCC can vectorize across rows
          sum[r] += xq[0] * wq[r * kQuad] + xq[1] * wq[r * kQuad + 1] + xq[2] * wq[r * kQuad + 2] +
                    xq[3] * wq[r * kQuad + 3];
      }
      std::memcpy(sums + static_cast<size_t>(c) * stride + p * kInt8Panel, sum, sizeof sum);
    }
  }
}

// One step of a vector kernel: acc + the four products of each lane's quad, u8 codes x by s8 weights w.
SWARM_TARGET_AVX2 inline __m256i step_avx2(__m256i acc, __m256i x, __m256i w) {
  return _mm256_add_epi32(acc, _mm256_madd_epi16(_mm256_maddubs_epi16(x, w), _mm256_set1_epi16(1)));
}
SWARM_TARGET_AVX_VNNI inline __m256i step_avx_vnni(__m256i acc, __m256i x, __m256i w) {
  return _mm256_dpbusd_avx_epi32(acc, x, w);
}
SWARM_TARGET_AVX512_VNNI inline __m256i step_avx512_vnni(__m256i acc, __m256i x, __m256i w) {
  return _mm256_dpbusd_epi32(acc, x, w);
}

// A tile of one panel by C <= 8 columns in registers: 8 accumulators, the panel's weights for one quad,
// the broadcast and the ones of VPMADDWD, within 16 ymm. Per quad, each column's four codes are broadcast
// to every lane and multiplied with the panel's 8 rows x 4 weights. Measured on Zen 3 (AVX2, 25 columns of
// the paper's network, best of 7 windows): this tile 31 us a forward; one panel by 4 columns 34 us; two
// panels by 4 columns 39 us (GCC spills two accumulators there); one VPMADDUBSW a cycle bounds them all.
// One body for the three instruction sets, each compiled with its own target so that none leaks into
// another's code.
#define SWARM_INT8_TILE(NAME, TARGET, STEP)                                                                    \
  template <int C>                                                                                            \
  TARGET void NAME(const PackedLayer& layer, int p, const uint8_t* x, int x_stride, int32_t* sums, int stride) { \
    const int quads = layer.k_quad / kQuad;                                                                   \
    const int8_t* w = layer.weights_i8.data() + static_cast<size_t>(p) * quads * kPanelBytes;                \
    __m256i acc[C];                                                                                           \
    for (int c = 0; c < C; ++c) acc[c] = _mm256_setzero_si256();                                             \
    for (int q = 0; q < quads; ++q) {                                                                         \
      const __m256i wq = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(w + q * kPanelBytes));          \
      for (int c = 0; c < C; ++c) {                                                                           \
        int32_t quad;                                                                                         \
        std::memcpy(&quad, x + static_cast<size_t>(c) * x_stride + q * kQuad, sizeof quad);                   \
        acc[c] = STEP(acc[c], _mm256_set1_epi32(quad), wq);                                                   \
      }                                                                                                       \
    }                                                                                                         \
    for (int c = 0; c < C; ++c)                                                                               \
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(sums + static_cast<size_t>(c) * stride + p * kInt8Panel), acc[c]); \
  }

SWARM_INT8_TILE(tile_avx2, SWARM_TARGET_AVX2, step_avx2)
SWARM_INT8_TILE(tile_avx_vnni, SWARM_TARGET_AVX_VNNI, step_avx_vnni)
SWARM_INT8_TILE(tile_avx512_vnni, SWARM_TARGET_AVX512_VNNI, step_avx512_vnni)
#undef SWARM_INT8_TILE

using TileFn = void (*)(const PackedLayer&, int, const uint8_t*, int, int32_t*, int);
using TileTable = std::array<TileFn, kInt8TileColumns>;  // [C - 1]: the tile of C columns

#define SWARM_INT8_TABLE(NAME) \
  TileTable { &NAME<1>, &NAME<2>, &NAME<3>, &NAME<4>, &NAME<5>, &NAME<6>, &NAME<7>, &NAME<8> }
constexpr TileTable kAvx2Tiles = SWARM_INT8_TABLE(tile_avx2);
constexpr TileTable kAvxVnniTiles = SWARM_INT8_TABLE(tile_avx_vnni);
constexpr TileTable kAvx512VnniTiles = SWARM_INT8_TABLE(tile_avx512_vnni);
#undef SWARM_INT8_TABLE

template <const TileTable& kTiles>
void product_vector(const PackedLayer& layer, const uint8_t* x, int x_stride, int columns, int32_t* sums, int stride) {
  for (int p = 0; p < int8_panels(layer.out); ++p) kTiles[columns - 1](layer, p, x, x_stride, sums, stride);
}

ProductFn product_for(DenseKernel kernel) {
  switch (kernel) {
    case DenseKernel::Int8Avx2: return &product_vector<kAvx2Tiles>;
    case DenseKernel::Int8AvxVnni: return &product_vector<kAvxVnniTiles>;
    case DenseKernel::Int8Avx512Vnni: return &product_vector<kAvx512VnniTiles>;
    default: return &product_scalar;
  }
}

// ---- The epilogue and the quantiser (this build's baseline target, the same for every kernel) -------

typedef int32_t NativeInt __attribute__((vector_size(kNativeLanes * sizeof(int32_t))));

// Rounds to the nearest integer, ties to even (CVTPS2DQ under the default MXCSR; Intel SDM Vol. 2A).
inline NativeInt round_to_int(NativeVec v) {
#if defined(__AVX512F__)
  return reinterpret_cast<NativeInt>(_mm512_cvtps_epi32(v));
#elif defined(__AVX__)
  return reinterpret_cast<NativeInt>(_mm256_cvtps_epi32(v));
#else
  return reinterpret_cast<NativeInt>(_mm_cvtps_epi32(v));
#endif
}
inline int32_t round_to_int(float v) { return _mm_cvtss_si32(_mm_set_ss(v)); }

// The lanes of q (codes in [1, 127]) as bytes at row, by saturating packs (GCC's generic conversion of
// the vector to bytes goes lane by lane through general registers).
inline void store_codes(uint8_t* row, NativeInt q) {
#if defined(__AVX512F__)
  _mm_storeu_si128(reinterpret_cast<__m128i*>(row), _mm512_cvtepi32_epi8(reinterpret_cast<__m512i>(q)));
#elif defined(__AVX__)
  const __m256i v = reinterpret_cast<__m256i>(q);
  const __m128i pairs = _mm_packs_epi32(_mm256_castsi256_si128(v), _mm256_extractf128_si256(v, 1));
  _mm_storel_epi64(reinterpret_cast<__m128i*>(row), _mm_packus_epi16(pairs, pairs));
#else
  const __m128i v = reinterpret_cast<__m128i>(q);
  const __m128i pairs = _mm_packs_epi32(v, v);
  const int32_t bytes = _mm_cvtsi128_si32(_mm_packus_epi16(pairs, pairs));
  std::memcpy(row, &bytes, sizeof bytes);
#endif
}

NativeVec abs_of(NativeVec v) {
  return reinterpret_cast<NativeVec>(reinterpret_cast<NativeInt>(v) & std::numeric_limits<int32_t>::max());
}

// The largest |x| of a column and a poison sum (x * 0 summed: NaN once any x is NaN or infinite), lane
// by lane; max and sum are exact here, so lanes and tail may be combined in any order.
struct Extent {
  NativeVec largest{}, poison{};
  void add(NativeVec v) {
    const NativeVec a = abs_of(v);
    largest = a > largest ? a : largest;
    poison += v * 0.0f;
  }
  float max() const {
    float m = 0.0f;
    for (int l = 0; l < kNativeLanes; ++l) m = std::max(m, largest[l]);
    return m;
  }
  bool finite() const {
    float bad = 0.0f;
    for (int l = 0; l < kNativeLanes; ++l) bad += poison[l];
    return bad == 0.0f;
  }
};

// One column of `in` floats into 7-bit codes (swarm/dense.h), given its largest |x|, m. A column with a
// NaN or an infinity gets the scale NaN (and zero codes), so its outputs are NaN as the fp32 kernel's.
void encode_column(const float* x, int in, float m, bool finite, uint8_t* row, float* scale) {
  if (!finite || m < kSmallestScaled) {
    *scale = finite ? 0.0f : std::numeric_limits<float>::quiet_NaN();
    std::memset(row, kInt8ZeroPoint, in);
    return;
  }
  *scale = m / kCodeLevels;
  const float inv = kCodeLevels / m;
  int k = 0;
  for (; k + kNativeLanes <= in; k += kNativeLanes)
    store_codes(row + k, round_to_int(load<NativeVec>(x + k) * inv) + kInt8ZeroPoint);
  for (; k < in; ++k) row[k] = static_cast<uint8_t>(round_to_int(x[k] * inv) + kInt8ZeroPoint);
}

void quantize_column(const float* x, int in, uint8_t* row, float* scale) {
  Extent e;
  int k = 0;
  for (; k + kNativeLanes <= in; k += kNativeLanes) e.add(load<NativeVec>(x + k));
  float m = e.max();
  bool finite = e.finite();
  for (; k < in; ++k) m = std::max(m, std::fabs(x[k])), finite = finite && std::isfinite(x[k]);
  encode_column(x, in, m, finite, row, scale);
}

// Columns [0, C) of a tile: y = act(float(sum - row_offset) * (row_scale * x_scale) + bias) over the
// layer's panels_for(out) * kPanel rows (zero past `out`, so they leave the largest |y| as it is), then
// quantised for the next layer or stored.
void finish(const PackedLayer& layer, Activation activation, const int32_t* sums, int stride, const float* x_scales,
            int columns, uint8_t* y_rows, int y_stride, float* y_scales, float* const* y, float* values) {
  const int rows = panels_for(layer.out) * kPanel;
  for (int c = 0; c < columns; ++c) {
    const NativeVec sx = broadcast(x_scales[c]);
    float* out = y_rows ? values : y[c];
    Extent e;
    for (int o = 0; o < rows; o += kNativeLanes) {
      NativeInt s, offset;
      std::memcpy(&s, sums + static_cast<size_t>(c) * stride + o, sizeof s);
      std::memcpy(&offset, layer.row_offset.data() + o, sizeof offset);
      const NativeVec v = __builtin_convertvector(s - offset, NativeVec);
      const NativeVec scale = load<NativeVec>(layer.row_scale.data() + o) * sx;
      const NativeVec r = activate(mul_add(v, scale, load<NativeVec>(layer.bias.data() + o)), activation);
      store(out + o, r);
      if (y_rows) e.add(r);
    }
    if (y_rows)
      encode_column(values, layer.out, e.max(), e.finite(), y_rows + static_cast<size_t>(c) * y_stride, y_scales + c);
  }
}

}  // namespace

DenseKernel int8_kernel_available() {
  static const DenseKernel detected = detect();
  const int forced = forced_kernel.load();
  return forced < 0 ? detected : static_cast<DenseKernel>(forced);
}

bool int8_kernel_runs(DenseKernel kernel) {
  switch (kernel) {
    case DenseKernel::Int8Scalar: return true;
    case DenseKernel::Int8Avx2: return has_avx2();
    case DenseKernel::Int8AvxVnni: return has_avx_vnni();
    case DenseKernel::Int8Avx512Vnni: return has_avx512_vnni();
    default: return false;
  }
}

void set_int8_kernel(int kernel) { forced_kernel.store(kernel); }

void size_layer_int8(PackedLayer& layer) {
  layer.k_quad = int8_k_quad(layer.in);
  layer.weights_i8.assign(static_cast<size_t>(int8_panels(layer.out)) * kInt8Panel * layer.k_quad, 0);
  layer.row_scale.assign(static_cast<size_t>(panels_for(layer.out)) * kPanel, 0.0f);
  layer.row_offset.assign(layer.row_scale.size(), 0);
}

// Per output row: m = max_k |W(o, k)|, scale m / 127, Q = round(W * 127 / m) (ties to even, clamped to
// +-127 against the last bit of 127 / m). A row of zeros gets scale 0; a row with a NaN or an infinity
// the scale NaN, so that its outputs are NaN as in fp32.
void pack_layer_int8(PackedLayer& layer, const float* params) {
  const int in = layer.in, quads = layer.k_quad / kQuad;
  for (int o = 0; o < layer.out; ++o) {
    const float* w = params + static_cast<size_t>(o) * in;
    float m = 0.0f;
    bool finite = true;
    for (int k = 0; k < in; ++k) m = std::max(m, std::fabs(w[k])), finite = finite && std::isfinite(w[k]);
    const bool zero = !finite || m < kSmallestScaled;
    layer.row_scale[o] = !finite ? std::numeric_limits<float>::quiet_NaN() : zero ? 0.0f : m / kWeightLevels;
    const float inv = zero ? 0.0f : kWeightLevels / m;
    const int p = o / kInt8Panel, r = o % kInt8Panel;
    int32_t sum = 0;
    for (int k = 0; k < in; ++k) {
      const int32_t q = zero ? 0 : std::clamp(round_to_int(w[k] * inv), -127, 127);
      layer.weights_i8[((static_cast<size_t>(p) * quads + k / kQuad) * kInt8Panel + r) * kQuad + k % kQuad] =
          static_cast<int8_t>(q);
      sum += q;
    }
    layer.row_offset[o] = kInt8ZeroPoint * sum;
  }
}

void quantize_columns_int8(const float* const* x, int n, int in, uint8_t* rows, int stride, float* scales) {
  for (int j = 0; j < n; ++j) quantize_column(x[j], in, rows + static_cast<size_t>(j) * stride, scales + j);
}

void dense_forward_int8(DenseKernel kernel, const PackedLayer& layer, Activation activation, const uint8_t* x,
                        int x_stride, const float* x_scales, int n, uint8_t* y_rows, int y_stride, float* y_scales,
                        float* const* y, Int8Buffers buffers) {
  const ProductFn product = product_for(kernel);
  const int stride = panels_for(layer.out) * kPanel, computed = int8_panels(layer.out) * kInt8Panel;
  // The fewest tiles, the columns shared out evenly (25: 6 + 6 + 6 + 7, not 8 + 8 + 8 + 1): a narrow tile
  // runs its broadcast and weight loads for fewer products.
  const int tiles = (n + kInt8TileColumns - 1) / kInt8TileColumns;
  for (int t = 0, j0 = 0; t < tiles; ++t) {
    const int columns = (n - j0) / (tiles - t);
    product(layer, x + static_cast<size_t>(j0) * x_stride, x_stride, columns, buffers.sums, stride);
    for (int c = 0; c < columns; ++c)  // rows past the int8 panels (to whole kPanel panels) sum to zero
      std::fill(buffers.sums + static_cast<size_t>(c) * stride + computed, buffers.sums + (c + 1) * stride, 0);
    finish(layer, activation, buffers.sums, stride, x_scales + j0, columns,
           y_rows ? y_rows + static_cast<size_t>(j0) * y_stride : nullptr, y_stride, y_scales ? y_scales + j0 : nullptr,
           y ? y + j0 : nullptr, buffers.values);
    j0 += columns;
  }
}

}  // namespace swarm
