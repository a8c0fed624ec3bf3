// The policy stage's dense layers: y = act(W x + b) over a set of columns, with a summation order fixed
// per output element, so that a column's result does not depend on how many other columns share the
// product, where they sit, or which episodes they come from (a batched rollout equals its episodes run
// alone, to the bit). Eigen's product does not promise that: its blocking, and with it the order in which
// a dot product is summed, follows the matrix sizes.
//
// Each output element is  act(b_o + sum_k W_ok x_k),  the sum taken in k = 0, 1, ..., in-1 with one
// fused multiply-add per term, starting from zero; the bias is added after the sum.
//
// Layout: the weights are packed once per episode into panels of kPanel output rows (one vector of
// floats), k-major within a panel, so the kernel streams them; outputs are written as whole panels, so
// every output column holds panels * kPanel floats (the padding rows are zero for zero-padded weights).
// Inputs and outputs are given as one pointer per column: the first layer reads each agent's
// observation column where the sense stage wrote it, in whichever episode's Data, and the last writes
// each agent's outputs back there, with nothing gathered or scattered.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace swarm {

constexpr int kPanel = 16;  // output rows per weight panel: one 512-bit vector of floats

// Output rows per panel of the fp32 kernel's weights: one vector on AVX-512 (kPanel), else 8 (one AVX2
// vector, two SSE ones). Narrower panels pad less: SPEC §5's layers of 200, 50 and 3 outputs compute 200,
// 56 and 8 rows instead of 208, 64 and 16 (8 % fewer multiply-adds). Outputs are still sized in whole
// kPanel panels, which hold the fp32 kernel's.
#if defined(__AVX512F__)
constexpr int kFp32Panel = kPanel;
#else
constexpr int kFp32Panel = 8;
#endif

enum class Activation { Tanh = 0, Relu = 1, Linear = 2 };

inline int panels_for(int rows) { return (rows + kPanel - 1) / kPanel; }

// How a network's layers are computed (issue #21). Fp32: the fixed-order fp32 kernel above. The bf16
// kernels (dense_bf16.cc) round the weights to bf16 once per episode, keep activations in bf16 and
// accumulate in fp32: Bf16Amx on AMX tiles, Bf16Avx512 with AVX-512 BF16 dot products. Each is
// fixed-order per output column, so batch-independent; the two bf16 kernels sum in different orders
// and may differ from each other in the last bits. The int8 kernels (dense_int8.cc, issue #30) sum exact
// integer products, so all four give the same bits: Int8Scalar in portable C++, Int8Avx2 with VPMADDUBSW
// + VPMADDWD, Int8AvxVnni and Int8Avx512Vnni with VPDPBUSD (its VEX and EVEX encodings).
enum class DenseKernel { Fp32 = 0, Bf16Avx512 = 1, Bf16Amx = 2, Int8Scalar = 3, Int8Avx2 = 4, Int8AvxVnni = 5,
                         Int8Avx512Vnni = 6 };
constexpr int kDenseKernelCount = 7;

inline bool is_bf16(DenseKernel k) { return k == DenseKernel::Bf16Avx512 || k == DenseKernel::Bf16Amx; }
inline bool is_int8(DenseKernel k) { return k >= DenseKernel::Int8Scalar; }

// Inputs of a bf16 layer are summed in chunks of kBf16Chunk (one AMX tile row of 64 bytes); `in` is
// padded with zeros to a whole number of chunks.
constexpr int kBf16Chunk = 32;
inline int bf16_k_pad(int in) { return (in + kBf16Chunk - 1) / kBf16Chunk * kBf16Chunk; }

struct PackedLayer {
  int in = 0, out = 0;
  // fp32 panels of kFp32Panel rows: weights[(p * in + k) * kFp32Panel + r] = W(p * kFp32Panel + r, k),
  // zero-padded to whole panels.
  Eigen::VectorXf weights;
  Eigen::VectorXf bias;  // (panels_for(out) * kPanel), zero-padded
  // bf16 kernels only (else empty): the weights rounded to bf16, in panels of pairs: with kp = k_pad / 2,
  // weights_bf16[((p * kp + q) * kPanel + r) * 2 + i] = bf16(W(p * kPanel + r, 2 q + i)), zero-padded.
  // That is the VNNI layout both VDPBF16PS (per 32-bit lane) and TDPBF16PS (per tile row) read; 16
  // consecutive pairs q of one panel are one 1 KiB AMX B tile.
  int k_pad = 0;
  std::vector<uint16_t> weights_bf16;
  // int8 kernels only (else empty), quantised once per episode (dense_int8.cc): each output row o has the
  // symmetric scale row_scale[o] = max_k |W(o, k)| / 127 and weights Q(o, k) = round(W(o, k) / row_scale[o])
  // in [-127, 127], in panels of kInt8Panel rows by quads of inputs: with kq = k_quad / 4,
  // weights_i8[((p * kq + q) * kInt8Panel + r) * 4 + i] = Q(p * kInt8Panel + r, 4 q + i), zero-padded.
  // row_offset[o] = 64 * sum_k Q(o, k), the share of the activations' zero point 64 in each sum.
  // row_scale and row_offset hold panels_for(out) * kPanel rows, zero past `out`.
  int k_quad = 0;
  std::vector<int8_t> weights_i8;
  std::vector<float> row_scale;
  std::vector<int32_t> row_offset;
};

// Sizes `layer` for an (out x in) layer; packing then writes in place.
void size_layer(PackedLayer& layer, int in, int out);

// Packs one layer of the parameter layout (docs/observations.md): W (out x in, row-major), then b (out).
void pack_layer(PackedLayer& layer, const float* params);

// y_j = act(W x_j + b) for the n columns x[j] (in floats each) into y[j] (panels * kPanel floats each).
void dense_forward(const PackedLayer& layer, Activation activation, const float* const* x, float* const* y, int n);

// Sizes the bf16 panels too (for networks run by a bf16 kernel); pack_layer then fills them.
void size_layer_bf16(PackedLayer& layer);

// The kernel a bf16 network gets on this machine, detected once from CPUID (and, for AMX, the OS's
// permission to use tile data): Bf16Amx, else Bf16Avx512, else Fp32. A testing override may lower it.
DenseKernel bf16_kernel_available();
// Tests only: caps what bf16_kernel_available() returns (Fp32 simulates a machine with neither unit);
// -1 lifts the cap. Affects networks compiled afterwards.
void set_bf16_kernel_cap(int cap);
const char* dense_kernel_name(DenseKernel kernel);

// fp32 -> bf16, round to nearest even; NaN stays a (quiet) NaN; as VCVTNEPS2BF16 does it (Intel SDM
// Vol. 2A, VCVTNEPS2BF16), input denormals become signed zeros.
uint16_t to_bf16(float x);
float from_bf16(uint16_t b);

// A bf16 layer over n columns. x: n rows of layer.k_pad bf16 each, `x_stride` apart, rows [n, n rounded
// up to 16) readable (their results are discarded). Outputs, per column, panels * kPanel values: into
// y_bf16 rows (`y_stride` apart, rounded up to 16 rows as for x) when y_bf16 is given, else as fp32 into
// y[j]. kernel is Bf16Amx or Bf16Avx512, and must be available.
void dense_forward_bf16(DenseKernel kernel, const PackedLayer& layer, Activation activation, const uint16_t* x,
                        int x_stride, int n, uint16_t* y_bf16, int y_stride, float* const* y);

// Converts n fp32 columns x[j] (in floats) to bf16 rows of k_pad, zero-padded, `stride` apart.
void to_bf16_rows(DenseKernel kernel, const float* const* x, int n, int in, int k_pad, uint16_t* rows, int stride);

// ---- int8 (dense_int8.cc) ----------------------------------------------------------------------------
// A layer's inputs are quantised per column to 7 bits: with m = max_k |x_k|, scale m / 63 and codes
// u_k = round(x_k * 63 / m) + 64 in [1, 127] (unsigned, zero point 64), rows of k_quad bytes. A product
// pair of VPMADDUBSW is then at most 2 * 127 * 127 = 32,258 in magnitude, inside its saturating int16.
constexpr int kInt8Panel = 8;         // output rows per int8 weight panel: one 256-bit vector of int32 sums
constexpr int kInt8TileColumns = 8;   // the most columns the kernels compute together
constexpr int kInt8ZeroPoint = 64;
// The most inputs an int8 layer may have: its int32 sums stay below 2^31 (127 * 127 * in).
constexpr int kInt8MaxInputs = 133000;
inline int int8_k_quad(int in) { return (in + 3) / 4 * 4; }
inline int int8_panels(int out) { return (out + kInt8Panel - 1) / kInt8Panel; }

// Sizes the int8 panels too (for networks run by an int8 kernel); pack_layer then fills them.
void size_layer_int8(PackedLayer& layer);
// Quantises the weights of one layer of the parameter layout into its sized int8 panels.
void pack_layer_int8(PackedLayer& layer, const float* params);

// The int8 kernel for this machine, detected once from CPUID (Int8Avx512Vnni, else Int8AvxVnni, else
// Int8Avx2, else Int8Scalar), or the one a test forced; and whether a kernel can run here.
DenseKernel int8_kernel_available();
bool int8_kernel_runs(DenseKernel kernel);
// Tests only: forces the int8 kernel of networks compiled afterwards (it must run here); -1 lifts it.
void set_int8_kernel(int kernel);

// Quantises n fp32 columns x[j] (in floats) into 7-bit rows (`stride` bytes apart) and their scales.
void quantize_columns_int8(const float* const* x, int n, int in, uint8_t* rows, int stride, float* scales);

// Working memory of one int8 layer: the int32 sums of one column tile and one column's activations.
struct Int8Buffers {
  int32_t* sums;    // kInt8TileColumns * panels_for(out) * kPanel
  float* values;    // panels_for(out) * kPanel
};

// An int8 layer over n columns: x rows (layer.k_quad bytes, `x_stride` apart) with their scales in.
// Outputs, per column, panels_for(out) * kPanel values: quantised into y_rows / y_scales (the next
// layer's input) when y_rows is given, else as fp32 into y[j].
void dense_forward_int8(DenseKernel kernel, const PackedLayer& layer, Activation activation, const uint8_t* x,
                        int x_stride, const float* x_scales, int n, uint8_t* y_rows, int y_stride, float* y_scales,
                        float* const* y, Int8Buffers buffers);

// Benchmarks only: one core's measured arithmetic peak, GFLOP/s, for the instructions a kernel uses
// (fp32: the fp32 kernel's vector FMA as this build compiles it); `kernel` must be fp32 or an available
// bf16 kernel.
double peak_gflops(DenseKernel kernel, double seconds);

// tanh on one float, as dense_forward computes it (within 6 ulp, dense_math.h; tests/policy/test_mlp.py).
float dense_tanh(float x);

}  // namespace swarm
