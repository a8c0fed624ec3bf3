// `simple_aircraft`: the kinematic aircraft the paper's public code flew (SCRIMMAGE SimpleAircraft).
// State [x, y, z, roll, pitch, yaw, V] (z up); controls [roll-rate cmd u_roll, pitch-rate cmd u_pitch,
// thrust]. x' = V cos(pitch) cos(yaw), y' = V cos(pitch) sin(yaw), z' = V sin(pitch),
// roll' = u_roll / 2, pitch' = u_pitch / 2, yaw' = (V / L) tan(roll), V' = thrust / m  (the paper's public code).
#include <cmath>

#include "engine/math.h"
#include "plugins/motion/motion_common.h"
#include "swarm/data.h"
#include "swarm/registry.h"

namespace swarm {
namespace {

class SimpleAircraft final : public MotionModel {
 public:
  explicit SimpleAircraft(const Params& p)
      : turn_length_(p.get("turn_length")),
        rate_scale_(p.get("rate_scale")),
        mass_(p.get("mass")),
        max_roll_(deg2rad(p.get("max_roll_deg"))),
        max_pitch_(deg2rad(p.get("max_pitch_deg"))),
        min_speed_(p.get("min_speed")),
        max_speed_(p.get("max_speed")),
        max_thrust_(p.get("max_thrust")),
        radius_(p.get("radius")) {}

  int state_size() const override { return 7; }
  int control_size() const override { return 3; }
  double radius() const override { return radius_; }

  void reset(const Model&, Data& d, int row) const override {
    auto s = d.motion_state.col(row);
    s.head<3>() = d.pos.col(row);
    s(3) = 0.0;
    s(4) = 0.0;
    s(5) = d.att(2, row);
    s(6) = clamp(d.vel.col(row).norm(), min_speed_, max_speed_);
    publish(d, row);
  }

  void step(const Model&, Data& d, int begin, int end, double dt) const override {
    for (int i = begin; i < end; ++i) {
      if (!d.alive[i]) continue;
      const double u_roll = clamp(d.controls(0, i), -1.0, 1.0);
      const double u_pitch = clamp(d.controls(1, i), -1.0, 1.0);
      const double thrust = clamp(d.controls(2, i), -max_thrust_, max_thrust_);
      State x = d.motion_state.col(i).head<7>();
      auto f = [&](const State& s) { return derivative(s, u_roll, u_pitch, thrust); };
      x = rk4_step(x, dt, f);
      x(3) = clamp(x(3), -max_roll_, max_roll_);
      x(4) = clamp(x(4), -max_pitch_, max_pitch_);
      x(5) = wrap_angle(x(5));
      x(6) = clamp(x(6), min_speed_, max_speed_);
      d.motion_state.col(i).head<7>() = x;
      publish(d, i);
    }
  }

 private:
  using State = Eigen::Matrix<double, 7, 1>;

  State derivative(const State& s, double u_roll, double u_pitch, double thrust) const {
    const double v = s(6);
    State ds;
    ds << v * std::cos(s(4)) * std::cos(s(5)), v * std::cos(s(4)) * std::sin(s(5)), v * std::sin(s(4)),
        rate_scale_ * u_roll, rate_scale_ * u_pitch, v / turn_length_ * std::tan(s(3)), thrust / mass_;
    return ds;
  }

  static void publish(Data& d, int i) {
    const auto s = d.motion_state.col(i);
    const double v = s(6);
    d.pos.col(i) = s.head<3>();
    d.att.col(i) << s(3), s(4), s(5);
    d.vel.col(i) << v * std::cos(s(4)) * std::cos(s(5)), v * std::cos(s(4)) * std::sin(s(5)), v * std::sin(s(4));
  }

  double turn_length_, rate_scale_, mass_, max_roll_, max_pitch_, min_speed_, max_speed_, max_thrust_, radius_;
};

}  // namespace

PluginInfo simple_aircraft_info() {
  return {PluginKind::Motion,
          "simple_aircraft",
          "Kinematic aircraft of the paper's public code: roll/pitch rate and thrust inputs, coordinated turns.",
          {
              float_param("turn_length", 13.0, "m", 0.1, 1e4, "L in yaw' = (V/L) tan(roll)"),
              float_param("rate_scale", 0.5, "1/s", 0.0, 100.0, "attitude rate per unit rate command"),
              float_param("mass", 5.0, "kg", 1e-3, 1e6, "V' = thrust / mass"),
              float_param("max_roll_deg", 30.0, "deg", 0.0, 89.0, "roll limit"),
              float_param("max_pitch_deg", 30.0, "deg", 0.0, 89.0, "pitch limit"),
              float_param("min_speed", 15.0, "m/s", 0.0, 1e3, "speed floor"),
              float_param("max_speed", 40.0, "m/s", 0.0, 1e3, "speed ceiling"),
              float_param("max_thrust", 100.0, "N", 0.0, 1e6, "thrust command limit"),
              float_param("radius", 1.5, "m", 0.01, 100.0, "collision sphere radius"),
          },
          [](const Params& p) { return std::make_unique<SimpleAircraft>(p); },
          {"simple_aircraft_pid"}};
}

}  // namespace swarm
