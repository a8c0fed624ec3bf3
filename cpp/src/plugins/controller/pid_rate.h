// Helpers over engine/pid.h for the attitude loops of fixed_wing_pid and quadrotor_pid.
// pid_step differentiates the measurement between controller calls (0.1 s apart), which lags a loop whose
// bandwidth is a few rad/s; an autopilot's inner loops take the derivative from the rate gyro instead.
// pid_step_rate is pid_step with that measured rate as the derivative of the measurement; it keeps the
// same state layout (kPidStateSize doubles), integrator band and anti-windup rule.
#pragma once

#include <cmath>
#include <string>

#include "engine/math.h"
#include "engine/pid.h"
#include "swarm/params.h"

namespace swarm {

inline double pid_step_rate(const PidGains& g, double* s, double setpoint, double measured, double rate,
                            double dt) {
  double error = setpoint - measured;
  if (g.angle) error = wrap_angle(error);
  s[1] = measured;
  s[2] = 1.0;
  const double integral = std::fabs(error) > g.band ? 0.0 : s[0] + error * dt;
  const double raw = g.kp * error + g.ki * integral - g.kd * rate;
  const double out = clamp(raw, -g.limit, g.limit);
  if (out == raw || (error > 0) != (raw > 0)) s[0] = integral;
  if (std::fabs(error) > g.band) s[0] = 0.0;
  return out;
}

// Reads the gains of loop `name` from `name_kp`, `name_ki`, `name_kd` and `name_band` (`name_band_deg`
// for angle loops, converted to rad).
inline PidGains loop_gains(const Params& p, const std::string& name, double limit, bool angle) {
  PidGains g;
  g.kp = p.get(name + "_kp");
  g.ki = p.get(name + "_ki");
  g.kd = p.get(name + "_kd");
  g.band = angle ? deg2rad(p.get(name + "_band_deg")) : p.get(name + "_band");
  g.limit = limit;
  g.angle = angle;
  return g;
}

// The four table rows of one loop.
inline void add_loop_params(ParamTable& t, const std::string& name, double kp, double ki, double kd,
                            double band, bool angle, const std::string& doc) {
  t.push_back(float_param(name + "_kp", kp, "", 0.0, 1e4, doc));
  t.push_back(float_param(name + "_ki", ki, "", 0.0, 1e4, doc + ": integral gain"));
  t.push_back(float_param(name + "_kd", kd, "", 0.0, 1e4, doc + ": derivative gain (on the measurement)"));
  if (angle)
    t.push_back(float_param(name + "_band_deg", band, "deg", 0.0, 360.0, doc + ": integrator band"));
  else
    t.push_back(float_param(name + "_band", band, "", 0.0, 1e9, doc + ": integrator band"));
}

}  // namespace swarm
