#pragma once
// Scene edits the API offers on top of core/scene's changes: removing the robot's own points from a
// point cloud, and clearing a box of octree voxels.
// NOTE: both are geometry and belong in core/scene and core/collision (a SceneChange::ClearRegion,
// a self filter beside the checker); they live here until those exist, behind this small interface.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "core/collision/collision_world.h"
#include "core/scene/geometry.h"

namespace synergos::server {

/// Keeps the points (world frame) that are farther than `padding` (m) from every collision shape of
/// the robot's links and of the attached objects, with the robot at `state`. Link poses come from
/// the collision world's checker. Mesh shapes are tested by their bounding sphere.
std::vector<Eigen::Vector3d> RemoveRobotPoints(const collision::CollisionWorldPtr& world,
                                               const Eigen::VectorXd& state,
                                               const std::vector<Eigen::Vector3d>& points, double padding,
                                               std::size_t* removed);

/// A copy of `octree` (whose frame is `world_from_octree`) with every occupied voxel whose centre
/// lies in the world box [lo, hi] set free; `cleared` counts them (finest-resolution voxels).
std::shared_ptr<const scene::Octree> ClearOctreeBox(const scene::Octree& octree,
                                                    const Eigen::Isometry3d& world_from_octree,
                                                    const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                                    std::size_t* cleared);

}  // namespace synergos::server
