// Small numeric helpers shared by plugins.
#pragma once

#include <algorithm>
#include <cmath>

namespace swarm {

constexpr double kPi = 3.14159265358979323846;
constexpr double kGravity = 9.81;  // m/s^2, standard gravity (docs/models.md, Frames)

inline double deg2rad(double deg) { return deg * kPi / 180.0; }

// Wraps an angle to [-pi, pi); one already there is returned as is (the common case, and fmod is slow).
inline double wrap_angle(double a) {
  if (a >= -kPi && a < kPi) return a;
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;
}

inline double clamp(double x, double lo, double hi) { return std::min(std::max(x, lo), hi); }

}  // namespace swarm
