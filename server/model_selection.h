#pragma once
// Choosing synergy models for a task by task likeness (thesis Section 4.2.3 (a)-(d); the rule is
// documented in docs/api.md, "Model auto"): used by Plan's model "auto" and by
// Synergies.SelectForTask.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/robot/robot_model.h"
#include "core/synergy/basis.h"
#include "server/model_registry.h"

namespace synergos::server {

struct RankedModel {
  ModelEntryPtr entry;
  double likeness = 0.0;      ///< L in (0, 1] (may underflow to 0 for far-apart bases)
  double log_likeness = 0.0;  ///< log L, the ranking key
  double fraction_in_box = 0.0;  ///< share of the samples inside the model's B_k; 0 without samples
  bool same_task = false;     ///< the model's task equals the task the call names
};

/// The coordinate kinds of a group (revolute/continuous: angular; prismatic: linear).
std::vector<synergy::CoordinateKind> GroupKinds(const robot::RobotModel& robot, const robot::Group& group);

/// The basis of group configurations (group order, at least 2). @throws InvalidArgument naming
/// `field` for fewer than 2 samples.
synergy::SynergyBasis SampleBasis(const robot::RobotModel& robot, const robot::Group& group,
                                  const std::vector<Eigen::VectorXd>& samples, const std::string& field);

/// (a) the candidates: models of `group` (its joint names, in order) with zero-order synergies,
/// restricted to `names` when not empty (a named model of another group or without zero-order
/// synergies is INVALID_ARGUMENT naming `names_field`; an unknown one NOT_FOUND); (b) models whose
/// task equals `task` (when not empty) first; (c) within each of those two classes by decreasing
/// task likeness L(reference, model zero-order basis) (log L, so far-apart bases still order),
/// ties by name. `samples` (may be empty) give fraction_in_box.
std::vector<RankedModel> RankModels(const ModelRegistry& models, const robot::RobotModel& robot,
                                    const robot::Group& group, const synergy::SynergyBasis& reference,
                                    const std::vector<Eigen::VectorXd>& samples, const std::string& task,
                                    const std::vector<std::string>& names, const std::string& names_field);

}  // namespace synergos::server
