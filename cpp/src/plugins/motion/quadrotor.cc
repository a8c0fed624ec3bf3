// `quadrotor`: the paper's "quadcopter, 12 states" with SCRIMMAGE's Multirotor rotor model (docs/models.md).
// NED world, FRD body, four rotors in "+" layout at arm length l:
//   rotor thrust T_i = c_T w_i^2 along -z_body, reaction torque -+c_Q w_i^2 about z_body;
//   p' = v;  m v' = m g e3 + R (0, 0, -sum T_i) - 1/2 c_D |v_r| v_r   (v_r = v - wind, air-relative);
//   e' = 1/2 Omega(w) e;  J w' = tau - w x J w  (Euler's equation, Beard & McLain §3.3 with Jxz = 0),
//   tau = (l (T_left - T_right), l (T_front - T_back), c_Q (w_right^2 + w_left^2 - w_front^2 - w_back^2)).
// Rotor speeds follow their commands at once (no motor lag), clamped to [min_rotor, max_rotor]: min_rotor
// is the motors' in-flight idle, not off (unlike SCRIMMAGE's Multirotor, where a command below it stops
// the rotor): an ESC keeps its motor spinning in flight, since a restart takes far longer than a step.
// Actuator noise defaults to 0.2% of the rotor range (1.7 rad/s), not the 2% of the other models: 2% shook the hover
// attitude by 8-10 deg RMS, 0.2% gives ~1 deg. A motor lag would not have filtered it: the noise is held
// for a 0.1 s step, so its power lies at the attitude loop's few rad/s, far below a motor's 1/tau
// (20-50 rad/s), where a lag passes it (docs/models.md).
// RK4 over `substeps` per step with rotor speeds and wind held; the quaternion is renormalized after each.
// Agents are integrated in packs of kLanes (lanes.h), the derivative written per component on lanes.
#include <cmath>

#include "engine/disturbance.h"
#include "plugins/motion/motion_common.h"
#include "plugins/motion/quadrotor.h"
#include "plugins/motion/lane_noise.h"
#include "plugins/motion/lanes.h"
#include "plugins/motion/rigid_body.h"
#include "plugins/motion/rigid_body_lanes.h"
#include "swarm/data.h"
#include "swarm/registry.h"

namespace swarm {
namespace {

using namespace quadrotor;
using PackState = LaneState<kIntegrated>;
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
    // Published through a pack of one, so the spawn pose reads exactly as a stepped one would.
    const auto one = pack_of_one(row);
    publish(d, one.data(), 1, load_pack<kIntegrated>(d, one.data(), 0));
  }

  // Integrates the live agents in packs of kLanes (lanes.h); rotor speeds and wind are held over the step.
  void step(const Model&, Data& d, int begin, int end, double dt) const override {
    const double h = dt / substeps_;
    for_each_pack(d, begin, end, [&](const int* rows, int n) {
      const double lo[kControlSize] = {frame_.min_rotor, frame_.min_rotor, frame_.min_rotor, frame_.min_rotor};
      const double hi[kControlSize] = {frame_.max_rotor, frame_.max_rotor, frame_.max_rotor, frame_.max_rotor};
      Lane rotor_thrust[kControlSize];  // rotor speeds, then thrust per rotor, N
      actuate_pack(disturbance_, d, rows, n, lo, hi, rotor_thrust);
      for (Lane& t : rotor_thrust) t = frame_.c_t * t.square();
      // Body forces and torques are constant over the step: the rotors are held.
      const Lane total = rotor_thrust[kFront] + rotor_thrust[kRight] + rotor_thrust[kBack] + rotor_thrust[kLeft];
      const LaneVec3 torque{frame_.arm * (rotor_thrust[kLeft] - rotor_thrust[kRight]),
                            frame_.arm * (rotor_thrust[kFront] - rotor_thrust[kBack]),
                            (frame_.c_q / frame_.c_t) * (rotor_thrust[kRight] + rotor_thrust[kLeft] -
                                                         rotor_thrust[kFront] - rotor_thrust[kBack])};
      const LaneVec3 wind = load_vec3(d, rows, kWind);
      PackState x = load_pack<kIntegrated>(d, rows, 0);
      auto f = [&](const PackState& s) { return derivative(s, total, torque, wind); };
      for (int k = 0; k < substeps_; ++k) {
        x = rk4_step(x, h, f);
        lane_quat_normalize(x, kQuat);
      }
      store_pack(d, rows, n, 0, x);
      step_wind_pack(disturbance_, d, rows, n, kWind, dt);
      publish(d, rows, n, x);
    });
  }

 private:
  PackState derivative(const PackState& s, const Lane& total_thrust, const LaneVec3& torque,
                       const LaneVec3& wind_ned) const {
    const Lane vx = s.col(kVel), vy = s.col(kVel + 1), vz = s.col(kVel + 2);
    const Lane p = s.col(kRate), q = s.col(kRate + 1), r = s.col(kRate + 2);
    const LaneDcm rot(s.col(kQuat), s.col(kQuat + 1), s.col(kQuat + 2), s.col(kQuat + 3));
    const Lane ax = vx - wind_ned.x, ay = vy - wind_ned.y, az = vz - wind_ned.z;  // air-relative
    const Lane drag_per_v = (-0.5 * frame_.c_d) * (ax * ax + ay * ay + az * az).sqrt();
    const double ix = frame_.inertia(0), iy = frame_.inertia(1), iz = frame_.inertia(2);
    const double inv_mass = 1.0 / frame_.mass;
    PackState ds;
    ds.col(kPos) = vx, ds.col(kPos + 1) = vy, ds.col(kPos + 2) = vz;
    // Thrust acts along -z_body, the third column of R.
    ds.col(kVel) = inv_mass * (rot.r02 * -total_thrust + drag_per_v * ax);
    ds.col(kVel + 1) = inv_mass * (rot.r12 * -total_thrust + drag_per_v * ay);
    ds.col(kVel + 2) = kGravity + inv_mass * (rot.r22 * -total_thrust + drag_per_v * az);
    lane_quat_rate(s, kQuat, p, q, r, ds);
    // J w' = tau - w x J w, J diagonal.
    ds.col(kRate) = (1.0 / ix) * (torque.x - (q * (iz * r) - r * (iy * q)));
    ds.col(kRate + 1) = (1.0 / iy) * (torque.y - (r * (ix * p) - p * (iz * r)));
    ds.col(kRate + 2) = (1.0 / iz) * (torque.z - (p * (iy * q) - q * (ix * p)));
    return ds;
  }

  static void publish(Data& d, const int* rows, int n, const PackState& x) {
    const LaneVec3 pos{x.col(kPos), x.col(kPos + 1), x.col(kPos + 2)};
    const LaneVec3 vel{x.col(kVel), x.col(kVel + 1), x.col(kVel + 2)};
    publish_pack(d, rows, n, pos, vel,
                 lane_quat_to_euler(x.col(kQuat), x.col(kQuat + 1), x.col(kQuat + 2), x.col(kQuat + 3)));
  }

  Airframe frame_;
  int substeps_;
  double radius_;
  Disturbance disturbance_;
};

ParamTable quadrotor_params() {
  ParamTable t;
  add_airframe_params(t, "");
  t.push_back(int_param("substeps", 2, 1, 1000, "RK4 substeps per engine step (docs/models.md)"));
  t.push_back(float_param("radius", 0.5, "m", 0.01, 100.0, "collision sphere radius"));
  add_disturbance_params(t, kActuatorNoise);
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
