// Whole episodes: one (run_episode), or a batch in lockstep (rollout), with optional recording.
#include "swarm/engine.h"

#include "engine/mlp.h"
#include "engine/observation.h"

namespace swarm {

void Recorder::capture(const Model& m, Data& d) {
  t.push_back(d.time);
  pos.insert(pos.end(), d.pos.data(), d.pos.data() + 3 * m.n_agent);
  vel.insert(vel.end(), d.vel.data(), d.vel.data() + 3 * m.n_agent);
  att.insert(att.end(), d.att.data(), d.att.data() + 3 * m.n_agent);
  alive.insert(alive.end(), d.alive.begin(), d.alive.end());
  events.insert(events.end(), d.events.begin(), d.events.end());
  stats_ = d.stats;  // assignment reuses the buffers after the first frame
  group_stats_ = d.group_stats;
  m.metric->score(m, d);
  for (const TeamStats& s : d.stats) score.push_back(s.score);
  d.stats.swap(stats_);
  d.group_stats.swap(group_stats_);
}

void run_episode(const Model& m, Data& d, uint64_t seed, Recorder* recorder) {
  reset(m, d, seed);
  if (recorder) recorder->capture(m, d);
  while (!d.done) {
    step(m, d);
    if (recorder) recorder->capture(m, d);
  }
  score_episode(m, d);
}

void rollout(const Model& m, Data* const* episodes, const uint64_t* seeds, int count, Recorder* const* recorders,
             std::vector<PolicyScratch>& scratch) {
  scratch.resize(m.policy_nets.size());
  for (size_t p = 0; p < m.policy_nets.size(); ++p) {
    const int needed = count * static_cast<int>(m.policy_nets[p].rows.size());
    if (scratch[p].columns < needed) size_policy_scratch(m.policy_nets[p], needed, scratch[p]);
  }
  auto recorder = [&](int e) { return recorders ? recorders[e] : nullptr; };
  for (int e = 0; e < count; ++e) {
    reset(m, *episodes[e], seeds[e]);
    if (Recorder* r = recorder(e)) r->capture(m, *episodes[e]);
  }
  // Episodes that end drop out of the batch; the rest keep stepping. `active` holds them in order, so
  // the network's columns come in the same episode order at every step.
  std::vector<Data*> active(episodes, episodes + count);
  std::vector<int> index(count);
  for (int e = 0; e < count; ++e) index[e] = e;
  while (!active.empty()) {
    const int n = static_cast<int>(active.size());
    for (Data* d : active) {
      begin_step(m, *d);
      sense_stage(m, *d);
    }
    batched_policy_stage(m, active.data(), n, scratch);
    int kept = 0;
    for (int a = 0; a < n; ++a) {
      step_advance(m, *active[a]);
      if (Recorder* r = recorder(index[a])) r->capture(m, *active[a]);
      if (active[a]->done) {
        score_episode(m, *active[a]);
      } else {
        active[kept] = active[a];
        index[kept++] = index[a];
      }
    }
    active.resize(kept);
    index.resize(kept);
  }
}

}  // namespace swarm
