// The disturbances of engine/disturbance.h for a pack of agents. Actuator noise, for all N controls: each
// lane's command k clamped to [lo[k], hi[k]], plus actuator_noise (hi[k] - lo[k]) N(0, 1), clamped again.
// Each agent's stream gives the uniforms its scalar normal() calls would take, control by control,
// so streams advance as with one normal() per control. The stream is copied into a
// local while it draws (its state then stays in registers), and the Box-Muller transform
// sqrt(-2 ln u1) cos(2 pi u2) runs on lanes: per-lane libm calls were a quarter of the motion stage.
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
  alignas(64) double u1[N][kLanes], u2[N][kLanes];
  for (int l = 0; l < n; ++l) {
    Rng rng = d.agent_rng[rows[l]];
    for (int k = 0; k < N; ++k) rng.normal_uniforms(u1[k][l], u2[k][l]);
    d.agent_rng[rows[l]] = rng;
  }
  for (int k = 0; k < N; ++k) {
    for (int l = n; l < kLanes; ++l) u1[k][l] = u1[k][n - 1], u2[k][l] = u2[k][n - 1];  // spare lanes draw nothing
    const Lane normal =
        (-2.0 * Lane(Eigen::Map<const Lane>(u1[k])).log()).sqrt() * lane_cos_2pi(Eigen::Map<const Lane>(u2[k]));
    out[k] = (out[k] + disturbance.actuator_noise * (hi[k] - lo[k]) * normal).max(lo[k]).min(hi[k]);
  }
}

// Advances the wind (state rows [wind_row, wind_row + 3)) of the pack's first n agents by one step.
inline void step_wind_pack(const Disturbance& disturbance, Data& d, const int* rows, int n, int wind_row, double dt) {
  for (int l = 0; l < n; ++l)
    disturbance.step_wind(d.agent_rng[rows[l]], d.motion_state.col(rows[l]).data() + wind_row, dt);
}

}  // namespace swarm
