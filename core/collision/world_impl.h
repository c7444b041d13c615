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
  double radius = 0.0;                                     ///< sphere, capsule, cylinder
  double half_length = 0.0;                                ///< capsule (segment), cylinder (half height)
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
  bool robot = false;  ///< link or attached object (moves with a link)
  int carrier = -1;    ///< link whose frame carries the shapes; -1 = world (scene objects)
  int first_shape = 0;
  int num_shapes = 0;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< bounding sphere, carrier frame
  double radius = 0.0;                               ///< bounding sphere radius (all margins excluded)
  int cluster = -1;
  int sub = -1;  ///< sub-cluster (index into CollisionWorld::Impl::subs)
};

/// A group of bodies under one bounding sphere, tested before the bodies' own spheres. A rooted
/// cluster is the subtree of `root_link`: its bodies are rigid in the root link's frame as long as
/// the joints inside the subtree keep their values, so the checker caches their geometry in that
/// frame together with tight spheres of the cluster and of its sub-clusters (refreshed when an
/// inner joint moves). `radius` is a reach bound about the root link's origin valid for every
/// configuration, used while that cache is stale. A singleton cluster is one body's sphere.
struct ClusterRec {
  int root_link = -1;
  int body = -1;
  double radius = 0.0;
  std::vector<int> members;          ///< rooted: bodies carried by the subtree
  std::vector<int> links;            ///< rooted: links strictly below the root, parents first
  std::vector<int> inner_variables;  ///< rooted: variables of the joints below the root
  int first_sub = 0;                 ///< sub-clusters [first_sub, first_sub + num_subs)
  int num_subs = 0;
};

/// A chain group: the clusters carried by the subtree of `root_link` (a wrist with its hand), whose
/// reach bound about the root's origin is at most kGroupRadius in every configuration. The checker
/// bounds the group by a sphere computed per query from its members' current spheres, and tests it
/// once against each cluster or group outside it before the blocks between them.
struct GroupRec {
  int root_link = -1;
  std::vector<int> clusters;
  /// Singleton clusters carried by the root's first kGroupChainLinks ancestors (a wrist group's
  /// own forearm and upper arm): always within reach of the group, so their spans skip the
  /// group sphere test.
  std::vector<int> chain_clusters;
};

/// One level below a cluster: a singleton cluster's body, or in a rooted cluster the root link's
/// own bodies or the subtree of one child of the root (one finger of a hand).
struct SubRec {
  int cluster = -1;
  int body = -1;             ///< singleton: the body (its sphere is the body's sphere)
  std::vector<int> members;  ///< rooted: the bodies
};

}  // namespace synergos::collision

namespace synergos::collision {

class PairSet {
 public:
  /// The pairs between two clusters (cluster_a <= cluster_b). When both are singletons the block
  /// holds exactly one body pair and is tested by the body spheres alone.
  struct Block {
    int cluster_a;
    int cluster_b;
    bool single;    ///< both clusters are singletons
    int sub_begin;  ///< into `subs`
    int sub_end;
  };
  /// The pairs of a block between two sub-clusters (sub_a <= sub_b).
  struct SubBlock {
    int sub_a;
    int sub_b;
    int begin;  ///< into `pairs`
    int end;
  };
  /// The blocks between two sides, each a chain group or a cluster outside every group. A side is
  /// named by a cluster index (a group by its first cluster), side_a <= side_b, so that spans keep
  /// the cluster order of the blocks. When a side is a group and the sides differ, the group's
  /// sphere is tested first (unless the other side is on the group's own chain).
  struct Span {
    int side_a;
    int side_b;
    int group_a;  ///< chain group of side_a, or -1
    int group_b;
    bool test;
    int block_begin;
    int block_end;
  };
  std::vector<Span> spans;
  std::vector<Block> blocks;
  std::vector<SubBlock> subs;
  std::vector<std::pair<int, int>> pairs;  ///< body pairs, grouped by block and sub-block
};

struct CollisionWorld::Impl {
  std::vector<BodyRec> bodies;
  std::vector<ShapeRec> shapes;
  std::vector<ClusterRec> clusters;
  std::vector<SubRec> subs;
  std::vector<GroupRec> groups;
  std::vector<int> cluster_group;  ///< per cluster: its chain group, or -1
  std::vector<int> link_body;      ///< per link, -1 when it has no shapes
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
  /// Span side of a cluster (PairSet::Span): its group's first cluster, or itself.
  int Side(int cluster) const {
    const int g = cluster_group[cluster];
    return g >= 0 ? groups[g].clusters.front() : cluster;
  }
};

}  // namespace synergos::collision
