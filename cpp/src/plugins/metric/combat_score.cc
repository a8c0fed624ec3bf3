// `combat_score`: the paper's score (Sec. IV-A), per team
//   J = w_kill * kills + w_base * enemy-base hits - w_dist * sum over surviving agents of the distance
//       to the nearest enemy base - w_collision * own collisions (the public code's term, off by default).
// The same sum over each entity group's own counts and survivors gives the group's share.
#include <vector>

#include "swarm/data.h"
#include "swarm/registry.h"

namespace swarm {
namespace {

class CombatScore final : public Metric {
 public:
  explicit CombatScore(const Params& p)
      : kill_(p.get("kill")), base_hit_(p.get("base_hit")), distance_(p.get("distance")), collision_(p.get("collision")) {}

  void score(const Model& m, Data& d) const override {
    score_rows(m, d, d.stats, m.agent_team);
    score_rows(m, d, d.group_stats, m.agent_group);
  }

 private:
  // Scores every entry of `stats` (teams or groups), each agent row counting for entry owner[row]. Called
  // at the episode's end only, so the per-entry distance sums may allocate.
  void score_rows(const Model& m, Data& d, std::vector<TeamStats>& stats, const std::vector<int>& owner) const {
    std::vector<double> distance_sum(stats.size(), 0.0);
    for (TeamStats& s : stats) s.survivors = 0;
    for (int i = 0; i < m.n_agent; ++i) {
      if (!d.alive[i]) continue;
      ++stats[owner[i]].survivors;
      if (const Team* base = m.nearest_enemy_base(m.agent_team[i], d.pos.col(i)))
        distance_sum[owner[i]] += (d.pos.col(i) - base->base).norm();
    }
    for (size_t k = 0; k < stats.size(); ++k) {
      TeamStats& s = stats[k];
      s.score = kill_ * s.kills + base_hit_ * s.base_hits - distance_ * distance_sum[k] -
                collision_ * (s.ground_collisions + s.midair_collisions);
    }
  }

  double kill_, base_hit_, distance_, collision_;
};

}  // namespace

PluginInfo combat_score_info() {
  return {PluginKind::Metric,
          "combat_score",
          "J = kill*kills + base_hit*base hits - distance*sum(survivor distance to enemy base) - collision*collisions.",
          {
              float_param("kill", 10.0, "points", -1e9, 1e9, "per enemy killed"),
              float_param("base_hit", 50.0, "points", -1e9, 1e9, "per enemy base hit"),
              float_param("distance", 1e-5, "points/m", -1e9, 1e9, "per metre of survivor distance to the enemy base"),
              float_param("collision", 0.0, "points", -1e9, 1e9, "per own ground or mid-air collision"),
          },
          [](const Params& p) { return std::make_unique<CombatScore>(p); },
          {}};
}

}  // namespace swarm
