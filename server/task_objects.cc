#include "server/task_objects.h"

#include <algorithm>
#include <memory>

#include "core/common/error.h"
#include "core/tasks/sampling.h"
#include "server/convert.h"

namespace synergos::server {
namespace {

// The links a flange carries, the flange itself left out (an attached object may touch its link).
std::vector<std::string> HandLinks(const robot::RobotModel& robot, const std::string& flange) {
  const int root = robot.FindLink(flange);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < robot.links().size(); ++i) {
    if (static_cast<int>(i) != root && IsCarriedBy(robot, static_cast<int>(i), root)) {
      out.push_back(robot.links()[i].name);
    }
  }
  return out;
}

// A scene object or an attached object of that name.
scene::ObjectPtr FindAnyObject(const scene::Scene& scene, const std::string& name) {
  if (scene::ObjectPtr o = scene.FindObject(name)) return o;
  if (scene::AttachedObjectPtr a = scene.FindAttached(name)) return a->object;
  return nullptr;
}

scene::GeometryPtr ShapeGeometry(const tasks::ShapeSpec& s) {
  if (s.type == "box") return scene::Geometry::Box(s.size);
  if (s.type == "cylinder") return scene::Geometry::Cylinder(s.radius, s.length);
  if (s.type == "sphere") return scene::Geometry::Sphere(s.radius);
  return nullptr;
}

std::string ObjectList(const tasks::Task& task) {
  std::string names;
  for (const tasks::TaskObject& o : task.objects) names += (names.empty() ? "" : ", ") + o.name;
  return names.empty() ? "none" : names;
}

}  // namespace

TaskObjects PlanTaskObjects(const robot::RobotModel& robot, const tasks::Task& task,
                            const scene::Scene& scene, const std::map<std::string, std::string>& bindings,
                            const std::string& field) {
  TaskObjects out;
  const std::string task_field = field + ".task";
  for (const auto& [key, value] : bindings) {
    const std::string f = field + ".scene_objects[" + key + "]";
    if (task.FindObject(key) == nullptr) {
      throw NotFound(f + ": task '" + task.name + "' has no object '" + key +
                     "' (objects: " + ObjectList(task) + ")");
    }
    if (value.empty())
      throw InvalidArgument(f, "expected the name of the scene object that task object '" + key + "' is");
    if (!FindAnyObject(scene, value)) {
      throw NotFound(f + ": no object '" + value + "' in scene '" + scene.name() + "'");
    }
    for (const auto& [other, other_value] : bindings) {
      if (other != key && other_value == value) {
        throw InvalidArgument(f,
                              "scene object '" + value + "' is bound to task object '" + other + "' as well");
      }
    }
  }
  auto scene_name = [&](const tasks::TaskObject& o) {
    const auto it = bindings.find(o.name);
    if (it != bindings.end()) return it->second;
    return o.in_scene && !o.scene_object.empty() ? o.scene_object : o.name;
  };

  scene::ScenePtr task_scene;  // the task's own scene file, read when an object's geometry is needed
  const Eigen::Isometry3d flange_in_hand = tasks::MadarFlangeInHand();
  std::vector<std::string> carried_scene_names;
  for (tasks::Hand hand : {tasks::Hand::kLeft, tasks::Hand::kRight}) {
    const std::string side = tasks::HandName(hand);
    const tasks::HandRequirement& at_start = task.start.hand(hand);
    const tasks::HandRequirement& at_goal = task.goal.hand(hand);
    if (at_start.kind != tasks::HandRequirement::Kind::kGrasp) {
      // Reaching for an object (approach, bookshelf grasp): it stays where the scene has it.
      if (at_goal.kind != tasks::HandRequirement::Kind::kGrasp) continue;
      for (const std::string& g : at_goal.grasps) {
        const tasks::Grasp* grasp = task.FindGrasp(g);
        const tasks::TaskObject* object = grasp ? task.FindObject(grasp->object) : nullptr;
        if (object == nullptr) continue;
        const std::string name = scene_name(*object);
        const std::pair<std::string, std::string> target{side, name};
        if (FindAnyObject(scene, name) &&
            std::find(out.targets.begin(), out.targets.end(), target) == out.targets.end()) {
          out.targets.push_back(target);
        }
      }
      continue;
    }
    if (at_start.grasps.size() != 1) {
      throw InvalidArgument(
          task_field, "task '" + task.name + "': the start set lets the " + side + " hand hold one of " +
                          std::to_string(at_start.grasps.size()) +
                          " grasps; a plan carries each object with one grasp through the motion");
    }
    const tasks::Grasp* grasp = task.FindGrasp(at_start.grasps.front());
    const tasks::TaskObject* object = grasp ? task.FindObject(grasp->object) : nullptr;
    if (object == nullptr) {
      throw FailedPrecondition(task_field + ": task '" + task.name + "': the " + side +
                               " hand's start grasp '" + at_start.grasps.front() +
                               "' names no grasp of an object of the task");
    }
    if (at_goal.kind == tasks::HandRequirement::Kind::kGrasp &&
        !(at_goal.grasps.size() == 1 && at_goal.grasps.front() == grasp->name)) {
      throw InvalidArgument(task_field,
                            "task '" + task.name + "': the " + side + " hand holds grasp '" + grasp->name +
                                "' at the start and another at the goal; a plan carries each object with "
                                "one grasp through the motion (a re-grasp is not one motion)");
    }
    const std::string name = scene_name(*object);
    if (std::find(carried_scene_names.begin(), carried_scene_names.end(), name) !=
        carried_scene_names.end()) {
      throw InvalidArgument(task_field,
                            "task '" + task.name + "': both hands hold '" + name +
                                "'; the planners do not keep the closed chain of one object in two hands");
    }
    carried_scene_names.push_back(name);

    CarriedObject c;
    c.object = object->name;
    c.hand = side;
    c.grasp = grasp->name;
    auto carried = std::make_shared<scene::Object>();
    carried->name = name;
    if (const scene::ObjectPtr copy = FindAnyObject(scene, name)) {
      // The user's object: its geometry, carried instead of where the scene has it.
      c.scene_object = name;
      c.geometry_source = "scene";
      carried->shapes = copy->shapes;
      out.changes.push_back(scene::SceneChange::Remove(name));
    } else if (object->in_scene) {
      if (!task_scene) task_scene = scene::Scene::Load(task.scene_path);
      const scene::ObjectPtr own = task_scene->FindObject(object->scene_object);
      if (!own) {
        throw FailedPrecondition(task_field + ": task '" + task.name + "': its scene file has no object '" +
                                 object->scene_object + "'");
      }
      c.geometry_source = "task_scene";
      carried->shapes = own->shapes;
    } else {
      const scene::GeometryPtr geometry = ShapeGeometry(object->shape);
      if (!geometry) {
        throw FailedPrecondition(task_field + ": task '" + task.name + "': object '" + object->name +
                                 "' has neither a scene object nor a shape");
      }
      c.geometry_source = "task_shape";
      carried->shapes.push_back(scene::ObjectShape{geometry, Eigen::Isometry3d::Identity()});
    }
    // The flange target of a grasp is object * hand_in_object * flange_in_hand (SampleTaskPoses):
    // carried, the object sits at the inverse of that in the flange frame, for every draw.
    carried->pose = (grasp->hand_in_object * flange_in_hand).inverse();
    auto attached = std::make_shared<scene::AttachedObject>();
    attached->object = carried;
    attached->link = side + "_flange";
    attached->touch_links = HandLinks(robot, attached->link);
    out.changes.push_back(scene::SceneChange::AttachNew(carried, attached->link, attached->touch_links));
    c.attached = attached;
    out.carried.push_back(std::move(c));
  }
  // A target that is also carried is no longer in the world.
  out.targets.erase(std::remove_if(out.targets.begin(), out.targets.end(),
                                   [&](const auto& t) {
                                     return std::find(carried_scene_names.begin(), carried_scene_names.end(),
                                                      t.second) != carried_scene_names.end();
                                   }),
                    out.targets.end());
  out.key = "task " + task.name + " " + task.file_sha256;
  for (const auto& [key, value] : bindings) out.key += "\n" + key + "=" + value;
  return out;
}

}  // namespace synergos::server
