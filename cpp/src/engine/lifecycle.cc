// Agent entry and removal, and the event/statistics bookkeeping shared by interactions. Every count goes
// to the agent's team and to its entity group.
#include "swarm/engine.h"

namespace swarm {
namespace {

// Adds one to a statistic of the team and of the group of `row`.
void count(const Model& m, Data& d, int row, int TeamStats::*stat) {
  ++(d.stats[m.agent_team[row]].*stat);
  ++(d.group_stats[m.agent_group[row]].*stat);
}

// Sets every entry's final position: the mean over the rows i with owner[i] == k that entered, or over all
// of them where none did. Entries are few (teams, groups), so a pass over the rows per entry; nothing
// allocates.
void mean_positions(const Model& m, const Data& d, std::vector<TeamStats>& stats, const std::vector<int>& owner) {
  // Waves enter in entry order, every row due at a step together (begin_step), so the rows that entered
  // are those due no later than the last one that did.
  const int last_entered = d.next_entry ? m.enter_step[m.entry_order[d.next_entry - 1]] : 0;
  for (size_t k = 0; k < stats.size(); ++k) {
    Eigen::Vector3d entered = Eigen::Vector3d::Zero(), waiting = Eigen::Vector3d::Zero();
    int n_entered = 0, n_waiting = 0;
    for (int i = 0; i < m.n_agent; ++i) {
      if (owner[i] != static_cast<int>(k)) continue;
      if (m.enter_step[i] <= last_entered) {
        entered += d.pos.col(i);
        ++n_entered;
      } else {
        waiting += d.pos.col(i);
        ++n_waiting;
      }
    }
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();  // an entry without rows stays at the origin
    if (n_entered) sum = entered / n_entered;
    else if (n_waiting) sum = waiting / n_waiting;
    stats[k].final_x = sum.x();
    stats[k].final_y = sum.y();
    stats[k].final_z = sum.z();
  }
}

}  // namespace

void score_episode(const Model& m, Data& d) {
  mean_positions(m, d, d.stats, m.agent_team);
  mean_positions(m, d, d.group_stats, m.agent_group);
  m.metric->score(m, d);
}

void begin_step(const Model& m, Data& d) {
  d.events.clear();
  const int n = static_cast<int>(m.entry_order.size());
  while (d.next_entry < n && m.enter_step[m.entry_order[d.next_entry]] <= d.steps)
    d.alive[m.entry_order[d.next_entry++]] = 1;
}

void remove_agent(const Model& m, Data& d, int row) {
  if (!d.alive[row]) return;
  d.alive[row] = 0;
  count(m, d, row, &TeamStats::losses);
}

void record_ground_collision(const Model& m, Data& d, int row) {
  d.events.push_back({EventType::GroundCollision, d.time, row, -1, m.agent_team[row], false});
  count(m, d, row, &TeamStats::ground_collisions);
  remove_agent(m, d, row);
}

void record_midair_collision(const Model& m, Data& d, int a, int b) {
  d.events.push_back({EventType::MidairCollision, d.time, a, b, m.agent_team[a], false});
  count(m, d, a, &TeamStats::midair_collisions);
  count(m, d, b, &TeamStats::midair_collisions);
  remove_agent(m, d, a);
  remove_agent(m, d, b);
}

void record_base_hit(const Model& m, Data& d, int row, int base_team) {
  d.events.push_back({EventType::BaseHit, d.time, row, -1, base_team, false});
  count(m, d, row, &TeamStats::base_hits);
  remove_agent(m, d, row);
}

void record_shot(const Model& m, Data& d, int shooter, int target, bool hit, double damage) {
  const int team = m.agent_team[shooter];
  d.events.push_back({EventType::Shot, d.time, shooter, target, team, hit});
  count(m, d, shooter, &TeamStats::shots);
  if (!hit || !d.alive[target]) return;
  count(m, d, shooter, &TeamStats::hits);
  d.health[target] -= damage;
  if (d.health[target] > 0) return;
  d.events.push_back({EventType::Kill, d.time, shooter, target, team, true});
  count(m, d, shooter, &TeamStats::kills);
  remove_agent(m, d, target);
}

}  // namespace swarm
