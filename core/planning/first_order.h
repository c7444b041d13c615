#pragma once
// What the first-order-synergy planners share (thesis Section 4.4.2; docs/planning.md, "First-order
// planners"): the direction blend of Eq 4.11 and the adaptive λ of Eq 4.12, state values in group
// order for any of our planning spaces, the vector field seen from OMPL states, and the tree-cell
// projection onto B_k. OMPL-facing (see ompl_bridge.h).

#include <ompl/base/Planner.h>
#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/util/RandomNumbers.h>

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "core/planning/ompl_bridge.h"
#include "core/synergy/box.h"
#include "core/synergy/synergy_tree.h"
#include "core/synergy/vector_field.h"

namespace synergos::planning {

/// λ_min, λ_max of Eq 4.12 (thesis: "no significant changes are observed in v̂_new when λ varies
/// from 0 to λ_min or from λ_max to ∞").
inline constexpr double kLambdaMin = 1e-3;
inline constexpr double kLambdaMax = 1e5;

/// Eq 4.11: v̂_new = ω_rand v̂_rand + ω_field v̂_field with ω_rand, ω_field >= 0 and |v̂_new| = 1, the
/// weights as Ko et al. (2014) relate them to λ and c = v̂_rand·v̂_field (thesis Fig 4.12): with
/// s = (1 - c) / 2, v̂_new makes the angle acos(a) with v̂_field, a = 1 + ln(1 - s(1 - e^{-2λ})) / λ,
/// inside the arc from v̂_field to v̂_rand. λ -> 0 gives v̂_rand (a -> c), λ -> ∞ gives v̂_field (a -> 1).
/// Both inputs unit vectors of the same size; for c = -1 (opposite) the result is v̂_rand.
Eigen::VectorXd BlendDirection(const Eigen::VectorXd& v_rand, const Eigen::VectorXd& v_field, double lambda);

/// Eq 4.12: λ' = λ e^{-1} when the motion collided, else λ e^{1 - 2(1 - δ/ε)^0.3} (δ/ε clamped to
/// [0, 1]); then clamped to [lambda_min, lambda_max].
double UpdateLambda(double lambda, bool collided, double delta, double epsilon, double lambda_min = kLambdaMin,
                    double lambda_max = kLambdaMax);

/// Values of a state in group order, for BkStateSpace / GroupStateSpace (through GroupValuesMap) and
/// for a plain RealVectorStateSpace (its coordinates, for the 2-D examples of Section 4.4.3).
class StateValues {
 public:
  /// @throws InvalidArgument (field "state_space") for any other space.
  explicit StateValues(const ompl::base::StateSpace* space);
  int size() const { return size_; }
  void Get(const ompl::base::State* state, Eigen::VectorXd& q) const;
  /// Writes q into `state`; continuous joints are wrapped (GroupStateSpace), nothing is clamped.
  void Set(const Eigen::VectorXd& q, ompl::base::State* state) const;

 private:
  const GroupValuesMap* map_ = nullptr;
  const ompl::base::StateSpace* space_ = nullptr;
  int size_ = 0;
};

/// A synergy::VectorField as OMPL's VFRRT and VFUpstreamCriterionOptimizationObjective want it
/// (ompl::geometric::VFRRT::VectorField): f at the state's group values. NOTE: OMPL reads states by
/// value location; the orders agree for groups without continuous joints (the arms) and for
/// real-vector spaces. `field` must outlive the function (it is held).
std::function<Eigen::VectorXd(const ompl::base::State*)> StateField(std::shared_ptr<const synergy::VectorField> field,
                                                                     const ompl::base::StateSpace* space);

/// Mean of |f| over `samples` uniform states (Ko et al.'s normalisation of λ by the field's
/// magnitude: λ |f(q)| / mean |f|). Returns 1 when the mean is 0.
double MeanFieldNorm(const synergy::VectorField& field, const ompl::base::SpaceInformation& si,
                     ompl::base::StateSampler& sampler, int samples = 1000);

/// The frame of B_k in which the tree cells of FOS-KPIECE live: q ↦ z = U_kᵀ(q - μ), root cell
/// [-half_sides, half_sides].
struct TreeCellFrame {
  Eigen::VectorXd origin;      ///< μ, n
  Eigen::MatrixXd axes;        ///< U_k, n x k
  Eigen::VectorXd half_sides;  ///< λσ_j, k, > 0
  static TreeCellFrame FromTree(const synergy::SynergyTree& tree);
  static TreeCellFrame FromBox(const synergy::SynergyBox& box);
};

/// The projection of a state onto B_k's coordinates (Fig 4.11-right), cells of side
/// 2 half_sides_j / cells_per_axis (thesis: 20 cells per axis, after Şucan and Kavraki 2012). The grid
/// is not bounded: states projecting outside the box fall into cells of the same size beyond it.
class BoxProjection : public ompl::base::ProjectionEvaluator {
 public:
  /// @throws InvalidArgument naming "frame" (sizes, non-positive sides) or "cells_per_axis" (< 1).
  BoxProjection(const ompl::base::StateSpace* space, TreeCellFrame frame, int cells_per_axis = 20);
  unsigned int getDimension() const override { return static_cast<unsigned int>(frame_.half_sides.size()); }
  void project(const ompl::base::State* state, Eigen::Ref<Eigen::VectorXd> projection) const override;
  void defaultCellSizes() override;
  /// Re-derives the cell sizes for another count (>= 1).
  void SetCellsPerAxis(int cells);
  int cells_per_axis() const { return cells_; }

 private:
  TreeCellFrame frame_;
  StateValues values_;
  int cells_;
  mutable Eigen::VectorXd q_;
};

/// A seed for a planner's own RNG: `seed` when non-zero, else derived from one draw of `sampler`
/// (seeded per instance by SeedSamplers, so the planner is reproducible with it).
std::uint32_t PlannerSeed(std::uint32_t seed, const ompl::base::SpaceInformation& si,
                          ompl::base::StateSampler& sampler);

/// True for the ids MakeFirstOrderPlanner knows.
bool IsFirstOrderPlanner(const std::string& id);

/// For a first-order planner id: `tree` is given and its dimension is the group size `n`.
/// @throws InvalidArgument (field "synergy_tree") otherwise.
void ValidateFirstOrderRequest(const std::string& id, const synergy::SynergyTree* tree, int n);

/// The first-order planners by PlanningRequest::planner id (planner.h): "vf_rrt" (VfRrt),
/// "vf_rrt_original" (VfRrtOriginal), "fos_kpiece" and "fos_bkpiece" (FosKpiece; tree cells in the
/// tree's B_k), all following `tree`'s field, with ε = `range` (> 0; VfRrtOriginal: its range and
/// goal tolerance) and the planner RNG seeded with `seed` (0: from the space's sampler). nullptr for
/// any other id. The iteration budget is the caller's termination condition (one evaluation per
/// iteration).
ompl::base::PlannerPtr MakeFirstOrderPlanner(const std::string& id, const ompl::base::SpaceInformationPtr& si,
                                             const std::shared_ptr<const synergy::SynergyTree>& tree,
                                             double range, std::uint32_t seed);

}  // namespace synergos::planning
