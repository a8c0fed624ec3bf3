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
// a hit records the mid-air collision (both die) and moves on to the next `a`. The sorted order is
// unique, so it does not depend on where the sort starts: it starts from the last step's order
// (data.sweep), which agents move little against, and an insertion sort then takes about linear time.
// Nothing is allocated.
template <typename Lo, typename Hi, typename Collide>
void sweep_midair(const Model& m, Data& d, bool same_team, Lo lo, Hi hi, Collide collide) {
  SweepOrder& s = d.sweep;
  auto& order = s.order;
  const int ax = sweep_axis(m, d);
  // The last order less the agents that died since. If it is not all the live agents (a new episode),
  // they start in row order.
  int count = 0, live = 0;
  for (int u = 0; u < s.count; ++u)
    if (d.alive[order[u]]) order[count++] = order[u];
  for (int i = 0; i < m.n_agent; ++i) live += d.alive[i];
  const bool fresh = count != live || ax != s.axis;
  if (count != live) {
    count = 0;
    for (int i = 0; i < m.n_agent; ++i)
      if (d.alive[i]) order[count++] = i;
  }
  for (int u = 0; u < count; ++u) {
    const int i = order[u];
    s.lo[i] = lo(i, ax);
    s.hi[i] = hi(i, ax);
  }
  auto before = [&](int a, int b) { return s.lo[a] < s.lo[b] || (s.lo[a] == s.lo[b] && a < b); };
  if (fresh) {
    std::sort(order.begin(), order.begin() + count, before);
  } else {
    for (int u = 1; u < count; ++u) {
      const int a = order[u];
      int v = u;
      for (; v > 0 && before(a, order[v - 1]); --v) order[v] = order[v - 1];
      order[v] = a;
    }
  }
  s.count = count;
  s.axis = ax;
  for (int u = 0; u < count; ++u) {
    const int a = order[u];
    if (!d.alive[a]) continue;
    for (int v = u + 1; v < count && s.lo[order[v]] <= s.hi[a]; ++v) {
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
