// The spatial index of the sense stage: one uniform xy grid (cell list) per team over its live agents,
// rebuilt every step, answering "the k nearest agents of team t to point q" by growing a box of cells
// outward from q's cell until no unseen cell can hold anything nearer. At a fixed density a query
// visits a bounded number of cells, so sensing every agent costs O(n) per step, not O(n^2).
#pragma once

#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "swarm/data.h"
#include "swarm/model.h"

namespace swarm {

constexpr int kMaxNeighbours = 16;  // capacity of one query's result; observations use 5

// The best candidates so far, nearest first; ties are broken by the lower agent row so results do not
// depend on the grid layout.
struct Neighbours {
  int count = 0;
  int idx[kMaxNeighbours];
  double d2[kMaxNeighbours];  // squared distances, m^2
};

// Whether a neighbour at squared distance d2 with row j goes before the one at (best_d2, best_j): nearer,
// or as near with the lower row. Every neighbour query orders its results by this rule.
inline bool goes_before(double d2, int j, double best_d2, int best_j) {
  return d2 < best_d2 || (d2 == best_d2 && j < best_j);
}

// The squared length of (dx, dy, dz): the one formula every query uses. sensing.cc, where the sense
// stage's queries live, is compiled without FMA contraction (CMakeLists.txt), so that their scalar and
// vector evaluations (query_grid, nearest_in_pack) round alike. (for_each_within, instantiated in the
// plugins, may fuse; its callers make their own decisions.)
inline double distance2(double dx, double dy, double dz) { return dx * dx + dy * dy + dz * dz; }

// ... from q to item s of grid g.
inline double distance2(const TeamGrid& g, int s, const Eigen::Vector3d& q) {
  return distance2(g.item_pos(s, 0) - q.x(), g.item_pos(s, 1) - q.y(), g.item_pos(s, 2) - q.z());
}

// Sizes one grid per team for the given members (agent rows); called once by make_data.
void init_grids(std::vector<TeamGrid>& grids, const std::vector<std::vector<int>>& team_rows);

// Rebuilds every team's grid from the live agents; allocates nothing.
void build_grids(std::vector<TeamGrid>& grids, const std::vector<std::vector<int>>& team_rows,
                 const Eigen::Matrix3Xd& pos, const std::vector<uint8_t>& alive);

// Rebuilds the grids unless they already index the current positions and live agents. The weapon
// stage builds them after motion; the next step's sense stage finds the same positions, and reuses them
// unless an agent has been removed since (most steps none is).
void refresh_grids(const Model& m, Data& d);

// Merges the k nearest agents of `grid` to q (other than row `exclude`, within sqrt(range2)) into
// `best`. Calling it for several grids with the same `best` gives the k nearest over their union.
void query_grid(const TeamGrid& grid, const Eigen::Vector3d& q, int exclude, double range2, int k, Neighbours& best);

// Up to this many agents a grid answers the sense stage's queries with nearest_in_pack.
constexpr int kPackedMax = 64;

// For observers rows[0, n) (agent rows, all querying grid g with the same range; the sense stage passes
// eight), merges the K nearest of g's agents other than the observer itself into best[0, n), as
// query_grid would, with no branch on the data, as many observers at a time as one of the target's
// vector registers holds doubles (sensing.cc says how). Instantiated for K = 5, the observation's count.
template <int K>
void nearest_in_pack(const TeamGrid& g, const Eigen::Matrix3Xd& pos, const int* rows, int n, double range2,
                     Neighbours* best);

// Calls fn(j, d2) for every agent j of `grid` within `range` of q (3-D distance, d2 its square), in cell
// order, each cell's rows ascending. Visits only the cells overlapping the square of half-width `range`
// around q. An fn that returns bool returns true when no later row of the current cell can matter to
// it (a nearest-neighbour search whose best is at distance 0 with a lower row): the rest of the cell
// is skipped, so agents crowded at one point cost a few visits, not all of them.
template <typename Fn>
void for_each_within(const TeamGrid& g, const Eigen::Vector3d& q, double range, Fn&& fn) {
  if (g.n_items == 0) return;
  const double h = g.cell;
  const double x_lo = (q.x() - range - g.x0) / h, x_hi = (q.x() + range - g.x0) / h;
  const double y_lo = (q.y() - range - g.y0) / h, y_hi = (q.y() + range - g.y0) / h;
  if (x_hi < 0 || y_hi < 0 || x_lo >= g.nx || y_lo >= g.ny) return;
  const int ix0 = x_lo < 0 ? 0 : static_cast<int>(x_lo), ix1 = x_hi >= g.nx ? g.nx - 1 : static_cast<int>(x_hi);
  const int iy0 = y_lo < 0 ? 0 : static_cast<int>(y_lo), iy1 = y_hi >= g.ny ? g.ny - 1 : static_cast<int>(y_hi);
  const double range2 = range * range;
  for (int iy = iy0; iy <= iy1; ++iy) {
    for (int ix = ix0; ix <= ix1; ++ix) {
      const int c = iy * g.nx + ix;
      for (int s = g.start[c]; s < g.start[c + 1]; ++s) {
        const double d2 = distance2(g, s, q);
        if (d2 > range2) continue;
        if constexpr (std::is_same_v<decltype(fn(0, 0.0)), bool>) {
          if (fn(g.items[s], d2)) break;
        } else {
          fn(g.items[s], d2);
        }
      }
    }
  }
}

}  // namespace swarm
