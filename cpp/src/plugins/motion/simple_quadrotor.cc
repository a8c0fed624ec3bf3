// `simple_quadrotor`: the kinematic quadcopter of the paper's public code (SCRIMMAGE SimpleQuadrotor).
// State [x, y, z, u (forward speed), w (climb rate), yaw, yaw rate]; controls [forward acceleration,
// vertical acceleration, yaw acceleration]. It moves along its yaw; speeds are clamped (docs/models.md).
#include <cmath>

#include "engine/math.h"
#include "plugins/motion/motion_common.h"
#include "swarm/data.h"
#include "swarm/registry.h"

namespace swarm {
namespace {

class SimpleQuadrotor final : public MotionModel {
 public:
  explicit SimpleQuadrotor(const Params& p)
      : max_horizontal_(p.get("max_horizontal_speed")),
        max_vertical_(p.get("max_vertical_speed")),
        max_accel_(p.get("max_acceleration")),
        radius_(p.get("radius")) {}

  int state_size() const override { return 7; }
  int control_size() const override { return 3; }
  double radius() const override { return radius_; }

  void reset(const Model&, Data& d, int row) const override {
    auto s = d.motion_state.col(row);
    s.head<3>() = d.pos.col(row);
    s(3) = clamp(d.vel.col(row).head<2>().norm(), 0.0, max_horizontal_);
    s(4) = 0.0;
    s(5) = d.att(2, row);
    s(6) = 0.0;
    publish(d, row);
  }

  void step(const Model&, Data& d, int begin, int end, double dt) const override {
    for (int i = begin; i < end; ++i) {
      if (!d.alive[i]) continue;
      const double a_fwd = clamp(d.controls(0, i), -max_accel_, max_accel_);
      const double a_up = clamp(d.controls(1, i), -max_accel_, max_accel_);
      const double yaw_accel = clamp(d.controls(2, i), -max_accel_, max_accel_);
      State x = d.motion_state.col(i).head<7>();
      auto f = [&](const State& s) {
        State ds;
        ds << s(3) * std::cos(s(5)), s(3) * std::sin(s(5)), s(4), a_fwd, a_up, s(6), yaw_accel;
        return ds;
      };
      x = rk4_step(x, dt, f);
      x(3) = clamp(x(3), -max_horizontal_, max_horizontal_);
      x(4) = clamp(x(4), -max_vertical_, max_vertical_);
      x(5) = wrap_angle(x(5));
      d.motion_state.col(i).head<7>() = x;
      publish(d, i);
    }
  }

 private:
  using State = Eigen::Matrix<double, 7, 1>;

  static void publish(Data& d, int i) {
    const auto s = d.motion_state.col(i);
    d.pos.col(i) = s.head<3>();
    d.att.col(i) << 0.0, 0.0, s(5);
    d.vel.col(i) << s(3) * std::cos(s(5)), s(3) * std::sin(s(5)), s(4);
  }

  double max_horizontal_, max_vertical_, max_accel_, radius_;
};

}  // namespace

PluginInfo simple_quadrotor_info() {
  return {PluginKind::Motion,
          "simple_quadrotor",
          "Kinematic quadcopter of the paper's public code: forward, vertical and yaw accelerations.",
          {
              float_param("max_horizontal_speed", 15.0, "m/s", 0.0, 1e3, "forward speed limit"),
              float_param("max_vertical_speed", 10.0, "m/s", 0.0, 1e3, "climb/descent rate limit"),
              float_param("max_acceleration", 20.0, "m/s^2", 0.0, 1e4, "limit on each control input"),
              float_param("radius", 0.5, "m", 0.01, 100.0, "collision sphere radius"),
          },
          [](const Params& p) { return std::make_unique<SimpleQuadrotor>(p); },
          {"simple_quadrotor_lqr"}};
}

}  // namespace swarm
