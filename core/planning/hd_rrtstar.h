#pragma once
// HD-RRT* (Human-Demonstrated RRT*) and its motion-cost objective. OMPL-facing header (see
// ompl_bridge.h): included by synergos::planning's sources and by code that drives OMPL itself.

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/Planner.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/util/RandomNumbers.h>

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/planning/ompl_bridge.h"
#include "core/planning/planner.h"
#include "core/planning/potential_field.h"

namespace synergos::planning {

/// GroupValuesMap of a plain RealVectorStateSpace whose coordinates are the group values (q = x),
/// e.g. the 2-D configuration space of a planar arm in tests and benchmarks.
class RealVectorValuesMap : public GroupValuesMap {
 public:
  explicit RealVectorValuesMap(int size) : size_(size) {}
  int group_size() const override { return size_; }
  void ToGroupValues(const ompl::base::State* state, Eigen::VectorXd& q) const override;
  void FromGroupValues(const Eigen::VectorXd& q, ompl::base::State* state) const override;

 private:
  int size_;
};

/// The motion cost c(q_i, q_f) of thesis Eq 4.9 as an OMPL objective over a planning space (C, or
/// B_k, or any space with a GroupValuesMap): states are mapped to C and the PotentialField measures
/// the straight motion between them there (in B_k a straight line in z is a straight line in q).
/// Additive (a path costs the sum of its segments), symmetric, state cost 0. The cost-to-go
/// heuristic ω_P |q_1 - q_2| is admissible: c_I, c_D >= 0 because V >= 0.
///
/// Weights: SetWeights, or SetWeightsFromStraightMotion (ω_Γ = 1 / c_Γ(q_start, q_goal), thesis
/// Section 4.3.1), which HdRrtStar calls on its start and goal unless weights were set.
///
/// Not thread-safe (the field holds the instance's distance queries): one per planner instance.
class HdMotionCostObjective : public ompl::base::OptimizationObjective {
 public:
  /// @pre `map` outlives the objective.
  HdMotionCostObjective(const ompl::base::SpaceInformationPtr& si, const GroupValuesMap& map,
                        std::shared_ptr<PotentialField> field);

  ompl::base::Cost stateCost(const ompl::base::State* s) const override;
  ompl::base::Cost motionCost(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  ompl::base::Cost motionCostHeuristic(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool isSymmetric() const override { return true; }

  /// c of Eq 4.9 with V already known at the ends (HdRrtStar keeps V per tree node).
  double MotionCost(const ompl::base::State* s1, double v1, const ompl::base::State* s2, double v2) const;
  /// c_P, c_I, c_D of one motion (unweighted).
  MotionCostTerms MotionTerms(const ompl::base::State* s1, const ompl::base::State* s2) const;

  void SetWeights(const MotionCostWeights& w);
  void SetWeightsFromStraightMotion(const ompl::base::State* start, const ompl::base::State* goal);
  bool has_weights() const { return has_weights_; }
  const MotionCostWeights& weights() const { return weights_; }

  /// V at a state (Eq 4.4 at its configuration in C).
  double Potential(const ompl::base::State* s) const;
  /// ∇V in the planning space's real coordinates (StateSpace::copyToReals order): Jᵀ ∇_q V with J
  /// = ∂q/∂x, the Jacobian of the state-to-configuration map (constant: every map of
  /// ompl_bridge.h is affine; measured once by differences). For B_k, Jᵀ = U_kᵀ.
  void PotentialGradient(const ompl::base::State* s, std::vector<double>& gradient) const;

  PotentialField& field() const { return *field_; }
  const GroupValuesMap& map() const { return map_; }

 private:
  const GroupValuesMap& map_;
  std::shared_ptr<PotentialField> field_;
  MotionCostWeights weights_;
  bool has_weights_ = false;
  mutable Eigen::VectorXd q1_, q2_;
  mutable Eigen::MatrixXd jacobian_;  // n x d, measured on first use
};

/// HD-RRT*, thesis Section 4.3.1 (Algorithms 5-7; Karaman and Frazzoli, 2011; Akgun and Stilman,
/// 2011): RRT* minimising the motion cost of Eq 4.9 over the potential field of Eq 4.4-4.8
/// (HdMotionCostObjective; with any other objective of the problem definition it is an RRT* with
/// the same bias and rejection, and NEWCONF's gradient branches fall back to the plain step).
///
/// Per iteration (Alg 5): q_rand = RANDCONF (with probability `p_bias` once a solution exists, a
/// sample within ε of a uniformly chosen point of the best path, Akgun-Stilman's sampling bias;
/// else the goal with probability `goal_bias`; else uniform). Node rejection (Akgun-Stilman):
/// a sample whose heuristic cost from the start through it to the goal is not below the best
/// solution's cost is discarded, and so is a new node whose cost-to-come plus heuristic cost-to-go
/// is not. BESTEXTEND (Alg 6) with line 2 replaced by NEWCONF (Alg 7): with probability 1 - P_grad
/// a step of at most ε from q_near towards q_rand; with probability P_grad one of: towards q_goal
/// (chosen with probability ω_P / Σω), along -∇V(q_near) (ω_I / Σω), along a random unit vector
/// orthogonal to ∇V(q_near) (ω_D / Σω), each of length ε (at most |q_goal - q_near| towards the
/// goal). BESTPARENT: among the k nearest nodes (k = rewire_factor · e (1 + 1/d) log n) within ε
/// of q_new (Karaman-Frazzoli's near ball is at most the steering step; q_near always), the one
/// giving the lowest cost-to-come whose straight motion is collision-free. REWIRE: every other
/// neighbour is re-parented to q_new when that lowers its cost (costs of its subtree updated).
/// The Eq 4.9 integrals are the expensive part, so both steps compute a neighbour's exact cost
/// only when the admissible lower bound (cost-to-come + ω_P |Δq|) still allows an improvement.
///
/// Anytime: solve() keeps improving until the termination condition, `max_iterations`, or the
/// objective's cost threshold is met (OptimizationObjective::isSatisfied); then it adds the best
/// path (EXACT_SOLUTION) if any. Each improvement is reported to the problem definition's
/// intermediate-solution callback and recorded in cost_history().
///
/// Space: C (GroupStateSpace), B_k (BkStateSpace: the start and goal are q'_start, q'_goal, the
/// field is evaluated at q = μ + U_k z and its gradient enters as U_kᵀ ∇V), or any real-vector
/// space with a map. Steps and gradients are taken in the space's real coordinates; ε is measured
/// in the space's distance (for the arms' unit weights, rad).
///
/// Random numbers: the state sampler (seeded by SeedSamplers) and the planner's own ompl::RNG,
/// seeded by setSeed (RNG::setLocalSeed): a fixed seed and iteration budget reproduce a run.
///
/// Parameters (declareParam): "range" ε (0 = 0.2 x the maximum extent), "p_grad" (thesis 0.1),
/// "p_bias" (thesis 0.1), "goal_bias" (0.05), "rewire_factor" (1.1), "node_rejection" (1),
/// "max_iterations" (0 = none), "seed".
class HdRrtStar : public ompl::base::Planner {
 public:
  explicit HdRrtStar(const ompl::base::SpaceInformationPtr& si);
  ~HdRrtStar() override;

  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void setup() override;
  void getPlannerData(ompl::base::PlannerData& data) const override;

  void setRange(double range) { range_ = range; }
  double getRange() const { return range_; }
  void setGradientProbability(double p) { p_grad_ = p; }
  double getGradientProbability() const { return p_grad_; }
  void setPathBias(double p) { p_bias_ = p; }
  double getPathBias() const { return p_bias_; }
  void setGoalBias(double p) { goal_bias_ = p; }
  double getGoalBias() const { return goal_bias_; }
  void setRewireFactor(double f) { rewire_factor_ = f; }
  double getRewireFactor() const { return rewire_factor_; }
  void setNodeRejection(bool on) { node_rejection_ = on; }
  bool getNodeRejection() const { return node_rejection_; }
  void setMaxIterations(unsigned int n) { max_iterations_ = n; }
  unsigned int getMaxIterations() const { return max_iterations_; }
  /// Seeds the planner's RNG (RNG::setLocalSeed). Call before solve().
  void setSeed(unsigned int seed);
  unsigned int getSeed() const { return seed_; }

  /// One improvement of the best solution.
  struct Improvement {
    double seconds = 0.0;  ///< since the start of solve()
    std::uint64_t iteration = 0;
    double cost = 0.0;
  };
  const std::vector<Improvement>& cost_history() const { return history_; }
  /// Cost of the best solution, +inf when none.
  double best_cost() const;
  /// Seconds from the start of solve() to the first solution, -1 when none.
  double first_solution_seconds() const { return history_.empty() ? -1.0 : history_.front().seconds; }
  /// Iterations of Alg 5's loop in the last solve().
  std::uint64_t iterations() const { return iterations_; }
  std::size_t tree_nodes() const;
  /// Iterations whose extension was collision-free and grew the tree, divided by the iterations
  /// that attempted an extension (samples rejected by the node rejection do not attempt one):
  /// Table 4.6's "valid motion rate". 0 before any attempt.
  double valid_motion_rate() const;
  std::uint64_t rejected_samples() const { return rejected_samples_; }
  std::uint64_t rejected_nodes() const { return rejected_nodes_; }
  std::uint64_t gradient_steps() const { return gradient_steps_; }

 private:
  struct Motion;

  void FreeMemory();
  void SampleNearPath(ompl::base::State* out);
  /// Alg 7. Writes q_new into `out`; false when no step is possible (q_near = target).
  bool NewConf(const Motion* near, const ompl::base::State* q_rand, ompl::base::State* out);
  void StepAlong(const ompl::base::State* from, const std::vector<double>& direction, double length,
                 ompl::base::State* out);
  double EdgeCost(const Motion* a, const ompl::base::State* s, double v) const;
  void UpdateSubtreeCosts(Motion* m);
  void UpdateBest(double elapsed);
  std::vector<const Motion*> BestPath() const;

  double range_ = 0.0;
  double p_grad_ = 0.1;
  double p_bias_ = 0.1;
  double goal_bias_ = 0.05;
  double rewire_factor_ = 1.1;
  bool node_rejection_ = true;
  unsigned int max_iterations_ = 0;
  unsigned int seed_ = 0;

  double step_ = 0.0;
  double k_rrt_ = 0.0;
  std::shared_ptr<ompl::NearestNeighbors<Motion*>> nn_;
  ompl::base::StateSamplerPtr sampler_;
  ompl::base::OptimizationObjectivePtr opt_;
  HdMotionCostObjective* hd_ = nullptr;
  ompl::RNG rng_;
  ompl::base::State* goal_state_ = nullptr;
  Motion* start_motion_ = nullptr;
  std::vector<Motion*> goal_motions_;
  Motion* best_ = nullptr;
  double best_cost_ = 0.0;
  std::vector<Improvement> history_;
  std::uint64_t iterations_ = 0;
  std::uint64_t attempts_ = 0;
  std::uint64_t grown_ = 0;
  std::uint64_t rejected_samples_ = 0;
  std::uint64_t rejected_nodes_ = 0;
  std::uint64_t gradient_steps_ = 0;
};

/// One anytime planner instance of MotionPlanner's race ("hd_rrtstar" or "rrtstar"): the planner,
/// with the objective set on `pdef` (HD-RRT*: HdMotionCostObjective over a PotentialField with
/// request.hd's demonstrations and parameters, goal `goal_in_c`, CollisionArmDistances of the
/// instance's world; RRT*: OMPL's path length), seeded from `seed`, the iteration budget
/// (0 = none) and the cost target (PlanningParams::cost_target as the objective's threshold).
/// `hd` receives the HdRrtStar (null for RRT*).
ompl::base::PlannerPtr MakeAnytimePlanner(const PlanningRequest& request, collision::CollisionWorldPtr world,
                                          const ompl::base::SpaceInformationPtr& si,
                                          const ompl::base::ProblemDefinitionPtr& pdef, const GroupValuesMap& map,
                                          const Eigen::VectorXd& goal_in_c, const std::vector<bool>& continuous,
                                          std::uint64_t seed, int budget, HdRrtStar** hd);

/// True for the anytime planner ids (kHdRrtStar, kRrtStar).
bool IsAnytimePlanner(const std::string& id);

/// The checks of request.hd for MotionPlanner::Plan (group size `n`).
/// @throws InvalidArgument naming the field.
void ValidateHdRequest(const PlanningRequest& request, int n);

}  // namespace synergos::planning
