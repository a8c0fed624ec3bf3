// Agent removal and the event/statistics bookkeeping shared by interactions.
#include "swarm/engine.h"

namespace swarm {

void remove_agent(const Model& m, Data& d, int row) {
  if (!d.alive[row]) return;
  d.alive[row] = 0;
  ++d.stats[m.agent_team[row]].losses;
}

void record_ground_collision(const Model& m, Data& d, int row) {
  d.events.push_back({EventType::GroundCollision, d.time, row, -1, m.agent_team[row], false});
  ++d.stats[m.agent_team[row]].ground_collisions;
  remove_agent(m, d, row);
}

void record_midair_collision(const Model& m, Data& d, int a, int b) {
  d.events.push_back({EventType::MidairCollision, d.time, a, b, m.agent_team[a], false});
  ++d.stats[m.agent_team[a]].midair_collisions;
  ++d.stats[m.agent_team[b]].midair_collisions;
  remove_agent(m, d, a);
  remove_agent(m, d, b);
}

void record_base_hit(const Model& m, Data& d, int row, int base_team) {
  d.events.push_back({EventType::BaseHit, d.time, row, -1, base_team, false});
  ++d.stats[m.agent_team[row]].base_hits;
  remove_agent(m, d, row);
}

void record_shot(const Model& m, Data& d, int shooter, int target, bool hit, double damage) {
  const int team = m.agent_team[shooter];
  d.events.push_back({EventType::Shot, d.time, shooter, target, team, hit});
  ++d.stats[team].shots;
  if (!hit || !d.alive[target]) return;
  ++d.stats[team].hits;
  d.health[target] -= damage;
  if (d.health[target] > 0) return;
  d.events.push_back({EventType::Kill, d.time, shooter, target, team, true});
  ++d.stats[team].kills;
  remove_agent(m, d, target);
}

}  // namespace swarm
