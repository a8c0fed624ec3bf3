// A small, portable random number generator: xoshiro256** (Blackman & Vigna, 2018) seeded through
// splitmix64. std::normal_distribution differs between standard libraries, so the engine draws its own
// normals: an episode must be the same bits on every platform.
#pragma once

#include <cmath>
#include <cstdint>

namespace swarm {

inline uint64_t splitmix64(uint64_t& x) {
  uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// A stream key mixes the episode seed with an identity (kind, group, index) so each agent and plugin
// gets its own stream: adding an agent to one group leaves every other stream untouched.
inline uint64_t stream_key(uint64_t seed, uint64_t kind, uint64_t a, uint64_t b) {
  uint64_t x = seed;
  uint64_t h = splitmix64(x);
  x = h ^ (kind * 0xd1342543de82ef95ULL);
  h = splitmix64(x);
  x = h ^ (a * 0x9e3779b97f4a7c15ULL);
  h = splitmix64(x);
  x = h ^ (b * 0xc2b2ae3d27d4eb4fULL);
  return splitmix64(x);
}

class Rng {
 public:
  Rng() { seed(0); }
  explicit Rng(uint64_t key) { seed(key); }

  void seed(uint64_t key) {
    for (auto& word : s_) word = splitmix64(key);
  }

  uint64_t next() {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  // Standard normal by Box-Muller; one draw per call keeps the stream position easy to reason about.
  double normal() {
    double u1, u2;
    normal_uniforms(u1, u2);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

  // The two uniforms one normal() consumes, in its order: u1 in (0, 1] (so its log is finite), then u2.
  // The motion models' packed actuator noise draws these, one pair for two controls (both normals of the
  // Box-Muller transform, on SIMD lanes: plugins/motion/lane_noise.h).
  void normal_uniforms(double& u1, double& u2) {
    u1 = 1.0 - uniform();
    u2 = uniform();
  }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
};

// Stream kinds, part of every stream key.
enum StreamKind : uint64_t { kAgentStream = 1, kPluginStream = 2, kPolicyInitStream = 3 };

}  // namespace swarm
