#include "server/model_selection.h"

#include <algorithm>
#include <cmath>

#include "core/common/error.h"
#include "core/planning/query.h"
#include "core/synergy/likeness.h"

namespace synergos::server {
namespace {

std::vector<std::string> JointNames(const robot::RobotModel& robot, const robot::Group& group) {
  std::vector<std::string> names;
  for (int v : group.variables) names.push_back(robot.variables()[static_cast<std::size_t>(v)].name);
  return names;
}

}  // namespace

std::vector<synergy::CoordinateKind> GroupKinds(const robot::RobotModel& robot, const robot::Group& group) {
  std::vector<synergy::CoordinateKind> kinds;
  for (int v : group.variables) {
    const robot::Variable& var = robot.variables()[static_cast<std::size_t>(v)];
    kinds.push_back(robot.joints()[static_cast<std::size_t>(var.joint)].kind == robot::JointKind::kPrismatic
                        ? synergy::CoordinateKind::kLinear
                        : synergy::CoordinateKind::kAngular);
  }
  return kinds;
}

synergy::SynergyBasis SampleBasis(const robot::RobotModel& robot, const robot::Group& group,
                                  const std::vector<Eigen::VectorXd>& samples, const std::string& field) {
  if (samples.size() < 2) {
    throw InvalidArgument(field, "expected at least 2 configurations of group '" + group.name + "', got " +
                                     std::to_string(samples.size()));
  }
  Eigen::MatrixXd m(static_cast<Eigen::Index>(samples.size()), static_cast<Eigen::Index>(group.variables.size()));
  for (std::size_t i = 0; i < samples.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = samples[i].transpose();
  return synergy::ComputeBasis(m, GroupKinds(robot, group));
}

std::vector<RankedModel> RankModels(const ModelRegistry& models, const robot::RobotModel& robot,
                                    const robot::Group& group, const synergy::SynergyBasis& reference,
                                    const std::vector<Eigen::VectorXd>& samples, const std::string& task,
                                    const std::vector<std::string>& names, const std::string& names_field) {
  const std::vector<std::string> joints = JointNames(robot, group);
  std::vector<ModelEntryPtr> candidates;
  if (names.empty()) {
    for (const ModelEntryPtr& e : models.List()) {
      if (e->model.provenance.joint_names == joints && e->model.zero_order) candidates.push_back(e);
    }
  } else {
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string field = names_field + "[" + std::to_string(i) + "]";
      ModelEntryPtr e = models.Find(names[i], field);
      if (e->model.provenance.joint_names != joints) {
        throw InvalidArgument(field, "model '" + names[i] + "' is of group '" + e->model.provenance.group_name +
                                         "', not of '" + group.name + "'");
      }
      if (!e->model.zero_order) {
        throw InvalidArgument(field, "model '" + names[i] + "' has no zero-order synergies to compare");
      }
      candidates.push_back(std::move(e));
    }
  }
  std::vector<bool> continuous;
  for (int v : group.variables) {
    continuous.push_back(robot.variables()[static_cast<std::size_t>(v)].topology == robot::Topology::kContinuous);
  }
  std::vector<RankedModel> ranked;
  for (const ModelEntryPtr& e : candidates) {
    RankedModel r;
    r.entry = e;
    r.log_likeness = synergy::LogTaskLikeness(reference, e->model.zero_order->basis);
    r.likeness = std::exp(r.log_likeness);
    r.same_task = !task.empty() && e->model.task == task;
    if (!samples.empty() && e->box) {
      int inside = 0;
      for (const Eigen::VectorXd& q : samples) {
        if (e->box->Contains(planning::AlignToBox(q, *e->box, continuous), 1e-6)) ++inside;
      }
      r.fraction_in_box = static_cast<double>(inside) / static_cast<double>(samples.size());
    }
    ranked.push_back(std::move(r));
  }
  std::stable_sort(ranked.begin(), ranked.end(), [](const RankedModel& a, const RankedModel& b) {
    if (a.same_task != b.same_task) return a.same_task;
    if (a.log_likeness != b.log_likeness) return a.log_likeness > b.log_likeness;
    return a.entry->name < b.entry->name;
  });
  return ranked;
}

}  // namespace synergos::server
