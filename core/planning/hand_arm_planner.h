#pragma once
// The hand-arm multi-goal planner (thesis Section 5.2.3, Algorithms 13-14), and the grasp goals it
// starts from (Alg 14 lines 3-6: IK of each grasp's flange pose, the hand in the grasp's posture).
// OMPL-facing (see ompl_bridge.h).

#include <ompl/base/Planner.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/planning/approach_planner.h"
#include "core/planning/bidirectional_trees.h"
#include "core/planning/ompl_bridge.h"
#include "core/planning/planner.h"
#include "core/robot/robot_model.h"
#include "core/synergy/box.h"

namespace synergos::planning {

/// One grasp G_i = (q^h, χ^h_o) resolved to the world: the flange pose and the closed hand.
struct GraspTarget {
  std::string name;
  int family = 0;                                                  ///< 1..4
  Eigen::Isometry3d flange_world = Eigen::Isometry3d::Identity();  ///< UR5 flange, world frame
  Eigen::VectorXd hand;                                            ///< closed posture, hand group order
};

struct GraspGoals {
  std::vector<Eigen::VectorXd> configurations;  ///< hand_arm group values: arm from IK, hand closed
  std::vector<int> families;                    ///< per configuration
  std::vector<int> target;                      ///< index into the targets, per configuration
  std::vector<std::string> rejected;            ///< "<name>: <reason>" for targets without a solution
};

/// Alg 14 line 4 (INVKIN): for each target, the closed-form UR5 solutions of `arm_group` (its six
/// joints in DH order; the arm base is `<side>_arm_base_link` posed by `state`, side = the arm
/// group's prefix) inside the joint limits, nearest to the state's arm first, at most
/// `solutions_per_grasp` of them; the hand coordinates of `hand_group` set to the target's posture;
/// the result in the order of `group` (which holds both). Collision is the planner's check (line 5).
/// @throws InvalidArgument naming "group", "targets" (hand size) or "solutions_per_grasp".
GraspGoals GraspGoalConfigurations(const robot::RobotModelPtr& model, const std::string& group,
                                   const std::string& arm_group, const std::string& hand_group,
                                   const Eigen::VectorXd& state, const std::vector<GraspTarget>& targets,
                                   int solutions_per_grasp = 1);

/// Algorithm 14 with the EXTEND of Algorithm 13. Graph a: the tree rooted at q_start; graph b: the
/// trees rooted at every valid goal configuration (one per grasp). EXTEND steps at most ε from
/// q_near towards q_proj, q_target with its hand coordinates projected onto the B_k of the root of
/// q_near's tree (the pre-grasp box for the start tree, the grasp family's box for a goal tree; the
/// arm coordinates unchanged), and to q_target itself when it is within ε (lines 2-3). The less
/// greedy connection (lines 11-17): after a graph grew towards q_rand, the graphs are extended in
/// alternation, each one step towards the configuration the other one added last, until they meet
/// (V_a ∩ V_b ≠ ∅) or a step fails; then they swap roles (line 18).
///
/// Goal: ompl::base::GoalStates; `root_families` gives the family of each of its states (same
/// order); states failing the validity checker are not roots (line 5). Runs on GroupStateSpace
/// (`map`). Distances: Euclidean in group coordinates (the thesis's |q_target - q_near|).
/// Parameters (declareParam): "range" ε (rad), "max_iterations" (0 = none).
class HandArmPlanner : public ompl::base::Planner, public PlannerCounters {
 public:
  /// `hand_indices`: the group indices of the hand coordinates the boxes span. Null boxes: no
  /// projection (the no-synergy variant).
  HandArmPlanner(const ompl::base::SpaceInformationPtr& si, const GroupValuesMap& map, std::vector<int> hand_indices,
                 std::shared_ptr<const synergy::SynergyBox> pregrasp_box,
                 std::vector<std::shared_ptr<const synergy::SynergyBox>> family_boxes, std::vector<int> root_families);
  ~HandArmPlanner() override;

  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void setup() override;
  void getPlannerData(ompl::base::PlannerData& data) const override;

  void setRange(double r) { range_ = r; }
  double getRange() const { return range_; }
  void setMaxIterations(unsigned int n) { max_iterations_ = n; }
  unsigned int getMaxIterations() const { return max_iterations_; }

  std::uint64_t iterations() const override { return trees_.stats().iterations; }
  std::size_t tree_nodes() const override { return trees_.num_nodes(); }
  std::uint64_t extend_calls() const { return trees_.stats().extend_calls; }
  std::uint64_t extend_successes() const { return trees_.stats().extend_successes; }
  /// Index into the goal states of the root reached by the last solution, -1 before one.
  int reached_goal() const { return trees_.reached_root(); }

 private:
  using Motion = BidirectionalTrees::Motion;
  Motion* Extend(BidirectionalTrees::Side graph, const Eigen::VectorXd& target, bool& reached);
  const synergy::SynergyBox* BoxOfRoot(int root) const;

  const GroupValuesMap& map_;
  std::vector<int> hand_;
  std::shared_ptr<const synergy::SynergyBox> pregrasp_box_;
  std::vector<std::shared_ptr<const synergy::SynergyBox>> family_boxes_;
  std::vector<int> root_families_;
  double range_ = 1.0;
  unsigned int max_iterations_ = 0;
  BidirectionalTrees trees_;  ///< graph a: the start tree; graph b: the trees of the goal roots
  ompl::base::StateSamplerPtr sampler_;
};

/// For planner.cc: checks PlanningRequest::hand_arm against the group and the goal list.
void ValidateHandArmRequest(const robot::RobotModel& model, const robot::Group& group, const PlanningRequest& r);

/// For planner.cc: the planner of one instance; sets `pdef`'s goal to GoalStates of every
/// configuration of PlanningRequest::goal.
std::shared_ptr<HandArmPlanner> MakeHandArmPlanner(const PlanningRequest& r, const robot::RobotModel& model,
                                                   const robot::Group& group,
                                                   const ompl::base::SpaceInformationPtr& si,
                                                   const GroupValuesMap& map, ompl::base::ProblemDefinition& pdef,
                                                   unsigned int budget);

}  // namespace synergos::planning
