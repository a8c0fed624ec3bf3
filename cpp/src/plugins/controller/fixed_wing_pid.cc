// `fixed_wing_pid`: the cascaded autopilot of docs/models.md for fixed_wing_6dof, by successive loop closure
// (Beard & McLain ch. 6: lateral autopilot §6.3, longitudinal §6.4):
//   lateral:      course error (wrapped) -> desired roll (+-max_roll) -> aileron (roll PID, kd on the gyro
//                 rate p; the integrator takes out the aileron a steady turn needs, so the bank settles on
//                 the command); lateral acceleration -> rudder (PI: the turn coordinator centres the
//                 "ball", so the turn radius is V^2 / (g tan phi). Holding sideslip at zero instead
//                 leaves the rudder's own side force, C_Y_dr dr, pulling the turn 2-8 % tighter.)
//   longitudinal: altitude error -> desired pitch (+-max_pitch) -> elevator (pitch PID, kd on q, around a
//                 feedforward trim; the integrator finds the trim elevator at any airspeed, from -19 deg at
//                 16 m/s to -3 deg at 35 m/s for the default airframe); airspeed error -> throttle (PI
//                 around a trim).
// Beyond `altitude_zone` from the commanded altitude it switches to the book's climb/descend modes (§6.4,
// the altitude state machine): throttle at its limit and pitch holding airspeed, so the aircraft climbs
// or descends without stalling; this is also what flies a power-off glide (max_throttle = 0).
// Stall protection (ours): the desired pitch is held within max_alpha of the flight-path angle,
// gamma ~ theta - alpha from the air-data probe, so no command holds an angle of attack past max_alpha
// (the lift peak of fixed_wing_6dof is at 23.5 deg); the commanded airspeed has a floor, min_speed, just
// above the 1-g stall speed there (15.75 m/s).
// The course is the ground track (wind included), falling back to yaw below 1 m/s ground speed. Attitude
// comes from the published roll and pitch, air data from the motion model's air-data rows.
// Controls are written in the motion model's units: throttle [0, 1], surfaces in rad, Beard signs.
#include <cmath>
#include <utility>

#include "engine/fast_math.h"
#include "engine/math.h"
#include "engine/pid.h"
#include "plugins/motion/fixed_wing_6dof.h"
#include "swarm/data.h"
#include "swarm/registry.h"

namespace swarm {
namespace {

using namespace fixed_wing;

enum Loop { kHeading = 0, kRoll, kAltitude, kPitch, kSpeed, kSpeedPitch, kCoordination, kLoops };

class FixedWingPid final : public Controller {
 public:
  explicit FixedWingPid(const Params& p)
      : heading_(loop_gains(p, "heading", deg2rad(p.get("max_roll_deg")), true)),
        roll_(loop_gains(p, "roll", deg2rad(p.get("max_aileron_deg")), true)),
        altitude_(loop_gains(p, "altitude", deg2rad(p.get("max_pitch_deg")), false)),
        pitch_(loop_gains(p, "pitch", deg2rad(p.get("max_elevator_deg")), true)),
        speed_(loop_gains(p, "speed", 1.0, false)),
        speed_pitch_(loop_gains(p, "speed_pitch", deg2rad(p.get("max_pitch_deg")), false)),
        side_accel_(loop_gains(p, "side_accel", deg2rad(p.get("max_rudder_deg")), false)),
        zone_(p.get("altitude_zone")),
        throttle_trim_(p.get("throttle_trim")),
        elevator_trim_(deg2rad(p.get("elevator_trim_deg"))),
        min_throttle_(p.get("min_throttle")),
        max_throttle_(p.get("max_throttle")),
        min_speed_(p.get("min_speed")),
        max_speed_(p.get("max_speed")),
        max_elevator_(deg2rad(p.get("max_elevator_deg"))),
        max_alpha_(deg2rad(p.get("max_alpha_deg"))) {}

  int state_size() const override { return kLoops * kPidStateSize; }

  void reset(const Model&, Data& d, int row) const override {
    double* s = d.controller_state.col(row).data();
    for (int k = 0; k < kLoops; ++k) pid_reset(s + k * kPidStateSize);
  }

  void control(const Model&, Data& d, int begin, int end, double dt) const override {
    for (int i = begin; i < end; ++i) {
      if (!d.alive[i]) continue;
      double* s = d.controller_state.col(i).data();
      auto loop = [s](Loop k) { return s + k * kPidStateSize; };
      const auto x = d.motion_state.col(i);
      // NED roll and pitch from the published attitude (roll = -phi, pitch = theta; rigid_body.h).
      const double phi = -d.att(0, i), theta = d.att(1, i);
      const double p = x(kRate), q = x(kRate + 1), airspeed = x(kAirspeed);

      // Lateral: course (ENU, CCW) -> published roll (+ = left wing down) -> NED roll command -> aileron.
      const double ground_speed = d.vel.col(i).head<2>().norm();
      const double course = ground_speed > 1.0 ? atan2_kernel(d.vel(1, i), d.vel(0, i)) : d.att(2, i);
      const double roll_cmd = pid_step(heading_, loop(kHeading), d.cmd.heading[i], course, dt);
      // The roll loop holds the bank of the lift vector, mu, not the Euler roll: a level turn's radius is
      // V^2 / (g tan mu), and at 45 deg the two differ by 0.5 deg (1.7 % in radius). With no sideslip the
      // wind frame's y axis is the body's, so down-components give mu = atan2(sin phi cos theta,
      // sin alpha sin theta + cos alpha cos phi cos theta) (Beard & McLain §2.3-2.4 frames).
      const double alpha = x(kAlpha), sin_theta = std::sin(theta), cos_theta = std::cos(theta);
      const double bank = atan2_kernel(std::sin(phi) * cos_theta,
                                       std::sin(alpha) * sin_theta + std::cos(alpha) * std::cos(phi) * cos_theta);
      d.controls(kAileron, i) = pid_step_rate(roll_, loop(kRoll), -roll_cmd, bank, p, dt);
      // Side force to the left (a_y < 0: positive sideslip, or +rudder) takes -rudder: -rudder yaws the
      // nose right (C_n_dr < 0) and adds side force to the right (C_Y_dr < 0).
      d.controls(kRudder, i) = pid_step(side_accel_, loop(kCoordination), 0.0, -x(kSideAccel), dt);

      // Longitudinal, with the altitude state machine.
      const double speed_cmd = clamp(d.cmd.speed[i], min_speed_, max_speed_);
      const double altitude_error = d.cmd.altitude[i] - d.pos(2, i);
      double pitch_cmd, throttle;
      if (std::fabs(altitude_error) <= zone_) {
        // Bumpless entry (episode start, or back from climb/descend): the integrator starts at the
        // current angle of attack, the pitch that holds a level flight path, instead of at 0.
        double* alt = loop(kAltitude);
        if (alt[2] == 0.0 && altitude_.ki > 0.0) alt[0] = x(kAlpha) / altitude_.ki;
        pitch_cmd = pid_step(altitude_, loop(kAltitude), d.cmd.altitude[i], d.pos(2, i), dt);
        throttle = throttle_trim_ + pid_step(speed_, loop(kSpeed), speed_cmd, airspeed, dt);
        pid_reset(loop(kSpeedPitch));
      } else {
        // Too slow -> nose down: the pitch-for-airspeed loop's output is the negative of its PID.
        pitch_cmd = -pid_step(speed_pitch_, loop(kSpeedPitch), speed_cmd, airspeed, dt);
        throttle = altitude_error > 0 ? max_throttle_ : min_throttle_;
        pid_reset(loop(kAltitude));
        pid_reset(loop(kSpeed));
      }
      d.controls(kThrottle, i) = clamp(throttle, min_throttle_, max_throttle_);
      const double path = theta - x(kAlpha);  // flight-path angle, wings level
      pitch_cmd = clamp(pitch_cmd, path - max_alpha_, path + max_alpha_);
      // +elevator pitches the nose down (C_m_de < 0): the elevator is the trim minus the pitch PID.
      const double pitch_out = pid_step_rate(pitch_, loop(kPitch), pitch_cmd, theta, q, dt);
      d.controls(kElevator, i) = clamp(elevator_trim_ - pitch_out, -max_elevator_, max_elevator_);
    }
  }

 private:
  PidGains heading_, roll_, altitude_, pitch_, speed_, speed_pitch_, side_accel_;
  double zone_, throttle_trim_, elevator_trim_, min_throttle_, max_throttle_, min_speed_, max_speed_;
  double max_elevator_, max_alpha_;
};

ParamTable fixed_wing_pid_params() {
  ParamTable t;
  add_loop_params(t, "heading", 1.2, 0.02, 0.0, 10.0, true, "course error -> desired roll");
  add_loop_params(t, "roll", 0.4, 0.1, 0.03, 10.0, true, "roll error -> aileron (kd on p)");
  add_loop_params(t, "altitude", 0.04, 0.004, 0.0, 25.0, false, "altitude error -> desired pitch");
  add_loop_params(t, "pitch", 0.8, 0.8, 0.3, 180.0, true, "pitch error -> elevator (kd on q)");
  add_loop_params(t, "speed", 0.15, 0.05, 0.0, 5.0, false, "airspeed error -> throttle");
  add_loop_params(t, "speed_pitch", 0.08, 0.01, 0.0, 5.0, false, "climb/descend: airspeed error -> pitch");
  add_loop_params(t, "side_accel", 0.05, 0.05, 0.0, 1e3, false, "lateral acceleration (m/s^2) -> rudder");
  // The loop gains are tunable, so that a mission's `optimize` section can train the autopilot with the
  // network (the paper's "mixed parameterizations", Sec. V). A scale is the default's magnitude; a
  // derivative gain that is off by default gets a tenth of its loop's kp.
  const std::pair<const char*, double> loop_gain_scales[] = {
      {"heading_kp", 1.2},      {"heading_ki", 0.02},       {"heading_kd", 0.12},
      {"roll_kp", 0.4},         {"roll_ki", 0.1},           {"roll_kd", 0.03},
      {"altitude_kp", 0.04},    {"altitude_ki", 0.004},     {"altitude_kd", 0.004},
      {"pitch_kp", 0.8},        {"pitch_ki", 0.8},          {"pitch_kd", 0.3},
      {"speed_kp", 0.15},       {"speed_ki", 0.05},         {"speed_kd", 0.015},
      {"speed_pitch_kp", 0.08}, {"speed_pitch_ki", 0.01},   {"speed_pitch_kd", 0.008},
      {"side_accel_kp", 0.05},  {"side_accel_ki", 0.05},    {"side_accel_kd", 0.005}};
  for (const auto& [name, scale] : loop_gain_scales) mark_tunable(t, name, scale);
  t.push_back(float_param("max_roll_deg", 45.0, "deg", 0.0, 89.0, "desired roll limit"));
  t.push_back(float_param("max_pitch_deg", 25.0, "deg", 0.0, 89.0, "desired pitch limit"));
  t.push_back(float_param("max_alpha_deg", 23.0, "deg", 0.0, 89.0,
                          "stall limiter: desired pitch within this of the flight-path angle"));
  t.push_back(float_param("altitude_zone", 25.0, "m", 0.0, 1e6,
                          "altitude hold within this error; climb/descend modes beyond (Beard & McLain §6.4)"));
  t.push_back(float_param("throttle_trim", 0.37, "", 0.0, 1.0, "throttle feedforward in altitude hold"));
  t.push_back(float_param("elevator_trim_deg", -7.3, "deg", -90.0, 90.0, "elevator feedforward (the 25 m/s trim)"));
  t.push_back(float_param("min_throttle", 0.0, "", 0.0, 1.0, "throttle floor (descend mode)"));
  t.push_back(float_param("max_throttle", 1.0, "", 0.0, 1.0, "throttle ceiling (climb mode); 0 = power off"));
  t.push_back(float_param("min_speed", 16.0, "m/s", 0.0, 1e3, "commanded airspeed floor (above the 1-g stall speed)"));
  t.push_back(float_param("max_speed", 40.0, "m/s", 0.0, 1e3, "commanded airspeed ceiling"));
  t.push_back(float_param("max_aileron_deg", 30.0, "deg", 0.0, 90.0, "aileron output limit"));
  t.push_back(float_param("max_elevator_deg", 30.0, "deg", 0.0, 90.0, "elevator output limit"));
  t.push_back(float_param("max_rudder_deg", 15.0, "deg", 0.0, 90.0, "rudder output limit"));
  return t;
}

}  // namespace

PluginInfo fixed_wing_pid_info() {
  return {PluginKind::Controller,
          "fixed_wing_pid",
          "Cascaded PID autopilot (course/roll/aileron, altitude/pitch/elevator, airspeed/throttle, "
          "lateral acceleration/rudder) with climb/descend modes and an angle-of-attack limiter, for fixed_wing_6dof.",
          fixed_wing_pid_params(),
          [](const Params& p) { return std::make_unique<FixedWingPid>(p); },
          {"fixed_wing_6dof"}};
}

}  // namespace swarm
