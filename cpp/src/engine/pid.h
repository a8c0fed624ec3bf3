// A PID loop whose state lives in a caller-owned slice of Data (3 doubles), so controllers stay
// stateless. Derivative on the measurement (no kick on setpoint steps), integrator reset outside its
// band, and conditional integration (anti-windup) while the output is saturated.
#pragma once

#include <cmath>

#include "engine/math.h"

namespace swarm {

struct PidGains {
  double kp = 0, ki = 0, kd = 0;
  double band = 1e300;       // |error| above which the integrator is cleared
  double limit = 1e300;      // output saturation
  bool angle = false;        // wrap errors to [-pi, pi)
};

constexpr int kPidStateSize = 3;  // integral, previous measurement, has-previous flag

inline void pid_reset(double* s) { s[0] = s[1] = s[2] = 0.0; }

inline double pid_step(const PidGains& g, double* s, double setpoint, double measured, double dt) {
  double error = setpoint - measured;
  if (g.angle) error = wrap_angle(error);
  double derivative = 0.0;
  if (s[2] != 0.0) {
    double change = measured - s[1];
    if (g.angle) change = wrap_angle(change);
    derivative = -change / dt;
  }
  s[1] = measured;
  s[2] = 1.0;
  const double integral = std::fabs(error) > g.band ? 0.0 : s[0] + error * dt;
  const double raw = g.kp * error + g.ki * integral + g.kd * derivative;
  const double out = clamp(raw, -g.limit, g.limit);
  // Integrate only while unsaturated, or when the error would pull the output back inside.
  if (out == raw || (error > 0) != (raw > 0)) s[0] = integral;
  if (std::fabs(error) > g.band) s[0] = 0.0;
  return out;
}

}  // namespace swarm
