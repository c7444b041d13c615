#pragma once
// Geometry of scene objects: primitives, triangle meshes and occupancy octrees. Every geometry is
// immutable once built and shared between scene versions and threads through shared_ptr<const>.
// OctoMap and assimp stay behind this header: octomap::OcTree is only forward-declared.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

namespace octomap {
class OcTree;
}

namespace synergos::scene {

/// A triangle mesh in its own frame (metres), already scaled.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  ///< indices into `vertices`
};

/// Loads an STL, OBJ or PLY file (anything assimp reads), merges all its meshes, triangulates and
/// applies `scale` per axis.
/// @throws InvalidArgument naming `field` and the file when it cannot be read or holds no triangles.
std::shared_ptr<const TriangleMesh> LoadMesh(const std::string& path, const Eigen::Vector3d& scale,
                                             const std::string& field);

/// An occupancy octree (OctoMap). Immutable: insertion returns a new octree.
class Octree {
 public:
  /// Reads a .bt (binary) or .ot (full) OctoMap file.
  /// @throws InvalidArgument naming `field` and the file when it cannot be read or is not an OcTree.
  static std::shared_ptr<const Octree> Load(const std::string& path, const std::string& field);
  /// An empty octree with voxels of `resolution` metres (> 0).
  static std::shared_ptr<const Octree> Empty(double resolution);
  /// Builds an octree from a point cloud (points in the octree's frame, metres): every point's voxel
  /// is occupied, the rays from `sensor_origin` to the points are cleared.
  static std::shared_ptr<const Octree> FromPointCloud(const std::vector<Eigen::Vector3d>& points,
                                                      const Eigen::Vector3d& sensor_origin,
                                                      double resolution);
  /// A copy of this octree with a point cloud inserted (ray casting from `sensor_origin`; rays longer
  /// than `max_range` metres are truncated, max_range <= 0 means unlimited).
  /// @throws InvalidArgument naming the point when a point is not finite.
  std::shared_ptr<const Octree> WithPointCloud(const std::vector<Eigen::Vector3d>& points,
                                               const Eigen::Vector3d& sensor_origin,
                                               double max_range = -1.0) const;

  /// A copy of this octree (whose frame is `world_from_octree`) with every occupied voxel whose
  /// centre lies in the world box [lo, hi] set free; `cleared` (optional) counts them, in voxels of
  /// the finest resolution (a pruned leaf counts each finest voxel it spans inside the box).
  std::shared_ptr<const Octree> WithBoxCleared(const Eigen::Isometry3d& world_from_octree,
                                               const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                               std::size_t* cleared = nullptr) const;

  double resolution() const;
  /// Number of occupied leaf voxels.
  std::size_t NumOccupied() const;
  /// True when the voxel holding `point` is known and occupied.
  bool IsOccupied(const Eigen::Vector3d& point) const;
  /// The octree for the collision module (FCL wraps it without copying).
  const std::shared_ptr<const octomap::OcTree>& tree() const { return tree_; }

  explicit Octree(std::shared_ptr<const octomap::OcTree> tree);

 private:
  std::shared_ptr<const octomap::OcTree> tree_;
};

enum class GeometryType { kBox, kSphere, kCylinder, kCapsule, kMesh, kOctree };

/// "box", "sphere", ... as written in scene files.
const char* GeometryTypeName(GeometryType type);

/// One geometry. Sizes in metres: box `size` = full side lengths (x, y, z); sphere `radius`;
/// cylinder and capsule `radius` and `length` along the local z axis (a capsule's length is its
/// segment, excluding the two hemispherical caps, as in robot_model.h).
struct Geometry {
  GeometryType type = GeometryType::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box only
  double radius = 0.0;                             ///< sphere, cylinder, capsule
  double length = 0.0;                             ///< cylinder, capsule
  std::string file;                                ///< mesh/octree source file as written (may be empty)
  Eigen::Vector3d scale = Eigen::Vector3d::Ones(); ///< mesh only
  std::shared_ptr<const TriangleMesh> mesh;        ///< mesh only
  std::shared_ptr<const Octree> octree;            ///< octree only

  static std::shared_ptr<const Geometry> Box(const Eigen::Vector3d& size);
  static std::shared_ptr<const Geometry> Sphere(double radius);
  static std::shared_ptr<const Geometry> Cylinder(double radius, double length);
  static std::shared_ptr<const Geometry> Capsule(double radius, double length);
  static std::shared_ptr<const Geometry> Mesh(std::shared_ptr<const TriangleMesh> mesh,
                                              std::string file = "");
  static std::shared_ptr<const Geometry> FromOctree(std::shared_ptr<const Octree> octree,
                                                    std::string file = "");

  /// A sphere (centre in the geometry's frame, radius) that contains the geometry; for octrees it
  /// encloses the bounding box of the occupied voxels.
  void BoundingSphere(Eigen::Vector3d* center, double* radius) const;
};

using GeometryPtr = std::shared_ptr<const Geometry>;

}  // namespace synergos::scene
