// The spatial index of the sense stage: one uniform xy grid (cell list) per team over its live agents,
// rebuilt every step, answering "the k nearest agents of team t to point q" by growing a box of cells
// outward from q's cell until no unseen cell can hold anything nearer. At a fixed density a query
// visits a bounded number of cells, so sensing every agent costs O(n) per step, not O(n^2).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "swarm/data.h"

namespace swarm {

constexpr int kMaxNeighbours = 16;  // capacity of one query's result; observations use 5

// The best candidates so far, nearest first; ties are broken by the lower agent row so results do not
// depend on the grid layout.
struct Neighbours {
  int count = 0;
  int idx[kMaxNeighbours];
  double d2[kMaxNeighbours];  // squared distances, m^2
};

// Sizes one grid per team for the given members (agent rows); called once by make_data.
void init_grids(std::vector<TeamGrid>& grids, const std::vector<std::vector<int>>& team_rows);

// Rebuilds every team's grid from the live agents; allocates nothing.
void build_grids(std::vector<TeamGrid>& grids, const std::vector<std::vector<int>>& team_rows,
                 const Eigen::Matrix3Xd& pos, const std::vector<uint8_t>& alive);

// Merges the k nearest agents of `grid` to q (other than row `exclude`, within sqrt(range2)) into
// `best`. Calling it for several grids with the same `best` gives the k nearest over their union.
void query_grid(const TeamGrid& grid, const Eigen::Matrix3Xd& pos, const Eigen::Vector3d& q, int exclude,
                double range2, int k, Neighbours& best);

}  // namespace swarm
