#pragma once
// The bridge between a planning group and OMPL (docs/planning.md, "OMPL bridge"). OMPL-facing:
// included by the .cc files of synergos::planning only (planner.h keeps OMPL out of the API).
//
// - GroupStateSpace: the group's configuration space. Bounded joints form one weighted real-vector
//   component with the joint limits as bounds; each continuous joint (the base yaw) is an SO2
//   component. Weights come from Group::distance_weights.
// - BkStateSpace: the k-dimensional box B_k of a SynergyBox (thesis Eq 3.2, Fig 4.3), coordinates
//   z in [-λσ_j, λσ_j], mapped to q = μ + U_k z.
// - GroupValidityChecker / GroupMotionValidator: map a state of either space to group values and
//   check them with the instance's GroupChecker (group_checker.h).
// - SeedSamplers: every sampler allocated from a space draws from an RNG with a local seed.
// - TerminationCondition: an OMPL termination condition polling a CancellationToken.
// - InstallOmplLogHandler: OMPL's console output into core/common/log.h.

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSpace.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/planning/cancel.h"
#include "core/planning/group_checker.h"
#include "core/robot/robot_model.h"
#include "core/synergy/box.h"

namespace synergos::planning {

/// Conversion between the states of a planning space and group values (group order).
class GroupValuesMap {
 public:
  virtual ~GroupValuesMap() = default;
  virtual int group_size() const = 0;
  /// `q` must have group_size() entries (not resized: hot path).
  virtual void ToGroupValues(const ompl::base::State* state, Eigen::VectorXd& q) const = 0;
  /// For B_k: the box coordinates of q's projection onto B_k's flat (clamped into the box).
  virtual void FromGroupValues(const Eigen::VectorXd& q, ompl::base::State* state) const = 0;
};

/// A real-vector space whose distance is sqrt(Σ (w_i Δ_i)²) (per-coordinate weights, e.g. metres
/// of the base against radians).
class WeightedRealVectorStateSpace : public ompl::base::RealVectorStateSpace {
 public:
  explicit WeightedRealVectorStateSpace(std::vector<double> weights);
  double distance(const ompl::base::State* a, const ompl::base::State* b) const override;
  double getMaximumExtent() const override;

 private:
  std::vector<double> weights_;
};

/// The configuration space of one planning group: first a weighted real-vector component of the
/// bounded joints (when the group has any), then one SO2 component per continuous joint. NOTE: OMPL sums the
/// component distances (weighted); within the bounded component the distance is Euclidean (weighted), so a
/// yaw move adds to the arms' Euclidean distance instead of entering its square root.
class GroupStateSpace : public ompl::base::CompoundStateSpace, public GroupValuesMap {
 public:
  GroupStateSpace(const robot::RobotModel& model, const robot::Group& group);
  int group_size() const override { return static_cast<int>(slots_.size()); }
  void ToGroupValues(const ompl::base::State* state, Eigen::VectorXd& q) const override;
  void FromGroupValues(const Eigen::VectorXd& q, ompl::base::State* state) const override;

 private:
  struct Slot {
    int component = 0;
    int index = 0;  ///< within a real-vector component; -1 for SO2
  };
  std::vector<Slot> slots_;
};

/// B_k of a synergy box: a k-dimensional real-vector space (k = box.dimension() >= 1), bounds
/// ±half_widths, q = μ + U_k z (thesis Section 3.1.3, Eq 3.2). The Euclidean distance in z equals
/// the Euclidean distance of the mapped configurations (U_k has orthonormal columns).
class BkStateSpace : public ompl::base::RealVectorStateSpace, public GroupValuesMap {
 public:
  /// @throws InvalidArgument (field "box") for k = 0.
  BkStateSpace(std::shared_ptr<const synergy::SynergyBox> box, std::vector<bool> continuous);
  int group_size() const override { return box_->ambient_dimension(); }
  void ToGroupValues(const ompl::base::State* state, Eigen::VectorXd& q) const override;
  void FromGroupValues(const Eigen::VectorXd& q, ompl::base::State* state) const override;
  const synergy::SynergyBox& box() const { return *box_; }

 private:
  std::shared_ptr<const synergy::SynergyBox> box_;
  std::vector<bool> continuous_;
};

/// Validity through a GroupChecker. One per planner instance (the checker is not thread-safe).
class GroupValidityChecker : public ompl::base::StateValidityChecker {
 public:
  GroupValidityChecker(const ompl::base::SpaceInformationPtr& si, const GroupValuesMap& map,
                       GroupChecker& checker);
  bool isValid(const ompl::base::State* state) const override;

 private:
  const GroupValuesMap& map_;
  GroupChecker& checker_;
  mutable Eigen::VectorXd q_;
};

/// Straight motions through GroupChecker::CheckMotion at the checker's resolution (default
/// 0.02 rad). `stop` is polled inside long motions (see GroupChecker::CheckMotion).
class GroupMotionValidator : public ompl::base::MotionValidator {
 public:
  GroupMotionValidator(const ompl::base::SpaceInformationPtr& si, const GroupValuesMap& map,
                       GroupChecker& checker, const CancellationToken* stop);
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& last_valid) const override;

 private:
  const GroupValuesMap& map_;
  GroupChecker& checker_;
  const CancellationToken* stop_;
  mutable Eigen::VectorXd q1_, q2_;
};

/// Makes every sampler allocated from `space` (and, for a compound space, from each component)
/// draw from an ompl::RNG re-seeded with RNG::setLocalSeed: the j-th sampler allocated from
/// component c gets the seed Mix(seed, c, j). OMPL 1.5 has no per-planner seed: its RNG() draws
/// instance seeds from one process-wide generator (RNG::setSeed), so two threads allocating
/// samplers would interleave. Local seeds keep each planner instance reproducible on its own.
void SeedSamplers(ompl::base::StateSpace& space, std::uint64_t seed);

/// An OMPL termination condition that is true once `token` stops or, with `max_evaluations` > 0,
/// after that many evaluations (OMPL's RRTConnect evaluates it once per iteration: a fixed
/// iteration budget for deterministic runs). Built from a function, so no checker thread is
/// started (unlike Planner::solve(double)). `evaluations` (optional) receives the count.
ompl::base::PlannerTerminationCondition TerminationCondition(const CancellationToken& token,
                                                             std::int64_t max_evaluations = 0,
                                                             std::int64_t* evaluations = nullptr);

/// Routes OMPL's console output into core/common/log.h (OMPL info and debug → Debug, warnings →
/// Warn, errors → Error). Installed once per process; idempotent and thread-safe.
void InstallOmplLogHandler();

/// 32-bit seeds (OMPL's RNG seeds std::mt19937 with 32 bits) derived from a 64-bit seed and
/// indices by SplitMix64.
std::uint64_t MixSeed(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0);

}  // namespace synergos::planning
