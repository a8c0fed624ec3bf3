// `midair_fcl`: mid-air collisions between the posed vehicle wireframes (docs/weapons.md), with FCL.
//
// Broadphase: a sort-and-sweep over each live agent's path this step, along the wider horizontal axis of
// the live agents (engine/sweep.h, as midair_sphere), then a
// swept bounding-sphere test (closest approach of the linear paths vs the sum of the meshes' bounding
// radii). Narrowphase, only for surviving pairs: the interval of the step during which the bounding
// spheres overlap is sub-sampled so that the pair's relative displacement between samples is at most
// `resolution`, and each sample's poses are tested with fcl::collide on OBBRSS trees. The default
// 0.02 m is below the thinnest closed part of the meshes (the wing, 0.024 m thick), so aircraft meeting
// head-on at 40 m/s each (8 m closing per 0.1 s step) cannot pass through each other between checks.
// Positions move linearly from data.prev_pos to data.pos; the attitude is this step's (it changes by a
// few degrees per step at most). Both agents die (record_midair_collision).
//
// The BVH trees are built once per vehicle type when the plugin is made and only read afterwards, so the
// plugin stays const and shareable across threads. Vehicles without a wireframe of their own are tested
// as an fcl::Sphere of their collision radius, built on the stack. FCL allocates only when it stores
// the contact of a collision that is found; a step without collisions allocates nothing.
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>

#include "engine/geometry.h"
#include "engine/sweep.h"
#include "engine/vehicle_mesh.h"
#include "swarm/data.h"
#include "swarm/engine.h"
#include "swarm/registry.h"

namespace swarm {
namespace {

using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

std::shared_ptr<const Bvh> make_bvh(VehicleShape shape) {
  const VehicleMesh mesh = vehicle_mesh(shape, 1.0);
  std::vector<fcl::Vector3d> points(mesh.vertices.begin(), mesh.vertices.begin() + mesh.n_vertices);
  std::vector<fcl::Triangle> triangles;
  for (int k = 0; k < mesh.n_triangles; ++k)
    triangles.emplace_back(mesh.triangles[k][0], mesh.triangles[k][1], mesh.triangles[k][2]);
  auto bvh = std::make_shared<Bvh>();
  bvh->beginModel(mesh.n_triangles, mesh.n_vertices);
  bvh->addSubModel(points, triangles);
  bvh->endModel();
  bvh->computeLocalAABB();
  return bvh;
}

class MidairFcl final : public Interaction {
 public:
  explicit MidairFcl(const Params& p)
      : same_team_(p.get_bool("same_team")), resolution_(p.get("resolution")), max_samples_(p.get_int("max_samples")) {
    for (VehicleShape s : {VehicleShape::FixedWing, VehicleShape::Quadcopter}) {
      const int k = static_cast<int>(s);
      bvh_[k] = make_bvh(s);
      bounding_radius_[k] = vehicle_mesh(s, 1.0).bounding_radius;
    }
    max_mesh_radius_ = std::max(bounding_radius_[0], bounding_radius_[1]);
  }

  void apply(const Model& m, Data& d) const override {
    double pad = max_mesh_radius_;  // widest bounding radius of any live agent, for the sweep window
    for (int i = 0; i < m.n_agent; ++i)
      if (d.alive[i]) pad = std::max(pad, m.agent_radius[i]);
    auto lo = [&](int i, int ax) { return std::min(d.prev_pos(ax, i), d.pos(ax, i)); };
    auto hi = [&](int i, int ax) { return std::max(d.prev_pos(ax, i), d.pos(ax, i)) + 2.0 * pad; };
    sweep_midair(m, d, same_team_, lo, hi, [&](int a, int b) { return collide_pair(m, d, a, b); });
  }

 private:
  struct Body {
    VehicleShape shape;
    double radius;  // bounding radius, m
  };

  Body body(const Model& m, int i) const {
    const VehicleShape shape = vehicle_shape(m.groups[m.agent_group[i]].motion_name);
    if (shape == VehicleShape::Octahedron) return {shape, m.agent_radius[i]};
    return {shape, bounding_radius_[static_cast<int>(shape)]};
  }

  bool collide_pair(const Model& m, const Data& d, int a, int b) const {
    const Body ba = body(m, a), bb = body(m, b);
    const double reach = ba.radius + bb.radius;
    const Eigen::Vector3d a0 = d.prev_pos.col(a), a1 = d.pos.col(a), b0 = d.prev_pos.col(b), b1 = d.pos.col(b);
    if (closest_approach(a0, a1, b0, b1) > reach) return false;
    // The part [t0, t1] of the step with the bounding spheres overlapping: |p + t q| <= reach.
    const Eigen::Vector3d p = a0 - b0, q = (a1 - a0) - (b1 - b0);
    const double qq = q.squaredNorm(), pq = p.dot(q), c = p.squaredNorm() - reach * reach;
    double t0 = 0.0, t1 = 1.0;
    if (qq > 1e-18) {
      const double root = std::sqrt(std::max(0.0, pq * pq - qq * c));
      t0 = std::max(0.0, (-pq - root) / qq);
      t1 = std::min(1.0, (-pq + root) / qq);
      if (t0 > t1) t0 = t1 = std::clamp(-pq / qq, 0.0, 1.0);  // grazing: closest approach only
    }
    const double travel = std::sqrt(qq) * (t1 - t0);
    const int steps = std::clamp(static_cast<int>(std::ceil(travel / resolution_)), 1, std::max(1, max_samples_ - 1));

    fcl::Transform3d tf_a = fcl::Transform3d::Identity(), tf_b = fcl::Transform3d::Identity();
    tf_a.linear() = body_to_world(d.att(0, a), d.att(1, a), d.att(2, a));
    tf_b.linear() = body_to_world(d.att(0, b), d.att(1, b), d.att(2, b));
    fcl::Sphered sphere_a(ba.radius), sphere_b(bb.radius);
    const fcl::CollisionGeometryd* ga = geometry(ba, sphere_a);
    const fcl::CollisionGeometryd* gb = geometry(bb, sphere_b);
    const fcl::CollisionRequestd request(1, false);
    for (int k = 0; k <= steps; ++k) {
      const double t = t0 + (t1 - t0) * k / steps;
      tf_a.translation() = a0 + t * (a1 - a0);
      tf_b.translation() = b0 + t * (b1 - b0);
      fcl::CollisionResultd result;
      if (fcl::collide(ga, tf_a, gb, tf_b, request, result) > 0) return true;
    }
    return false;
  }

  const fcl::CollisionGeometryd* geometry(const Body& b, const fcl::Sphered& sphere) const {
    if (b.shape == VehicleShape::Octahedron) return &sphere;
    return bvh_[static_cast<int>(b.shape)].get();
  }

  bool same_team_;
  double resolution_;
  int max_samples_;
  std::array<std::shared_ptr<const Bvh>, 2> bvh_;  // indexed by VehicleShape (FixedWing, Quadcopter)
  std::array<double, 2> bounding_radius_{};
  double max_mesh_radius_ = 0.0;
};

}  // namespace

PluginInfo midair_fcl_info() {
  return {PluginKind::Interaction,
          "midair_fcl",
          "Agents whose posed wireframes meet during a step (FCL, swept broadphase, sub-sampled poses) both die.",
          {
              bool_param("same_team", true, "also collide agents of the same team"),
              float_param("resolution", 0.02, "m", 1e-4, 10.0, "largest relative displacement between pose samples"),
              int_param("max_samples", 2000, 2, 1e6, "cap on pose samples per pair and step (coarser beyond it)"),
          },
          [](const Params& p) { return std::make_unique<MidairFcl>(p); },
          {}};
}

}  // namespace swarm
