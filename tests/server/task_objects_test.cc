// The objects of a task plan (server/task_objects.h, docs/server.md "Task goals"): which objects a
// task's hands carry, where their geometry comes from, the attachment at the grasp, the bindings
// to scene objects and the tasks whose hands cannot carry one object through one motion.

#include "server/task_objects.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/common/error.h"
#include "core/scene/scene.h"
#include "core/tasks/random.h"
#include "core/tasks/sampling.h"
#include "core/tasks/task_file.h"

namespace synergos::server {
namespace {

const std::string kRobots = SYNERGOS_TEST_ROBOTS_DIR;

robot::RobotModelPtr Madar() {
  static robot::RobotModelPtr model =
      robot::RobotModel::Load(kRobots + "/madar/madar.urdf", kRobots + "/madar/madar.groups.xml");
  return model;
}

tasks::Task Task(const std::string& name) {
  return tasks::LoadTask(kRobots + "/madar/tasks/" + name + ".json");
}

scene::ScenePtr Table() {
  return scene::Scene::Load(kRobots + "/madar/scenes/table.json");
}

const CarriedObject* Find(const TaskObjects& t, const std::string& object) {
  for (const CarriedObject& c : t.carried) {
    if (c.object == object) return &c;
  }
  return nullptr;
}

template <typename E, typename F>
std::string ThrownMessage(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "nothing (of the expected type) was thrown";
  return {};
}

TEST(TaskObjects, PouringCarriesTheSceneCopiesAtTheGrasp) {
  const tasks::Task task = Task("pouring");
  const scene::ScenePtr table = Table();
  const TaskObjects t = PlanTaskObjects(*Madar(), task, *table, {}, "goal.task");
  ASSERT_EQ(t.carried.size(), 2u);
  const CarriedObject* bottle = Find(t, "bottle");
  const CarriedObject* glass = Find(t, "glass");
  ASSERT_TRUE(bottle && glass);
  EXPECT_EQ(bottle->hand, "left");
  EXPECT_EQ(bottle->grasp, "bottle_side_wrap");
  EXPECT_EQ(bottle->scene_object, "bottle");
  EXPECT_EQ(bottle->geometry_source, "scene");
  EXPECT_EQ(glass->hand, "right");
  EXPECT_EQ(bottle->attached->link, "left_flange");
  EXPECT_EQ(glass->attached->link, "right_flange");
  // The bottle's two shapes (body and neck), the scene's.
  EXPECT_EQ(bottle->attached->object->shapes.size(), table->FindObject("bottle")->shapes.size());
  const std::vector<std::string>& touch = bottle->attached->touch_links;
  EXPECT_NE(std::find(touch.begin(), touch.end(), "left_palm_link"), touch.end());
  EXPECT_EQ(std::find(touch.begin(), touch.end(), "right_palm_link"), touch.end());
  EXPECT_TRUE(t.targets.empty());

  // The attachment puts the object where every draw's flange target says it is.
  tasks::TaskRng rng(11);
  for (int i = 0; i < 5; ++i) {
    const tasks::TaskPoses poses = tasks::SampleTaskPoses(task, rng);
    for (const tasks::SetPoses* set : {&poses.start, &poses.goal}) {
      const Eigen::Isometry3d object = set->left.flange_world * bottle->attached->object->pose;
      EXPECT_LT((object.matrix() - set->objects.at("bottle").matrix()).norm(), 1e-9);
    }
  }

  // The plan's scene: the copies left out, the objects attached; the version's scene unchanged.
  const scene::ScenePtr planned = table->Apply(t.changes);
  EXPECT_FALSE(planned->FindObject("bottle"));
  EXPECT_FALSE(planned->FindObject("glass"));
  ASSERT_TRUE(planned->FindAttached("bottle"));
  EXPECT_EQ(planned->FindAttached("bottle")->link, "left_flange");
  EXPECT_TRUE(planned->FindObject("assembly_can"));  // other objects stay obstacles
  EXPECT_TRUE(table->FindObject("bottle"));
}

TEST(TaskObjects, GeometryFromTheTaskWhenTheSceneHasNoCopy) {
  // Bottle: the scene's bottle in the right hand; the cap is no scene object (a task shape).
  const TaskObjects b = PlanTaskObjects(*Madar(), Task("bottle"), *scene::Scene::Empty(), {}, "goal.task");
  ASSERT_EQ(b.carried.size(), 2u);
  EXPECT_EQ(Find(b, "bottle")->geometry_source, "task_scene");
  EXPECT_TRUE(Find(b, "bottle")->scene_object.empty());
  EXPECT_EQ(Find(b, "bottle_cap")->geometry_source, "task_shape");
  ASSERT_EQ(Find(b, "bottle_cap")->attached->object->shapes.size(), 1u);
  EXPECT_EQ(Find(b, "bottle_cap")->attached->object->shapes[0].geometry->type,
            scene::GeometryType::kCylinder);
  // Nothing to leave out: the changes only attach.
  for (const scene::SceneChange& c : b.changes) EXPECT_EQ(c.kind, scene::SceneChange::Kind::kAttach);
}

TEST(TaskObjects, ReachedForObjectsStayAndTasksWithoutGraspsCarryNothing) {
  // The bookshelf grasp reaches for the cylinder: not carried, a target of the right hand.
  const scene::ScenePtr shelf = scene::Scene::Load(kRobots + "/madar/scenes/bookshelf.json");
  const TaskObjects g = PlanTaskObjects(*Madar(), Task("bookshelf_grasp"), *shelf, {}, "goal.task");
  EXPECT_TRUE(g.carried.empty());
  EXPECT_TRUE(g.changes.empty());
  ASSERT_EQ(g.targets.size(), 1u);
  EXPECT_EQ(g.targets[0].first, "right");
  EXPECT_EQ(g.targets[0].second, "target_cylinder");
  // Free movement: hand poses only.
  const TaskObjects f = PlanTaskObjects(*Madar(), Task("free_movement"), *Table(), {}, "goal.task");
  EXPECT_TRUE(f.carried.empty() && f.changes.empty() && f.targets.empty());
}

TEST(TaskObjects, BindingsNameTheSceneObject) {
  const scene::ScenePtr table = Table();
  const TaskObjects t =
      PlanTaskObjects(*Madar(), Task("pouring"), *table, {{"bottle", "assembly_can"}}, "goal.task");
  EXPECT_EQ(Find(t, "bottle")->scene_object, "assembly_can");
  EXPECT_EQ(Find(t, "bottle")->attached->object->name, "assembly_can");
  EXPECT_EQ(Find(t, "bottle")->attached->object->shapes.size(), 1u);  // the can's one cylinder
  const TaskObjects other = PlanTaskObjects(*Madar(), Task("pouring"), *table, {}, "goal.task");
  EXPECT_NE(t.key, other.key);

  const tasks::Task pouring = Task("pouring");
  std::string m = ThrownMessage<NotFound>([&] {
    PlanTaskObjects(*Madar(), pouring, *table, {{"nope", "bottle"}}, "goal.task");
  });
  EXPECT_NE(m.find("goal.task.scene_objects[nope]"), std::string::npos) << m;
  m = ThrownMessage<NotFound>([&] {
    PlanTaskObjects(*Madar(), pouring, *table, {{"bottle", "no_such_object"}}, "goal.task");
  });
  EXPECT_NE(m.find("goal.task.scene_objects[bottle]"), std::string::npos) << m;
  m = ThrownMessage<InvalidArgument>([&] {
    PlanTaskObjects(*Madar(), pouring, *table, {{"bottle", ""}}, "goal.task");
  });
  EXPECT_NE(m.find("goal.task.scene_objects[bottle]"), std::string::npos) << m;
  m = ThrownMessage<InvalidArgument>([&] {
    PlanTaskObjects(*Madar(), pouring, *table, {{"bottle", "table"}, {"glass", "table"}}, "goal.task");
  });
  EXPECT_NE(m.find("goal.task.scene_objects["), std::string::npos) << m;
}

TEST(TaskObjects, TasksThatCannotCarryThroughOneMotionAreRefused) {
  const scene::ScenePtr table = Table();
  tasks::Task two = Task("pouring");
  two.start.left.grasps = {"bottle_side_wrap", "bottle_side_wrap"};
  std::string m =
      ThrownMessage<InvalidArgument>([&] { PlanTaskObjects(*Madar(), two, *table, {}, "goal.task"); });
  EXPECT_NE(m.find("goal.task.task"), std::string::npos) << m;

  tasks::Task regrasp = Task("pouring");
  regrasp.goal.left.grasps = {"glass_side_wrap"};
  m = ThrownMessage<InvalidArgument>([&] { PlanTaskObjects(*Madar(), regrasp, *table, {}, "goal.task"); });
  EXPECT_NE(m.find("another at the goal"), std::string::npos) << m;

  tasks::Task both = Task("pouring");
  both.start.right.grasps = {"bottle_side_wrap"};
  both.goal.right.grasps = {"bottle_side_wrap"};
  m = ThrownMessage<InvalidArgument>([&] { PlanTaskObjects(*Madar(), both, *table, {}, "goal.task"); });
  EXPECT_NE(m.find("both hands"), std::string::npos) << m;

  // Released at the goal (no grasp there): carried through the motion.
  tasks::Task release = Task("pouring");
  release.goal.left = tasks::HandRequirement{};
  EXPECT_EQ(PlanTaskObjects(*Madar(), release, *table, {}, "goal.task").carried.size(), 2u);
}

}  // namespace
}  // namespace synergos::server
