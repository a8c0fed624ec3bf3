// Vehicle wireframes: one small triangle mesh per vehicle type, the shape that weapons see (presented
// area, docs/weapons.md) and mid-air collisions test (midair_fcl).
//
// Body frame FLU: x forward (nose), y left, z up; origin at the vehicle's reference point (data.pos).
// Posing follows the engine's published attitude (plugins/motion/rigid_body.h, simple_aircraft.cc):
//   roll  positive = left wing down (so that yaw' = (V/L) tan(roll) > 0 turns CCW),
//   pitch positive = nose up (velocity = V (cos pitch cos yaw, cos pitch sin yaw, sin pitch)),
//   yaw   0 = +x east, CCW positive.
// Body -> world (ENU) rotation: R = Rz(yaw) * Ry(-pitch) * Rx(-roll), world = pos + R * body.
// (Equal to NED<-FRD Rz(psi)Ry(theta)Rx(phi) with phi = -roll, theta = pitch, psi = pi/2 - yaw, wrapped
// in the ENU/FLU axis swaps; checked numerically when this file was written.)
//
// Everything here works in fixed-size buffers so weapons can call it inside a step without allocating.
#pragma once

#include <array>
#include <string>

#include <Eigen/Core>

namespace swarm {

constexpr int kMaxMeshVertices = 24;
constexpr int kMaxMeshTriangles = 24;

enum class VehicleShape { FixedWing = 0, Quadcopter = 1, Octahedron = 2 };

struct VehicleMesh {
  VehicleShape shape = VehicleShape::Octahedron;
  int n_vertices = 0;
  int n_triangles = 0;
  std::array<Eigen::Vector3d, kMaxMeshVertices> vertices;   // body frame (FLU), m
  std::array<std::array<int, 3>, kMaxMeshTriangles> triangles;  // vertex indices
  double bounding_radius = 0.0;  // largest |vertex|, m: the sphere a broadphase may use
};

// Which wireframe a motion model flies: fixed-wing for simple_aircraft and fixed_wing_6dof, quadcopter
// for simple_quadrotor and quadrotor, an octahedron for anything else.
VehicleShape vehicle_shape(const std::string& motion_name);

// Fixed-wing: span 2.9 m (the Aerosonde's b = 2.8956 m, Beard & McLain app. E), length 1.8 m: a diamond-section
// fuselage 0.2 m deep, a wing of chord 0.19 m and 12% thickness, a flat tailplane and fin.
// Quadcopter: "+" layout, rotor hubs at arm 0.175 m (SCRIMMAGE's Multirotor) with 0.15 m rotor diamonds, tip to tip
// 0.5 m, and a body octahedron 0.2 m across and 0.16 m tall.
// Octahedron: vertices at +-radius on each body axis (the sphere-like fallback).
VehicleMesh vehicle_mesh(VehicleShape shape, double radius);
inline VehicleMesh vehicle_mesh(const std::string& motion_name, double radius) {
  return vehicle_mesh(vehicle_shape(motion_name), radius);
}

// R = Rz(yaw) Ry(-pitch) Rx(-roll), body (FLU) -> world (ENU); see the top of this file.
Eigen::Matrix3d body_to_world(double roll, double pitch, double yaw);

// The body x axis in the world: (cos pitch cos yaw, cos pitch sin yaw, sin pitch); roll does not move it.
Eigen::Vector3d nose_direction(double roll, double pitch, double yaw);

// Area of the convex hull of n points (x[k], y[k]) by Andrew's monotone chain. Sorts the points in
// place; n <= kMaxMeshVertices.
double convex_hull_area(std::array<double, kMaxMeshVertices>& x, std::array<double, kMaxMeshVertices>& y, int n);

// Area (m^2) of the convex hull of the mesh, posed by R, projected orthographically onto the plane
// perpendicular to the unit line of sight `los` (docs/weapons.md). Translation does not change it.
double presented_area(const VehicleMesh& mesh, const Eigen::Matrix3d& R, const Eigen::Vector3d& los);

}  // namespace swarm
