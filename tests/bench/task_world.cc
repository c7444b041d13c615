#include "tests/bench/task_world.h"

#include <memory>
#include <set>

#include "core/scene/scene.h"
#include "core/tasks/random.h"
#include "core/tasks/sampling.h"
#include "core/tasks/task_file.h"

namespace synergos::bench {

std::vector<std::string> LinksCarriedBy(const robot::RobotModel& robot, const std::string& link) {
  const int root = robot.FindLink(link);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < robot.links().size(); ++i) {
    for (int l = static_cast<int>(i); l >= 0;) {
      if (l == root) {
        out.push_back(robot.links()[i].name);
        break;
      }
      const int j = robot.links()[static_cast<std::size_t>(l)].parent_joint;
      if (j < 0) break;
      l = robot.joints()[static_cast<std::size_t>(j)].parent_link;
    }
  }
  return out;
}

server::TaskSets SampleTable42Sets(const robot::RobotModelPtr& model, const TaskWorld& world,
                                   const synergy::SynergyBox& box, int draws, std::uint64_t seed,
                                   planning::GroupChecker& checker) {
  const robot::Group& arms = model->FindGroup("arms");
  Eigen::VectorXd reference = model->HomeState();
  model->SetGroupValues(arms, box.mean(), reference);
  return server::SampleTaskSets(
      model, arms, world.task, model->HomeState(), draws, seed, &reference,
      [&](const Eigen::VectorXd& full) { return checker.IsValid(model->GetGroupValues(arms, full)); });
}

TaskWorld BuildTaskWorld(const robot::RobotModelPtr& model, const std::string& robots,
                         const std::string& task_name) {
  TaskWorld tw;
  tw.task = tasks::LoadTask(robots + "/madar/tasks/" + task_name + ".json");
  const tasks::Task& task = tw.task;
  const scene::ScenePtr loaded = scene::Scene::Load(task.scene_path);
  std::vector<scene::SceneChange> changes;
  tasks::TaskRng rng(7);
  const tasks::TaskPoses poses = tasks::SampleTaskPoses(task, rng);
  std::set<std::string> handled;
  for (tasks::Hand hand : {tasks::Hand::kLeft, tasks::Hand::kRight}) {
    const tasks::HandTarget& target = poses.start.hand(hand);
    if (!target.present || target.grasp.empty()) continue;
    const tasks::Grasp* grasp = task.FindGrasp(target.grasp);
    const tasks::TaskObject* object = task.FindObject(grasp->object);
    const std::string flange = std::string(tasks::HandName(hand)) + "_flange";
    const Eigen::Isometry3d link_pose = target.flange_world.inverse() * poses.start.objects.at(object->name);
    const std::vector<std::string> touch = LinksCarriedBy(*model, flange);
    if (object->in_scene) {
      changes.push_back(scene::SceneChange::Attach(object->scene_object, flange, link_pose, touch));
    } else {
      auto o = std::make_shared<scene::Object>();
      o->name = object->name;
      o->pose = link_pose;
      const tasks::ShapeSpec& s = object->shape;
      scene::ObjectShape shape;
      shape.geometry = s.type == "box"        ? scene::Geometry::Box(s.size)
                       : s.type == "cylinder" ? scene::Geometry::Cylinder(s.radius, s.length)
                                              : scene::Geometry::Sphere(s.radius);
      o->shapes.push_back(shape);
      changes.push_back(scene::SceneChange::AttachNew(o, flange, touch));
    }
    handled.insert(object->in_scene ? object->scene_object : object->name);
    tw.attached.push_back(object->name + " on " + flange);
  }
  // The table scene holds the objects of every table task at nominal places inside the other
  // tasks' areas: only the furniture stays.
  for (const scene::ObjectPtr& o : loaded->objects()) {
    if (o->name != "table" && !handled.count(o->name)) changes.push_back(scene::SceneChange::Remove(o->name));
  }
  tw.world = collision::CollisionWorld::Build(model, loaded->Apply(changes));
  return tw;
}

}  // namespace synergos::bench
