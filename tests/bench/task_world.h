#pragma once
// The collision world of a thesis task experiment (Tables 4.2 and 4.10, docs/experiments.md): the
// task's scene without the task's objects (their poses are drawn per query, one world serves every
// query), the grasped objects attached to the flanges at their grasp, the hand's links allowed to
// touch them — the thesis: "the manipulated objects are considered to be firmly grasped ... part of
// the last arm links". Shared by synergos-bench and the tests of the task queries.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/collision/collision_world.h"
#include "core/planning/group_checker.h"
#include "core/planning/thread_pool.h"
#include "core/robot/robot_model.h"
#include "core/synergy/box.h"
#include "core/tasks/task.h"
#include "server/goals.h"

namespace synergos::bench {

/// The links carried by `link` (itself included): the hand of a flange.
std::vector<std::string> LinksCarriedBy(const robot::RobotModel& robot, const std::string& link);

struct TaskWorld {
  tasks::Task task;
  collision::CollisionWorldPtr world;
  std::vector<std::string> attached;  ///< "<object> on <flange>"
};

/// The task sets of a Table 4.2 run (`server::SampleTaskSets`, `draws` = N_c, home state): per
/// draw, of the arms' IK branch combinations the one nearest to the mean of `box` (the human-like
/// branches of the mapped demonstrations, joint values the 2π copies nearest to it) that is
/// collision-free in the task's world. `checker`: group "arms" in `world.world` at `home`. The
/// combinations holding an arm solution that collides on its own (with the body, the scene, itself)
/// are skipped without a full check: the same sets as checking each (task_queries_test). `pool`
/// (may be null): the draws are solved on it (server::SamplingWorkers, each extra thread with its
/// own checkers), the same sets.
server::TaskSets SampleTable42Sets(const robot::RobotModelPtr& model, const TaskWorld& world,
                                   const synergy::SynergyBox& box, int draws, std::uint64_t seed,
                                   planning::GroupChecker& checker, planning::ThreadPool* pool = nullptr);

/// Loads `<robots>/madar/tasks/<task_name>.json` and builds its world for `model`.
TaskWorld BuildTaskWorld(const robot::RobotModelPtr& model, const std::string& robots,
                         const std::string& task_name);

}  // namespace synergos::bench
