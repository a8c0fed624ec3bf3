#include "swarm/engine.h"

namespace swarm {

void Recorder::reserve(const Model& m) {
  const size_t frames = static_cast<size_t>(m.max_steps) + 1;
  const size_t n = static_cast<size_t>(m.n_agent);
  t.reserve(frames);
  pos.reserve(frames * n * 3);
  vel.reserve(frames * n * 3);
  att.reserve(frames * n * 3);
  alive.reserve(frames * n);
}

void Recorder::capture(const Model& m, const Data& d) {
  t.push_back(d.time);
  pos.insert(pos.end(), d.pos.data(), d.pos.data() + 3 * m.n_agent);
  vel.insert(vel.end(), d.vel.data(), d.vel.data() + 3 * m.n_agent);
  att.insert(att.end(), d.att.data(), d.att.data() + 3 * m.n_agent);
  alive.insert(alive.end(), d.alive.begin(), d.alive.end());
  events.insert(events.end(), d.events.begin(), d.events.end());
}

void run_episode(const Model& m, Data& d, uint64_t seed, Recorder* recorder) {
  reset(m, d, seed);
  if (recorder) {
    recorder->reserve(m);
    recorder->capture(m, d);
  }
  while (!d.done) {
    step(m, d);
    if (recorder) recorder->capture(m, d);
  }
  m.metric->score(m, d);
}

}  // namespace swarm
