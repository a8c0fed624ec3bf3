// `simple_aircraft_pid`: the public code's loops (SCRIMMAGE SimpleAircraftControllerPID), in our ENU
// sign convention: the heading PID gives a desired roll, the altitude PID a desired pitch, and the rate
// commands are the attitude errors; the speed PID gives thrust. Gains from the paper's public code.
#include "engine/math.h"
#include "engine/pid.h"
#include "swarm/data.h"
#include "swarm/registry.h"

namespace swarm {
namespace {

class SimpleAircraftPid final : public Controller {
 public:
  explicit SimpleAircraftPid(const Params& p)
      : heading_(loop_gains(p, "heading", deg2rad(p.get("max_roll_deg")), true)),
        altitude_(loop_gains(p, "altitude", deg2rad(p.get("max_pitch_deg")), false)),
        speed_(loop_gains(p, "speed", p.get("max_thrust"), false)) {}

  int state_size() const override { return 3 * kPidStateSize; }

  void reset(const Model&, Data& d, int row) const override {
    double* s = d.controller_state.col(row).data();
    for (int k = 0; k < 3; ++k) pid_reset(s + k * kPidStateSize);
  }

  void control(const Model&, Data& d, int begin, int end, double dt) const override {
    for (int i = begin; i < end; ++i) {
      if (!d.alive[i]) continue;
      double* s = d.controller_state.col(i).data();
      const double roll = d.att(0, i), pitch = d.att(1, i), yaw = d.att(2, i);
      const double desired_roll = pid_step(heading_, s, d.cmd.heading[i], yaw, dt);
      const double desired_pitch = pid_step(altitude_, s + kPidStateSize, d.cmd.altitude[i], d.pos(2, i), dt);
      const double thrust = pid_step(speed_, s + 2 * kPidStateSize, d.cmd.speed[i], d.vel.col(i).norm(), dt);
      d.controls(0, i) = desired_roll - roll;
      d.controls(1, i) = desired_pitch - pitch;
      d.controls(2, i) = thrust;
    }
  }

 private:
  PidGains heading_, altitude_, speed_;
};

}  // namespace

PluginInfo simple_aircraft_pid_info() {
  return {PluginKind::Controller,
          "simple_aircraft_pid",
          "Heading/altitude/speed PID loops of the paper's public code, for simple_aircraft.",
          {
              tunable(float_param("heading_kp", 0.2, "", 0.0, 1e3, "heading error -> desired roll"), 0.2),
              tunable(float_param("heading_ki", 0.01, "", 0.0, 1e3, ""), 0.01),
              tunable(float_param("heading_kd", 0.001, "", 0.0, 1e3, ""), 0.001),
              float_param("heading_band_deg", 9.0, "deg", 0.0, 360.0, "integrator active within this error"),
              tunable(float_param("altitude_kp", 0.0025, "", 0.0, 1e3, "altitude error -> desired pitch"), 0.0025),
              tunable(float_param("altitude_ki", 0.0001, "", 0.0, 1e3, ""), 0.0001),
              tunable(float_param("altitude_kd", 0.0002, "", 0.0, 1e3, ""), 0.0002),
              float_param("altitude_band", 1.0, "m", 0.0, 1e6, "integrator active within this error"),
              tunable(float_param("speed_kp", 1.0, "", 0.0, 1e3, "speed error -> thrust"), 1.0),
              tunable(float_param("speed_ki", 0.1, "", 0.0, 1e3, ""), 0.1),
              tunable(float_param("speed_kd", 0.0, "", 0.0, 1e3, ""), 0.1),
              float_param("speed_band", 1.0, "m/s", 0.0, 1e6, "integrator active within this error"),
              float_param("max_roll_deg", 30.0, "deg", 0.0, 89.0, "desired roll limit"),
              float_param("max_pitch_deg", 30.0, "deg", 0.0, 89.0, "desired pitch limit"),
              float_param("max_thrust", 100.0, "N", 0.0, 1e6, "thrust output limit"),
          },
          [](const Params& p) { return std::make_unique<SimpleAircraftPid>(p); },
          {"simple_aircraft"}};
}

}  // namespace swarm
