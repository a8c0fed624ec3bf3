// Sort-and-sweep broadphases sort agents along one horizontal axis. Swarms often fly as a line abreast
// (the base attack's attackers spawn 100 m deep and 2 km wide), so sweeping along a fixed x would put
// every attacker in one interval; sweeping along the wider axis of the live agents keeps it near-linear.
#pragma once

#include "swarm/data.h"

namespace swarm {

// 0 (x) or 1 (y): the horizontal axis along which the live agents spread widest.
inline int sweep_axis(const Model& m, const Data& d) {
  double lo[2] = {0, 0}, hi[2] = {0, 0};
  bool any = false;
  for (int i = 0; i < m.n_agent; ++i) {
    if (!d.alive[i]) continue;
    for (int k = 0; k < 2; ++k) {
      const double v = d.pos(k, i);
      lo[k] = any ? std::min(lo[k], v) : v;
      hi[k] = any ? std::max(hi[k], v) : v;
    }
    any = true;
  }
  return hi[1] - lo[1] > hi[0] - lo[0] ? 1 : 0;
}

}  // namespace swarm
