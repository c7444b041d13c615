#pragma once
// The objects of a task plan (docs/server.md, "Task goals"): which objects the task's hands carry
// through the motion, and the scene changes that make the plan's own collision world from the
// scene version — each carried object attached to its hand's flange at the task's grasp, the hand's
// links allowed to touch it (MoveIt's attached objects), its copy in the scene left out. The thesis:
// "the manipulated objects are considered to be firmly grasped ... part of the last arm links"
// (Section 4.2.3). The scene version itself is never changed.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/robot/robot_model.h"
#include "core/scene/scene.h"
#include "core/tasks/task.h"

namespace synergos::server {

/// One object a task plan carries.
struct CarriedObject {
  std::string object;        ///< the task's object name
  std::string scene_object;  ///< the scene object left out of the plan's world; empty: none
  /// Where the geometry came from: "scene" (`scene_object`'s shapes), "task_scene" (the object of
  /// the task's own scene file) or "task_shape" (the task file's `shape`).
  std::string geometry_source;
  std::string hand;                   ///< "left" or "right"
  std::string grasp;                  ///< the task's grasp name
  scene::AttachedObjectPtr attached;  ///< as attached in the plan's world (pose relative to `link`)
};

struct TaskObjects {
  std::vector<CarriedObject> carried;
  /// The scene version's scene -> the plan's: per carried object, the removal of its scene copy
  /// (when there is one) and the attachment.
  std::vector<scene::SceneChange> changes;
  /// Objects a hand reaches for without carrying them (a grasp in the goal set only): hand
  /// ("left", "right") and the scene object, when the scene holds it. The plan allows the hand to
  /// touch them; they stay where the scene has them.
  std::vector<std::pair<std::string, std::string>> targets;
  /// Names what `changes` do for this scene (the task file's hash and the bindings), for
  /// SceneVersion::DerivedWorld.
  std::string key;
};

/// The carried and target objects of `task` planned in `scene`. A hand carries an object when the
/// task's start set has it holding a grasp: exactly one grasp, and the goal set (if it holds
/// something with that hand) holds the same grasp. `bindings` (TaskGoal.scene_objects) names the
/// scene object of a task object where it is not the task file's `scene_object` (or its name).
/// @throws NotFound naming `field`.scene_objects[KEY] for an unknown task object or scene object;
///         InvalidArgument naming `field`.scene_objects[KEY] for an empty or doubly bound name, and
///         naming `field`.task for a task whose hands cannot carry their objects through one
///         motion (several start grasps of one hand, another grasp at the goal, one object in both
///         hands).
TaskObjects PlanTaskObjects(const robot::RobotModel& robot, const tasks::Task& task,
                            const scene::Scene& scene, const std::map<std::string, std::string>& bindings,
                            const std::string& field);

}  // namespace synergos::server
