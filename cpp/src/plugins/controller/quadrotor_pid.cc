// `quadrotor_pid`: cascaded quadcopter controller for `quadrotor` (docs/models.md):
//   position -> desired velocity (P, speed-limited)  [with data.cmd.target; otherwise the velocity is
//     cmd.speed along cmd.heading and the altitude error sets the climb rate]
//   velocity -> desired acceleration (PID per ENU axis, derivative on the measurement)
//   acceleration + gravity (+ drag feedforward) -> thrust vector -> desired tilt and collective thrust
//     (the thrust vector's projection on the current rotor axis), tilt capped at max_tilt
//   attitude PD on the Euler errors with the gyro rates as derivative, scaled by the inertia
//   -> [T, L, M, N] -> rotor speeds by inverting the rotor model of `quadrotor` ("+" mixing).
// The physical parameters repeat the motion model's (same defaults); a mission that changes one there
// should change it here too, as for any model-based controller.
#include <cmath>
#include <utility>

#include "engine/fast_math.h"
#include "engine/math.h"
#include "engine/pid.h"
#include "plugins/motion/quadrotor.h"
#include "plugins/motion/rigid_body.h"
#include "swarm/data.h"
#include "swarm/registry.h"

namespace swarm {
namespace {

using namespace quadrotor;
using Vec3 = Eigen::Vector3d;

enum Loop { kVelX = 0, kVelY, kVelZ, kRoll, kPitch, kYaw, kLoops };

class QuadrotorPid final : public Controller {
 public:
  explicit QuadrotorPid(const Params& p)
      : vel_xy_(loop_gains(p, "vel_xy", p.get("max_accel"), false)),
        vel_z_(loop_gains(p, "vel_z", p.get("max_accel"), false)),
        att_(loop_gains(p, "att", 1e300, true)),
        yaw_(loop_gains(p, "yaw", 1e300, true)),
        pos_kp_(p.get("pos_kp")), alt_kp_(p.get("alt_kp")), max_speed_(p.get("max_speed")),
        max_climb_(p.get("max_climb")), tan_max_tilt_(std::tan(deg2rad(p.get("max_tilt_deg")))),
        max_yaw_accel_(p.get("max_yaw_accel")), brake_accel_(p.get("brake_accel")), yaw_radius_(p.get("yaw_radius")),
        frame_(p) {}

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
      const Vec3 pos = d.pos.col(i), vel = d.vel.col(i);  // ENU
      const double yaw = d.att(2, i);

      // Outer loop: desired velocity (ENU) and yaw.
      Vec3 v_des;
      double yaw_des = d.cmd.heading[i];
      const double speed_cap = d.cmd.speed[i] > 0 ? std::min(d.cmd.speed[i], max_speed_) : max_speed_;
      if (d.cmd.has_target[i]) {
        const Vec3 error = d.cmd.target.col(i) - pos;
        v_des = pos_kp_ * error;
        // Brake along sqrt(2 a d): a P law alone asks for more deceleration than the tilt limit gives
        // when it arrives at full speed, and overshoots.
        const double distance = error.norm(), brake_speed = std::sqrt(2.0 * brake_accel_ * distance);
        if (pos_kp_ * distance > brake_speed) v_des *= brake_speed / (pos_kp_ * distance);
        const double horizontal = error.head<2>().norm();
        // Face the goal while far from it; close in, hold the current yaw rather than chase atan2 noise.
        yaw_des = horizontal > yaw_radius_ ? atan2_kernel(error.y(), error.x()) : yaw;
      } else {
        v_des << d.cmd.speed[i] * std::cos(d.cmd.heading[i]), d.cmd.speed[i] * std::sin(d.cmd.heading[i]),
            alt_kp_ * (d.cmd.altitude[i] - pos.z());
      }
      const double v_xy = v_des.head<2>().norm();
      if (v_xy > speed_cap) v_des.head<2>() *= speed_cap / v_xy;
      v_des.z() = clamp(v_des.z(), -max_climb_, max_climb_);

      // Velocity loop -> desired force (ENU): m (a + g) plus the drag the model will apply (still air).
      const Vec3 accel(pid_step(vel_xy_, loop(kVelX), v_des.x(), vel.x(), dt),
                       pid_step(vel_xy_, loop(kVelY), v_des.y(), vel.y(), dt),
                       pid_step(vel_z_, loop(kVelZ), v_des.z(), vel.z(), dt));
      Vec3 force = frame_.mass * (accel + Vec3(0.0, 0.0, kGravity)) + 0.5 * frame_.c_d * vel.norm() * vel;
      force.z() = std::max(force.z(), 0.2 * frame_.mass * kGravity);  // never ask to fly inverted
      const double f_xy = force.head<2>().norm(), f_xy_max = force.z() * tan_max_tilt_;
      if (f_xy > f_xy_max) force.head<2>() *= f_xy_max / f_xy;

      // Thrust vector -> published roll (+ = left side down) and pitch (+ = nose up) in the yaw frame.
      const double cos_yaw = std::cos(yaw), sin_yaw = std::sin(yaw);
      const double f_fwd = cos_yaw * force.x() + sin_yaw * force.y();
      const double f_left = -sin_yaw * force.x() + cos_yaw * force.y();
      const double pitch_des = -atan2_kernel(f_fwd, force.z());
      const double roll_des = atan2_kernel(f_left, std::sqrt(f_fwd * f_fwd + force.z() * force.z()));
      const Vec3 euler_des = att_to_euler_ned(Vec3(roll_des, pitch_des, yaw_des));

      // Collective: the part of the desired force along the current rotor axis (-z_body, in NED).
      const auto x = d.motion_state.col(i);
      const Quat e = x.segment<4>(kQuat);
      const Eigen::Matrix3d rot = quat_to_dcm(e);
      const double thrust = std::max(0.0, ned_enu(force).dot(-rot.col(2)));

      // Attitude PD (NED Euler errors, gyro rates as derivative), as angular accelerations.
      const Vec3 euler = att_to_euler_ned(d.att.col(i));  // the published attitude, back in NED
      const Vec3 rate = x.segment<3>(kRate);
      const Vec3 ang_accel(pid_step_rate(att_, loop(kRoll), euler_des(0), euler(0), rate(0), dt),
                           pid_step_rate(att_, loop(kPitch), euler_des(1), euler(1), rate(1), dt),
                           clamp(pid_step_rate(yaw_, loop(kYaw), euler_des(2), euler(2), rate(2), dt),
                                 -max_yaw_accel_, max_yaw_accel_));
      const Vec3 torque = frame_.inertia.cwiseProduct(ang_accel) + rate.cross(frame_.inertia.cwiseProduct(rate));
      mix(d, i, thrust, torque);
    }
  }

 private:
  // Inverts T = c_T sum w^2, L = l c_T (w_l^2 - w_r^2), M = l c_T (w_f^2 - w_b^2),
  // N = c_Q (w_r^2 + w_l^2 - w_f^2 - w_b^2) for the squared rotor speeds, then clamps each rotor.
  void mix(Data& d, int i, double thrust, const Vec3& torque) const {
    const double t = thrust / (4.0 * frame_.c_t);
    const double l = torque.x() / (2.0 * frame_.arm * frame_.c_t);
    const double m = torque.y() / (2.0 * frame_.arm * frame_.c_t);
    const double n = frame_.c_q > 0 ? torque.z() / (4.0 * frame_.c_q) : 0.0;
    const double w2[kControlSize] = {t + m - n, t - l + n, t - m - n, t + l + n};  // front, right, back, left
    const double lo = frame_.min_rotor * frame_.min_rotor, hi = frame_.max_rotor * frame_.max_rotor;
    for (int k = 0; k < kControlSize; ++k) d.controls(k, i) = std::sqrt(clamp(w2[k], lo, hi));
  }

  PidGains vel_xy_, vel_z_, att_, yaw_;
  double pos_kp_, alt_kp_, max_speed_, max_climb_, tan_max_tilt_, max_yaw_accel_, brake_accel_, yaw_radius_;
  Airframe frame_;  // must equal the motion model's: the mixer inverts its rotor model
};

ParamTable quadrotor_pid_params() {
  ParamTable t = {
      tunable(float_param("pos_kp", 0.6, "1/s", 0.0, 1e3, "position error -> desired velocity"), 0.5),
      tunable(float_param("alt_kp", 1.0, "1/s", 0.0, 1e3, "altitude error -> climb rate (no target)"), 1.0),
      tunable(float_param("max_speed", 15.0, "m/s", 0.0, 1e3, "horizontal speed limit"), 10.0),
      float_param("max_climb", 5.0, "m/s", 0.0, 1e3, "vertical speed limit"),
      float_param("max_accel", 6.0, "m/s^2", 0.0, 1e3, "velocity loop output limit per axis"),
      float_param("max_tilt_deg", 35.0, "deg", 0.0, 80.0, "tilt limit of the thrust vector"),
      float_param("max_yaw_accel", 10.0, "rad/s^2", 0.0, 1e4, "yaw loop output limit"),
      float_param("brake_accel", 3.0, "m/s^2", 1e-3, 1e3, "approach speed <= sqrt(2 brake_accel distance)"),
      float_param("yaw_radius", 10.0, "m", 0.0, 1e6, "hold yaw within this horizontal distance of the target"),
  };
  add_loop_params(t, "vel_xy", 1.5, 0.3, 0.0, 5.0, false, "horizontal velocity error -> acceleration");
  add_loop_params(t, "vel_z", 3.0, 1.0, 0.0, 5.0, false, "vertical velocity error -> acceleration");
  add_loop_params(t, "att", 12.0, 0.0, 5.0, 180.0, true, "roll/pitch error -> angular acceleration");
  add_loop_params(t, "yaw", 4.0, 0.0, 3.0, 180.0, true, "yaw error -> angular acceleration");
  add_airframe_params(t, "; as the motion model's");
  // The loop gains are tunable; their scales are the defaults' magnitudes.
  const std::pair<const char*, double> loop_gain_scales[] = {
      {"vel_xy_kp", 1.5}, {"vel_xy_ki", 0.3}, {"vel_xy_kd", 0.1}, {"vel_z_kp", 3.0}, {"vel_z_ki", 1.0},
      {"vel_z_kd", 0.1},  {"att_kp", 12.0},   {"att_kd", 5.0},    {"yaw_kp", 4.0},   {"yaw_kd", 3.0}};
  for (const auto& [name, scale] : loop_gain_scales) mark_tunable(t, name, scale);
  return t;
}

}  // namespace

PluginInfo quadrotor_pid_info() {
  return {PluginKind::Controller,
          "quadrotor_pid",
          "Cascaded position/velocity/attitude PID with '+' rotor mixing, for quadrotor.",
          quadrotor_pid_params(),
          [](const Params& p) { return std::make_unique<QuadrotorPid>(p); },
          {"quadrotor"}};
}

}  // namespace swarm
