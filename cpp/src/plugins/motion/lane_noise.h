// Disturbance::actuate (engine/disturbance.h) for a pack of agents: each lane's command clamped to
// [lo, hi], plus actuator_noise (hi - lo) N(0, 1), clamped again. Each agent's stream gives the two
// uniforms its scalar normal() would take, in the same order, so streams advance exactly as before;
// only the Box-Muller transform sqrt(-2 ln u1) cos(2 pi u2) runs on lanes (libm per lane was a
// quarter of the motion stage).
#pragma once

#include "engine/disturbance.h"
#include "plugins/motion/lane_math.h"
#include "plugins/motion/lanes.h"
#include "swarm/data.h"

namespace swarm {

inline Lane actuate_pack(const Disturbance& disturbance, Data& d, const int* rows, int n, int control, double lo,
                         double hi) {
  Lane u;
  for (int l = 0; l < kLanes; ++l) u[l] = d.controls(control, rows[l]);
  u = u.max(lo).min(hi);
  if (disturbance.actuator_noise <= 0.0) return u;
  Lane u1, u2;
  for (int l = 0; l < n; ++l) d.agent_rng[rows[l]].normal_uniforms(u1[l], u2[l]);
  for (int l = n; l < kLanes; ++l) u1[l] = u1[n - 1], u2[l] = u2[n - 1];  // spare lanes draw nothing
  const Lane normal = (-2.0 * u1.log()).sqrt() * lane_cos_2pi(u2);
  return (u + disturbance.actuator_noise * (hi - lo) * normal).max(lo).min(hi);
}

}  // namespace swarm
