#pragma once
// The chapter 5 planners of a Plan call (docs/server.md, "Chapter 5 planners"): PlanRequest.approach
// and PlanRequest.hand_arm turned into planning::ApproachOptions and planning::HandArmOptions, the
// models they name (or "auto" chooses) looked up in the server's registry, and what the hand-arm
// planner reached written back into PlanResult.hand_arm.

#include <string>
#include <vector>

#include "core/planning/planner.h"
#include "core/robot/robot_model.h"
#include "core/scene/scene.h"
#include "server/model_registry.h"
#include "synergos/v1/planning.pb.h"

namespace synergos::server {

/// Planner "approach" (thesis Section 5.1.3): fills `q.approach` (the model's sector tree, its
/// group as the upper body, the leaf boxes' α and β, the table frame of `scene`, the steps) from
/// `r.model` and `r.approach`. Returns the model used.
/// @throws InvalidArgument naming the field (a task goal, steps out of range, a model without base
///         x, y outside its group); NotFound (model, table frame); FailedPrecondition (model "none",
///         a model without a sector tree, no loaded model with one).
ModelEntryPtr PrepareApproach(const ModelRegistry& models, const robot::RobotModel& robot,
                              const robot::Group& group, const scene::Scene& scene, const v1::PlanRequest& r,
                              planning::PlanningRequest& q);

/// What PrepareHandArm resolved, for the result.
struct HandArmPlan {
  std::vector<int> goal_grasp;             ///< per goal configuration: its index in goal.grasps.grasps
  std::string pregrasp_model;              ///< "none" without a box
  std::vector<std::string> family_models;  ///< per family 1..; "none" without a box
};

/// Planner "hand_arm" (thesis Section 5.2.3): fills `q.hand_arm` (hand group of the grasp set's
/// hand, the pre-grasp and family boxes of the named or "auto" models, each goal configuration's
/// family through `goal_grasp`, its grasp index per configuration of `q.goal`).
/// @throws InvalidArgument naming the field (goal not a grasp set, family 0 or beyond
///         family_models, a model of another group); NotFound (model); FailedPrecondition (a model
///         without zero-order synergies).
HandArmPlan PrepareHandArm(const ModelRegistry& models, const robot::RobotModel& robot,
                           const robot::Group& group, const v1::PlanRequest& r,
                           const std::vector<int>& goal_grasp, planning::PlanningRequest& q);

/// PlanResult.hand_arm: the grasp whose goal configuration `path` ends at (group values of `q.goal`)
/// and the models used.
void FillHandArmResult(const HandArmPlan& plan, const planning::PlanningRequest& q,
                       const std::vector<Eigen::VectorXd>& path, const v1::PlanRequest& r,
                       v1::HandArmResult* out);

}  // namespace synergos::server
