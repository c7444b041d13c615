#pragma once
// Collision and distance queries against a CollisionWorld. A CollisionChecker holds per-thread
// query state (link pose cache, shape transforms, FCL request/result objects): create one per
// thread; any number of checkers share one immutable world. Queries do not allocate after the first
// call (contact reports and motion checks longer than any before them excepted).

#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/collision/collision_world.h"

namespace synergos::collision {

/// Per-query allowed collisions between bodies (by name: links and objects). Resolve once, reuse
/// for many queries.
class AllowedCollisions {
 public:
  explicit AllowedCollisions(const CollisionWorld& world);
  /// Allows contact between `a` and `b`. `b` may be "*" (any body).
  /// @throws NotFound naming an unknown body.
  void Allow(const std::string& a, const std::string& b);
  bool IsAllowed(int body_a, int body_b) const {
    return matrix_[static_cast<std::size_t>(body_a) * n_ + body_b] != 0;
  }
  /// The world whose bodies the names were resolved against.
  const CollisionWorld& world() const { return *world_; }

 private:
  const CollisionWorld* world_;
  std::size_t n_;
  std::vector<char> matrix_;
};

/// A colliding pair, by body name.
struct Contact {
  std::string body_a;
  std::string body_b;
};

/// Result of a minimum-distance query. Distances in metres, 0 when touching or penetrating.
struct DistanceResult {
  double distance = 0.0;
  int body_a = -1;  ///< the closest pair; -1 when one of the sets was empty (distance = +inf)
  int body_b = -1;
};

/// Discretisation of a straight segment in configuration space.
struct MotionParams {
  /// Largest step of any revolute or continuous coordinate between checked states, rad (> 0).
  /// Default 0.02.
  double max_step_rad = 0.02;
  /// Largest step of any prismatic coordinate (the base x, y), metres (> 0). Default 0.01.
  double max_step_m = 0.01;
  /// Also check the start state (planners usually checked it already). Default false.
  bool check_start = false;
};

struct MotionResult {
  bool valid = true;
  /// Where the first collision found lies, as a fraction of the segment in [0, 1]; -1 if valid.
  /// Because states are visited in bisection order this is a colliding point, not necessarily the
  /// earliest one.
  double collision_fraction = -1.0;
  int states_checked = 0;
};

class CollisionChecker {
 public:
  explicit CollisionChecker(CollisionWorldPtr world);
  ~CollisionChecker();
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  const CollisionWorld& world() const { return *world_; }

  /// True when any pair of `pairs` (default: AllPairs) is closer than the margin.
  /// `state` is the full robot state (RobotModel::num_variables()).
  /// @throws InvalidArgument naming "state" for a wrong size or a non-finite value.
  bool InCollision(const Eigen::VectorXd& state, Margin margin = Margin::kPlanning);
  bool InCollision(const Eigen::VectorXd& state, const PairSet& pairs, Margin margin,
                   const AllowedCollisions* allowed = nullptr);

  /// The verdict of InCollision computed the plain way, as the baseline of tests and benchmarks:
  /// every pair of `pairs` and every shape pair, no bounding-volume culling, no closed forms, one
  /// FCL collide call per shape pair on the margin's geometry (the round side grown by the whole
  /// margin, box/cylinder pairs by half each; FCL distance for mesh/octree pairs).
  bool InCollisionPlainFcl(const Eigen::VectorXd& state, const PairSet& pairs, Margin margin);
  /// Every colliding pair of `pairs` the plain way (as InCollisionPlainFcl), as body index pairs
  /// (a < b) in `pairs` order, appended to `out` (cleared first).
  void ContactPairsPlainFcl(const Eigen::VectorXd& state, const PairSet& pairs, Margin margin,
                            std::vector<std::pair<int, int>>& out);

  /// Every colliding pair of `pairs` (for reports, tests and the collision-pairs tool).
  std::vector<Contact> Contacts(const Eigen::VectorXd& state, const PairSet& pairs, Margin margin,
                                const AllowedCollisions* allowed = nullptr);
  /// As Contacts, as body index pairs (a < b), appended to `out` (cleared first).
  void ContactPairs(const Eigen::VectorXd& state, const PairSet& pairs, Margin margin,
                    std::vector<std::pair<int, int>>& out, const AllowedCollisions* allowed = nullptr);

  /// Minimum distance between the bodies of `set_a` and those of `set_b` (body indices; a body in
  /// both sets is not measured against itself; disabled robot pairs and allowed attached-object
  /// contacts are skipped). Exact for sphere/capsule pairs, FCL (GJK) otherwise. Thesis Eq 4.7-4.8:
  /// d(L_q, R_q), d(L_q, O_j).
  /// @throws InvalidArgument for a bad state or a body index out of range.
  DistanceResult MinDistance(const Eigen::VectorXd& state, const std::vector<int>& set_a,
                             const std::vector<int>& set_b);

  /// Checks the straight segment from `from` to `to` (continuous coordinates take the shorter way
  /// round), stepping at most MotionParams' steps, states visited in bisection order (the end,
  /// then the midpoint, then the quarter points, ...) so that a collision is found early. The
  /// start is checked only with `check_start`.
  /// @throws InvalidArgument naming "from"/"to" for bad states, "max_step_rad"/"max_step_m" for
  ///         non-positive steps.
  MotionResult CheckMotion(const Eigen::VectorXd& from, const Eigen::VectorXd& to,
                           const PairSet& pairs, Margin margin, const MotionParams& params = {},
                           const AllowedCollisions* allowed = nullptr);

  /// Link poses of the last query's state (every link brought up to date), for tests.
  const std::vector<Eigen::Isometry3d>& LinkPoses(const Eigen::VectorXd& state);

 private:
  struct State;
  CollisionWorldPtr world_;
  std::unique_ptr<State> s_;
};

}  // namespace synergos::collision
