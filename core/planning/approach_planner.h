#pragma once
// The approach planner for base and upper body (thesis Section 5.1.3, Algorithm 12). OMPL-facing
// (see ompl_bridge.h): included by synergos::planning's sources and by code that drives OMPL itself.

#include <ompl/base/Planner.h>

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/planning/bidirectional_trees.h"
#include "core/planning/ompl_bridge.h"
#include "core/planning/planner.h"
#include "core/synergy/box.h"
#include "core/synergy/sector_tree.h"

namespace synergos::planning {

/// Where χ and θ sit in the planning group, and the B_k of every sector-tree leaf.
struct ApproachLayout {
  int base_x = -1, base_y = -1;  ///< group indices of χ
  std::vector<int> upper_body;   ///< group index of each θ coordinate, in the sector tree's order
  std::vector<int> others;       ///< group coordinates in neither (stepped like θ, never projected)
  std::vector<bool> upper_body_continuous;  ///< per θ coordinate
  std::vector<std::shared_ptr<const synergy::SynergyBox>> leaf_boxes;  ///< B_k(leaf)
};

/// Builds the layout for `group` (the planning group) and the options.
/// @throws InvalidArgument naming "approach.sector_tree", "approach.upper_body_group",
///         "approach.base_range", "approach.upper_body_range" or "group".
ApproachLayout MakeApproachLayout(const robot::RobotModel& model, const robot::Group& group,
                                  const ApproachOptions& options);

/// RRT-Connect (Alg 2 and 4) whose EXTEND is Algorithm 12: from q_near (line 1) the base position
/// steps at most ε_χ towards χ_target (line 2); θ steps at most ε_θ from θ_near towards
/// PROJECT(θ_target, B_k(χ_new)), the projection onto the B_k of the sector-tree leaf that holds
/// χ_new (lines 3-4); q_new is kept when the straight motion q_near -> q_new is collision-free
/// (lines 6-8). The sector lookup uses χ_new in the table frame (ApproachOptions::table_pose);
/// continuous θ coordinates (the torso = base yaw) are moved by whole turns next to the box mean
/// before projecting, and step the shorter way.
///
/// Deviation (documented): when q_target is within ε_χ (base) and ε_θ (the rest) of q_near, q_new
/// = q_target, as in Algorithm 13 line 2-3, so that CONNECT can reach a node whose θ lies off the
/// B_k of the sector it is approached from (the start and goal are not projected).
///
/// Runs on a SpaceInformation over GroupStateSpace (`map`). Parameters (declareParam):
/// "base_range" ε_χ (m), "upper_body_range" ε_θ (rad), "max_iterations" (0 = none).
class ApproachPlanner : public ompl::base::Planner, public PlannerCounters {
 public:
  ApproachPlanner(const ompl::base::SpaceInformationPtr& si, const GroupValuesMap& map,
                  std::shared_ptr<const ApproachLayout> layout,
                  std::shared_ptr<const synergy::SectorTree> sector_tree, const Eigen::Vector3d& table_pose);
  ~ApproachPlanner() override;

  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void setup() override;
  void getPlannerData(ompl::base::PlannerData& data) const override;

  void setBaseRange(double r) { base_range_ = r; }
  double getBaseRange() const { return base_range_; }
  void setUpperBodyRange(double r) { upper_body_range_ = r; }
  double getUpperBodyRange() const { return upper_body_range_; }
  void setMaxIterations(unsigned int n) { max_iterations_ = n; }
  unsigned int getMaxIterations() const { return max_iterations_; }

  std::uint64_t iterations() const override { return trees_.stats().iterations; }
  std::size_t tree_nodes() const override { return trees_.num_nodes(); }
  /// EXTEND calls of the last solve() and how many added a node (the valid motion rate).
  std::uint64_t extend_calls() const { return trees_.stats().extend_calls; }
  std::uint64_t extend_successes() const { return trees_.stats().extend_successes; }

  /// Algorithm 12 lines 2-5 on group values: q_new from q_near towards q_target. Exposed for tests.
  Eigen::VectorXd Steer(const Eigen::VectorXd& q_near, const Eigen::VectorXd& q_target) const;

 private:
  using Motion = BidirectionalTrees::Motion;
  Motion* Extend(BidirectionalTrees::Side side, const Eigen::VectorXd& target, bool& reached);

  const GroupValuesMap& map_;
  std::shared_ptr<const ApproachLayout> layout_;
  std::shared_ptr<const synergy::SectorTree> tree_;
  Eigen::Vector3d table_pose_;
  double base_range_ = 0.3;
  double upper_body_range_ = 1.0;
  unsigned int max_iterations_ = 0;
  BidirectionalTrees trees_;
  ompl::base::StateSamplerPtr sampler_;
};

/// For planner.cc: checks PlanningRequest::approach (throws as MakeApproachLayout).
void ValidateApproachRequest(const robot::RobotModel& model, const robot::Group& group, const PlanningRequest& r);

/// For planner.cc: the planner of one instance (ε_θ = 0 takes PlanningParams::range).
std::shared_ptr<ApproachPlanner> MakeApproachPlanner(const PlanningRequest& r, const robot::RobotModel& model,
                                                     const robot::Group& group,
                                                     const ompl::base::SpaceInformationPtr& si,
                                                     const GroupValuesMap& map, unsigned int budget);

}  // namespace synergos::planning
