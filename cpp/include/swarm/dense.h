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
// and may differ from each other in the last bits.
enum class DenseKernel { Fp32 = 0, Bf16Avx512 = 1, Bf16Amx = 2 };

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

// Benchmarks only: one core's measured arithmetic peak, GFLOP/s, for the instructions a kernel uses
// (fp32: the fp32 kernel's vector FMA as this build compiles it); `kernel` must be available.
double peak_gflops(DenseKernel kernel, double seconds);

// tanh on one float, as dense_forward computes it (within 6 ulp, dense_math.h; tests/policy/test_mlp.py).
float dense_tanh(float x);

}  // namespace swarm
