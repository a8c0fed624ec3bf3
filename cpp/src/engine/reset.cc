// reset(): a new episode from a seed. Each agent's stream is keyed by (group, index in group), so its
// spawn and noise do not depend on how many agents other groups have.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "swarm/engine.h"

namespace swarm {
namespace {

constexpr int kSpawnTries = 100;  // after this many re-draws the last draw is kept

// The rows spawned so far, bucketed into cubes of side >= the spacing being checked. A draw closer than
// the spacing to an earlier row has that row in one of the 27 cubes around its own, so a check compares
// a handful of rows instead of every earlier one (a full scan made spawning quadratic: 100,000 agents
// never finished). The grid only narrows which rows are compared; the comparison, the draws and so
// every spawn position are those of the full scan.
class SpawnGrid {
 public:
  // Indexes rows [0, rows). `extent` bounds every coordinate; the cube side is kept above a 2^-30th of it,
  // so cube indices fit an int and the rounding of position / side is far below the side's margin.
  SpawnGrid(const Data& d, int rows, double spacing, double extent)
      : side_(std::max(spacing, extent * 0x1p-30) * (1.0 + 1e-6)) {
    cells_.reserve(static_cast<size_t>(rows) + 1);
    for (int r = 0; r < rows; ++r) add(d, r);
  }

  void add(const Data& d, int row) { cells_[key(cube(d.pos(0, row)), cube(d.pos(1, row)), cube(d.pos(2, row)))].push_back(row); }

  bool too_close(const Data& d, int row, double spacing) const {
    const double limit = spacing * spacing;
    const int cx = cube(d.pos(0, row)), cy = cube(d.pos(1, row)), cz = cube(d.pos(2, row));
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(key(cx + dx, cy + dy, cz + dz));
          if (it == cells_.end()) continue;
          for (int j : it->second)
            if ((d.pos.col(j) - d.pos.col(row)).squaredNorm() < limit) return true;
        }
    return false;
  }

 private:
  int cube(double x) const { return static_cast<int>(std::floor(x / side_)); }
  // One hash key from the three cube indices. Two cubes with one key share a list: more rows to compare,
  // none lost.
  static uint64_t key(int x, int y, int z) {
    uint64_t h = static_cast<uint32_t>(x);
    h = h * 0x9E3779B97F4A7C15ULL ^ static_cast<uint32_t>(y);
    h = h * 0x9E3779B97F4A7C15ULL ^ static_cast<uint32_t>(z);
    return h;
  }

  double side_;
  std::unordered_map<uint64_t, std::vector<int>> cells_;
};

// Draws row's spawn pose; false when every draw was closer than the spacing (the last one is kept).
bool spawn(const Group& g, Data& d, int row, const SpawnGrid* grid) {
  Rng& rng = d.agent_rng[row];
  bool spaced = false;
  for (int attempt = 0; attempt < kSpawnTries && !spaced; ++attempt) {
    for (int k = 0; k < 3; ++k) d.pos(k, row) = rng.uniform(g.spawn_lo[k], g.spawn_hi[k]);
    spaced = !grid || !grid->too_close(d, row, g.min_spacing);  // no spacing: the first draw stands
  }
  d.att.col(row) << 0.0, 0.0, g.heading;
  d.vel.col(row) << g.speed * std::cos(g.heading), g.speed * std::sin(g.heading), 0.0;
  return spaced;
}

// The largest coordinate magnitude any spawn box allows.
double spawn_extent(const Model& m) {
  double extent = 1.0;
  for (const Group& g : m.groups) extent = std::max({extent, g.spawn_lo.cwiseAbs().maxCoeff(), g.spawn_hi.cwiseAbs().maxCoeff()});
  return extent;
}

}  // namespace

void reset(const Model& m, Data& d, uint64_t seed) {
  d.time = 0.0;
  d.steps = 0;
  d.done = false;
  d.grids_steps = d.grids_removals = -1;  // the grids index the last episode's agents
  for (double& seconds : d.stage_seconds) seconds = 0.0;
  d.events.clear();
  for (auto& s : d.stats) s = TeamStats{};
  for (auto& s : d.group_stats) s = TeamStats{};
  std::fill(d.spawn_crowded.begin(), d.spawn_crowded.end(), 0);
  d.next_entry = 0;
  d.motion_state.setZero();
  d.controller_state.setZero();
  d.autonomy_state.setZero();
  d.weapon_state.setZero();
  d.health.setConstant(1.0);  // the paper's one hit point (docs/weapons.md), unless a weapon plugin sets otherwise
  d.controls.setZero();
  const double extent = spawn_extent(m);
  for (size_t gi = 0; gi < m.groups.size(); ++gi) {
    const Group& g = m.groups[gi];
    // Each group checks its own spacing against every earlier row, so it gets a grid of its own.
    std::unique_ptr<SpawnGrid> grid;
    if (g.min_spacing > 0 && g.end > g.begin) grid = std::make_unique<SpawnGrid>(d, g.begin, g.min_spacing, extent);
    for (int i = g.begin; i < g.end; ++i) {
      d.agent_rng[i].seed(stream_key(seed, kAgentStream, gi, i - g.begin));
      d.alive[i] = m.enter_step[i] == 0;  // a later wave is drawn now and waits, not alive, for its step
      d.failed[i] = 0;
      if (!spawn(g, d, i, grid.get())) ++d.spawn_crowded[gi];
      if (grid) grid->add(d, i);
      g.motion->reset(m, d, i);
      const GroupPlugins& plugins = d.plugins[gi];
      plugins.controller->reset(m, d, i);
      plugins.autonomy->reset(m, d, i);
      if (plugins.weapon) plugins.weapon->reset(m, d, i);
    }
  }
  d.prev_pos = d.pos;
}

}  // namespace swarm
