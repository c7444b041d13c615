#pragma once
// The task-set sampling (server::SampleTaskSets) and the query procedure (planning::SelectQueries)
// computed the plain way, as they were written before their fast paths: every IK branch
// combination built as a full state and sorted, the forward kinematics of the whole robot per
// target, every candidate evaluated on one thread. The baseline of the equivalence tests
// (task_queries_test) and of `synergos-bench t42_queries`, which check that the fast paths select
// exactly the same configurations and queries, and measure the ratio in the same process.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <random>

#include "core/planning/cancel.h"
#include "core/planning/group_checker.h"
#include "core/planning/query.h"
#include "core/robot/robot_model.h"
#include "core/synergy/box.h"
#include "core/tasks/task.h"
#include "server/goals.h"

namespace synergos::bench {

/// server::SampleTaskSets, the plain way (same arguments, same contract).
server::TaskSets ReferenceSampleTaskSets(const robot::RobotModelPtr& robot, const robot::Group& group,
                                         const tasks::Task& task, const Eigen::VectorXd& state, int draws,
                                         std::uint64_t seed,
                                         const Eigen::VectorXd* branch_reference = nullptr,
                                         const std::function<bool(const Eigen::VectorXd&)>& accept = nullptr);

/// planning::SelectQueries, the plain way: one checker, every candidate evaluated in list order.
planning::QuerySelection ReferenceSelectQueries(const planning::ConfigurationSet& start_set,
                                                const planning::ConfigurationSet& goal_set,
                                                const synergy::SynergyBox* box,
                                                const planning::QueryParams& params, int n_c,
                                                planning::GroupChecker& checker, std::mt19937_64& rng,
                                                const planning::CancellationToken& stop);

}  // namespace synergos::bench
