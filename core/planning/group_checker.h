#pragma once
// Validity of a planning group's configurations for one planner instance (one thread): joint
// limits, then collision of the group's pair list (CollisionWorld::GroupPairs) with the other joints
// taken from a fixed full state. The OMPL validity checker and motion validator (ompl_bridge.h) and
// the query sampler (query.h) all check through this class, so they agree on what "valid" means and
// count collision checks the same way.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/collision/collision_checker.h"
#include "core/collision/collision_world.h"
#include "core/planning/cancel.h"
#include "core/robot/robot_model.h"

namespace synergos::planning {

class GroupChecker {
 public:
  /// `base_state` (full robot state) provides the joints outside `group`; its pairs outside the
  /// group must have been checked (GroupPairs' precondition), e.g. by an AllPairs check of the start.
  /// `resolution_rad` (> 0) is the largest step of a revolute or continuous joint between checked
  /// states of a motion; prismatic joints (the base x, y) step at most 0.01 m.
  /// `allowed` (may be null; must be resolved against `world` and outlive this checker): contacts
  /// that do not make a state invalid, e.g. the fingers with a grasped object.
  /// @throws NotFound for an unknown group, InvalidArgument for a bad base state or resolution.
  GroupChecker(collision::CollisionWorldPtr world, const std::string& group,
               const Eigen::VectorXd& base_state, double resolution_rad,
               const collision::AllowedCollisions* allowed = nullptr);
  ~GroupChecker();
  GroupChecker(const GroupChecker&) = delete;
  GroupChecker& operator=(const GroupChecker&) = delete;

  const robot::Group& group() const { return *group_; }
  int size() const { return static_cast<int>(group_->variables.size()); }
  /// True for each group coordinate that is a continuous joint (wrapped, SO2 in OMPL).
  const std::vector<bool>& continuous() const { return continuous_; }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  double resolution() const { return resolution_; }

  /// Bounded coordinates within their limits (1e-9 tolerance) and no collision of the group pairs
  /// under the planning margin. `q` has size() entries (unchecked: hot path).
  bool IsValid(const Eigen::VectorXd& q);
  /// The straight motion q1 -> q2 (continuous coordinates the shorter way round), q2 included and
  /// q1 assumed valid, at most resolution() rad between checked states. Long motions are checked in
  /// chunks of at most kChunkStates states, in bisection order of the chunks (the end first), and
  /// `stop` is polled between chunks: when it says stop the motion is reported invalid, so a planner
  /// blocked in one long check still reacts to a cancel within one chunk (about 0.1-0.5 ms here).
  bool CheckMotion(const Eigen::VectorXd& q1, const Eigen::VectorXd& q2,
                   const CancellationToken* stop = nullptr);
  /// Scans q1 -> q2 from q1 at the same steps as CheckMotion and returns the fraction of the last
  /// valid state before the first invalid one (0 = q1), or exactly 1 when the whole motion is valid.
  /// For OMPL's checkMotion with lastValid.
  double LastValidFraction(const Eigen::VectorXd& q1, const Eigen::VectorXd& q2);

  /// The full robot state for group values `q` (continuous coordinates wrapped to [-π, π)). The
  /// reference stays valid until the next call.
  const Eigen::VectorXd& FullState(const Eigen::VectorXd& q);

  /// Number of single-state collision queries so far (each state of a motion counts one).
  std::int64_t collision_checks() const { return checks_; }

  static constexpr int kChunkStates = 24;

 private:
  bool WithinLimits(const Eigen::VectorXd& q) const;
  void Interpolate(const Eigen::VectorXd& q1, const Eigen::VectorXd& q2, double t,
                   Eigen::VectorXd& out) const;
  int Steps(const Eigen::VectorXd& q1, const Eigen::VectorXd& q2) const;

  collision::CollisionWorldPtr world_;
  const robot::Group* group_ = nullptr;
  const collision::PairSet* pairs_ = nullptr;
  const collision::AllowedCollisions* allowed_ = nullptr;
  std::unique_ptr<collision::CollisionChecker> checker_;
  std::vector<bool> continuous_;
  std::vector<bool> prismatic_;
  Eigen::VectorXd lower_, upper_;
  double resolution_ = 0.02;
  Eigen::VectorXd full_, full_b_;
  Eigen::VectorXd qa_, qb_;
  std::vector<std::pair<int, int>> bisect_;
  std::int64_t checks_ = 0;
};

}  // namespace synergos::planning
