// Tests of the thesis task queries (Table 4.2, docs/experiments.md): the start and goal sets of the
// Assembly, Pouring, Box and Bottle task files (and of the task of the real LEGO recordings),
// drawn as in the experiments (N_c draws through the closed-form IK, server/goals.h), give arm
// configurations that are collision-free in the task's world (grasped objects attached, the
// table), the branch filter changes only the branch, the fast paths of the sampling and of the
// query procedure select exactly what their plain baselines (reference_queries.h) select, and a
// Table 4.2 plan with the task's own synergies (Pouring, Assembly, Box) solves deterministically.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/collision/collision_checker.h"
#include "core/planning/group_checker.h"
#include "core/planning/planner.h"
#include "core/planning/query.h"
#include "core/planning/thread_pool.h"
#include "core/robot/kinematics.h"
#include "core/robot/robot_model.h"
#include "core/synergy/box.h"
#include "core/synergy/storage.h"
#include "server/goals.h"
#include "tests/bench/reference_queries.h"
#include "tests/bench/task_world.h"

namespace synergos::bench {
namespace {

const std::string kRobots = SYNERGOS_TEST_ROBOTS_DIR;

robot::RobotModelPtr Madar() {
  static const robot::RobotModelPtr model =
      robot::RobotModel::Load(kRobots + "/madar/madar.urdf", kRobots + "/madar/madar.groups.xml");
  return model;
}

std::shared_ptr<const synergy::SynergyBox> Box(const std::string& name) {
  const synergy::SynergyModel m = synergy::LoadModel(kRobots + "/madar/models/" + name + ".synm");
  return std::make_shared<const synergy::SynergyBox>(m.zero_order->Box());
}

struct SetCount {
  int sampled = 0, valid = 0, projectable = 0;
  std::map<std::string, int> contacts;
};

// Per set: the IK solutions, those valid at the planning margin, and those whose projection onto
// `box` and the segment to it are valid (conditions (a)-(b) of Section 4.2.2).
SetCount Count(const TaskWorld& tw, const std::vector<Eigen::VectorXd>& set, const synergy::SynergyBox& box) {
  const robot::RobotModelPtr model = Madar();
  const robot::Group& arms = model->FindGroup("arms");
  const Eigen::VectorXd state = model->HomeState();
  planning::GroupChecker gc(tw.world, "arms", state, 0.02);
  collision::CollisionChecker cc(tw.world);
  SetCount c;
  for (const Eigen::VectorXd& q : set) {
    ++c.sampled;
    if (!gc.IsValid(q)) {
      Eigen::VectorXd full = state;
      model->SetGroupValues(arms, q, full);
      for (const collision::Contact& k :
           cc.Contacts(full, *tw.world->AllPairs(), collision::Margin::kPlanning))
        ++c.contacts[k.body_a + "-" + k.body_b];
      continue;
    }
    ++c.valid;
    const Eigen::VectorXd p = box.Project(q);
    if (gc.IsValid(p) && gc.CheckMotion(q, p)) ++c.projectable;
  }
  return c;
}

// The experiments' task sets (SampleTable42Sets).
server::TaskSets Sample(const TaskWorld& tw, const synergy::SynergyBox& box, int draws, std::uint64_t seed) {
  planning::GroupChecker checker(tw.world, "arms", Madar()->HomeState(), 0.02);
  return SampleTable42Sets(Madar(), tw, box, draws, seed, checker);
}

std::string Describe(const SetCount& c) {
  std::ostringstream s;
  s << c.sampled << " sampled, " << c.valid << " valid, " << c.projectable << " projectable;";
  for (const auto& [k, n] : c.contacts) s << " " << k << " x" << n;
  return s.str();
}

class TaskQueries : public ::testing::TestWithParam<std::string> {};

// Every table task's grasps are reachable over the table with MADAR's hands: most draws of both
// sets give a collision-free configuration in the human-like IK branch family, and every one of
// them is collision-free in the task's world (attached objects, table).
TEST_P(TaskQueries, StartAndGoalSetsAreReachableAndCollisionFree) {
  const std::string task = GetParam();
  const TaskWorld tw = BuildTaskWorld(Madar(), kRobots, task);
  const auto box = Box(task == "bottle" ? "assembly" : task);
  const server::TaskSets sets = Sample(tw, *box, 40, 4200);
  const SetCount start = Count(tw, sets.start, *box), goal = Count(tw, sets.goal, *box);
  SCOPED_TRACE("start: " + Describe(start) + " | goal: " + Describe(goal));
  EXPECT_EQ(sets.draws, 40);
  EXPECT_GE(start.sampled, 15) << "of 40 draws";
  EXPECT_GE(goal.sampled, 15) << "of 40 draws";
  EXPECT_EQ(start.valid, start.sampled);
  EXPECT_EQ(goal.valid, goal.sampled);
  EXPECT_EQ(sets.start.size() + static_cast<std::size_t>(sets.unreachable_start), 40u);
}

INSTANTIATE_TEST_SUITE_P(Table42, TaskQueries, ::testing::Values("assembly", "pouring", "box", "bottle"));

// The task of the real LEGO recordings (its queries are in the task file, written from the shared
// data by synergos-recorded-task): the N_c draws of both sets reach collision-free configurations
// over the lowered table, and some of them project onto the recorded LEGO model's B_k with a free
// segment, so the query procedure of Table 4.2 has valid queries.
TEST(TaskQueries, RecordedLegoTaskHasValidQueries) {
  const TaskWorld tw = BuildTaskWorld(Madar(), kRobots, "lego_assembly_recorded");
  ASSERT_GE(tw.task.recordings.queries.size(), 10u);
  const auto box = Box("lego_assembly_recorded");
  const server::TaskSets sets = Sample(tw, *box, 100, 4200);
  const SetCount start = Count(tw, sets.start, *box), goal = Count(tw, sets.goal, *box);
  SCOPED_TRACE("start: " + Describe(start) + " | goal: " + Describe(goal));
  EXPECT_GE(start.sampled, 30) << "of 100 draws";
  EXPECT_GE(goal.sampled, 30) << "of 100 draws";
  EXPECT_EQ(start.valid, start.sampled);
  EXPECT_EQ(goal.valid, goal.sampled);
  EXPECT_GE(start.projectable, 1);
  EXPECT_GE(goal.projectable, 1);
  // The configurations are not the home state: the recorded flange poses moved both arms.
  const Eigen::VectorXd home = Madar()->GetGroupValues(Madar()->FindGroup("arms"), Madar()->HomeState());
  for (const Eigen::VectorXd& q : sets.start) EXPECT_GT((q - home).norm(), 0.1);
}

void ExpectSameVectors(const std::vector<Eigen::VectorXd>& a, const std::vector<Eigen::VectorXd>& b,
                       const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << what << " " << i;  // bit for bit
}

void ExpectSameSets(const server::TaskSets& a, const server::TaskSets& b) {
  ExpectSameVectors(a.start, b.start, "start");
  ExpectSameVectors(a.goal, b.goal, "goal");
  EXPECT_EQ(a.draws, b.draws);
  EXPECT_EQ(a.unreachable_start, b.unreachable_start);
  EXPECT_EQ(a.unreachable_goal, b.unreachable_goal);
  EXPECT_EQ(a.first_reason, b.first_reason);
}

// The task-set sampling (IK branches ranked lazily, arms that collide on their own pruning the
// combinations, the pairs between the arms alone for combinations of clean arms; on one thread and
// with the draws solved on a 2-thread pool) and the query
// procedure (list entries evaluated on a 2-thread pool) give, on fixed seeds, the same sets and the
// same queries bit for bit as their plain baselines: every combination built and checked in full,
// every candidate on one thread. The sets are not trivial: both have members and skipped draws
// where the task has them, and the own box keeps queries.
TEST_P(TaskQueries, FastSamplingAndQuerySelectionEqualThePlainOnes) {
  const std::string task = GetParam();
  const robot::RobotModelPtr model = Madar();
  const robot::Group& arms = model->FindGroup("arms");
  const Eigen::VectorXd home = model->HomeState();
  const TaskWorld tw = BuildTaskWorld(model, kRobots, task);
  const auto own = Box(task == "bottle" ? "assembly" : task);
  const auto other = Box(task == "pouring" ? "box" : "pouring");
  Eigen::VectorXd reference = home;
  model->SetGroupValues(arms, own->mean(), reference);
  planning::ThreadPool pool(2);
  int rejected_draws = 0, selected = 0;
  for (std::uint64_t seed : {4200u, 4201u, 4202u}) {
    SCOPED_TRACE(task + " seed " + std::to_string(seed));
    planning::GroupChecker checker(tw.world, "arms", home, 0.02);
    const server::TaskSets plain = ReferenceSampleTaskSets(
        model, arms, tw.task, home, 100, seed, &reference,
        [&](const Eigen::VectorXd& full) { return checker.IsValid(model->GetGroupValues(arms, full)); });
    const server::TaskSets fast = Sample(tw, *own, 100, seed);
    ExpectSameSets(plain, fast);
    {
      SCOPED_TRACE("draws solved on the 2-thread pool");
      planning::GroupChecker on_pool(tw.world, "arms", home, 0.02);
      ExpectSameSets(plain, SampleTable42Sets(model, tw, *own, 100, seed, on_pool, &pool));
    }
    rejected_draws += fast.unreachable_start + fast.unreachable_goal;
    // The server's form: no filter, the nearest branch of each draw.
    ExpectSameSets(ReferenceSampleTaskSets(model, arms, tw.task, home, 100, seed),
                   server::SampleTaskSets(model, arms, tw.task, home, 100, seed));
    if (fast.start.empty() || fast.goal.empty()) continue;
    const auto starts = planning::ConfigurationSet::List(fast.start);
    const auto goals = planning::ConfigurationSet::List(fast.goal);
    planning::QueryWorkers workers;
    workers.pool = &pool;
    workers.make_checker = [&] {
      return std::make_unique<planning::GroupChecker>(tw.world, "arms", home, 0.02);
    };
    const planning::CancellationToken never;
    for (const synergy::SynergyBox* box :
         {own.get(), other.get(), static_cast<const synergy::SynergyBox*>(nullptr)}) {
      planning::QueryParams params;
      planning::GroupChecker c1(tw.world, "arms", home, 0.02), c2(tw.world, "arms", home, 0.02);
      std::mt19937_64 r1(seed), r2(seed);
      const planning::QuerySelection a =
          ReferenceSelectQueries(starts, goals, box, params, 10, c1, r1, never);
      const planning::QuerySelection b =
          planning::SelectQueries(starts, goals, box, params, 10, c2, r2, never, &workers);
      EXPECT_EQ(c1.collision_checks(), c2.collision_checks() + b.worker_collision_checks);
      EXPECT_EQ(a.num_valid, b.num_valid);
      EXPECT_EQ(a.num_attempts, b.num_attempts);
      EXPECT_EQ(a.start_set_empty, b.start_set_empty);
      EXPECT_EQ(a.goal_set_empty, b.goal_set_empty);
      ASSERT_EQ(a.queries.size(), b.queries.size());
      for (std::size_t i = 0; i < a.queries.size(); ++i) {
        EXPECT_EQ(a.queries[i].start, b.queries[i].start) << i;
        EXPECT_EQ(a.queries[i].goal, b.queries[i].goal) << i;
        EXPECT_EQ(a.queries[i].start_in_box, b.queries[i].start_in_box) << i;
        EXPECT_EQ(a.queries[i].goal_in_box, b.queries[i].goal_in_box) << i;
        EXPECT_EQ(a.queries[i].box_distance, b.queries[i].box_distance) << i;
        EXPECT_EQ(a.queries[i].order, b.queries[i].order) << i;
      }
      EXPECT_EQ(r1(), r2());  // the same draws of the generator
      if (box == own.get()) selected += static_cast<int>(b.queries.size());
    }
  }
  if (task == "pouring") {
    EXPECT_GT(rejected_draws, 0);  // draws whose every combination collides (the bottle in the glass)
    EXPECT_GT(selected, 0);
  }
}

// Without the collision filter each draw takes the nearest branch even when it collides (a UR5
// wrist link in the table, the upper arm against the torso); the filter changes which branch is
// taken, never the flange targets, and never loses a valid draw.
TEST(TaskQueries, BranchFilterOnlyChangesTheBranch) {
  const TaskWorld tw = BuildTaskWorld(Madar(), kRobots, "assembly");
  const robot::Group& arms = Madar()->FindGroup("arms");
  const auto box = Box("assembly");
  Eigen::VectorXd reference = Madar()->HomeState();
  Madar()->SetGroupValues(arms, box->mean(), reference);
  const server::TaskSets plain =
      server::SampleTaskSets(Madar(), arms, tw.task, Madar()->HomeState(), 20, 4200, &reference);
  const server::TaskSets filtered = Sample(tw, *box, 20, 4200);
  ASSERT_EQ(plain.start.size(), 20u);
  ASSERT_EQ(filtered.start.size(), 20u);  // every start draw has a collision-free branch
  robot::Kinematics kin(Madar());
  const int left = Madar()->FindLink("left_flange"), right = Madar()->FindLink("right_flange");
  for (std::size_t i = 0; i < plain.start.size(); ++i) {
    Eigen::VectorXd a = Madar()->HomeState(), b = Madar()->HomeState();
    Madar()->SetGroupValues(arms, plain.start[i], a);
    Madar()->SetGroupValues(arms, filtered.start[i], b);
    const auto pa = kin.ComputeLinkPoses(a), pb = kin.ComputeLinkPoses(b);
    for (int l : {left, right}) {
      EXPECT_TRUE(pa[static_cast<std::size_t>(l)].isApprox(pb[static_cast<std::size_t>(l)], 1e-6)) << i;
    }
  }
  const SetCount p = Count(tw, plain.start, *box), f = Count(tw, filtered.start, *box);
  EXPECT_EQ(f.valid, 20);
  EXPECT_LE(p.valid, f.valid);
}

// A Table 4.2 plan with the task's own synergies (ZOS-RRTConnect in B_k of the task's model, the
// queries selected as in the experiment: N_c = 100 draws, n_c = 10 closest to B_k) solves, in
// deterministic mode twice with the same path, and the path is collision-free. Assembly and Box:
// their demonstrations and the task sets share one IK branch family of MADAR's arms (docs/tasks.md,
// the elbow swivel; Box also its MADAR task geometry), so start and goal are connected inside B_k.
class TaskPlan : public ::testing::TestWithParam<std::string> {};

TEST_P(TaskPlan, OwnSynergiesSolveDeterministically) {
  const std::string task = GetParam();
  const TaskWorld tw = BuildTaskWorld(Madar(), kRobots, task);
  const auto box = Box(task);
  const server::TaskSets sets = Sample(tw, *box, 100, 4200);
  const SetCount start = Count(tw, sets.start, *box), goal = Count(tw, sets.goal, *box);
  ASSERT_GE(start.projectable, 1) << Describe(start);
  ASSERT_GE(goal.projectable, 1) << Describe(goal);
  planning::ThreadPool pool(2);
  planning::MotionPlanner planner(tw.world, pool);
  planning::PlanningRequest q;
  q.group = "arms";
  q.start_state = Madar()->HomeState();
  q.start_set = planning::ConfigurationSet::List(sets.start);
  q.goal = planning::ConfigurationSet::List(sets.goal);
  q.planner = planning::kZosRrtConnect;
  q.box = box;
  q.allowed_time = 30.0;
  q.seed = 11;
  q.deterministic = true;
  q.params.instances = 10;
  q.params.max_iterations = 3000;
  const planning::PlanningResult a = planner.Plan(q);
  ASSERT_EQ(a.status, planning::PlanningStatus::kSolved) << a.message;
  const planning::PlanningResult b = planner.Plan(q);
  ASSERT_EQ(b.status, planning::PlanningStatus::kSolved) << b.message;
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_TRUE(a.path[i].isApprox(b.path[i], 0.0)) << i;
  EXPECT_GT(a.metrics.fraction_in_box, 0.0);
  planning::GroupChecker gc(tw.world, "arms", Madar()->HomeState(), 0.02);
  for (std::size_t i = 0; i < a.path.size(); ++i) {
    EXPECT_TRUE(gc.IsValid(a.path[i])) << i;
    if (i > 0) {
      EXPECT_TRUE(gc.CheckMotion(a.path[i - 1], a.path[i])) << i;
    }
  }
  // The plan's ends are the selected query's: a start and a goal candidate of the task's sets.
  auto among = [](const Eigen::VectorXd& q, const std::vector<Eigen::VectorXd>& set) {
    return std::any_of(set.begin(), set.end(),
                       [&](const Eigen::VectorXd& c) { return c.isApprox(q, 1e-12); });
  };
  EXPECT_TRUE(among(a.path.front(), sets.start));
  EXPECT_TRUE(among(a.path.back(), sets.goal));
}

INSTANTIATE_TEST_SUITE_P(Table42, TaskPlan, ::testing::Values("pouring", "assembly", "box"));

}  // namespace
}  // namespace synergos::bench
