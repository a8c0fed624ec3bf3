// The bf16 dense layers (swarm/dense.h, issue #21): weights rounded to bf16 once per episode,
// activations in bf16, products accumulated in fp32, bias and activation applied in fp32 by the same
// vector code as the fp32 kernel (engine/dense_math.h).
//
// Two kernels, chosen at run time from CPUID so that one build serves every machine; both are compiled
// with function-level target attributes, so nothing in this file needs AVX-512 or AMX at compile time
// and a SWARM_PORTABLE build runs on machines with neither (the engine then falls back to fp32).
//
//  - AVX-512 BF16: VDPBF16PS (Intel SDM Vol. 2A, "VDPBF16PS"). Per 32-bit lane i it adds to the fp32
//    accumulator the two products a.bf16[2i] * b.bf16[2i] and a.bf16[2i+1] * b.bf16[2i+1], with
//    round-to-nearest-even, input denormals treated as zero and output denormals flushed, whatever MXCSR
//    says. A lane is one output row of a 16-row panel; the pair is two consecutive inputs k = 2q, 2q+1 of
//    one column, broadcast. A tile of up to 3 panels x 8 columns lives in registers, as in dense.cc.
//  - AMX: TDPBF16PS (Intel SDM Vol. 2B, "TDPBF16PS"; Intel AMX in SDM Vol. 1, ch. 18). With A a tile of
//    M rows of 32 bf16 and B a tile of 16 rows of 16 bf16 pairs, C[m][n] (fp32) accumulates over the 16
//    pairs k of the chunk A[m][2k] * B[k][2n] + A[m][2k+1] * B[k][2n+1], again RNE with denormals
//    flushed. Rows m are columns of our product (agents), C's 16 columns one weight panel's outputs.
//
// Batch independence: in both kernels an output element is a sequence of instructions that read only its
// own column's activations and its own output row's weights, in an order fixed by the layer (pairs q in
// order, or chunks c in order, from a zeroed accumulator), never by how many columns share the product:
// the AMX kernel always works on whole 16-row tiles (rows past the last column read padding and are
// discarded), and blocks of 1 or 2 row tiles by 1 or 2 panels run the same per-element instructions.
// The two kernels group the sums differently, so they may differ from each other in the last bits.
#include <algorithm>
#include <array>
#include <atomic>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <utility>

#include <cpuid.h>
#include <immintrin.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "engine/cpu_features.h"
#include "engine/dense_math.h"
#include "swarm/dense.h"

#define SWARM_TARGET_BF16 __attribute__((target("avx512f,avx512bw,avx512vl,avx512bf16,fma")))
#define SWARM_TARGET_AMX __attribute__((target("avx512f,avx512bw,avx512vl,avx512bf16,fma,amx-tile,amx-bf16")))

namespace swarm {
namespace {

using namespace dense_math;

// ---- CPU detection --------------------------------------------------------------------------------

// AVX-512 BF16: CPUID.(EAX=7,ECX=1):EAX[5], with AVX-512 F/BW/VL (CPUID.(7,0):EBX[16,30,31]) and the OS
// saving the ZMM state (XCR0 bits 1, 2, 5, 6, 7; SDM Vol. 1, 15.2 "Detection of AVX-512 support").
bool has_avx512_bf16() {
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (!os_saves(0xE6)) return false;
  if (!__get_cpuid_count(7, 0, &a, &b, &c, &d)) return false;
  const bool f = b & (1u << 16), bw = b & (1u << 30), vl = b & (1u << 31);
  if (!(f && bw && vl) || a < 1) return false;
  __get_cpuid_count(7, 1, &a, &b, &c, &d);
  return a & (1u << 5);
}

// AMX: CPUID.(7,0):EDX[24] AMX-TILE and EDX[22] AMX-BF16; palette 1 with at least 8 tiles of 16 rows of 64
// bytes (CPUID leaf 1DH, subleaf 1: EBX[15:0] bytes per row, EBX[31:16] tile names, ECX[15:0] rows);
// XCR0 bits 17-18 (XTILECFG, XTILEDATA) enabled by the OS; and Linux's per-process permission for tile
// data, asked for with arch_prctl(ARCH_REQ_XCOMP_PERM, XFEATURE_XTILEDATA) (Linux
// Documentation/arch/x86/xstate.rst). The permission is process-wide and stays once granted.
bool has_amx_bf16() {
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (!has_avx512_bf16()) return false;  // the kernel's epilogue converts with VCVTNEPS2BF16
  __get_cpuid_count(7, 0, &a, &b, &c, &d);
  if (!(d & (1u << 24)) || !(d & (1u << 22))) return false;
  if (__get_cpuid_max(0, nullptr) < 0x1D) return false;
  __get_cpuid_count(0x1D, 1, &a, &b, &c, &d);
  if ((b & 0xFFFF) < 64 || (b >> 16) < 8 || (c & 0xFFFF) < 16) return false;
  if ((xgetbv0() & (3u << 17)) != (3u << 17)) return false;
#ifdef __linux__
  constexpr long kArchReqXcompPerm = 0x1023, kXfeatureXtiledata = 18;
  if (syscall(SYS_arch_prctl, kArchReqXcompPerm, kXfeatureXtiledata) != 0) return false;
#endif
  return true;
}

DenseKernel detect() {
  if (has_amx_bf16()) return DenseKernel::Bf16Amx;
  if (has_avx512_bf16()) return DenseKernel::Bf16Avx512;
  return DenseKernel::Fp32;
}

std::atomic<int> kernel_cap{-1};

// ---- AVX-512 BF16 -----------------------------------------------------------------------------------

constexpr int kTilePanels = 3;
constexpr int kTileColumns = 8;

SWARM_TARGET_BF16 inline __m512bh load_bh(const uint16_t* p) {
  return reinterpret_cast<__m512bh>(_mm512_loadu_si512(p));
}

// tanh for the bf16 kernels, whose every hidden activation is then rounded to bf16 (relative error up
// to 2^-9): tanh|x| = (1 - e) / (1 + e), e = exp(-2|x|), |x| capped at 9, cheaper than dense_math.h's
// tanh_vec where that precision is not kept: e from a degree-6 Taylor series of 2^f (truncation below
// 2e-7 relative at |f ln 2| <= 0.347) scaled by VSCALEFPS, and the division as VRCP14PS (relative
// error below 2^-14, Intel SDM Vol. 2C, VRCP14PS) refined by one Newton step r (2 - d r). No small-|x|
// series: near 0 the absolute error stays below 3e-7, far under a bf16 rounding of the outputs.
SWARM_TARGET_BF16 inline __m512 tanh_bf16(__m512 x) {
  const __m512 a = _mm512_min_ps(_mm512_abs_ps(x), _mm512_set1_ps(9.0f));
  const __m512 t = _mm512_mul_ps(a, _mm512_set1_ps(-2.0f * 1.44269504088896341f));  // -2|x| log2(e)
  const __m512 n = _mm512_roundscale_ps(t, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  const __m512 z = _mm512_mul_ps(_mm512_sub_ps(t, n), _mm512_set1_ps(0.693147180559945309f));
  __m512 p = _mm512_set1_ps(1.0f / 720);
  p = _mm512_fmadd_ps(p, z, _mm512_set1_ps(1.0f / 120));
  p = _mm512_fmadd_ps(p, z, _mm512_set1_ps(1.0f / 24));
  p = _mm512_fmadd_ps(p, z, _mm512_set1_ps(1.0f / 6));
  p = _mm512_fmadd_ps(p, z, _mm512_set1_ps(0.5f));
  p = _mm512_fmadd_ps(p, z, _mm512_set1_ps(1.0f));
  p = _mm512_fmadd_ps(p, z, _mm512_set1_ps(1.0f));
  const __m512 e = _mm512_scalef_ps(p, n);
  const __m512 one = _mm512_set1_ps(1.0f);
  const __m512 d = _mm512_add_ps(one, e);
  __m512 r = _mm512_rcp14_ps(d);
  r = _mm512_mul_ps(r, _mm512_fnmadd_ps(d, r, _mm512_set1_ps(2.0f)));
  const __m512 magnitude = _mm512_mul_ps(_mm512_sub_ps(one, e), r);
  // The sign of x back on (NaN stays NaN: min(NaN, 9) is 9 per VMINPS's second-operand rule, so NaN is
  // restored by the blend).
  const __m512 signed_out = _mm512_castsi512_ps(_mm512_or_si512(
      _mm512_castps_si512(magnitude), _mm512_and_si512(_mm512_castps_si512(x), _mm512_set1_epi32(INT32_MIN))));
  return _mm512_mask_blend_ps(_mm512_cmp_ps_mask(x, x, _CMP_UNORD_Q), signed_out, x);
}

SWARM_TARGET_BF16 inline __m512 activate_bf16(__m512 v, Activation activation) {
  switch (activation) {
    case Activation::Tanh: return tanh_bf16(v);
    case Activation::Relu: return _mm512_max_ps(v, _mm512_setzero_ps());
    case Activation::Linear: return v;
  }
  return v;
}

// Bias, activation and the store of one column's panel: bf16 into the next layer's rows, or fp32.
SWARM_TARGET_BF16 inline void finish(Vec acc, const PackedLayer& layer, Activation activation, int p,
                                     uint16_t* row_bf16, float* column) {
  const Vec v = activate_bf16(acc + load(layer.bias.data() + p * kPanel), activation);
  if (row_bf16 != nullptr) {
    const __m256bh h = _mm512_cvtneps_pbh(v);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(row_bf16 + p * kPanel), reinterpret_cast<__m256i>(h));
  } else {
    store(column + p * kPanel, v);
  }
}

template <int P, int C>
SWARM_TARGET_BF16 void tile_avx512(const PackedLayer& layer, Activation activation, int p0, const uint16_t* x,
                                   int x_stride, int j0, uint16_t* y_bf16, int y_stride, float* const* y) {
  const int kp = layer.k_pad / 2, pairs = (layer.in + 1) / 2;
  const uint16_t* w[P];
  for (int p = 0; p < P; ++p) w[p] = layer.weights_bf16.data() + static_cast<size_t>(p0 + p) * kp * 2 * kPanel;
  const uint16_t* xc[C];
  for (int c = 0; c < C; ++c) xc[c] = x + static_cast<size_t>(j0 + c) * x_stride;
  __m512 acc[P][C];
  for (int p = 0; p < P; ++p)
    for (int c = 0; c < C; ++c) acc[p][c] = _mm512_setzero_ps();
  for (int q = 0; q < pairs; ++q) {
    __m512bh wq[P];
    for (int p = 0; p < P; ++p) wq[p] = load_bh(w[p] + q * 2 * kPanel);
    for (int c = 0; c < C; ++c) {
      uint32_t pair;
      std::memcpy(&pair, xc[c] + 2 * q, sizeof pair);
      const __m512bh xq = reinterpret_cast<__m512bh>(_mm512_set1_epi32(static_cast<int>(pair)));
      for (int p = 0; p < P; ++p) acc[p][c] = _mm512_dpbf16_ps(acc[p][c], wq[p], xq);
    }
  }
  for (int p = 0; p < P; ++p)
    for (int c = 0; c < C; ++c)
      finish(acc[p][c], layer, activation, p0 + p,
             y_bf16 ? y_bf16 + static_cast<size_t>(j0 + c) * y_stride : nullptr, y_bf16 ? nullptr : y[j0 + c]);
}

using Avx512Tile = void (*)(const PackedLayer&, Activation, int, const uint16_t*, int, int, uint16_t*, int,
                            float* const*);

template <int P, int... C>
constexpr std::array<Avx512Tile, sizeof...(C)> avx512_tiles_of(std::integer_sequence<int, C...>) {
  return {&tile_avx512<P, C + 1>...};
}

constexpr auto kColumnRange = std::make_integer_sequence<int, kTileColumns>{};
const std::array<Avx512Tile, kTileColumns> kAvx512Tiles[kTilePanels] = {
    avx512_tiles_of<1>(kColumnRange), avx512_tiles_of<2>(kColumnRange), avx512_tiles_of<3>(kColumnRange)};

void forward_avx512(const PackedLayer& layer, Activation activation, const uint16_t* x, int x_stride, int n,
                    uint16_t* y_bf16, int y_stride, float* const* y) {
  const int panels = panels_for(layer.out);
  for (int j0 = 0; j0 < n; j0 += kTileColumns) {
    const int columns = std::min(kTileColumns, n - j0);
    for (int p0 = 0; p0 < panels; p0 += kTilePanels) {
      const int tile_panels = std::min(kTilePanels, panels - p0);
      kAvx512Tiles[tile_panels - 1][columns - 1](layer, activation, p0, x, x_stride, j0, y_bf16, y_stride, y);
    }
  }
}

// ---- AMX ----------------------------------------------------------------------------------------------

constexpr int kTileRows = 16;  // rows per A and C tile: agents

// The LDTILECFG operand (SDM Vol. 2A, LDTILECFG): palette 1; tiles 0-3 accumulate C (16 rows of 16 fp32),
// 4-5 hold A (16 rows of 32 bf16), 6-7 hold B (16 rows of 16 bf16 pairs); every tile is 16 x 64 bytes.
struct alignas(64) TileConfig {
  uint8_t palette = 1;
  uint8_t start_row = 0;
  uint8_t reserved[14] = {};
  uint16_t colsb[16] = {};
  uint8_t rows[16] = {};
};

TileConfig make_tile_config() {
  TileConfig t;
  for (int i = 0; i < 8; ++i) t.colsb[i] = 64, t.rows[i] = kTileRows;
  return t;
}

const TileConfig kTileConfig = make_tile_config();

// GCC's AMX intrinsics are asm statements without memory clobbers; these keep the compiler from moving
// ordinary loads and stores of the tiles' memory across them.
inline void compiler_barrier() { __asm__ volatile("" ::: "memory"); }

// Row tiles [m0, m0 + 16 MB) by panels [p0, p0 + PB).
template <int MB, int PB>
SWARM_TARGET_AMX void block_amx(const PackedLayer& layer, Activation activation, const uint16_t* x, int x_stride,
                                int m0, int p0, int n, uint16_t* y_bf16, int y_stride, float* const* y) {
  const int chunks = layer.k_pad / kBf16Chunk, kp = layer.k_pad / 2;
  const long a_stride = static_cast<long>(x_stride) * sizeof(uint16_t);
  const uint16_t* a0 = x + static_cast<size_t>(m0) * x_stride;
  const uint16_t* a1 = a0 + static_cast<size_t>(kTileRows) * x_stride;
  const uint16_t* b0 = layer.weights_bf16.data() + static_cast<size_t>(p0) * kp * 2 * kPanel;
  const uint16_t* b1 = b0 + static_cast<size_t>(kp) * 2 * kPanel;
  constexpr long kBStride = 2 * kPanel * sizeof(uint16_t);  // one pair row: 64 bytes
  compiler_barrier();
  _tile_zero(0);
  if (PB > 1) _tile_zero(1);
  if (MB > 1) _tile_zero(2);
  if (MB > 1 && PB > 1) _tile_zero(3);
  for (int c = 0; c < chunks; ++c) {
    const int k = c * kBf16Chunk;             // bf16 offset into an A row
    const size_t q = static_cast<size_t>(c) * (kBf16Chunk / 2) * 2 * kPanel;  // into a panel
    _tile_loadd(4, a0 + k, a_stride);
    _tile_loadd(6, b0 + q, kBStride);
    _tile_dpbf16ps(0, 4, 6);
    if (PB > 1) {
      _tile_loadd(7, b1 + q, kBStride);
      _tile_dpbf16ps(1, 4, 7);
    }
    if (MB > 1) {
      _tile_loadd(5, a1 + k, a_stride);
      _tile_dpbf16ps(2, 5, 6);
      if (PB > 1) _tile_dpbf16ps(3, 5, 7);
    }
  }
  alignas(64) float out[4][kTileRows * kPanel];
  _tile_stored(0, out[0], 64);
  if (PB > 1) _tile_stored(1, out[1], 64);
  if (MB > 1) _tile_stored(2, out[2], 64);
  if (MB > 1 && PB > 1) _tile_stored(3, out[3], 64);
  compiler_barrier();
  for (int mb = 0; mb < MB; ++mb)
    for (int pb = 0; pb < PB; ++pb)
      for (int r = 0; r < kTileRows; ++r) {
        const int j = m0 + mb * kTileRows + r;
        if (y_bf16 == nullptr && j >= n) break;  // padding rows: nowhere to write fp32
        finish(load(out[mb * 2 + pb] + r * kPanel), layer, activation, p0 + pb,
               y_bf16 ? y_bf16 + static_cast<size_t>(j) * y_stride : nullptr, y_bf16 ? nullptr : y[j]);
      }
}

SWARM_TARGET_AMX void forward_amx(const PackedLayer& layer, Activation activation, const uint16_t* x, int x_stride,
                                  int n, uint16_t* y_bf16, int y_stride, float* const* y) {
  const int panels = panels_for(layer.out);
  const int row_tiles = (n + kTileRows - 1) / kTileRows;
  // Tile configuration is per thread; loaded per layer, released after it so that an idle thread does not
  // keep the tile state live (it would be saved and restored on every context switch).
  _tile_loadconfig(&kTileConfig);
  for (int t = 0; t < row_tiles; t += 2) {
    const int m0 = t * kTileRows;
    const bool two_rows = t + 1 < row_tiles;
    for (int p0 = 0; p0 < panels; p0 += 2) {
      const bool two_panels = p0 + 1 < panels;
      if (two_rows && two_panels) block_amx<2, 2>(layer, activation, x, x_stride, m0, p0, n, y_bf16, y_stride, y);
      else if (two_rows) block_amx<2, 1>(layer, activation, x, x_stride, m0, p0, n, y_bf16, y_stride, y);
      else if (two_panels) block_amx<1, 2>(layer, activation, x, x_stride, m0, p0, n, y_bf16, y_stride, y);
      else block_amx<1, 1>(layer, activation, x, x_stride, m0, p0, n, y_bf16, y_stride, y);
    }
  }
  _tile_release();
}

SWARM_TARGET_BF16 void rows_avx512(const float* const* x, int n, int in, int k_pad, uint16_t* rows, int stride) {
  for (int j = 0; j < n; ++j) {
    uint16_t* row = rows + static_cast<size_t>(j) * stride;
    for (int k = 0; k < k_pad; k += kPanel) {
      const int left = std::max(0, std::min(kPanel, in - k));
      const __mmask16 mask = static_cast<__mmask16>((1u << left) - 1);
      const __m256bh h = _mm512_cvtneps_pbh(_mm512_maskz_loadu_ps(mask, x[j] + k));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(row + k), reinterpret_cast<__m256i>(h));
    }
  }
}

}  // namespace

DenseKernel bf16_kernel_available() {
  static const DenseKernel detected = detect();
  const int cap = kernel_cap.load();
  return cap < 0 ? detected : static_cast<DenseKernel>(std::min(cap, static_cast<int>(detected)));
}

void set_bf16_kernel_cap(int cap) { kernel_cap.store(cap); }

const char* dense_kernel_name(DenseKernel kernel) {
  switch (kernel) {
    case DenseKernel::Fp32: return "fp32";
    case DenseKernel::Bf16Avx512: return "avx512_bf16";
    case DenseKernel::Bf16Amx: return "amx_bf16";
    case DenseKernel::Int8Scalar: return "int8_scalar";
    case DenseKernel::Int8Avx2: return "int8_avx2";
    case DenseKernel::Int8AvxVnni: return "int8_avx_vnni";
    case DenseKernel::Int8Avx512Vnni: return "int8_avx512_vnni";
  }
  return "?";
}

uint16_t to_bf16(float x) {
  uint32_t u;
  std::memcpy(&u, &x, sizeof u);
  if ((u & 0x7FFFFFFFu) > 0x7F800000u) return static_cast<uint16_t>((u >> 16) | 0x40);  // quiet NaN
  if ((u & 0x7F800000u) == 0) return static_cast<uint16_t>((u >> 16) & 0x8000);        // zero, denormal
  u += 0x7FFFu + ((u >> 16) & 1);
  return static_cast<uint16_t>(u >> 16);
}

float from_bf16(uint16_t b) {
  const uint32_t u = static_cast<uint32_t>(b) << 16;
  float x;
  std::memcpy(&x, &u, sizeof x);
  return x;
}

void size_layer_bf16(PackedLayer& layer) {
  layer.k_pad = bf16_k_pad(layer.in);
  layer.weights_bf16.assign(static_cast<size_t>(panels_for(layer.out)) * layer.k_pad * kPanel, 0);
}

void dense_forward_bf16(DenseKernel kernel, const PackedLayer& layer, Activation activation, const uint16_t* x,
                        int x_stride, int n, uint16_t* y_bf16, int y_stride, float* const* y) {
  if (n <= 0) return;
  if (kernel == DenseKernel::Bf16Amx) forward_amx(layer, activation, x, x_stride, n, y_bf16, y_stride, y);
  else forward_avx512(layer, activation, x, x_stride, n, y_bf16, y_stride, y);
}

void to_bf16_rows(DenseKernel kernel, const float* const* x, int n, int in, int k_pad, uint16_t* rows, int stride) {
  rows_avx512(x, n, in, k_pad, rows, stride);
}

}  // namespace swarm

// ---- Peak microkernels (benchmarks/roofline.py) --------------------------------------------------------
//
// Register-only loops of independent multiply-adds, enough of them in flight to cover the units' latency:
// the arithmetic peak of one core for each kernel, measured rather than taken from a data sheet (the
// clock under load is what it is). FLOP counts: an fp32 FMA on 16 lanes is 32; VDPBF16PS on 16 lanes
// 64; TDPBF16PS on 16 x 16 x 32 is 16,384.
#include "engine/cpu_clock.h"

namespace swarm {
namespace {

// Timed by this thread's CPU time: time the scheduler gives other processes is not the core's.
template <typename Body>
double gflops_for(double seconds, double flops_per_round, Body body) {
  long rounds = 1024;
  for (;;) {
    const double start = thread_cpu_seconds();
    body(rounds);
    const double s = thread_cpu_seconds() - start;
    if (s >= seconds) return flops_per_round * rounds / s * 1e-9;
    rounds *= 2;
  }
}

constexpr int kPeakChains = 24;
// Independent FMA chains on the fp32 kernel's native vectors: enough to cover FMA latency times
// throughput, few enough to stay in registers (32 zmm, or 16 ymm/xmm).
constexpr int kFp32PeakChains = kVectorRegisters * 3 / 4;  // 24 of 32 registers, 12 of 16

void fp32_rounds(long rounds) {
  NativeVec acc[kFp32PeakChains];
  for (int i = 0; i < kFp32PeakChains; ++i) acc[i] = splat<NativeVec>(1.0f + i * 1e-3f);
  NativeVec m = splat<NativeVec>(0.999999f), a = splat<NativeVec>(1e-7f);
  __asm__ volatile("" : "+m"(m), "+m"(a));
  for (long r = 0; r < rounds; ++r) {
#pragma GCC unroll 32
    for (int i = 0; i < kFp32PeakChains; ++i) acc[i] = acc[i] * m + a;
  }
  float sink = 0;
  for (int i = 0; i < kFp32PeakChains; ++i) sink += acc[i][0];
  __asm__ volatile("" ::"m"(sink));
}

SWARM_TARGET_BF16 void bf16_rounds(long rounds) {
  __m512 acc[kPeakChains];
  for (int i = 0; i < kPeakChains; ++i) acc[i] = _mm512_set1_ps(static_cast<float>(i));
  __m512i ai = _mm512_set1_epi32(0x3F803F80), bi = _mm512_set1_epi32(0x3A803A80);  // bf16 1.0 and ~1e-3
  __asm__ volatile("" : "+v"(ai), "+v"(bi));
  const __m512bh a = reinterpret_cast<__m512bh>(ai), b = reinterpret_cast<__m512bh>(bi);
  for (long r = 0; r < rounds; ++r) {
#pragma GCC unroll 32
    for (int i = 0; i < kPeakChains; ++i) acc[i] = _mm512_dpbf16_ps(acc[i], a, b);
  }
  float sink = 0;
  for (int i = 0; i < kPeakChains; ++i) sink += acc[i][0];
  __asm__ volatile("" ::"m"(sink));
}

SWARM_TARGET_AMX void amx_rounds(long rounds) {
  alignas(64) static uint16_t operand[kTileRows * kBf16Chunk];  // zeros: the unit's speed does not depend on values
  alignas(64) float out[kTileRows * kPanel];
  _tile_loadconfig(&kTileConfig);
  compiler_barrier();
  _tile_zero(0);
  _tile_zero(1);
  _tile_zero(2);
  _tile_zero(3);
  _tile_loadd(4, operand, 64);
  _tile_loadd(5, operand, 64);
  _tile_loadd(6, operand, 64);
  _tile_loadd(7, operand, 64);
  for (long r = 0; r < rounds; ++r) {
    _tile_dpbf16ps(0, 4, 6);
    _tile_dpbf16ps(1, 4, 7);
    _tile_dpbf16ps(2, 5, 6);
    _tile_dpbf16ps(3, 5, 7);
  }
  _tile_stored(0, out, 64);
  compiler_barrier();
  _tile_release();
  __asm__ volatile("" ::"m"(out));
}

}  // namespace

double peak_gflops(DenseKernel kernel, double seconds) {
  switch (kernel) {
    case DenseKernel::Fp32: return gflops_for(seconds, 2.0 * kNativeLanes * kFp32PeakChains, fp32_rounds);
    case DenseKernel::Bf16Avx512: return gflops_for(seconds, 64.0 * kPeakChains, bf16_rounds);
    case DenseKernel::Bf16Amx: return gflops_for(seconds, 4.0 * 16384, amx_rounds);
    default: break;  // the int8 kernels have no peak microkernel
  }
  return 0;
}

}  // namespace swarm
