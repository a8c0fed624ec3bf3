// step(): the fixed stage order (docs/architecture.md), in two phases. Each stage is a loop over groups
// (one virtual call per group) or over interaction plugins; nothing here allocates.
#include <cmath>

#include "engine/cpu_clock.h"
#include "engine/mlp.h"
#include "engine/observation.h"
#include "engine/sensing.h"
#include "swarm/engine.h"

namespace swarm {
namespace {

// Stages call the episode's plugins (Data::plugins), which are the Model's unless a member tuned them.
void autonomy_stage(const Model& m, Data& d) {
  for (size_t k = 0; k < m.groups.size(); ++k) d.plugins[k].autonomy->decide(m, d, m.groups[k].begin, m.groups[k].end);
}

void safety_stage(const Model& m, Data& d) {
  for (size_t k = 0; k < m.groups.size(); ++k)
    // Each plugin filters the command the one before it left (the mission's order).
    for (const Safety* safety : d.plugins[k].safety) safety->filter(m, d, m.groups[k].begin, m.groups[k].end);
}

void weapon_stage(const Model& m, Data& d) {
  bool armed = false;
  for (const Group& g : m.groups) armed = armed || g.weapon;
  if (!armed) return;
  // Guns aim at where agents are after this step's motion, so the index built by the sense stage is
  // rebuilt here (O(n)); the next step's sense stage reuses it (refresh_grids).
  if (m.needs_sensing) refresh_grids(m, d);
  for (size_t k = 0; k < m.groups.size(); ++k)
    if (const Weapon* weapon = d.plugins[k].weapon) weapon->fire(m, d, m.groups[k].begin, m.groups[k].end);
}

void controller_stage(const Model& m, Data& d) {
  for (size_t k = 0; k < m.groups.size(); ++k)
    d.plugins[k].controller->control(m, d, m.groups[k].begin, m.groups[k].end, m.dt);
}

void motion_stage(const Model& m, Data& d) {
  d.prev_pos = d.pos;
  for (const Group& g : m.groups) g.motion->step(m, d, g.begin, g.end, m.dt);
}

// A diverged agent is removed and counted; the episode goes on. Its last finite position is kept so
// replays and scores stay finite, and its motion state is zeroed so that it does not fail the whole-array
// test below again.
void nonfinite_stage(const Model& m, Data& d) {
  // x * 0 is 0 for every finite x and NaN otherwise. Dead agents' values are finite too (see above), so
  // one vectorized sum over the whole arrays clears the usual step; only a non-zero sum looks per agent.
  auto zero_sum = [](const auto& values) { return (values.array() * 0.0).sum(); };
  if (zero_sum(d.pos) + zero_sum(d.vel) + zero_sum(d.att) + zero_sum(d.motion_state) == 0.0) return;
  for (int i = 0; i < m.n_agent; ++i) {
    if (!d.alive[i]) continue;
    const bool finite = zero_sum(d.pos.col(i)) + zero_sum(d.vel.col(i)) + zero_sum(d.att.col(i)) +
                            zero_sum(d.motion_state.col(i)) == 0.0;
    if (finite) continue;
    d.pos.col(i) = d.prev_pos.col(i);
    d.vel.col(i).setZero();
    d.att.col(i).setZero();
    d.motion_state.col(i).setZero();
    d.failed[i] = 1;
    ++d.stats[m.agent_team[i]].nonfinite;
    ++d.group_stats[m.agent_group[i]].nonfinite;
    remove_agent(m, d, i);
  }
}

void interaction_stage(const Model& m, Data& d) {
  for (const auto& interaction : m.interactions) interaction->apply(m, d);
}

bool end_stage(const Model& m, const Data& d) {
  if (d.steps >= m.max_steps) return true;
  for (const auto& condition : m.end_conditions)
    if (condition->done(m, d)) return true;
  return false;
}

// Runs one stage, adding the CPU time it took on this thread to data.stage_seconds when profiling (off:
// one branch).
template <typename Stage>
void timed(Data& d, StageId id, Stage&& stage) {
  if (!d.profile) {
    stage();
    return;
  }
  const double start = thread_cpu_seconds();
  stage();
  d.stage_seconds[id] += thread_cpu_seconds() - start;
}

}  // namespace

void step_observe(const Model& m, Data& d) {
  begin_step(m, d);
  // spatial index and observations, only for agents that observe
  timed(d, kStageSense, [&] { sense_stage(m, d); });
  // one matrix product per layer per shared network
  timed(d, kStagePolicy, [&] { policy_stage(m, d); });
}

void step_advance(const Model& m, Data& d) {
  timed(d, kStageAutonomy, [&] { autonomy_stage(m, d); });
  timed(d, kStageSafety, [&] { safety_stage(m, d); });
  timed(d, kStageControl, [&] { controller_stage(m, d); });
  timed(d, kStageMotion, [&] {
    motion_stage(m, d);
    nonfinite_stage(m, d);
  });
  d.time += m.dt;
  ++d.steps;
  timed(d, kStageInteractions, [&] {
    weapon_stage(m, d);
    interaction_stage(m, d);
  });
  d.done = end_stage(m, d);
}

void step(const Model& m, Data& d) {
  step_observe(m, d);
  step_advance(m, d);
}

}  // namespace swarm
