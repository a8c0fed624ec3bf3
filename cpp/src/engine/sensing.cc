// Uniform-grid spatial index. The grid is horizontal (x, y): scenarios spread over kilometres in x and
// y but a few hundred metres in z, so a third axis would add empty cells without pruning much; distances
// are still full 3-D, and the horizontal gap is a valid lower bound for pruning.
#include "engine/sensing.h"

#include "engine/native_vector.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swarm {
namespace {

constexpr double kMinCell = 1e-3;  // m; keeps the cell edge positive when all agents share a point

// About two agents per cell: fewer cells leave long lists, more cells leave many empty ones to visit.
int target_cells(int n) { return std::max(1, n / 2); }

double gap(double v, double lo, double hi) { return v < lo ? lo - v : (v > hi ? v - hi : 0.0); }

void offer(Neighbours& best, int k, int j, double d2) {
  auto before = [&](int a) { return goes_before(d2, j, best.d2[a], best.idx[a]); };
  if (best.count == k && !before(k - 1)) return;
  int slot = best.count < k ? best.count++ : k - 1;
  while (slot > 0 && before(slot - 1)) {
    best.d2[slot] = best.d2[slot - 1];
    best.idx[slot] = best.idx[slot - 1];
    --slot;
  }
  best.d2[slot] = d2;
  best.idx[slot] = j;
}

void build_one(TeamGrid& g, const std::vector<int>& rows, const Eigen::Matrix3Xd& pos,
               const std::vector<uint8_t>& alive) {
  double lo_x = 0, lo_y = 0, hi_x = 0, hi_y = 0;
  int n = 0;
  for (int r : rows) {
    if (!alive[r]) continue;
    const double x = pos(0, r), y = pos(1, r);
    g.by_row.row(n) << x, y, pos(2, r), r;
    if (n == 0) {
      lo_x = hi_x = x;
      lo_y = hi_y = y;
    } else {
      lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x);
      lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
    }
    ++n;
  }
  g.n_items = n;
  if (n == 0) {
    g.nx = g.ny = 0;
    return;
  }
  const double wx = hi_x - lo_x, wy = hi_y - lo_y;
  const int target = target_cells(n);
  // Square cells with about `target` of them over the box; the second term caps the long axis when the
  // box is a thin strip (e.g. a line abreast), so nx*ny <= 3*target + 1.
  double h = std::max({std::sqrt(wx * wy / target), std::max(wx, wy) / target, kMinCell});
  for (;;) {
    g.nx = static_cast<int>(wx / h) + 1;
    g.ny = static_cast<int>(wy / h) + 1;
    if (static_cast<long long>(g.nx) * g.ny <= g.max_cells) break;
    h *= 1.25;  // only reached through rounding; never more than a step or two
  }
  g.x0 = lo_x;
  g.y0 = lo_y;
  g.cell = h;
  const int n_cells = g.nx * g.ny;
  std::fill(g.start.begin(), g.start.begin() + n_cells + 1, 0);
  // Counting sort by cell; members are visited in ascending row order, so each cell's list is sorted.
  int m = 0;
  for (int r : rows) {
    if (!alive[r]) continue;
    const int cx = std::min(static_cast<int>((pos(0, r) - lo_x) / h), g.nx - 1);
    const int cy = std::min(static_cast<int>((pos(1, r) - lo_y) / h), g.ny - 1);
    const int c = cy * g.nx + cx;
    g.cell_of[m++] = c;
    ++g.start[c + 1];
  }
  for (int c = 0; c < n_cells; ++c) g.start[c + 1] += g.start[c];
  // Place items using start[c] as a cursor, then shift the cursors back into starts.
  m = 0;
  for (int r : rows) {
    if (!alive[r]) continue;
    const int s = g.start[g.cell_of[m++]]++;
    g.items[s] = r;
    g.item_pos.row(s) = pos.col(r).transpose();
  }
  for (int c = n_cells; c > 0; --c) g.start[c] = g.start[c - 1];
  g.start[0] = 0;
}

}  // namespace

void init_grids(std::vector<TeamGrid>& grids, const std::vector<std::vector<int>>& team_rows) {
  grids.assign(team_rows.size(), TeamGrid{});
  for (size_t t = 0; t < team_rows.size(); ++t) {
    const int n = static_cast<int>(team_rows[t].size());
    TeamGrid& g = grids[t];
    g.max_cells = 3 * target_cells(n) + 4;
    g.start.assign(g.max_cells + 1, 0);
    g.items.assign(n, 0);
    g.item_pos.setZero(n, 3);
    g.by_row.setZero(n, 4);
    g.cell_of.assign(n, 0);
  }
}

void build_grids(std::vector<TeamGrid>& grids, const std::vector<std::vector<int>>& team_rows,
                 const Eigen::Matrix3Xd& pos, const std::vector<uint8_t>& alive) {
  for (size_t t = 0; t < grids.size(); ++t) build_one(grids[t], team_rows[t], pos, alive);
}

void refresh_grids(const Model& m, Data& d) {
  // Every removal counts as a loss of the agent's team (remove_agent); entries advance next_entry.
  int removed = d.next_entry;
  for (const TeamStats& s : d.stats) removed += s.losses;
  if (d.grids_steps == d.steps && d.grids_removals == removed) return;
  build_grids(d.grids, m.team_rows, d.pos, d.alive);
  d.grids_steps = d.steps;
  d.grids_removals = removed;
}

void query_grid(const TeamGrid& g, const Eigen::Vector3d& q, int exclude, double range2, int k, Neighbours& best) {
  if (g.n_items == 0 || k <= 0) return;
  k = std::min(k, kMaxNeighbours);
  const double h = g.cell;
  // Clamped as doubles: a far-away q would overflow an int cast.
  const int cx = static_cast<int>(std::clamp(std::floor((q.x() - g.x0) / h), 0.0, g.nx - 1.0));
  const int cy = static_cast<int>(std::clamp(std::floor((q.y() - g.y0) / h), 0.0, g.ny - 1.0));
  // Horizontal distance from q to the grid's x and y spans: part of the bound for q outside the grid.
  const double gx = gap(q.x(), g.x0, g.x0 + g.nx * h), gy = gap(q.y(), g.y0, g.y0 + g.ny * h);
  if (gx * gx + gy * gy > range2) return;  // the whole grid is out of range
  auto visit = [&](int ix, int iy) {
    const int c = iy * g.nx + ix;
    if (g.start[c] == g.start[c + 1]) return;
    if (best.count == k) {  // skip a cell that cannot hold anything nearer than the k-th so far
      const double dx = gap(q.x(), g.x0 + ix * h, g.x0 + (ix + 1) * h);
      const double dy = gap(q.y(), g.y0 + iy * h, g.y0 + (iy + 1) * h);
      if (dx * dx + dy * dy > best.d2[k - 1]) return;
    }
    for (int s = g.start[c]; s < g.start[c + 1]; ++s) {
      const int j = g.items[s];
      // A cell's rows ascend: once the k-th best is at distance 0 with a lower row, nothing later in the
      // cell can go before it. Without this, agents at one point made every query scan them all, and
      // the step quadratic (80,000 coincident agents: 36 s); the result is the full scan's.
      if (best.count == k && best.d2[k - 1] == 0.0 && j > best.idx[k - 1]) break;
      if (j == exclude) continue;
      const double d2 = distance2(g, s, q);
      if (d2 <= range2) offer(best, k, j, d2);
    }
  };
  // Grow a visited box of cells from q's cell one column or row at a time, always on the side whose
  // unseen strip is nearest. Every unseen cell lies in one of the four strips beyond the box, so the
  // nearest strip bounds the distance of anything not yet seen. Growing the nearest side first (rather
  // than whole rings) matters for q far outside the grid, e.g. an enemy team across the arena: the box
  // then spreads along the near face of the grid instead of filling a square as deep as it is wide.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  int ix0 = cx, ix1 = cx, iy0 = cy, iy1 = cy;
  visit(cx, cy);
  for (;;) {
    double b_right = kInf, b_left = kInf, b_up = kInf, b_down = kInf;
    if (ix1 < g.nx - 1) {
      const double dx = std::max(0.0, g.x0 + (ix1 + 1) * h - q.x());
      b_right = dx * dx + gy * gy;
    }
    if (ix0 > 0) {
      const double dx = std::max(0.0, q.x() - (g.x0 + ix0 * h));
      b_left = dx * dx + gy * gy;
    }
    if (iy1 < g.ny - 1) {
      const double dy = std::max(0.0, g.y0 + (iy1 + 1) * h - q.y());
      b_up = gx * gx + dy * dy;
    }
    if (iy0 > 0) {
      const double dy = std::max(0.0, q.y() - (g.y0 + iy0 * h));
      b_down = gx * gx + dy * dy;
    }
    const double bound2 = std::min({b_right, b_left, b_up, b_down});
    if (bound2 == kInf || bound2 > range2) break;
    // Strict: an unseen agent at exactly the k-th distance may still win the tie on its row.
    if (best.count == k && best.d2[k - 1] < bound2) break;
    if (bound2 == b_right) {
      ++ix1;
      for (int iy = iy0; iy <= iy1; ++iy) visit(ix1, iy);
    } else if (bound2 == b_left) {
      --ix0;
      for (int iy = iy0; iy <= iy1; ++iy) visit(ix0, iy);
    } else if (bound2 == b_up) {
      ++iy1;
      for (int ix = ix0; ix <= ix1; ++ix) visit(ix, iy1);
    } else {
      --iy0;
      for (int ix = ix0; ix <= ix1; ++ix) visit(ix, iy0);
    }
  }
}

namespace {

// The scan runs on NativeDoubles (engine/native_vector.h). A wider vector would not be one register: GCC
// keeps it in memory and lowers its selects to scalar code through the stack, which on AVX2 made this
// scan (eight doubles) a fifth of the whole episode. Eigen 3.4 has no vectorized select.
constexpr int kScanLanes = kNativeDoubles;

// scan_lanes: up to kScanLanes observers (rows[0, n)) as the lanes of one vector. Each member's distance
// to all of them is computed together and inserted into each lane's sorted list by selects, so no branch
// depends on the data. query_grid's cell walk mispredicts whenever positions change, which in an episode
// is every step; for a small grid this branch-free linear pass is faster (base_attack's sense stage:
// 0.035 -> 0.027 s on AVX-512). The answer is the same: the same distances to the bit (distance2's
// formula; this file is compiled without contraction into FMAs, see CMakeLists.txt) and the same order
// (distance, then row). The members are scanned in ascending row order, so a later one goes before an
// entry only when strictly nearer: one comparison per slot instead of the (distance, row) pair. Every
// lane is computed alone, so a list does not depend on the vector width or on the other observers.
template <int K>
void scan_lanes(const TeamGrid& g, const Eigen::Matrix3Xd& pos, const int* rows, int n, double range2,
                Neighbours* best) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const NativeDoubles inf = NativeDoubles{} + kInf, limit = NativeDoubles{} + range2;
  // Per lane: the observer, and its list of this grid's nearest (distance, row as a double), nearest
  // first, inf when empty. Spare lanes repeat the last observer and are not read back.
  NativeDoubles qx, qy, qz, self, dist[K], row[K];
  for (int l = 0; l < kScanLanes; ++l) {
    const int i = rows[l < n ? l : n - 1];
    qx[l] = pos(0, i), qy[l] = pos(1, i), qz[l] = pos(2, i), self[l] = i;
  }
  for (int s = 0; s < K; ++s) dist[s] = row[s] = inf;
  const double *mx = g.by_row.col(0).data(), *my = g.by_row.col(1).data(), *mz = g.by_row.col(2).data(),
               *mr = g.by_row.col(3).data();
  for (int s = 0; s < g.n_items; ++s) {
    const NativeDoubles r = NativeDoubles{} + mr[s];
    const NativeDoubles dx = mx[s] - qx, dy = my[s] - qy, dz = mz[s] - qz;
    const NativeDoubles d = dx * dx + dy * dy + dz * dz;  // distance2's formula
    const NativeDoubles cand = (r == self) | (d > limit) ? inf : d;
    // Slot k takes slot k-1's entry if the candidate goes before that, else the candidate if it goes
    // before slot k's, else keeps its own. Updating from the last slot up reads only old entries.
    for (int k = K - 1; k > 0; --k) {
      const auto before_k = cand < dist[k], before_prev = cand < dist[k - 1];
      dist[k] = before_prev ? dist[k - 1] : before_k ? cand : dist[k];
      row[k] = before_prev ? row[k - 1] : before_k ? r : row[k];
    }
    const auto first = cand < dist[0];
    dist[0] = first ? cand : dist[0];
    row[0] = first ? r : row[0];
  }
  // Into each observer's list: copied when it is empty (the first grid merged), else merged in order.
  for (int l = 0; l < n; ++l) {
    Neighbours& b = best[l];
    const bool fresh = b.count == 0;
    for (int s = 0; s < K && dist[s][l] != kInf; ++s) {
      if (fresh) {
        b.d2[s] = dist[s][l];
        b.idx[s] = static_cast<int>(row[s][l]);
        ++b.count;
      } else {
        offer(b, K, static_cast<int>(row[s][l]), dist[s][l]);
      }
    }
  }
}

}  // namespace

template <int K>
void nearest_in_pack(const TeamGrid& g, const Eigen::Matrix3Xd& pos, const int* rows, int n, double range2,
                     Neighbours* best) {
  static_assert(K >= 1 && K <= kMaxNeighbours, "K nearest");
  for (int l = 0; l < n; l += kScanLanes) scan_lanes<K>(g, pos, rows + l, std::min(kScanLanes, n - l), range2, best + l);
}

template void nearest_in_pack<5>(const TeamGrid&, const Eigen::Matrix3Xd&, const int*, int, double, Neighbours*);

}  // namespace swarm
