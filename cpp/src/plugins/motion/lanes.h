// Agent packs for the rigid-body motion models: kLanes agents are integrated together, one SIMD lane each,
// so the derivative evaluations of their RK4 substeps run as vector instructions over the pack instead
// of scalar code per agent. A pack's state is a kLanes x N array whose column k holds state k of every lane.
//
// Every agent is always integrated in a full pack: a short last pack repeats its last agent in the spare
// lanes. The lanes are independent, so an agent's result does not depend on its lane or its pack-mates.
#pragma once

#include <array>

#include <Eigen/Core>

#include "swarm/data.h"

namespace swarm {

// 8 doubles: one AVX-512 register, two AVX2 registers.
constexpr int kLanes = 8;
using Lane = Eigen::Array<double, kLanes, 1>;
template <int N>
using LaneState = Eigen::Array<double, kLanes, N>;

// a where x > threshold, else b. Eigen 3.4 evaluates select() one coefficient at a time, which turns the
// whole expression around it scalar; this loop vectorizes.
inline Lane where_above(const Lane& x, double threshold, const Lane& a, const Lane& b) {
  Lane out;
  for (int l = 0; l < kLanes; ++l) out[l] = x[l] > threshold ? a[l] : b[l];
  return out;
}

// One classical Runge-Kutta step of x' = f(x) with a step h of each lane's own.
template <typename State, typename Derivative>
State rk4_lanes(const State& x, const Lane& h, Derivative&& f) {
  const Lane half = 0.5 * h;
  const State k1 = f(x);
  const State k2 = f(x + k1.colwise() * half);
  const State k3 = f(x + k2.colwise() * half);
  const State k4 = f(x + k3.colwise() * h);
  return x + (k1 + 2.0 * k2 + 2.0 * k3 + k4).colwise() * (h / 6.0);
}

// Calls body(rows, n) for the live agents of [begin, end) in packs: rows[0, n) are the pack's agents,
// rows[n, kLanes) repeat rows[n - 1] (computed, never written back).
template <typename Body>
void for_each_pack(const Data& d, int begin, int end, Body&& body) {
  int rows[kLanes];
  int n = 0;
  for (int i = begin; i < end; ++i) {
    if (!d.alive[i]) continue;
    rows[n++] = i;
    if (n == kLanes) {
      body(rows, n);
      n = 0;
    }
  }
  if (n == 0) return;
  for (int l = n; l < kLanes; ++l) rows[l] = rows[n - 1];
  body(rows, n);
}

// A pack holding one agent in every lane: how a model publishes a single agent (at reset) with the code
// and rounding of a stepped pack.
inline std::array<int, kLanes> pack_of_one(int row) {
  std::array<int, kLanes> rows;
  rows.fill(row);
  return rows;
}

// Loads state rows [first, first + N) of the pack's agents from data.motion_state.
template <int N>
LaneState<N> load_pack(const Data& d, const int* rows, int first) {
  LaneState<N> x;
  for (int l = 0; l < kLanes; ++l)
    for (int k = 0; k < N; ++k) x(l, k) = d.motion_state(first + k, rows[l]);
  return x;
}

// Stores the first n lanes back into state rows [first, first + N).
template <int N>
void store_pack(Data& d, const int* rows, int n, int first, const LaneState<N>& x) {
  for (int l = 0; l < n; ++l)
    for (int k = 0; k < N; ++k) d.motion_state(first + k, rows[l]) = x(l, k);
}

}  // namespace swarm
