#pragma once
// Goal and start sets of a Plan call in group configurations (docs/server.md, "Planning"): hand
// poses through the closed-form UR5 inverse kinematics (core/ik), and the start and goal sets of a
// task file (core/tasks) drawn as flange targets and turned into configurations the same way.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/robot/robot_model.h"
#include "core/scene/scene.h"
#include "core/tasks/task.h"

namespace synergos::planning {
class ThreadPool;
}  // namespace synergos::planning

namespace synergos::server {

/// The UR5 arms whose six coordinates `group` contains: "left", "right" or both, in that order.
std::vector<std::string> GroupArms(const robot::RobotModel& robot, const robot::Group& group);

/// The arm ("left" or "right") whose flange carries `link` (the flange itself, the palm, fingers).
/// @throws NotFound naming `field` for an unknown link; InvalidArgument naming `field` for a link
///         no flange carries.
std::string ArmOfLink(const robot::RobotModel& robot, const std::string& link, const std::string& field);

/// A wanted flange pose (world) of one arm.
struct FlangeTarget {
  std::string side;  ///< "left" or "right"
  Eigen::Isometry3d world_flange = Eigen::Isometry3d::Identity();
};

/// Full states reaching every target: `state` with each targeted arm's joints replaced by an IK
/// solution within the limits (other coordinates, the base among them, as in `state`). All
/// combinations of the arms' solutions, nearest to `state` first, at most `max_results`. Empty
/// when an arm cannot reach its target; `reason` (when not null) then says which and why.
std::vector<Eigen::VectorXd> SolveFlangeTargets(const robot::RobotModelPtr& robot,
                                                const std::vector<FlangeTarget>& targets,
                                                const Eigen::VectorXd& state, std::size_t max_results,
                                                std::string* reason);

/// World pose of `link` wanted at `pose` (in `frame`: "world" or empty, a scene frame, or a scene
/// object) turned into the flange's world pose, with the flange -> link transform taken at `state`.
/// @throws NotFound naming `field` for an unknown frame.
FlangeTarget FlangeTargetOfLink(const robot::RobotModelPtr& robot, const scene::Scene& scene,
                                const std::string& link, const Eigen::Isometry3d& pose,
                                const std::string& frame, const Eigen::VectorXd& state,
                                const std::string& field);

/// The start and goal sets of a task, as group configurations over `state`: `draws` queries of
/// SampleTaskPoses (seeded with `seed`), each side's flange target (relative to the robot base,
/// placed on the base of `state`) solved by IK; a draw whose targets cannot be reached is skipped
/// for that set. A set without hand targets is `state`'s group values alone. Of each target's IK
/// solutions (all combinations of the arms' branches) the one nearest to `branch_reference` is
/// taken (full state; null: `state`), e.g. a human-like posture so that every draw uses the arms'
/// human-like branch; with `accept`, the nearest one it accepts (full state), e.g. collision-free.
/// `accept_arm` (optional, used with `accept` when a set targets both arms) only saves calls of
/// `accept`: called with a side ("left" or "right") and a full state `accept` has just rejected, it
/// may return false only when `accept` rejects every state with that arm's joints as in this one,
/// whatever the other arm's (e.g. that arm collides with the body or the scene); the remaining
/// combinations with that arm's solution are then skipped. The sets are the same with or without it.
/// Setup (kinematics, the arms' base poses) is done once per call; per draw only the combination
/// taken is built as a full state.
struct TaskSets {
  std::vector<Eigen::VectorXd> start, goal;  ///< group order
  int draws = 0;
  int unreachable_start = 0, unreachable_goal = 0;
  std::string first_reason;  ///< why the first skipped draw was skipped
};
/// The accept tests of SampleTaskSets (see there), as one worker's own copy.
struct SamplingTests {
  std::function<bool(const Eigen::VectorXd&)> accept;
  std::function<bool(const std::string& side, const Eigen::VectorXd&)> accept_arm;
};

/// Extra threads for SampleTaskSets: the draws' poses are drawn first, in order, on the calling
/// thread; then the draws are solved on `pool` (the caller's tests on the calling worker, those of
/// `make_tests` on each other one); the sets are merged in draw order, so they are those of one
/// thread. `make_tests` must give tests with the same verdicts as the caller's `accept` and
/// `accept_arm` that may run concurrently with them (e.g. each with its own collision checker).
struct SamplingWorkers {
  planning::ThreadPool* pool = nullptr;
  std::function<SamplingTests()> make_tests;
};

/// `workers` (may be null): solve the draws on a pool, see SamplingWorkers. Not used when the
/// caller is a worker of that pool (the draws are then solved on the calling thread).
/// @throws InvalidArgument naming "branch_reference" when it is not a full state.
TaskSets SampleTaskSets(
    const robot::RobotModelPtr& robot, const robot::Group& group, const tasks::Task& task,
    const Eigen::VectorXd& state, int draws, std::uint64_t seed,
    const Eigen::VectorXd* branch_reference = nullptr,
    const std::function<bool(const Eigen::VectorXd&)>& accept = nullptr,
    const std::function<bool(const std::string& side, const Eigen::VectorXd&)>& accept_arm = nullptr,
    const SamplingWorkers* workers = nullptr);

/// Loads `<robots_dir>/<robot>/tasks/<name>.json`. @throws NotFound naming `field`; InvalidArgument
/// for a malformed name (anything but [A-Za-z0-9_-]).
tasks::Task LoadNamedTask(const std::string& robots_dir, const std::string& robot, const std::string& name,
                          const std::string& field);

}  // namespace synergos::server
