#pragma once
// VF-RRT on a vector field of desired velocities: the thesis's modified planner (adaptive λ) and
// OMPL's VFRRT (Ko et al. 2014) as its baseline. OMPL-facing header (see ompl_bridge.h).

#include <ompl/base/Planner.h>
#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/geometric/planners/rrt/VFRRT.h>
#include <ompl/util/RandomNumbers.h>

#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "core/planning/bidirectional_trees.h"
#include "core/planning/first_order.h"
#include "core/synergy/vector_field.h"

namespace synergos::planning {

/// Modified VF-RRT, thesis Section 4.4.2 (Eq 4.11-4.12; Ko et al. 2014 for the original). An RRT
/// from the start: each iteration samples q_rand (the goal with probability `goal_bias`), takes its
/// nearest tree node q_near, blends v̂_rand = (q_rand - q_near)/|.| with v̂_field = f(q_near)/|f| by
/// Eq 4.11 (BlendDirection, λ scaled by |f(q_near)| / mean |f| as Ko et al. do) and steps ε along
/// the result: q_new = q_near + ε v̂_new. λ starts at λ_max and is updated every iteration by Eq 4.12
/// (UpdateLambda: e^{-1} on a collision, else by δ/ε with δ the distance from q_new to its nearest
/// tree node), clamped to [λ_min, λ_max] = [1e-3, 1e5]: no user-tuned λ_init, E*_ineff, δ_ineff or
/// update period. A node within ε of the goal is joined to it by a checked straight motion (the
/// solution is exact).
///
/// The field is read in group order (StateValues: GroupStateSpace, BkStateSpace or a real-vector
/// space); steps are taken in those coordinates. Random numbers: the space's sampler (seeded per
/// instance by SeedSamplers) and the planner's own RNG, seeded by `seed` or, when 0, from the sampler
/// (PlannerSeed): one instance is reproducible with a fixed iteration budget.
///
/// Parameters (declareParam): "range" ε (> 0; 0 = 0.05 x the space's maximum extent), "goal_bias"
/// [0, 1] (0.05), "lambda_min", "lambda_max", "max_iterations" (0 = none, per solve()), "seed".
///
/// solve() resumes: a later call continues the same tree, λ, goal and generators where the previous
/// call stopped (the time-sliced race), so solves of n1 and n2 iterations grow the tree of one solve
/// of n1 + n2 iterations. clear() starts over.
class VfRrt : public ompl::base::Planner, public PlannerCounters {
 public:
  VfRrt(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const synergy::VectorField> field);
  ~VfRrt() override;

  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void setup() override;
  void getPlannerData(ompl::base::PlannerData& data) const override;

  void setRange(double v) { range_ = v; }
  double getRange() const { return range_; }
  void setGoalBias(double v) { goal_bias_ = v; }
  double getGoalBias() const { return goal_bias_; }
  void setLambdaMin(double v) { lambda_min_ = v; }
  double getLambdaMin() const { return lambda_min_; }
  void setLambdaMax(double v) { lambda_max_ = v; }
  double getLambdaMax() const { return lambda_max_; }
  void setMaxIterations(unsigned int n) { max_iterations_ = n; }
  unsigned int getMaxIterations() const { return max_iterations_; }
  void setSeed(unsigned int s) { seed_ = s; }
  unsigned int getSeed() const { return seed_; }

  /// Iterations of the last solve().
  std::uint64_t iterations() const override { return iterations_; }
  std::size_t tree_nodes() const override;
  /// λ after the last iteration.
  double lambda() const { return lambda_; }
  /// Motions checked and motions found collision-free since clear() (valid motion rate).
  std::uint64_t motions_checked() const { return motions_checked_; }
  std::uint64_t motions_valid() const { return motions_valid_; }

 private:
  struct Motion;
  void FreeMemory();

  std::shared_ptr<const synergy::VectorField> field_;
  std::unique_ptr<StateValues> values_;
  std::shared_ptr<ompl::NearestNeighbors<Motion*>> nn_;
  ompl::base::StateSamplerPtr sampler_;
  ompl::RNG rng_;
  double range_ = 0.0, step_ = 0.0, goal_bias_ = 0.05;
  double lambda_min_ = kLambdaMin, lambda_max_ = kLambdaMax, lambda_ = kLambdaMax;
  double mean_norm_ = 0.0;
  unsigned int max_iterations_ = 0, seed_ = 0;
  std::uint64_t iterations_ = 0, motions_checked_ = 0, motions_valid_ = 0;
  Motion* goal_motion_ = nullptr;
  ompl::base::State* goal_state_ = nullptr;  // the goal, kept for the solves that resume
};

/// OMPL's VFRRT (Ko et al. 2014, the thesis's "original VF-RRT") with λ_init, the exploration
/// setting E*_ineff and the update period N as given. Two additions, nothing else changed: the
/// goal-bias RNG of OMPL's RRT is re-seeded locally (RNG::setLocalSeed) with `seed` or, when 0, from
/// the sampler, so an instance is reproducible; and the goal counts as reached within
/// `goal_tolerance` (0 = the range; OMPL's VFRRT steps along a field-tilted direction and never lands
/// exactly on a goal state), the reached node then joined to the goal state by a checked straight
/// motion. The range defaults to OMPL's (the validity-checking resolution) unless setRange is called.
class VfRrtOriginal : public ompl::geometric::VFRRT {
 public:
  VfRrtOriginal(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const synergy::VectorField> field,
                double exploration = 0.7, double initial_lambda = 1.0, unsigned int update_freq = 100);
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void setup() override;

  void setSeed(unsigned int s) { seed_ = s; }
  unsigned int getSeed() const { return seed_; }
  void setGoalTolerance(double t) { goal_tolerance_ = t; }
  double getGoalTolerance() const { return goal_tolerance_; }

 private:
  unsigned int seed_ = 0;
  double goal_tolerance_ = 0.0;
  bool seeded_ = false;
};

}  // namespace synergos::planning
