// A PID loop whose state lives in a caller-owned slice of Data (3 doubles), so controllers stay
// stateless. Derivative on the measurement (no kick on setpoint steps), integrator reset outside its
// band, and conditional integration (anti-windup) while the output is saturated.
//
// Two ways to get the measurement's derivative: pid_step differences the measurement between controller
// calls (0.1 s apart), fine for slow outer loops; pid_step_rate takes a measured rate (a rate gyro), which
// the attitude loops of fixed_wing_pid and quadrotor_pid need: differencing would lag a loop whose
// bandwidth is a few rad/s. Both share one law (pid_output) and one state layout.
#pragma once

#include <cmath>
#include <string>

#include "engine/math.h"
#include "swarm/params.h"

namespace swarm {

struct PidGains {
  double kp = 0, ki = 0, kd = 0;
  double band = 1e300;       // |error| above which the integrator is cleared
  double limit = 1e300;      // output saturation
  bool angle = false;        // wrap errors to [-pi, pi)
};

constexpr int kPidStateSize = 3;  // integral, previous measurement, has-previous flag

inline void pid_reset(double* s) { s[0] = s[1] = s[2] = 0.0; }

// The law both steps share: `error` is setpoint - measured (wrapped for angles), `measured_rate` the
// measurement's time derivative.
inline double pid_output(const PidGains& g, double* s, double error, double measured, double measured_rate,
                         double dt) {
  s[1] = measured;
  s[2] = 1.0;
  const double integral = std::fabs(error) > g.band ? 0.0 : s[0] + error * dt;
  const double raw = g.kp * error + g.ki * integral - g.kd * measured_rate;
  const double out = clamp(raw, -g.limit, g.limit);
  // Integrate only while unsaturated, or when the error would pull the output back inside.
  if (out == raw || (error > 0) != (raw > 0)) s[0] = integral;
  if (std::fabs(error) > g.band) s[0] = 0.0;
  return out;
}

inline double pid_error(const PidGains& g, double setpoint, double measured) {
  const double error = setpoint - measured;
  return g.angle ? wrap_angle(error) : error;
}

// Derivative by differencing the measurement since the previous call (none on the first call).
inline double pid_step(const PidGains& g, double* s, double setpoint, double measured, double dt) {
  double rate = 0.0;
  if (s[2] != 0.0) {
    double change = measured - s[1];
    if (g.angle) change = wrap_angle(change);
    rate = change / dt;
  }
  return pid_output(g, s, pid_error(g, setpoint, measured), measured, rate, dt);
}

// Derivative from a measured rate of the measurement.
inline double pid_step_rate(const PidGains& g, double* s, double setpoint, double measured, double rate,
                            double dt) {
  return pid_output(g, s, pid_error(g, setpoint, measured), measured, rate, dt);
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

// The four table rows of one loop, named as loop_gains reads them.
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
