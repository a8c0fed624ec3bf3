// `quadrotor`: the paper's "quadcopter, 12 states" with SCRIMMAGE's Multirotor rotor model (SPEC §2).
// NED world, FRD body, four rotors in "+" layout at arm length l:
//   rotor thrust T_i = c_T w_i^2 along -z_body, reaction torque -+c_Q w_i^2 about z_body;
//   p' = v;  m v' = m g e3 + R (0, 0, -sum T_i) - 1/2 c_D |v_r| v_r   (v_r = v - wind, air-relative);
//   e' = 1/2 Omega(w) e;  J w' = tau - w x J w  (Euler's equation, Beard & McLain §3.3 with Jxz = 0),
//   tau = (l (T_left - T_right), l (T_front - T_back), c_Q (w_right^2 + w_left^2 - w_front^2 - w_back^2)).
// Rotor speeds follow their commands at once (no motor lag), clamped to [min_rotor, max_rotor].
// RK4 over `substeps` per step with rotor speeds and wind held; the quaternion is renormalized after each.
#include <cmath>

#include "engine/disturbance.h"
#include "plugins/motion/motion_common.h"
#include "plugins/motion/quadrotor.h"
#include "plugins/motion/rigid_body.h"
#include "swarm/data.h"
#include "swarm/registry.h"

namespace swarm {
namespace {

using namespace quadrotor;
using State = Eigen::Matrix<double, kIntegrated, 1>;
using Vec3 = Eigen::Vector3d;

class Quadrotor final : public MotionModel {
 public:
  explicit Quadrotor(const Params& p)
      : frame_(p), substeps_(p.get_int("substeps")), radius_(p.get("radius")),
        disturbance_(p) {}

  int state_size() const override { return kStateSize; }
  int control_size() const override { return kControlSize; }
  double radius() const override { return radius_; }

  void reset(const Model&, Data& d, int row) const override {
    auto s = d.motion_state.col(row);
    s.segment<3>(kPos) = ned_enu(d.pos.col(row));
    s.segment<3>(kVel) = ned_enu(d.vel.col(row));
    const Vec3 euler = att_to_euler_ned(d.att.col(row));
    s.segment<4>(kQuat) = euler_to_quat(euler(0), euler(1), euler(2));
    s.segment<3>(kRate).setZero();
    double wind[3];
    disturbance_.reset_wind(d.agent_rng[row], wind);
    s.segment<3>(kWind) = Vec3(wind[0], wind[1], wind[2]);
    publish(d, row);
  }

  void step(const Model&, Data& d, int begin, int end, double dt) const override {
    const double h = dt / substeps_;
    for (int i = begin; i < end; ++i) {
      if (!d.alive[i]) continue;
      Rng& rng = d.agent_rng[i];
      Eigen::Vector4d thrust;  // per rotor, N
      for (int k = 0; k < kControlSize; ++k) {
        const double w = disturbance_.actuate(rng, d.controls(k, i), frame_.min_rotor, frame_.max_rotor);
        thrust(k) = frame_.c_t * w * w;
      }
      // Body forces and torques are constant over the step: the rotors are held.
      const double total = thrust.sum();
      const Vec3 torque(frame_.arm * (thrust(kLeft) - thrust(kRight)), frame_.arm * (thrust(kFront) - thrust(kBack)),
                        (frame_.c_q / frame_.c_t) * (thrust(kRight) + thrust(kLeft) - thrust(kFront) - thrust(kBack)));
      auto col = d.motion_state.col(i);
      const Vec3 wind = col.segment<3>(kWind);
      State x = col.head<kIntegrated>();
      auto f = [&](const State& s) { return derivative(s, total, torque, wind); };
      for (int k = 0; k < substeps_; ++k) {
        x = rk4_step(x, h, f);
        quat_normalize(x.segment<4>(kQuat));
      }
      col.head<kIntegrated>() = x;
      disturbance_.step_wind(rng, col.data() + kWind, dt);
      publish(d, i);
    }
  }

 private:
  State derivative(const State& s, double total_thrust, const Vec3& torque, const Vec3& wind_ned) const {
    const Vec3 v = s.segment<3>(kVel);
    const Quat e = s.segment<4>(kQuat);
    const Vec3 w = s.segment<3>(kRate);
    const Eigen::Matrix3d rot = quat_to_dcm(e);
    const Vec3 v_air = v - wind_ned;
    const Vec3 drag = -0.5 * frame_.c_d * v_air.norm() * v_air;
    State ds;
    ds.segment<3>(kPos) = v;
    ds.segment<3>(kVel) = Vec3(0.0, 0.0, kGravity) + (rot.col(2) * (-total_thrust) + drag) / frame_.mass;
    ds.segment<4>(kQuat) = quat_rate(e, w);
    ds.segment<3>(kRate) = (torque - w.cross(frame_.inertia.cwiseProduct(w))).cwiseQuotient(frame_.inertia);
    return ds;
  }

  static void publish(Data& d, int i) {
    const auto s = d.motion_state.col(i);
    d.pos.col(i) = ned_enu(s.segment<3>(kPos));
    d.vel.col(i) = ned_enu(s.segment<3>(kVel));
    d.att.col(i) = euler_ned_to_att(quat_to_euler(s.segment<4>(kQuat)));
  }

  Airframe frame_;
  int substeps_;
  double radius_;
  Disturbance disturbance_;
};

ParamTable quadrotor_params() {
  ParamTable t;
  add_airframe_params(t, "");
  t.push_back(int_param("substeps", 5, 1, 1000, "RK4 substeps per engine step"));
  t.push_back(float_param("radius", 0.5, "m", 0.01, 100.0, "collision sphere radius"));
  add_disturbance_params(t);
  return t;
}

}  // namespace

PluginInfo quadrotor_info() {
  return {PluginKind::Motion,
          "quadrotor",
          "Rigid-body quadcopter, '+' rotor layout, SCRIMMAGE Multirotor values; controls: four rotor "
          "speeds (front, right, back, left), rad/s.",
          quadrotor_params(),
          [](const Params& p) { return std::make_unique<Quadrotor>(p); },
          {"quadrotor_pid"}};
}

}  // namespace swarm
