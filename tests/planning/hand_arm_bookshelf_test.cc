// The hand-arm multi-goal planner (thesis Section 5.2.3, Algorithms 13-14) on the task of Section
// 5.2.4: MADAR's right arm and hand grasp the cylinder on the bookshelf with one of the task's 8
// grasps, the real grasp models as B_k (tests/planning/bookshelf_problem.h, docs/experiments.md).

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "core/collision/collision_checker.h"
#include "core/collision/collision_world.h"
#include "core/planning/planner.h"
#include "core/planning/thread_pool.h"
#include "core/robot/robot_model.h"
#include "core/scene/scene.h"
#include "core/synergy/storage.h"
#include "core/tasks/random.h"
#include "core/tasks/sampling.h"
#include "core/tasks/task_file.h"
#include "tests/planning/bookshelf_problem.h"

namespace synergos::planning {
namespace {

const std::string kDir = std::string(SYNERGOS_TEST_ROBOTS_DIR) + "/madar";

std::shared_ptr<const synergy::SynergyBox> ModelBox(const std::string& name) {
  const synergy::SynergyModel m = synergy::LoadModel(kDir + "/models/" + name + ".synm");
  return std::make_shared<const synergy::SynergyBox>(m.zero_order->Box());
}

TEST(HandArmBookshelf, ProperSynergiesSolveTheTaskDeterministically) {
  const auto model = robot::RobotModel::Load(kDir + "/madar.urdf", kDir + "/madar.groups.xml");
  const tasks::Task task = tasks::LoadTask(kDir + "/tasks/bookshelf_grasp.json");
  collision::CollisionParams params;
  params.planning_margin = bookshelf::kPlanningMargin;
  const auto world = collision::CollisionWorld::Build(model, scene::Scene::Load(task.scene_path), params);
  const bookshelf::GraspPostures postures = bookshelf::MapGraspPostures(model, task, model->HomeState());
  tasks::TaskRng rng(5300);
  const tasks::TaskPoses poses = tasks::SampleTaskPoses(task, rng);
  const bookshelf::BookshelfRun run =
      bookshelf::BookshelfGoals(model, world, task, poses, postures, "right_hand_arm");
  // Most of the 8 grasps give a free pre-contact configuration (g2 puts the palm into the shelf).
  ASSERT_GE(run.goals.configurations.size(), 4u);

  PlanningRequest r;
  r.group = "right_hand_arm";
  r.start_state = run.start;
  r.goal = ConfigurationSet::List(run.goals.configurations);
  r.planner = kHandArm;
  r.hand_arm.hand_group = "right_hand";
  r.hand_arm.goal_families = run.goals.families;
  r.hand_arm.pregrasp_box = ModelBox("grasp_pregrasp");
  for (int f = 1; f <= 4; ++f)
    r.hand_arm.family_boxes.push_back(ModelBox("grasp_family" + std::to_string(f)));
  r.allowed_time = 60.0;
  r.seed = 11;
  r.deterministic = true;
  r.params.instances = 2;

  ThreadPool pool(2);
  MotionPlanner planner(world, pool);
  const PlanningResult a = planner.Plan(r);
  const PlanningResult b = planner.Plan(r);
  ASSERT_EQ(a.status, PlanningStatus::kSolved) << a.message;
  ASSERT_EQ(b.status, PlanningStatus::kSolved) << b.message;
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i], b.path[i]) << "state " << i;

  const robot::Group& group = model->FindGroup("right_hand_arm");
  EXPECT_LT((a.path.front() - model->GetGroupValues(group, run.start)).norm(), 1e-12);
  bool ends_on_goal = false;
  for (const Eigen::VectorXd& g : run.goals.configurations) ends_on_goal |= (a.path.back() - g).norm() < 1e-9;
  EXPECT_TRUE(ends_on_goal) << "the path must end at one of the grasp goals";
  // Every segment, all pairs (the shelf, the cylinder, the fingers, the body), at the validation margin.
  collision::CollisionChecker checker(world);
  collision::MotionParams mp;
  mp.max_step_rad = 0.01;
  mp.check_start = true;
  Eigen::VectorXd from = run.start, to = run.start;
  for (std::size_t i = 0; i + 1 < a.path.size(); ++i) {
    model->SetGroupValues(group, a.path[i], from);
    model->SetGroupValues(group, a.path[i + 1], to);
    EXPECT_TRUE(checker.CheckMotion(from, to, *world->AllPairs(), collision::Margin::kValidation, mp).valid)
        << "segment " << i;
  }
}

}  // namespace
}  // namespace synergos::planning
