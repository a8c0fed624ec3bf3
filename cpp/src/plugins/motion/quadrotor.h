// The motion-state layout and physical defaults of `quadrotor`, shared with quadrotor_pid (whose mixer
// inverts the same rotor model). Defaults: SCRIMMAGE's Multirotor (docs/models.md).
#pragma once

#include <string>

#include <Eigen/Core>

#include "swarm/params.h"

namespace swarm {
namespace quadrotor {

// motion_state column: [0,3) position NED, m; [3,6) velocity NED, m/s; [6,10) attitude quaternion
// body(FRD)->NED; [10,13) body rates (p, q, r), rad/s; [13,16) wind NED, m/s. Position, velocity, attitude
// and rates are the paper's 12 states; the attitude is carried as a quaternion so that no attitude
// (inverted, vertical) is singular, and published as roll/pitch/yaw.
constexpr int kPos = 0, kVel = 3, kQuat = 6, kRate = 10, kWind = 13;
constexpr int kIntegrated = 13;
constexpr int kStateSize = 16;

// Controls: rotor speed commands in rad/s, "+" layout in FRD: front (+x), right (+y), back, left.
// Front/back spin clockwise seen from above, right/left counter-clockwise.
constexpr int kFront = 0, kRight = 1, kBack = 2, kLeft = 3;
constexpr int kControlSize = 4;

constexpr double kMass = 1.5;            // kg
constexpr double kIxx = 0.0122, kIyy = 0.0122, kIzz = 0.0244;  // kg m^2
constexpr double kArm = 0.175;           // m, rotor to centre
constexpr double kThrustCoeff = 5.45e-6;  // N / (rad/s)^2
constexpr double kTorqueCoeff = 2.284e-7;  // N m / (rad/s)^2
constexpr double kMinRotor = 346.41, kMaxRotor = 1200.0;  // rad/s
constexpr double kDragCoeff = 0.058;     // drag force -1/2 c_D |v| v, N / (m/s)^2
constexpr double kActuatorNoise = 0.002;  // rotor-speed noise sigma / (max_rotor - min_rotor) (quadrotor.cc)

// The airframe and rotor constants. The motion model and quadrotor_pid (whose mixer inverts the same
// rotor model) read them from the same parameter rows, written by add_airframe_params.
struct Airframe {
  explicit Airframe(const Params& p)
      : mass(p.get("mass")), inertia(p.get("Ixx"), p.get("Iyy"), p.get("Izz")), arm(p.get("arm")),
        c_t(p.get("c_T")), c_q(p.get("c_Q")), c_d(p.get("c_D")), min_rotor(p.get("min_rotor")),
        max_rotor(p.get("max_rotor")) {}

  double mass;
  Eigen::Vector3d inertia;  // Ixx, Iyy, Izz
  double arm, c_t, c_q, c_d, min_rotor, max_rotor;
};

// The parameter rows Airframe reads; `role` ends each row's doc (e.g. which plugin's copy it is).
inline void add_airframe_params(ParamTable& t, const std::string& role) {
  const ParamTable rows = {
      float_param("mass", kMass, "kg", 1e-3, 1e4, "mass (SCRIMMAGE Multirotor)" + role),
      float_param("Ixx", kIxx, "kg m^2", 1e-6, 1e4, "roll moment of inertia" + role),
      float_param("Iyy", kIyy, "kg m^2", 1e-6, 1e4, "pitch moment of inertia" + role),
      float_param("Izz", kIzz, "kg m^2", 1e-6, 1e4, "yaw moment of inertia" + role),
      float_param("arm", kArm, "m", 1e-3, 10.0, "rotor arm length" + role),
      float_param("c_T", kThrustCoeff, "N s^2", 1e-12, 1.0, "rotor thrust T = c_T w^2" + role),
      float_param("c_Q", kTorqueCoeff, "N m s^2", 0.0, 1.0, "rotor reaction torque c_Q w^2" + role),
      float_param("c_D", kDragCoeff, "N s^2/m^2", 0.0, 100.0, "drag force -1/2 c_D |v| v (air-relative)" + role),
      float_param("min_rotor", kMinRotor, "rad/s", 0.0, 1e5, "rotor speed floor: in-flight idle, not off" + role),
      float_param("max_rotor", kMaxRotor, "rad/s", 0.0, 1e5, "rotor speed ceiling" + role),
  };
  t.insert(t.end(), rows.begin(), rows.end());
}

}  // namespace quadrotor
}  // namespace swarm
