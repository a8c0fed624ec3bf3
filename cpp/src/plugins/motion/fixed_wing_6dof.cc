// `fixed_wing_6dof`: the paper's "6DoF fixed-wing", the small-UAV rigid-body model of Beard & McLain,
// Small Unmanned Aircraft (2012), with its Aerosonde coefficients (first-edition table, App. E).
//  - Rigid body in NED/FRD (§3.3): p' = R v; v' = -w x v + F / m; e' = 1/2 Omega(w) e;
//    w' = J^-1 (M - w x J w), written with the Gamma constants of eq. 3.13 (J has the Jxz product).
//  - Forces and moments (§4.2, eqs. 4.18-4.20): lift and drag in the stability frame rotated into the body
//    by alpha; side force and the three moments from the linear coefficients with nondimensional rates
//    p b / 2Va, q c / 2Va, r b / 2Va; gravity.
//  - Lift (§4.2.2, eq. 4.9): C_L blends from C_L0 + C_La alpha to the flat plate 2 sign(a) sin^2(a) cos(a)
//    through sigma(a) = (1 + e^-M(a-a0) + e^M(a+a0)) / ((1 + e^-M(a-a0))(1 + e^M(a+a0))) (eq. 4.10).
//  - Drag, attached flow: the book's eq. 4.11, C_D = C_Dp + (C_L0 + C_La alpha)^2 / (pi e AR). Past the
//    stall (our extension, not the book's): the same sigma blends it to the flat plate C_Dp + 2 sin^2(a).
//  - Pitch moment past the stall (our extension): the same sigma blends C_m0 + C_ma alpha to
//    C_m0 - x_stall C_N, the flat plate's normal force C_N = 2 sign(a) sin^2(a) acting x_stall chords
//    behind the centre of gravity. Linear at every alpha, full up elevator would trim a stable deep stall
//    at alpha ~ 36 deg; with the break it cannot hold alpha past alpha_0 (docs/models.md).
//  - Thrust along body x, power-limited (our model, instead of the book's eq. 4.17 propeller, whose
//    Aerosonde k_motor gives ~740 N at full throttle): T = throttle * min(T_max, eta P / Va), a fixed
//    shaft power P turned into thrust power at propeller efficiency eta, capped at the static thrust T_max.
// RK4 substeps with controls and wind held, the quaternion renormalized after each. Their number follows
// the airspeed: the rate-damping modes stiffen linearly with it, and each agent takes just enough
// substeps to keep h |lambda| <= max_h_lambda (2 at cruise, 5 at 100 m/s; docs/models.md).
// Agents are integrated in packs of kLanes (lanes.h), the derivative written per component on lanes.
#include <algorithm>
#include <cmath>

#include "engine/disturbance.h"
#include "plugins/motion/fixed_wing_6dof.h"
#include "plugins/motion/motion_common.h"
#include "plugins/motion/lane_noise.h"
#include "plugins/motion/lanes.h"
#include "plugins/motion/rigid_body.h"
#include "plugins/motion/rigid_body_lanes.h"
#include "swarm/data.h"
#include "swarm/registry.h"

namespace swarm {
namespace {

using namespace fixed_wing;
using PackState = LaneState<kIntegrated>;

constexpr int kMaxSubsteps = 1000;
using Vec3 = Eigen::Vector3d;

// One aerodynamic coefficient table: the constant, alpha/beta and rate derivatives, and the surfaces.
struct Coefficients {
  double CL0, CL_alpha, CL_q, CL_de, CD_p, CD_q, CD_de, oswald;
  double CY0, CY_beta, CY_p, CY_r, CY_da, CY_dr;
  double Cl0, Cl_beta, Cl_p, Cl_r, Cl_da, Cl_dr;
  double Cm0, Cm_alpha, Cm_q, Cm_de, Cm_stall_arm;
  double Cn0, Cn_beta, Cn_p, Cn_r, Cn_da, Cn_dr;
  double stall_alpha, stall_sharpness;
};

// Air data (Beard & McLain §2.4) on lanes: the air-relative body velocity (u, v, w) = v_body - R^T wind,
// airspeed Va, alpha = atan2(w, u) and beta = asin(v / Va), computed as atan2(v, sqrt(u^2 + w^2)) (the
// same angle without a division or a clamp). Below 1e-6 m/s the angles are undefined and reported as 0.
struct LaneAir {
  LaneAir(const Lane& vel_u, const Lane& vel_v, const Lane& vel_w, const LaneDcm& rot, const LaneVec3& wind_ned) {
    const LaneVec3 wind_body = rot.to_body(wind_ned.x, wind_ned.y, wind_ned.z);
    u = vel_u - wind_body.x, v = vel_v - wind_body.y, w = vel_w - wind_body.z;
    uw = (u * u + w * w).sqrt();
    airspeed = (u * u + v * v + w * w).sqrt();
    alpha = where_above(airspeed, 1e-6, lane_atan2(w, u), Lane::Zero());
    beta = where_above(airspeed, 1e-6, lane_atan2(v, uw), Lane::Zero());
  }
  Lane u, v, w, uw, airspeed, alpha, beta;
};

class FixedWing6dof final : public MotionModel {
 public:
  explicit FixedWing6dof(const Params& p)
      : mass_(p.get("mass")), jx_(p.get("Jx")), jy_(p.get("Jy")), jz_(p.get("Jz")), jxz_(p.get("Jxz")),
        area_(p.get("S")), span_(p.get("b")), chord_(p.get("c")), rho_(p.get("rho")),
        max_thrust_(p.get("max_thrust")), thrust_power_(p.get("prop_efficiency") * p.get("engine_power")),
        max_aileron_(deg2rad(p.get("max_aileron_deg"))),
        max_elevator_(deg2rad(p.get("max_elevator_deg"))), max_rudder_(deg2rad(p.get("max_rudder_deg"))),
        min_substeps_(p.get_int("substeps")), max_h_lambda_(p.get("max_h_lambda")), radius_(p.get("radius")),
        spawn_trim_(p.get_bool("spawn_trim")),
        disturbance_(p) {
    c_ = {p.get("CL0"), p.get("CL_alpha"), p.get("CL_q"), p.get("CL_de"), p.get("CD_p"), p.get("CD_q"), p.get("CD_de"), p.get("oswald"), p.get("CY0"), p.get("CY_beta"), p.get("CY_p"),
          p.get("CY_r"), p.get("CY_da"), p.get("CY_dr"), p.get("Cl0"), p.get("Cl_beta"), p.get("Cl_p"),
          p.get("Cl_r"), p.get("Cl_da"), p.get("Cl_dr"), p.get("Cm0"), p.get("Cm_alpha"), p.get("Cm_q"),
          p.get("Cm_de"), p.get("Cm_stall_arm"), p.get("Cn0"), p.get("Cn_beta"), p.get("Cn_p"), p.get("Cn_r"), p.get("Cn_da"),
          p.get("Cn_dr"), deg2rad(p.get("stall_alpha_deg")), p.get("stall_sharpness")};
    // Gamma constants of Beard & McLain eq. 3.13: the inverse of J with its xz product of inertia.
    const double g = jx_ * jz_ - jxz_ * jxz_;
    g1_ = jxz_ * (jx_ - jy_ + jz_) / g;
    g2_ = (jz_ * (jz_ - jy_) + jxz_ * jxz_) / g;
    g3_ = jz_ / g;
    g4_ = jxz_ / g;
    g5_ = (jz_ - jx_) / jy_;
    g6_ = jxz_ / jy_;
    g7_ = ((jx_ - jy_) * jx_ + jxz_ * jxz_) / g;
    g8_ = jx_ / g;
    // The fastest modes are the rate dampings; their eigenvalues grow linearly with airspeed (Beard &
    // McLain §5.4, e.g. roll: a_phi1 = -1/4 rho Va S b^2 C_p_p with C_p_p = Gamma3 C_l_p + Gamma4 C_n_p):
    // stiffness_ is the largest |lambda| / Va of roll, pitch and yaw, 0.45 s^-1 per m/s for the Aerosonde.
    const double roll = std::fabs(g3_ * c_.Cl_p + g4_ * c_.Cn_p) * span_ * span_;
    const double pitch = std::fabs(c_.Cm_q / jy_) * chord_ * chord_;
    const double yaw = std::fabs(g4_ * c_.Cl_r + g8_ * c_.Cn_r) * span_ * span_;
    stiffness_ = 0.25 * rho_ * area_ * std::max({roll, pitch, yaw});
    inv_mass_ = 1.0 / mass_;
    inv_jy_ = 1.0 / jy_;
    induced_ = 1.0 / (kPi * c_.oswald * span_ * span_ / area_);  // 1 / (pi e AR), AR = b^2 / S
  }

  int state_size() const override { return kStateSize; }
  int control_size() const override { return kControlSize; }
  double radius() const override { return radius_; }

  // Spawn pose -> state. With spawn_trim the aircraft starts at the wings-level angle of attack whose
  // lift carries its weight at the spawn speed (linear lift, elevator at its moment trim), so an
  // episode does not open with a sink while the controller catches up.
  void reset(const Model&, Data& d, int row) const override {
    auto s = d.motion_state.col(row);
    const Vec3 v_ned = ned_enu(d.vel.col(row));
    const double speed = v_ned.norm();
    const double psi = wrap_angle(0.5 * kPi - d.att(2, row));
    const double alpha = spawn_trim_ ? trim_alpha(speed) : 0.0;
    s.segment<3>(kPos) = ned_enu(d.pos.col(row));
    s.segment<3>(kVel) = Vec3(speed * std::cos(alpha), 0.0, speed * std::sin(alpha));
    s.segment<4>(kQuat) = euler_to_quat(-d.att(0, row), d.att(1, row) + alpha, psi);
    s.segment<3>(kRate).setZero();
    double wind[3];
    disturbance_.reset_wind(d.agent_rng[row], wind);
    s.segment<3>(kWind) = Vec3(wind[0], wind[1], wind[2]);
    // Published through a pack of one, so the spawn pose reads exactly as a stepped one would.
    const auto one = pack_of_one(row);
    publish(d, one.data(), 1, load_pack<kIntegrated>(d, one.data(), 0), Lane::Zero(), Lane::Zero());
  }

  // Integrates the live agents in packs of kLanes (lanes.h); controls and wind are held over the step.
  void step(const Model&, Data& d, int begin, int end, double dt) const override {
    for_each_pack(d, begin, end, [&](const int* rows, int n) {
      const double lo[kControlSize] = {0.0, -max_aileron_, -max_elevator_, -max_rudder_};
      const double hi[kControlSize] = {1.0, max_aileron_, max_elevator_, max_rudder_};
      Lane applied[kControlSize];
      actuate_pack(disturbance_, d, rows, n, lo, hi, applied);
      const LaneControls u{applied[kThrottle], applied[kAileron], applied[kElevator], applied[kRudder]};
      const LaneVec3 wind = load_vec3(d, rows, kWind);
      // Each lane's own substep count and step h; a lane that has taken its count keeps its state while
      // the pack's others go on, so an agent's result does not depend on its pack-mates.
      const Lane count = substeps_for(load_pack<1>(d, rows, kAirspeed).col(0), dt);
      const Lane h = dt / count;
      PackState x = load_pack<kIntegrated>(d, rows, 0);
      auto f = [&](const PackState& s) { return derivative(s, u, wind); };
      const int most = static_cast<int>(count.maxCoeff()), fewest = static_cast<int>(count.minCoeff());
      for (int k = 0; k < most; ++k) {
        PackState next = rk4_lanes(x, h, f);
        lane_quat_normalize(next, kQuat);
        if (k < fewest) {
          x = next;
        } else {
          for (int c = 0; c < kIntegrated; ++c) x.col(c) = where_above(count, k, next.col(c), x.col(c));
        }
      }
      store_pack(d, rows, n, 0, x);
      step_wind_pack(disturbance_, d, rows, n, kWind, dt);
      publish(d, rows, n, x, u.aileron, u.rudder);
    });
  }

 private:
  // RK4 substeps for a step of dt at each lane's airspeed: at least `substeps`, and enough that h |lambda|
  // stays within max_h_lambda for the fastest mode, whose rate grows with airspeed (see the constructor).
  Lane substeps_for(const Lane& airspeed, double dt) const {
    const Lane fewest = Lane::Constant(min_substeps_);
    if (max_h_lambda_ <= 0.0) return fewest;
    const Lane needed = (dt * stiffness_ / max_h_lambda_ * airspeed).ceil();
    return where_above(needed, min_substeps_, needed, fewest).min(double{kMaxSubsteps});  // NaN: the fewest
  }

  struct LaneControls {
    Lane throttle, aileron, elevator, rudder;
  };

  // The state derivative of every lane, term by term as in the header comment.
  PackState derivative(const PackState& s, const LaneControls& u, const LaneVec3& wind_ned) const {
    const Lane uu = s.col(kVel), vv = s.col(kVel + 1), ww = s.col(kVel + 2);
    const Lane p = s.col(kRate), q = s.col(kRate + 1), r = s.col(kRate + 2);
    const LaneDcm rot(s.col(kQuat), s.col(kQuat + 1), s.col(kQuat + 2), s.col(kQuat + 3));

    const LaneAir air(uu, vv, ww, rot, wind_ned);
    const Lane &va = air.airspeed, &alpha = air.alpha, &beta = air.beta;
    const Lane qbar_s = (0.5 * rho_ * area_) * va * va;
    // 1 / Va and 1 / sqrt(u^2 + w^2) from one division (a vector division is among the slowest
    // instructions, and this function runs 8 times per agent and step), each guarded against zero.
    const Lane va_safe = where_above(va, 1e-3, va, Lane::Ones());
    const Lane uw_safe = where_above(air.uw, 1e-9, air.uw, Lane::Ones());
    const Lane inv_product = (va_safe * uw_safe).inverse();
    const Lane inv_va = uw_safe * inv_product;  // 1 at (near) zero airspeed, where it only caps the thrust
    // Nondimensional rates p b / 2Va etc.; at (near) zero airspeed the dynamic pressure is zero anyway.
    const Lane inv_2va = where_above(va, 1e-3, 0.5 * inv_va, Lane::Zero());
    const Lane pn = p * span_ * inv_2va, qn = q * chord_ * inv_2va, rn = r * span_ * inv_2va;
    // sin and cos of alpha straight from the air velocity's xz components.
    const Lane inv_uw = where_above(air.uw, 1e-9, va_safe * inv_product, Lane::Zero());
    const Lane ca = where_above(air.uw, 1e-9, air.u * inv_uw, Lane::Ones()), sa = air.w * inv_uw;

    // Lift, drag and pitch-moment coefficients with the stall blend (header). The exp arguments are
    // capped: beyond ~700 they overflow, and the blend is already 0 or 1 there.
    const double m = c_.stall_sharpness, a0 = c_.stall_alpha;
    const Lane e1 = (-m * (alpha - a0)).max(-600.0).min(600.0).exp();
    const Lane e2 = (m * (alpha + a0)).max(-600.0).min(600.0).exp();
    const Lane sigma = (1.0 + e1 + e2) / ((1.0 + e1) * (1.0 + e2));
    const Lane cl_linear = c_.CL0 + c_.CL_alpha * alpha;
    const Lane plate_normal = 2.0 * sa * sa.abs();  // 2 sign(alpha) sin^2(alpha); sa has alpha's sign
    const Lane cl = (1.0 - sigma) * cl_linear + sigma * (plate_normal * ca);
    const Lane cd_attached = c_.CD_p + cl_linear * cl_linear * induced_;
    const Lane cd_plate = c_.CD_p + 2.0 * sa * sa;
    const Lane cd = (1.0 - sigma) * cd_attached + sigma * cd_plate;
    const Lane cm = c_.Cm0 + (1.0 - sigma) * (c_.Cm_alpha * alpha) - sigma * (c_.Cm_stall_arm * plate_normal);

    const Lane lift = qbar_s * (cl + c_.CL_q * qn + c_.CL_de * u.elevator);
    const Lane drag = qbar_s * (cd + c_.CD_q * qn + c_.CD_de * u.elevator);
    const Lane thrust = u.throttle * (thrust_power_ * inv_va).min(max_thrust_);
    // Gravity in the body frame is R^T (0, 0, m g): the third row of R.
    const double weight = mass_ * kGravity;
    const Lane fx = -ca * drag + sa * lift + thrust + weight * rot.r20;
    const Lane fy = qbar_s * (c_.CY0 + c_.CY_beta * beta + c_.CY_p * pn + c_.CY_r * rn + c_.CY_da * u.aileron +
                              c_.CY_dr * u.rudder) +
                    weight * rot.r21;
    const Lane fz = -sa * drag - ca * lift + weight * rot.r22;

    const Lane ell = (qbar_s * span_) * (c_.Cl0 + c_.Cl_beta * beta + c_.Cl_p * pn + c_.Cl_r * rn +
                                         c_.Cl_da * u.aileron + c_.Cl_dr * u.rudder);
    const Lane em = (qbar_s * chord_) * (cm + c_.Cm_q * qn + c_.Cm_de * u.elevator);
    const Lane en = (qbar_s * span_) * (c_.Cn0 + c_.Cn_beta * beta + c_.Cn_p * pn + c_.Cn_r * rn +
                                        c_.Cn_da * u.aileron + c_.Cn_dr * u.rudder);

    PackState ds;
    const LaneVec3 pos_rate = rot.to_ned(uu, vv, ww);
    ds.col(kPos) = pos_rate.x, ds.col(kPos + 1) = pos_rate.y, ds.col(kPos + 2) = pos_rate.z;
    // v' = -w x v + F / m
    ds.col(kVel) = r * vv - q * ww + inv_mass_ * fx;
    ds.col(kVel + 1) = p * ww - r * uu + inv_mass_ * fy;
    ds.col(kVel + 2) = q * uu - p * vv + inv_mass_ * fz;
    lane_quat_rate(s, kQuat, p, q, r, ds);
    ds.col(kRate) = g1_ * p * q - g2_ * q * r + g3_ * ell + g4_ * en;
    ds.col(kRate + 1) = g5_ * p * r - g6_ * (p * p - r * r) + inv_jy_ * em;
    ds.col(kRate + 2) = g7_ * p * q - g1_ * q * r + g4_ * ell + g8_ * en;
    return ds;
  }

  // Level, wings-level trim angle of attack at `speed`: lift = weight with the elevator that zeroes the
  // pitching moment (C_m0 + C_ma a + C_mde de = 0), solved in closed form on the linear lift curve.
  double trim_alpha(double speed) const {
    if (speed < 1.0) return 0.0;
    const double cl_needed = mass_ * kGravity / (0.5 * rho_ * speed * speed * area_);
    // CL0 + CLa a + CLde de = cl_needed with de = -(Cm0 + Cma a) / Cmde.
    const double k = c_.Cm_de != 0.0 ? c_.CL_de / c_.Cm_de : 0.0;
    const double slope = c_.CL_alpha - k * c_.Cm_alpha;
    if (slope <= 0.0) return 0.0;
    return clamp((cl_needed - c_.CL0 + k * c_.Cm0) / slope, -c_.stall_alpha, c_.stall_alpha);
  }

  // Publishes pose and velocity, the air data rows with the wind the next step will fly in, and the
  // lateral accelerometer: the side force of eq. 4.19 at the final state with the step's surfaces.
  void publish(Data& d, const int* rows, int n, const PackState& x, const Lane& aileron, const Lane& rudder) const {
    const Lane e0 = x.col(kQuat), e1 = x.col(kQuat + 1), e2 = x.col(kQuat + 2), e3 = x.col(kQuat + 3);
    const LaneDcm rot(e0, e1, e2, e3);
    const Lane u = x.col(kVel), v = x.col(kVel + 1), w = x.col(kVel + 2);
    const LaneAir air(u, v, w, rot, load_vec3(d, rows, kWind));
    const Lane inv_2va = where_above(air.airspeed, 1e-3, 0.5 / air.airspeed, Lane::Zero());
    const Lane side = (0.5 * rho_ * area_ * inv_mass_) * air.airspeed * air.airspeed *
                      (c_.CY0 + c_.CY_beta * air.beta + c_.CY_p * span_ * inv_2va * x.col(kRate) +
                       c_.CY_r * span_ * inv_2va * x.col(kRate + 2) + c_.CY_da * aileron + c_.CY_dr * rudder);
    LaneState<4> air_rows;
    air_rows << air.airspeed, air.alpha, air.beta, side;
    store_pack(d, rows, n, kAirspeed, air_rows);
    const LaneVec3 pos{x.col(kPos), x.col(kPos + 1), x.col(kPos + 2)};
    publish_pack(d, rows, n, pos, rot.to_ned(u, v, w), lane_quat_to_euler(e0, e1, e2, e3));
  }

  double mass_, jx_, jy_, jz_, jxz_, area_, span_, chord_, rho_, max_thrust_, thrust_power_;
  double max_aileron_, max_elevator_, max_rudder_;
  double min_substeps_, max_h_lambda_, stiffness_;
  double radius_;
  bool spawn_trim_;
  Disturbance disturbance_;
  Coefficients c_;
  double g1_, g2_, g3_, g4_, g5_, g6_, g7_, g8_, induced_, inv_mass_, inv_jy_;
};

ParamTable fixed_wing_params() {
  auto coef = [](const char* name, double value, const char* doc) {
    return float_param(name, value, "", -1e3, 1e3, doc);
  };
  ParamTable t = {
      float_param("mass", 13.5, "kg", 1e-3, 1e5, "mass (Aerosonde values of Beard & McLain)"),
      float_param("Jx", 0.8244, "kg m^2", 1e-6, 1e5, "roll moment of inertia"),
      float_param("Jy", 1.135, "kg m^2", 1e-6, 1e5, "pitch moment of inertia"),
      float_param("Jz", 1.759, "kg m^2", 1e-6, 1e5, "yaw moment of inertia"),
      float_param("Jxz", 0.1204, "kg m^2", -1e5, 1e5, "xz product of inertia"),
      float_param("S", 0.55, "m^2", 1e-4, 1e4, "wing area"),
      float_param("b", 2.8956, "m", 1e-3, 1e3, "wing span"),
      float_param("c", 0.18994, "m", 1e-3, 1e3, "mean chord"),
      float_param("rho", 1.225, "kg/m^3", 0.0, 10.0, "air density (sea level, standard atmosphere)"),
      float_param("oswald", 0.9, "", 0.05, 1.0, "Oswald efficiency e in C_L^2 / (pi e AR)"),
      coef("CL0", 0.28, "lift at zero alpha"), coef("CL_alpha", 3.45, "lift slope, 1/rad"),
      coef("CL_q", 0.0, "lift per q c / 2Va"),
      coef("CL_de", 0.13, "lift per elevator rad (revised mavsim table; + as C_m_de < 0: docs/models.md)"),
      coef("CD_p", 0.0437, "parasitic drag of eq. 4.11, C_D = C_Dp + C_L^2 / (pi e AR)"),
      coef("CD_q", 0.0, "drag per q c / 2Va"), coef("CD_de", 0.0, "drag per elevator rad"),
      coef("CY0", 0.0, "side force at zero sideslip"), coef("CY_beta", -0.98, "side force per beta"),
      coef("CY_p", 0.0, "side force per p b / 2Va"), coef("CY_r", 0.0, "side force per r b / 2Va"),
      coef("CY_da", 0.0, "side force per aileron rad"), coef("CY_dr", -0.17, "side force per rudder rad"),
      coef("Cl0", 0.0, "roll moment at zero"), coef("Cl_beta", -0.12, "roll moment per beta"),
      coef("Cl_p", -0.26, "roll damping"), coef("Cl_r", 0.14, "roll moment per r b / 2Va"),
      coef("Cl_da", 0.08, "roll moment per aileron rad"), coef("Cl_dr", 0.105, "roll moment per rudder rad"),
      coef("Cm0", -0.02338, "pitch moment at zero alpha"), coef("Cm_alpha", -0.38, "pitch stiffness"),
      coef("Cm_q", -3.6, "pitch damping"), coef("Cm_de", -0.5, "pitch moment per elevator rad"),
      coef("Cm_stall_arm", 0.85, "past the stall, C_m -> C_m0 - this * 2 sign(a) sin^2(a) (our estimate)"),
      coef("Cn0", 0.0, "yaw moment at zero"), coef("Cn_beta", 0.25, "weathercock stability"),
      coef("Cn_p", 0.022, "yaw moment per p b / 2Va"), coef("Cn_r", -0.35, "yaw damping"),
      coef("Cn_da", 0.06, "yaw moment per aileron rad"), coef("Cn_dr", -0.032, "yaw moment per rudder rad"),
      float_param("stall_alpha_deg", 27.0, "deg", 1.0, 89.0, "alpha_0 of the stall blend (Beard & McLain 4.10)"),
      float_param("stall_sharpness", 50.0, "", 1.0, 1e3, "M of the stall blend"),
      float_param("max_thrust", 50.0, "N", 0.0, 1e5, "static thrust: T = throttle * min(this, eta P / Va)"),
      float_param("engine_power", 1000.0, "W", 0.0, 1e7, "engine shaft power P at full throttle"),
      float_param("prop_efficiency", 0.75, "", 0.0, 1.0, "propeller efficiency eta: thrust power / shaft power"),
      float_param("max_aileron_deg", 30.0, "deg", 0.0, 90.0, "aileron deflection limit"),
      float_param("max_elevator_deg", 30.0, "deg", 0.0, 90.0, "elevator deflection limit"),
      float_param("max_rudder_deg", 15.0, "deg", 0.0, 90.0, "rudder deflection limit"),
      int_param("substeps", 1, 1, kMaxSubsteps, "fewest RK4 substeps per engine step"),
      float_param("max_h_lambda", 1.0, "", 0.0, 2.5,
                  "more substeps as airspeed grows, until h |lambda| <= this for the fastest mode "
                  "(docs/models.md); 0 = always `substeps`"),
      float_param("radius", 1.4478, "m", 0.01, 100.0, "collision sphere radius (default half span)"),
      bool_param("spawn_trim", true, "spawn at the level-flight trim angle of attack for the spawn speed"),
  };
  add_disturbance_params(t);
  return t;
}

}  // namespace

PluginInfo fixed_wing_6dof_info() {
  return {PluginKind::Motion,
          "fixed_wing_6dof",
          "6-DoF rigid-body small UAV (Beard & McLain, Aerosonde coefficients): quaternion attitude, RK4 "
          "substeps, stall blend, wind and actuator noise. Controls: throttle, aileron, elevator, rudder (rad).",
          fixed_wing_params(),
          [](const Params& p) { return std::make_unique<FixedWing6dof>(p); },
          {"fixed_wing_pid"}};
}

}  // namespace swarm
