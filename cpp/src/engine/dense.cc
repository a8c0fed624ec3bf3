// The fixed-order dense layer (swarm/dense.h). The kernel computes a tile of up to kTilePanels panels by
// up to kTileColumns columns in registers (on AVX-512, 48 output rows by 8 columns: per k, three weight
// vectors are loaded and each column's x_k is broadcast into 24 fused multiply-adds; on AVX2, 16 rows
// by 6 columns, 12 multiply-adds per k). Edge tiles (fewer
// panels or columns) run the same per-element arithmetic, which is what makes the result independent of
// the tiling, and of the tile shape each instruction set gets.
//
// The arithmetic is on the target's native vectors (dense_math.h's NativeVec); every term is one FMA
// wherever the target has FMA (dense_math.h's mul_add), in every tile alike.
#include "swarm/dense.h"

#include "engine/dense_math.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <utility>

namespace swarm {
namespace {

using namespace dense_math;

int fp32_panels(int rows) { return (rows + kFp32Panel - 1) / kFp32Panel; }

// The tile is as large as the vector register file allows. A panel is kFp32Panel / kNativeLanes native
// vectors (dense_math.h); a tile of P panels by C columns holds P * kSub * C accumulators, plus P * kSub
// weight vectors and one broadcast. A tile that does not fit spills its accumulators on every k.
constexpr int kSub = kFp32Panel / kNativeLanes;
#if defined(__AVX512F__)
constexpr int kTilePanels = 3, kTileColumns = 8;  // 24 + 3 + 1 = 28 zmm
#elif defined(__AVX__)
constexpr int kTilePanels = 2, kTileColumns = 6;  // 12 + 2 + 1 = 15 ymm
#else
constexpr int kTilePanels = 2, kTileColumns = 2;  // 8 + 4 + 1 = 13 xmm
#endif
static_assert(kTilePanels * kSub * kTileColumns + kTilePanels * kSub + 1 <= kVectorRegisters,
              "a tile's accumulators, weights and broadcast must fit the vector registers");

// One tile: panels [p0, p0 + P) of the layer by columns [j0, j0 + C), as R = P * kSub native rows.
template <int P, int C>
void tile(const PackedLayer& layer, Activation activation, int p0, const float* const* x, float* const* y) {
  constexpr int R = P * kSub;
  const int in = layer.in;
  // Row r is native vector r % kSub of panel p0 + r / kSub: k-major, kFp32Panel floats apart per k.
  const float* w[R];
  for (int r = 0; r < R; ++r)
    w[r] = layer.weights.data() + static_cast<size_t>(p0 + r / kSub) * in * kFp32Panel + r % kSub * kNativeLanes;
  NativeVec acc[R][C];
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) acc[r][c] = NativeVec{};
  for (int k = 0; k < in; ++k) {
    NativeVec wk[R];
    for (int r = 0; r < R; ++r) wk[r] = load<NativeVec>(w[r] + k * kFp32Panel);
    for (int c = 0; c < C; ++c) {
      const NativeVec xk = broadcast(x[c][k]);
      for (int r = 0; r < R; ++r) acc[r][c] = mul_add(wk[r], xk, acc[r][c]);
    }
  }
  for (int r = 0; r < R; ++r) {
    const int offset = p0 * kFp32Panel + r * kNativeLanes;
    const NativeVec b = load<NativeVec>(layer.bias.data() + offset);
    for (int c = 0; c < C; ++c) store(y[c] + offset, activate(acc[r][c] + b, activation));
  }
}

using TileFn = void (*)(const PackedLayer&, Activation, int, const float* const*, float* const*);

// A tile of fewer than kTilePanels panels (the rows left over after the full tiles) takes proportionally
// more columns, so that it still has as many accumulators to hide the FMA latency with.
constexpr int kMaxColumns = kTilePanels * kTileColumns;
constexpr int columns_for(int panels) { return kMaxColumns / panels; }

template <int P, int... C>
constexpr std::array<TileFn, kMaxColumns> tiles_of(std::integer_sequence<int, C...>) {
  return {(C + 1 <= columns_for(P) ? &tile<P, (C + 1 <= columns_for(P) ? C + 1 : 1)> : nullptr)...};
}

constexpr auto kColumnRange = std::make_integer_sequence<int, kMaxColumns>{};
template <int... P>
constexpr std::array<std::array<TileFn, kMaxColumns>, sizeof...(P)> tile_table(std::integer_sequence<int, P...>) {
  return {tiles_of<P + 1>(kColumnRange)...};
}
// kTiles[P - 1][C - 1]: the tile of P panels by C <= columns_for(P) columns.
constexpr auto kTiles = tile_table(std::make_integer_sequence<int, kTilePanels>{});

// Panels [p0, p0 + P) by all n columns, in the fewest tiles of at most columns_for(P) columns, the
// columns shared out evenly among them (25 columns on AVX2: five tiles of 5, not four of 6 and one of 1):
// a narrow tile has too few independent accumulators to cover the FMA latency, so it runs at a fraction
// of the peak for the same weight traffic.
struct ColumnTiles {
  int count, width;
  ColumnTiles(int n, int panels) : count((n + columns_for(panels) - 1) / columns_for(panels)), width(n) {}
  // The width of tile t, whose first column is j0.
  int columns(int t, int j0) const { return (width - j0) / (count - t); }
};

}  // namespace

void size_layer(PackedLayer& layer, int in, int out) {
  layer.in = in;
  layer.out = out;
  layer.weights.setZero(static_cast<Eigen::Index>(fp32_panels(out)) * in * kFp32Panel);
  layer.bias.setZero(static_cast<Eigen::Index>(panels_for(out)) * kPanel);
}

void pack_layer(PackedLayer& layer, const float* params) {
  const int in = layer.in, out = layer.out;
  for (int o = 0; o < out; ++o) {
    const int p = o / kFp32Panel, r = o % kFp32Panel;
    for (int k = 0; k < in; ++k) layer.weights[(static_cast<size_t>(p) * in + k) * kFp32Panel + r] = params[o * in + k];
    layer.bias[o] = params[static_cast<size_t>(out) * in + o];
  }
  if (!layer.weights_i8.empty()) pack_layer_int8(layer, params);
  if (layer.weights_bf16.empty()) return;
  // The bf16 panels (swarm/dense.h): weights rounded once per episode, here.
  const int kp = layer.k_pad / 2;
  for (int o = 0; o < out; ++o) {
    const int p = o / kPanel, r = o % kPanel;
    for (int k = 0; k < in; ++k)
      layer.weights_bf16[((static_cast<size_t>(p) * kp + k / 2) * kPanel + r) * 2 + k % 2] = to_bf16(params[o * in + k]);
  }
}

void dense_forward(const PackedLayer& layer, Activation activation, const float* const* x, float* const* y, int n) {
  const int panels = fp32_panels(layer.out);
  const int full = panels / kTilePanels * kTilePanels, rest = panels - full;
  // Columns outside, panels inside: a tile's columns stay in L1 while the weights (at most a few hundred
  // KiB for policy-sized networks) stream from L2. Then the rows left over, over all columns again.
  const ColumnTiles tiles(n, kTilePanels);
  for (int t = 0, j0 = 0; t < tiles.count; ++t) {
    const int columns = tiles.columns(t, j0);
    for (int p0 = 0; p0 < full; p0 += kTilePanels) kTiles[kTilePanels - 1][columns - 1](layer, activation, p0, x + j0, y + j0);
    j0 += columns;
  }
  if (rest == 0) return;
  const ColumnTiles edge(n, rest);
  for (int t = 0, j0 = 0; t < edge.count; ++t) {
    const int columns = edge.columns(t, j0);
    kTiles[rest - 1][columns - 1](layer, activation, full, x + j0, y + j0);
    j0 += columns;
  }
}

float dense_tanh(float x) {
  float out[kNativeLanes];
  store(out, tanh_vec(splat<NativeVec>(x)));
  return out[0];
}

}  // namespace swarm
