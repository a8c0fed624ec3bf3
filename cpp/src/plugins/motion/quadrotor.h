// The motion-state layout and physical defaults of `quadrotor`, shared with quadrotor_pid (whose mixer
// inverts the same rotor model). Defaults: SCRIMMAGE's Multirotor (SPEC §2).
#pragma once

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

}  // namespace quadrotor
}  // namespace swarm
