// `simple_quadrotor_lqr`: the public code's LQR-style law for simple_quadrotor (docs/models.md):
// a_z = -k_z (z - z_d) - sqrt(2 k_z) w, yaw accel = -k_yaw wrap(yaw - yaw_d) - sqrt(2 k_yaw) yaw rate
// (critically damped), a_fwd = clamp(v_sp - |v_xy|, +-a_max). With a goal point the set speed is 0 within
// `stop_radius` of it and distance / `approach_time` beyond; otherwise it is the commanded speed.
#include <cmath>

#include "engine/math.h"
#include "swarm/data.h"
#include "swarm/registry.h"

namespace swarm {
namespace {

class SimpleQuadrotorLqr final : public Controller {
 public:
  explicit SimpleQuadrotorLqr(const Params& p)
      : k_z_(p.get("altitude_gain")),
        k_yaw_(p.get("yaw_gain")),
        max_accel_(p.get("max_acceleration")),
        stop_radius_(p.get("stop_radius")),
        approach_time_(p.get("approach_time")) {}

  void control(const Model&, Data& d, int begin, int end, double) const override {
    for (int i = begin; i < end; ++i) {
      if (!d.alive[i]) continue;
      const auto s = d.motion_state.col(i);  // simple_quadrotor layout
      double set_speed = d.cmd.speed[i];
      double desired_yaw = d.cmd.heading[i];
      if (d.cmd.has_target[i]) {
        const Eigen::Vector2d to_goal = d.cmd.target.col(i).head<2>() - d.pos.col(i).head<2>();
        const double distance = to_goal.norm();
        set_speed = distance < stop_radius_ ? 0.0 : distance / approach_time_;
        if (distance >= stop_radius_) desired_yaw = std::atan2(to_goal.y(), to_goal.x());
      }
      d.controls(0, i) = clamp(set_speed - std::fabs(s(3)), -max_accel_, max_accel_);
      d.controls(1, i) = -k_z_ * (s(2) - d.cmd.altitude[i]) - std::sqrt(2.0 * k_z_) * s(4);
      d.controls(2, i) = -k_yaw_ * wrap_angle(s(5) - desired_yaw) - std::sqrt(2.0 * k_yaw_) * s(6);
    }
  }

 private:
  double k_z_, k_yaw_, max_accel_, stop_radius_, approach_time_;
};

}  // namespace

PluginInfo simple_quadrotor_lqr_info() {
  return {PluginKind::Controller,
          "simple_quadrotor_lqr",
          "LQR-style altitude, yaw and speed law of the paper's public code, for simple_quadrotor.",
          {
              tunable(float_param("altitude_gain", 1.0, "1/s^2", 0.0, 1e3, "k_z"), 1.0),
              tunable(float_param("yaw_gain", 1.0, "1/s^2", 0.0, 1e3, "k_yaw"), 1.0),
              float_param("max_acceleration", 20.0, "m/s^2", 0.0, 1e4, "forward acceleration limit"),
              float_param("stop_radius", 10.0, "m", 0.0, 1e5, "set speed is 0 this close to the goal"),
              tunable(float_param("approach_time", 10.0, "s", 1e-3, 1e5, "set speed = distance / approach_time"), 10.0),
          },
          [](const Params& p) { return std::make_unique<SimpleQuadrotorLqr>(p); },
          {"simple_quadrotor"}};
}

}  // namespace swarm
