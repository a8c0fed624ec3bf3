// Sort-and-sweep broadphases sort agents along one horizontal axis. Swarms often fly as a line abreast
// (the base attack's attackers spawn 100 m deep and 2 km wide), so sweeping along a fixed x would put
// every attacker in one interval; sweeping along the wider axis of the live agents keeps it near-linear.
#pragma once

#include <algorithm>

#include "swarm/data.h"
#include "swarm/engine.h"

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

// The mid-air sort-and-sweep: live agents sorted by lo(i, axis) (ties by row), and for each agent `a` the
// later ones whose lo does not pass hi(a, axis) are candidates. collide(a, b) decides a candidate pair;
// a hit records the mid-air collision (both die) and moves on to the next `a`. Uses data.scratch_index
// and sorts in place: nothing is allocated.
template <typename Lo, typename Hi, typename Collide>
void sweep_midair(const Model& m, Data& d, bool same_team, Lo lo, Hi hi, Collide collide) {
  auto& order = d.scratch_index;
  int count = 0;
  for (int i = 0; i < m.n_agent; ++i)
    if (d.alive[i]) order[count++] = i;
  const int ax = sweep_axis(m, d);
  std::sort(order.begin(), order.begin() + count,
            [&](int a, int b) { return lo(a, ax) < lo(b, ax) || (lo(a, ax) == lo(b, ax) && a < b); });
  for (int u = 0; u < count; ++u) {
    const int a = order[u];
    if (!d.alive[a]) continue;
    for (int v = u + 1; v < count && lo(order[v], ax) <= hi(a, ax); ++v) {
      const int b = order[v];
      if (!d.alive[b]) continue;
      if (!same_team && m.agent_team[a] == m.agent_team[b]) continue;
      if (collide(a, b)) {
        record_midair_collision(m, d, std::min(a, b), std::max(a, b));
        break;  // a is gone
      }
    }
  }
}

}  // namespace swarm
