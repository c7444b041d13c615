#pragma once
// Private: the data of a CollisionWorld. Included only by core/collision/*.cc (it pulls in FCL).

#include <fcl/geometry/collision_geometry.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "core/collision/collision_world.h"

namespace synergos::collision {

/// FCL geometry variants of one shape: exact, and inflated for each margin by half or all of it.
enum GeometryVariant : int {
  kExact = 0,
  kPlanningHalf = 1,
  kPlanningFull = 2,
  kValidationHalf = 3,
  kValidationFull = 4,
  kNumVariants = 5,
};

/// How the narrow phase treats a shape (docs/collision.md, "Margins" and "Narrow phase").
enum class ShapeKind : int { kSphere, kCapsule, kBox, kCylinder, kMesh, kOctree };

struct ShapeRec {
  int body = -1;
  ShapeKind kind = ShapeKind::kSphere;
  /// Sphere or capsule: a segment (half length along local z, 0 for a sphere) swept by `radius`.
  /// The exact margin rule applies to every pair with a round side.
  bool round = false;
  /// Primitives can be inflated; meshes and octrees cannot (their pairs use a distance threshold).
  bool inflatable = false;
  double radius = 0.0;       ///< sphere, capsule, cylinder
  double half_length = 0.0;  ///< capsule (segment), cylinder (half height)
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  ///< box
  /// Bounding sphere in the shape frame (exact shape, no margin).
  Eigen::Vector3d sphere_center = Eigen::Vector3d::Zero();
  double sphere_radius = 0.0;
  /// Carrier frame (the link frame; the world for scene objects) -> shape frame.
  Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
  std::shared_ptr<fcl::CollisionGeometryd> geometry[kNumVariants];
};

struct BodyRec {
  BodyInfo info;
  bool robot = false;   ///< link or attached object (moves with a link)
  int carrier = -1;     ///< link whose frame carries the shapes; -1 = world (scene objects)
  int first_shape = 0;
  int num_shapes = 0;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< bounding sphere, carrier frame
  double radius = 0.0;                               ///< bounding sphere radius (all margins excluded)
  int cluster = -1;
};

/// A group of bodies under one bounding sphere, tested before the bodies' own spheres. A rooted
/// cluster is the subtree of `root_link` (centre: that link's origin, radius: a reach bound valid
/// for every configuration); a singleton cluster is one body's sphere.
struct ClusterRec {
  int root_link = -1;
  int body = -1;
  double radius = 0.0;
};

}  // namespace synergos::collision

namespace synergos::collision {

class PairSet {
 public:
  struct ClusterPair {
    int cluster_a;
    int cluster_b;
    int begin;  ///< into `pairs`
    int end;
  };
  std::vector<ClusterPair> cluster_pairs;
  std::vector<std::pair<int, int>> pairs;  ///< body pairs, grouped by cluster pair
};

struct CollisionWorld::Impl {
  std::vector<BodyRec> bodies;
  std::vector<ShapeRec> shapes;
  std::vector<ClusterRec> clusters;
  std::vector<int> link_body;  ///< per link, -1 when it has no shapes
  /// Per link, the bitset of variables on its path from the root.
  std::vector<std::vector<std::uint64_t>> path_vars;
  /// Candidate pairs after static exclusions (disabled, touch links, object-object).
  std::vector<std::pair<int, int>> candidates;
  /// num_bodies x num_bodies, 1 where (a, b) is a candidate (symmetric).
  std::vector<char> candidate_matrix;
  std::vector<std::string> group_names;
  std::vector<PairSetPtr> group_pairs;
  PairSetPtr all_pairs;
  double margins[3] = {0, 0, 0};

  PairSetPtr MakePairSet(std::vector<std::pair<int, int>> pairs) const;
};

}  // namespace synergos::collision
