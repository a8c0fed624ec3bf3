// The disturbances of engine/disturbance.h for a pack of agents. Actuator noise, for all N controls: each
// lane's command k clamped to [lo[k], hi[k]], plus actuator_noise (hi[k] - lo[k]) N(0, 1), clamped again.
// The normals come in pairs from one Box-Muller draw, sqrt(-2 ln u1) (cos, sin)(2 pi u2): controls 2j
// and 2j + 1 take pair j, so an agent's stream gives two uniforms per two controls, in control order
// (Rng::normal_uniforms). The stream is copied into a local while it draws (its state then stays in
// registers), and the transform runs on lanes: per-lane libm calls were a quarter of the motion stage.
#pragma once

#include "engine/disturbance.h"
#include "plugins/motion/lane_math.h"
#include "plugins/motion/lanes.h"
#include "swarm/data.h"

namespace swarm {

template <int N>
void actuate_pack(const Disturbance& disturbance, Data& d, const int* rows, int n, const double (&lo)[N],
                  const double (&hi)[N], Lane (&out)[N]) {
  for (int k = 0; k < N; ++k) {
    for (int l = 0; l < kLanes; ++l) out[k][l] = d.controls(k, rows[l]);
    out[k] = out[k].max(lo[k]).min(hi[k]);
  }
  if (disturbance.actuator_noise <= 0.0) return;
  constexpr int kPairs = (N + 1) / 2;
  alignas(64) double u1[kPairs][kLanes], u2[kPairs][kLanes];
  for (int l = 0; l < n; ++l) {
    Rng rng = d.agent_rng[rows[l]];
    for (int j = 0; j < kPairs; ++j) rng.normal_uniforms(u1[j][l], u2[j][l]);
    d.agent_rng[rows[l]] = rng;
  }
  for (int j = 0; j < kPairs; ++j) {
    for (int l = n; l < kLanes; ++l) u1[j][l] = u1[j][n - 1], u2[j][l] = u2[j][n - 1];  // spare lanes draw nothing
    const Lane radius = (-2.0 * Lane(Eigen::Map<const Lane>(u1[j])).log()).sqrt();
    Lane c, s;
    lane_sincos_2pi(Eigen::Map<const Lane>(u2[j]), c, s);
    const Lane normal[2] = {radius * c, radius * s};
    for (int h = 0; h < 2 && 2 * j + h < N; ++h) {
      const int k = 2 * j + h;
      out[k] = (out[k] + disturbance.actuator_noise * (hi[k] - lo[k]) * normal[h]).max(lo[k]).min(hi[k]);
    }
  }
}

// Advances the wind (state rows [wind_row, wind_row + 3)) of the pack's first n agents by one step.
inline void step_wind_pack(const Disturbance& disturbance, Data& d, const int* rows, int n, int wind_row, double dt) {
  for (int l = 0; l < n; ++l)
    disturbance.step_wind(d.agent_rng[rows[l]], d.motion_state.col(rows[l]).data() + wind_row, dt);
}

}  // namespace swarm
