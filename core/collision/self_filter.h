#pragma once
// Self filtering of point clouds: removing the robot's own points (its links and the objects
// attached to them) before the points go into an octree.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "core/collision/collision_world.h"

namespace synergos::collision {

/// Keeps the points (world frame) that are farther than `padding` (m) from every collision shape of
/// the robot's links and of the attached objects, with the robot at `state`. Link poses come from
/// the collision world's checker. Mesh shapes (and attached octrees) are tested by their bounding
/// sphere; a robot mesh by a sphere about its origin whose radius is its largest scale (MADAR's
/// collision model has no meshes). `removed` (optional) counts the points dropped.
std::vector<Eigen::Vector3d> RemoveRobotPoints(const CollisionWorldPtr& world, const Eigen::VectorXd& state,
                                               const std::vector<Eigen::Vector3d>& points, double padding,
                                               std::size_t* removed = nullptr);

}  // namespace synergos::collision
