#include "core/collision/self_filter.h"

#include <algorithm>
#include <cmath>

#include "core/collision/collision_checker.h"
#include "core/collision/primitive_tests.h"

namespace synergos::collision {
namespace {

// A primitive in world coordinates, for point tests.
struct Solid {
  enum Kind { kSphere, kBox, kCylinder, kCapsule } kind = kSphere;
  Eigen::Isometry3d world_to_local = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();  // box half sides
  double radius = 0.0;
  double half_length = 0.0;

  bool Near(const Eigen::Vector3d& world_point, double pad) const {
    const Eigen::Vector3d p = world_to_local * world_point;
    switch (kind) {
      case kSphere:
        return p.norm() <= radius + pad;
      case kBox: {
        const Eigen::Vector3d excess = (p.cwiseAbs() - half).cwiseMax(0.0);
        return excess.norm() <= pad;
      }
      case kCylinder:
        return PointCylinderDistance(p, radius, half_length) <= pad;
      case kCapsule: {
        const double z = std::clamp(p.z(), -half_length, half_length);
        return (p - Eigen::Vector3d(0, 0, z)).norm() <= radius + pad;
      }
    }
    return false;
  }
};

Solid FromRobotShape(const robot::Shape& s, const Eigen::Isometry3d& world_from_link) {
  Solid solid;
  Eigen::Isometry3d world_from_shape = world_from_link * s.origin;
  switch (s.type) {
    case robot::ShapeType::kSphere:
      solid.kind = Solid::kSphere;
      solid.radius = s.size.x();
      break;
    case robot::ShapeType::kBox:
      solid.kind = Solid::kBox;
      solid.half = 0.5 * s.size;
      break;
    case robot::ShapeType::kCylinder:
      solid.kind = Solid::kCylinder;
      solid.radius = s.size.x();
      solid.half_length = 0.5 * s.size.y();
      break;
    case robot::ShapeType::kCapsule:
      solid.kind = Solid::kCapsule;
      solid.radius = s.size.x();
      solid.half_length = 0.5 * s.size.y();
      break;
    case robot::ShapeType::kMesh: {
      // Robot meshes are tested by a sphere around the shape origin scaled by the mesh scale;
      // MADAR's collision model has no meshes (docs/madar.md).
      solid.kind = Solid::kSphere;
      solid.radius = s.size.maxCoeff();
      break;
    }
  }
  solid.world_to_local = world_from_shape.inverse();
  return solid;
}

Solid FromSceneGeometry(const scene::Geometry& g, const Eigen::Isometry3d& world_from_shape) {
  Solid solid;
  switch (g.type) {
    case scene::GeometryType::kBox:
      solid.kind = Solid::kBox;
      solid.half = 0.5 * g.size;
      break;
    case scene::GeometryType::kSphere:
      solid.kind = Solid::kSphere;
      solid.radius = g.radius;
      break;
    case scene::GeometryType::kCylinder:
      solid.kind = Solid::kCylinder;
      solid.radius = g.radius;
      solid.half_length = 0.5 * g.length;
      break;
    case scene::GeometryType::kCapsule:
      solid.kind = Solid::kCapsule;
      solid.radius = g.radius;
      solid.half_length = 0.5 * g.length;
      break;
    case scene::GeometryType::kMesh:
    case scene::GeometryType::kOctree: {
      Eigen::Vector3d c;
      double r = 0.0;
      g.BoundingSphere(&c, &r);
      solid.kind = Solid::kSphere;
      solid.radius = r;
      Eigen::Isometry3d t = world_from_shape;
      t.translation() = world_from_shape * c;
      solid.world_to_local = t.inverse();
      return solid;
    }
  }
  solid.world_to_local = world_from_shape.inverse();
  return solid;
}

}  // namespace

std::vector<Eigen::Vector3d> RemoveRobotPoints(const CollisionWorldPtr& world, const Eigen::VectorXd& state,
                                               const std::vector<Eigen::Vector3d>& points, double padding,
                                               std::size_t* removed) {
  CollisionChecker checker(world);
  const std::vector<Eigen::Isometry3d>& poses = checker.LinkPoses(state);
  const robot::RobotModel& robot = world->robot();
  std::vector<Solid> solids;
  for (std::size_t l = 0; l < robot.links().size(); ++l) {
    for (const robot::Shape& s : robot.links()[l].collision) solids.push_back(FromRobotShape(s, poses[l]));
  }
  for (const scene::AttachedObjectPtr& a : world->scene()->attached()) {
    const Eigen::Isometry3d world_from_object =
        poses[static_cast<std::size_t>(robot.FindLink(a->link))] * a->object->pose;
    for (const scene::ObjectShape& s : a->object->shapes) {
      solids.push_back(FromSceneGeometry(*s.geometry, world_from_object * s.pose));
    }
  }
  std::vector<Eigen::Vector3d> kept;
  kept.reserve(points.size());
  std::size_t n_removed = 0;
  for (const Eigen::Vector3d& p : points) {
    const bool on_robot =
        std::any_of(solids.begin(), solids.end(), [&](const Solid& s) { return s.Near(p, padding); });
    if (on_robot) {
      ++n_removed;
    } else {
      kept.push_back(p);
    }
  }
  if (removed) *removed = n_removed;
  return kept;
}

}  // namespace synergos::collision
