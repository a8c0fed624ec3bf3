// The episode engine: reset per seed, then a fixed-order step that allocates nothing.
#pragma once

#include <cstdint>
#include <vector>

#include "swarm/data.h"
#include "swarm/model.h"

namespace swarm {

void reset(const Model& model, Data& data, uint64_t seed);

// The step in two phases, as MuJoCo's mj_step1 / mj_step2: step_observe runs sense (spatial index,
// observations) and the policy forward; step_advance runs autonomy -> safety -> controller -> motion ->
// non-finite check -> weapons -> interactions -> end conditions. Between the two, outside code may read
// data.obs and data.policy_out and write data.action (the `external` autonomy). step() is both.
void step_observe(const Model& model, Data& data);
void step_advance(const Model& model, Data& data);
void step(const Model& model, Data& data);

// Collects the trajectory and events of one episode for replays. Buffers grow only while recording, as
// the episode runs: reserving every frame of run.duration up front asked for memory an episode that
// ends early never uses, and failed at once (bad_alloc) for a long one. Python refuses a recording whose
// full length would pass its limit before the run (mission/limits.py, check_recording).
struct Recorder {
  std::vector<double> t;
  std::vector<double> pos, vel, att;  // (T x n x 3) flattened
  std::vector<uint8_t> alive;         // (T x n)
  std::vector<double> score;          // (T x n_team) the metric's score of each team had the episode ended there
  std::vector<Event> events;
  // Appends one frame. The running score is the metric applied to this state; the statistics the metric
  // writes are put back afterwards, so a recorded episode steps and ends exactly as an unrecorded one.
  void capture(const Model& model, Data& data);

 private:
  std::vector<TeamStats> stats_, group_stats_;  // the episode's statistics while the metric scores a frame
};

// The end-of-episode statistics, whatever the mission's metric: each team's and group's mean final
// position (TeamStats::final_x..z), then the metric's survivors and score. Every path that ends an
// episode calls it; called earlier, it reports the state as if the episode ended now.
void score_episode(const Model& model, Data& data);

// Resets, steps until an end condition holds, then scores. Records when `recorder` is not null.
void run_episode(const Model& model, Data& data, uint64_t seed, Recorder* recorder);

// B episodes in lockstep, reset from seeds[b] into *episodes[b]: at each step, every network runs one
// product per layer over the live agents of all episodes whose parameters for it share a weights_id
// (PolicyBuffers), with the fixed-order kernel, so each episode ends exactly as run_episode would end it.
// `recorders` may be null, or hold null entries. `scratch` (one per network) is sized by the first call.
void rollout(const Model& model, Data* const* episodes, const uint64_t* seeds, int count, Recorder* const* recorders,
             std::vector<PolicyScratch>& scratch);

// The start of every step: clears the step's events and lets in the agents of spawn waves due at this
// step (Model::entry_order), at the pose drawn for them at reset. O(1) on steps when none is due.
void begin_step(const Model& model, Data& data);

// Agent removal with the bookkeeping every interaction needs (events, team statistics).
void remove_agent(const Model& model, Data& data, int row);
void record_ground_collision(const Model& model, Data& data, int row);
void record_midair_collision(const Model& model, Data& data, int a, int b);
void record_base_hit(const Model& model, Data& data, int row, int base_team);
// A shot from `shooter` at `target`; on a hit the target loses `damage` hit points and, at zero, dies
// with the kill credited to the shooter's team.
void record_shot(const Model& model, Data& data, int shooter, int target, bool hit, double damage);

}  // namespace swarm
