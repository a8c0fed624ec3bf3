// Vehicle wireframes and the presented-area geometry of docs/weapons.md. See vehicle_mesh.h for frames.
#include "engine/vehicle_mesh.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace swarm {
namespace {

struct MeshBuilder {
  VehicleMesh& m;
  int v(double x, double y, double z) {
    m.vertices[m.n_vertices] = Eigen::Vector3d(x, y, z);
    return m.n_vertices++;
  }
  void t(int a, int b, int c) { m.triangles[m.n_triangles++] = {a, b, c}; }
  void quad(int a, int b, int c, int d) {  // a-b-c-d around the face
    t(a, b, c);
    t(a, c, d);
  }
};

// 20 vertices, 23 triangles. Dimensions: the Aerosonde of Beard & McLain, app. E (b = 2.8956 m, c = 0.18994 m) and a 1.8 m fuselage.
void build_fixed_wing(VehicleMesh& m) {
  MeshBuilder b{m};
  // Fuselage: nose and tail points joined to a diamond ring 0.2 m across just ahead of the wing's
  // mid-chord (closed, so a wing or a rotor passing through it cuts its surface).
  const int nose = b.v(0.9, 0, 0), tail = b.v(-0.9, 0, 0);
  const int ring[4] = {b.v(0.15, 0.1, 0), b.v(0.15, 0, 0.1), b.v(0.15, -0.1, 0), b.v(0.15, 0, -0.1)};
  for (int k = 0; k < 4; ++k) {
    b.t(nose, ring[k], ring[(k + 1) % 4]);
    b.t(tail, ring[(k + 1) % 4], ring[k]);
  }
  // Wing: a closed double wedge (leading edge, trailing edge, top and bottom ridge at mid-chord),
  // 12% thick, so wings meeting in the same plane intersect as volumes rather than coplanar sheets.
  const double le = 0.25, te = 0.06, mid = 0.155, half_t = 0.012, half_span = 1.45;
  int tip[2][4];  // per side: le, top, te, bottom
  for (int s = 0; s < 2; ++s) {
    const double y = s == 0 ? half_span : -half_span;
    tip[s][0] = b.v(le, y, 0);
    tip[s][1] = b.v(mid, y, half_t);
    tip[s][2] = b.v(te, y, 0);
    tip[s][3] = b.v(mid, y, -half_t);
  }
  for (int k = 0; k < 4; ++k) b.quad(tip[0][k], tip[0][(k + 1) % 4], tip[1][(k + 1) % 4], tip[1][k]);
  for (int s = 0; s < 2; ++s) b.quad(tip[s][0], tip[s][1], tip[s][2], tip[s][3]);  // tip caps
  // Tailplane (span 0.7 m, chord 0.2 m) and fin (0.3 m tall), flat plates at the tail.
  b.quad(b.v(-0.7, 0.35, 0), b.v(-0.9, 0.35, 0), b.v(-0.9, -0.35, 0), b.v(-0.7, -0.35, 0));
  b.t(tail, b.v(-0.7, 0, 0), b.v(-0.92, 0, 0.32));
}

// 18 vertices, 16 triangles: a body octahedron and four rotor diamonds in the arm plane.
void build_quadcopter(VehicleMesh& m) {
  MeshBuilder b{m};
  const double body = 0.1, half_h = 0.08, hub = 0.175, rotor = 0.075;
  const double arm[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};  // +x, +y, -x, -y: the "+" layout
  int ring[4];
  for (int k = 0; k < 4; ++k) ring[k] = b.v(body * arm[k][0], body * arm[k][1], 0);
  const int top = b.v(0, 0, half_h), bottom = b.v(0, 0, -half_h);
  for (int k = 0; k < 4; ++k) {
    b.t(top, ring[k], ring[(k + 1) % 4]);
    b.t(bottom, ring[(k + 1) % 4], ring[k]);
  }
  // Arm k along (c, s): the rotor diamond spans [0.1, 0.25] m along the arm and +-0.075 m across it,
  // its inner corner the body vertex, so the "+" is one connected surface.
  for (int k = 0; k < 4; ++k) {
    const double c = arm[k][0], s = arm[k][1];
    const int outer = b.v((hub + rotor) * c, (hub + rotor) * s, 0);
    const int left = b.v(hub * c - rotor * s, hub * s + rotor * c, 0);
    const int right = b.v(hub * c + rotor * s, hub * s - rotor * c, 0);
    b.t(ring[k], right, outer);
    b.t(ring[k], outer, left);
  }
}

void build_octahedron(VehicleMesh& m, double r) {
  MeshBuilder b{m};
  const int ring[4] = {b.v(r, 0, 0), b.v(0, r, 0), b.v(-r, 0, 0), b.v(0, -r, 0)};
  const int top = b.v(0, 0, r), bottom = b.v(0, 0, -r);
  for (int k = 0; k < 4; ++k) {
    b.t(top, ring[k], ring[(k + 1) % 4]);
    b.t(bottom, ring[(k + 1) % 4], ring[k]);
  }
}

// z-component of (b - a) x (c - a): positive when a -> b -> c turns counter-clockwise.
double cross(double ax, double ay, double bx, double by, double cx, double cy) {
  return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
}

}  // namespace

VehicleShape vehicle_shape(const std::string& motion_name) {
  if (motion_name == "simple_aircraft" || motion_name == "fixed_wing_6dof") return VehicleShape::FixedWing;
  if (motion_name == "simple_quadrotor" || motion_name == "quadrotor") return VehicleShape::Quadcopter;
  return VehicleShape::Octahedron;
}

VehicleMesh vehicle_mesh(VehicleShape shape, double radius) {
  VehicleMesh m;
  m.shape = shape;
  switch (shape) {
    case VehicleShape::FixedWing: build_fixed_wing(m); break;
    case VehicleShape::Quadcopter: build_quadcopter(m); break;
    case VehicleShape::Octahedron: build_octahedron(m, radius); break;
  }
  for (int k = 0; k < m.n_vertices; ++k) m.bounding_radius = std::max(m.bounding_radius, m.vertices[k].norm());
  return m;
}

Eigen::Matrix3d body_to_world(double roll, double pitch, double yaw) {
  // Ry(-pitch) lifts the nose for positive pitch; Rx(-roll) lowers the left (+y) wing for positive roll.
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(-roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d nose_direction(double, double pitch, double yaw) {
  return Eigen::Vector3d(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
}

double convex_hull_area(std::array<double, kMaxMeshVertices>& x, std::array<double, kMaxMeshVertices>& y, int n) {
  if (n < 3) return 0.0;
  // Insertion sort by (x, y): n is at most a few dozen, and std::sort on paired arrays would need an
  // index buffer anyway.
  for (int i = 1; i < n; ++i) {
    const double xi = x[i], yi = y[i];
    int j = i - 1;
    while (j >= 0 && (x[j] > xi || (x[j] == xi && y[j] > yi))) {
      x[j + 1] = x[j];
      y[j + 1] = y[j];
      --j;
    }
    x[j + 1] = xi;
    y[j + 1] = yi;
  }
  // Andrew's monotone chain: lower hull left to right, then upper hull right to left; collinear points
  // are dropped (cross <= 0), which does not change the area.
  std::array<int, 2 * kMaxMeshVertices> hull;
  int k = 0;
  for (int i = 0; i < n; ++i) {
    while (k >= 2 && cross(x[hull[k - 2]], y[hull[k - 2]], x[hull[k - 1]], y[hull[k - 1]], x[i], y[i]) <= 0) --k;
    hull[k++] = i;
  }
  for (int i = n - 2, lower = k + 1; i >= 0; --i) {
    while (k >= lower && cross(x[hull[k - 2]], y[hull[k - 2]], x[hull[k - 1]], y[hull[k - 1]], x[i], y[i]) <= 0) --k;
    hull[k++] = i;
  }
  // hull[k - 1] repeats hull[0]; the shoelace sum over the closed loop is twice the area.
  double twice = 0.0;
  for (int i = 0; i + 1 < k; ++i) twice += x[hull[i]] * y[hull[i + 1]] - x[hull[i + 1]] * y[hull[i]];
  return 0.5 * std::fabs(twice);
}

double presented_area(const VehicleMesh& mesh, const Eigen::Matrix3d& R, const Eigen::Vector3d& los) {
  // An orthonormal basis (e1, e2) of the plane perpendicular to the line of sight, built from the world
  // axis least aligned with it so the cross product is well conditioned.
  const Eigen::Vector3d a = std::fabs(los.x()) < 0.6 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = los.cross(a).normalized();
  const Eigen::Vector3d e2 = los.cross(e1);
  std::array<double, kMaxMeshVertices> x, y;
  for (int k = 0; k < mesh.n_vertices; ++k) {
    const Eigen::Vector3d w = R * mesh.vertices[k];
    x[k] = w.dot(e1);
    y[k] = w.dot(e2);
  }
  return convex_hull_area(x, y, mesh.n_vertices);
}

}  // namespace swarm
