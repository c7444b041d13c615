// HD-RRT* (thesis Section 4.3): the potential field and motion cost (Eq 4.4-4.9), the planner on the
// planar 2-link arm of Fig 4.8 / Table 4.5 (determinism, anytime cost decrease, closeness to the
// demonstrations against RRT*, cancel), and on MADAR's arms through MotionPlanner in C and in B_k
// (valid paths, anytime racing to the deadline, cost target, cancel, the RRT* baseline).

#include <gtest/gtest.h>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>

#include <chrono>
#include <cstdio>
#include <random>
#include <thread>

#include "core/collision/collision_checker.h"
#include "core/collision/collision_world.h"
#include "core/planning/hd_rrtstar.h"
#include "core/planning/ompl_bridge.h"
#include "core/planning/planner.h"
#include "core/planning/potential_field.h"
#include "core/robot/robot_model.h"
#include "core/scene/scene.h"
#include "core/synergy/basis.h"
#include "core/synergy/box.h"
#include "tests/planning/planar_arm.h"

namespace synergos::planning {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// ---- potential field --------------------------------------------------------------------------

PotentialField PlanarField(const planar::PlanarArm& arm) {
  return PotentialField(arm.goal, arm.Demonstrations(), PotentialFieldParams{},
                        std::make_shared<planar::PlanarArmDistances>(arm));
}

TEST(PotentialField, TermsFollowEquations) {
  const planar::PlanarArm arm;
  PotentialField field = PlanarField(arm);
  const PotentialFieldParams p;
  // At the goal V_goal = 0; the goal lies on every demonstration, so V_paths = 0 too.
  const auto at_goal = field.Evaluate(arm.goal);
  EXPECT_NEAR(at_goal.goal, 0.0, 1e-15);
  EXPECT_NEAR(at_goal.paths, 0.0, 1e-15);
  EXPECT_EQ(at_goal.arms, 0.0);  // one arm: no Eq 4.7 term
  EXPECT_GT(at_goal.obstacles, 0.0);
  // Eq 4.5 and 4.6 by hand at a point off the demonstrations.
  const Eigen::Vector2d q(-1.0, -1.0);
  const auto t = field.Evaluate(q);
  EXPECT_NEAR(t.goal, p.lambda_goal * (1 - std::exp(-p.sigma_goal * (q - Eigen::Vector2d(arm.goal)).squaredNorm())),
              1e-14);
  double paths = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double d = field.DistanceToDemonstration(q, i);
    paths += p.lambda_path / 3 * (1 - std::exp(-p.sigma_path * d * d));
  }
  EXPECT_NEAR(t.paths, paths, 1e-14);
  // The demonstrations form a valley: V on a demonstration is below V beside it.
  const Eigen::Vector2d on(-0.15, 2.1), off(-0.15, 2.9);
  EXPECT_LT(field.Evaluate(on).paths, field.Evaluate(off).paths);
  // Eq 4.8: a disc close to the arm raises V_obs.
  planar::PlanarArmDistances d(arm);
  WorkspaceDistanceValues wd;
  d.Compute(q, wd);
  double obs = 0.0;
  for (double x : wd.arm_obstacle) obs += std::exp(-p.sigma_obstacle * x * x);
  EXPECT_NEAR(t.obstacles, p.lambda_obstacle / 3 * obs, 1e-14);
}

TEST(PotentialField, GradientMatchesDifferences) {
  const planar::PlanarArm arm;
  PotentialField field = PlanarField(arm);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector2d q(u(rng), u(rng));
    if (!arm.Valid(q)) continue;  // inside a disc the distance is clamped to 0
    const Eigen::VectorXd g = field.Gradient(q);
    Eigen::VectorXd fd(2);
    for (int i = 0; i < 2; ++i) {
      Eigen::VectorXd a = q, b = q;
      a[i] += 1e-6;
      b[i] -= 1e-6;
      fd[i] = (field.Value(a) - field.Value(b)) / 2e-6;
    }
    EXPECT_LT((g - fd).norm(), 1e-4 * std::max(1.0, fd.norm())) << "at " << q.transpose();
  }
}

TEST(PotentialField, MotionCostAndWeights) {
  const planar::PlanarArm arm;
  PotentialField field = PlanarField(arm);
  const Eigen::VectorXd a = arm.start, c = arm.goal;
  const Eigen::VectorXd b = 0.5 * (a + c);
  const MotionCostTerms ac = field.MotionCost(a, c);
  const MotionCostTerms ab = field.MotionCost(a, b), bc = field.MotionCost(b, c);
  EXPECT_NEAR(ac.length, (c - a).norm(), 1e-12);
  EXPECT_NEAR(ab.length + bc.length, ac.length, 1e-12);
  EXPECT_NEAR(ab.integral + bc.integral, ac.integral, 1e-3 * ac.integral);
  EXPECT_NEAR(ab.variation + bc.variation, ac.variation, 1e-3 * ac.variation + 1e-9);
  EXPECT_GT(ac.integral, 0.0);
  EXPECT_GT(ac.variation, 0.0);
  // ω_Γ = 1 / c_Γ(q_start, q_goal): the straight motion costs 1 per term.
  const MotionCostWeights w = WeightsFromStraightMotion(ac);
  EXPECT_NEAR(WeightedCost(ac, w), 3.0, 1e-12);
  EXPECT_EQ(WeightsFromStraightMotion(MotionCostTerms{1.0, 0.0, 2.0}).integral, 0.0);
  // Constant V along a motion: c_D = 0, c_I = V L.
  PotentialFieldParams only_goal;
  only_goal.lambda_path = 0;
  PotentialField flat(Eigen::Vector2d(0, 0), {}, only_goal);
  const MotionCostTerms circle = flat.MotionCost(Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1e-9));
  EXPECT_NEAR(circle.variation, 0.0, 1e-12);
  EXPECT_THROW(PotentialField(Eigen::Vector2d(0, 0), {{Eigen::Vector3d(0, 0, 0)}}), InvalidArgument);
  PotentialFieldParams bad;
  bad.sigma_path = -1;
  EXPECT_THROW(PotentialField(Eigen::Vector2d(0, 0), {}, bad), InvalidArgument);
}

// ---- the planar arm (Fig 4.8, Table 4.5) ----------------------------------------------------------

struct PlanarRun {
  ob::PlannerStatus status;
  std::vector<Eigen::VectorXd> path;
  double cost = 0.0;  ///< HD cost (Eq 4.9, weights from the straight motion)
  double mean_distance = 0.0;
  std::vector<HdRrtStar::Improvement> history;
  std::uint64_t iterations = 0;
  double seconds = 0.0;
};

std::vector<Eigen::VectorXd> ToPath(const ob::ProblemDefinitionPtr& pdef) {
  std::vector<Eigen::VectorXd> path;
  auto& p = static_cast<og::PathGeometric&>(*pdef->getSolutionPath());
  for (const ob::State* s : p.getStates()) {
    const double* x = s->as<ob::RealVectorStateSpace::StateType>()->values;
    path.push_back(Eigen::Vector2d(x[0], x[1]));
  }
  return path;
}

/// `hd`: HD-RRT*, else OMPL's RRT* (path length). Both ε = 0.3 rad, the same sampler seed.
PlanarRun RunPlanar(bool hd, std::uint64_t seed, unsigned int iterations, double seconds = 60.0,
                    const CancellationToken* cancel = nullptr) {
  InstallOmplLogHandler();
  const planar::PlanarArm arm;
  auto si = planar::MakeSpaceInformation(arm);
  SeedSamplers(*si->getStateSpace(), seed);
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(si->getStateSpace()), goal(si->getStateSpace());
  RealVectorValuesMap map(2);
  map.FromGroupValues(arm.start, start.get());
  map.FromGroupValues(arm.goal, goal.get());
  pdef->setStartAndGoalStates(start, goal);
  ob::PlannerPtr planner;
  HdRrtStar* hd_planner = nullptr;
  if (hd) {
    auto field = std::make_shared<PotentialField>(PlanarField(arm));
    pdef->setOptimizationObjective(std::make_shared<HdMotionCostObjective>(si, map, field));
    auto p = std::make_shared<HdRrtStar>(si);
    p->setRange(0.3);
    p->setSeed(static_cast<unsigned int>(seed));
    p->setMaxIterations(iterations);
    hd_planner = p.get();
    planner = p;
  } else {
    pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
    auto p = std::make_shared<og::RRTstar>(si);
    p->setRange(0.3);
    planner = p;
  }
  planner->setProblemDefinition(pdef);
  planner->setup();
  CancellationToken token(cancel);
  token.SetTimeout(seconds);
  PlanarRun run;
  const auto t0 = Clock::now();
  run.status = planner->solve(TerminationCondition(token, hd ? 0 : iterations));
  run.seconds = SecondsSince(t0);
  if (run.status != ob::PlannerStatus::EXACT_SOLUTION) return run;
  run.path = ToPath(pdef);
  PotentialField field = PlanarField(arm);
  const MotionCostWeights w = WeightsFromStraightMotion(field.MotionCost(arm.start, arm.goal));
  run.cost = WeightedCost(field.PathCost(run.path), w);
  run.mean_distance = MeanDistanceToDemonstrations(run.path, arm.Demonstrations());
  if (hd_planner != nullptr) {
    run.history = hd_planner->cost_history();
    run.iterations = hd_planner->iterations();
  }
  return run;
}

void ExpectValidPlanarPath(const std::vector<Eigen::VectorXd>& path) {
  const planar::PlanarArm arm;
  ASSERT_GE(path.size(), 2u);
  EXPECT_LT((path.front() - arm.start).norm(), 1e-12);
  EXPECT_LT((path.back() - arm.goal).norm(), 1e-12);
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const int steps = static_cast<int>(std::ceil((path[i + 1] - path[i]).norm() / 0.002)) + 1;
    for (int k = 0; k <= steps; ++k) {
      const Eigen::VectorXd q = path[i] + (static_cast<double>(k) / steps) * (path[i + 1] - path[i]);
      ASSERT_TRUE(arm.Valid(q)) << "segment " << i << " collides at " << q.transpose();
    }
  }
}

TEST(HdRrtStarPlanar, StraightMotionIsBlocked) {
  const planar::PlanarArm arm;
  EXPECT_TRUE(arm.Valid(arm.start));
  EXPECT_TRUE(arm.Valid(arm.goal));
  EXPECT_FALSE(arm.Valid(0.5 * (arm.start + arm.goal)));
}

TEST(HdRrtStarPlanar, SolvesDeterministicallyWithAFixedSeed) {
  const PlanarRun a = RunPlanar(true, 5, 1500);
  const PlanarRun b = RunPlanar(true, 5, 1500);
  ASSERT_EQ(a.status, ob::PlannerStatus::EXACT_SOLUTION);
  ASSERT_EQ(b.status, ob::PlannerStatus::EXACT_SOLUTION);
  std::printf("planar HD-RRT*: %zu waypoints, cost %.4f, first solution after %llu iterations (%.3f s), %.3f s\n",
              a.path.size(), a.cost, static_cast<unsigned long long>(a.history.front().iteration),
              a.history.front().seconds, a.seconds);
  EXPECT_EQ(a.iterations, 1500u);
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ((a.path[i] - b.path[i]).norm(), 0.0);
  EXPECT_EQ(a.cost, b.cost);
  ExpectValidPlanarPath(a.path);
  // The planner's own best cost is the path's cost in Eq 4.9.
  EXPECT_NEAR(a.history.back().cost, a.cost, 1e-9 * a.cost);
}

TEST(HdRrtStarPlanar, CostDoesNotIncreaseWithMoreTime) {
  const PlanarRun shorter = RunPlanar(true, 9, 400);
  const PlanarRun longer = RunPlanar(true, 9, 4000);
  ASSERT_EQ(shorter.status, ob::PlannerStatus::EXACT_SOLUTION);
  ASSERT_EQ(longer.status, ob::PlannerStatus::EXACT_SOLUTION);
  for (std::size_t i = 1; i < longer.history.size(); ++i) {
    EXPECT_LT(longer.history[i].cost, longer.history[i - 1].cost);
    EXPECT_GE(longer.history[i].seconds, longer.history[i - 1].seconds);
  }
  std::printf("planar HD-RRT* cost: %.4f after 400 iterations, %.4f after 4000 (%zu improvements)\n", shorter.cost,
              longer.cost, longer.history.size());
  EXPECT_LE(longer.cost, shorter.cost + 1e-12);
  // The same seed: the longer run passed through the shorter run's tree.
  double at_400 = 0.0;
  for (const auto& h : longer.history) {
    if (h.iteration <= 400) at_400 = h.cost;
  }
  EXPECT_NEAR(at_400, shorter.cost, 1e-9 * shorter.cost);
}

TEST(HdRrtStarPlanar, FollowsTheDemonstrationsCloserThanRrtStar) {
  double hd_distance = 0.0, rrt_distance = 0.0, hd_cost = 0.0, rrt_cost = 0.0;
  const int seeds = 3;
  for (int s = 1; s <= seeds; ++s) {
    const PlanarRun hd = RunPlanar(true, 100 + s, 3000);
    const PlanarRun rrt = RunPlanar(false, 100 + s, 3000);
    ASSERT_EQ(hd.status, ob::PlannerStatus::EXACT_SOLUTION);
    ASSERT_EQ(rrt.status, ob::PlannerStatus::EXACT_SOLUTION);
    ExpectValidPlanarPath(hd.path);
    ExpectValidPlanarPath(rrt.path);
    std::printf("seed %d: HD-RRT* distance %.3f rad cost %.3f | RRT* distance %.3f rad cost %.3f\n", 100 + s,
                hd.mean_distance, hd.cost, rrt.mean_distance, rrt.cost);
    hd_distance += hd.mean_distance / seeds;
    rrt_distance += rrt.mean_distance / seeds;
    hd_cost += hd.cost / seeds;
    rrt_cost += rrt.cost / seeds;
  }
  EXPECT_LT(hd_distance, rrt_distance);
  EXPECT_LT(hd_cost, rrt_cost);  // HD-RRT* minimises Eq 4.9, RRT* the length
}

TEST(HdRrtStarPlanar, StopsPromptlyWhenCancelledMidPlan) {
  CancellationToken cancel;
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    cancel.Cancel();
  });
  const PlanarRun run = RunPlanar(true, 4, 0, 60.0, &cancel);
  canceller.join();
  const double latency = std::chrono::duration<double>(Clock::now() - cancel.StopTime()).count();
  std::printf("planar HD-RRT*: %llu iterations in %.3f s, stopped within %.2f ms of the cancel\n",
              static_cast<unsigned long long>(run.iterations), run.seconds, latency * 1e3);
  EXPECT_GE(run.seconds, 0.14);
  EXPECT_LT(run.seconds, 1.0);
  // Anytime: the best path so far is the solution (none yet on a very slow machine).
  EXPECT_TRUE(run.status == ob::PlannerStatus::EXACT_SOLUTION || run.status == ob::PlannerStatus::TIMEOUT);
}

// ---- MADAR through MotionPlanner ---------------------------------------------------------------

class HdMadar : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string robots = SYNERGOS_TEST_ROBOTS_DIR;
    model_ = robot::RobotModel::Load(robots + "/madar/madar.urdf", robots + "/madar/madar.groups.xml");
    world_ = collision::CollisionWorld::Build(model_, scene::Scene::Empty());
    pool_ = new ThreadPool(2);
  }
  static void TearDownTestSuite() {
    delete pool_;
    pool_ = nullptr;
    world_.reset();
    model_.reset();
  }

  const robot::Group& Arms() const { return model_->FindGroup("arms"); }
  Eigen::VectorXd Home() const { return model_->HomeState(); }
  Eigen::VectorXd HomeArms() const { return model_->GetGroupValues(Arms(), Home()); }
  Eigen::VectorXd ReadyArms() const {
    const auto& s = model_->FindNamedState("ready");
    Eigen::VectorXd full = Home();
    model_->SetGroupValues(model_->FindGroup(s.group), s.values, full);
    return model_->GetGroupValues(Arms(), full);
  }
  /// The directions of the synthetic samples (as tests/planning/planning_test.cc).
  void Directions(Eigen::VectorXd& d1, Eigen::VectorXd& d2) const {
    std::mt19937_64 rng(42);
    std::normal_distribution<double> normal(0.0, 1.0);
    d1.resize(12);
    d2.resize(12);
    for (int i = 0; i < 12; ++i) {
      d1[i] = normal(rng);
      d2[i] = normal(rng);
    }
    d1.normalize();
    d2 -= d2.dot(d1) * d1;
    d2.normalize();
  }
  /// B_k (k = 2) of samples around the line home -> ready (as tests/planning/planning_test.cc).
  std::shared_ptr<const synergy::SynergyBox> LineBox() const {
    const Eigen::VectorXd h = HomeArms(), r = ReadyArms();
    Eigen::VectorXd d1, d2;
    Directions(d1, d2);
    std::mt19937_64 rng(42);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    for (int i = 0; i < 24; ++i) normal(rng);  // the draws of the directions
    Eigen::MatrixXd samples(400, 12);
    for (int s = 0; s < 400; ++s) {
      const double t = uniform(rng);
      Eigen::VectorXd q = h + t * (r - h) + 0.5 * normal(rng) * d1 + 0.3 * normal(rng) * d2;
      for (int i = 0; i < 12; ++i) q[i] += 0.01 * normal(rng);
      samples.row(s) = q.transpose();
    }
    const auto basis = synergy::ComputeBasis(
        samples, std::vector<synergy::CoordinateKind>(12, synergy::CoordinateKind::kAngular));
    return std::make_shared<synergy::SynergyBox>(basis, synergy::SynergyBoxParams{});
  }
  /// Three demonstrations home -> ready bowing along d1 by 0.3, 0.45, 0.6 rad at mid-way.
  std::vector<std::vector<Eigen::VectorXd>> Demonstrations() const {
    Eigen::VectorXd d1, d2;
    Directions(d1, d2);
    const Eigen::VectorXd h = HomeArms(), r = ReadyArms();
    std::vector<std::vector<Eigen::VectorXd>> demos;
    for (double a : {0.3, 0.45, 0.6}) {
      std::vector<Eigen::VectorXd> p;
      for (int k = 0; k <= 10; ++k) {
        const double t = k / 10.0;
        p.push_back(h + t * (r - h) + a * std::sin(M_PI * t) * d1);
      }
      demos.push_back(p);
    }
    return demos;
  }
  PlanningRequest Request(const std::string& planner, bool in_box) const {
    PlanningRequest r;
    r.group = "arms";
    r.start_state = Home();
    r.goal = ConfigurationSet::Single(ReadyArms());
    r.planner = planner;
    r.box = LineBox();
    r.allowed_time = 60.0;
    r.seed = 3;
    r.params.instances = 2;
    r.params.range = 0.5;
    r.hd.demonstrations = Demonstrations();
    r.hd.in_box = in_box;
    return r;
  }
  void ExpectValidPath(const std::vector<Eigen::VectorXd>& path) const {
    ASSERT_GE(path.size(), 2u);
    EXPECT_LT((path.front() - HomeArms()).norm(), 1e-9);
    EXPECT_LT((path.back() - ReadyArms()).norm(), 1e-9);
    collision::CollisionChecker checker(world_);
    collision::MotionParams mp;
    mp.max_step_rad = 0.01;
    mp.check_start = true;
    Eigen::VectorXd a = Home(), b = Home();
    for (std::size_t i = 0; i < path.size(); ++i) {
      EXPECT_NO_THROW(model_->CheckGroupValues(Arms(), path[i], "path", 1e-9)) << "state " << i;
      if (i + 1 == path.size()) break;
      model_->SetGroupValues(Arms(), path[i], a);
      model_->SetGroupValues(Arms(), path[i + 1], b);
      EXPECT_TRUE(checker.CheckMotion(a, b, *world_->GroupPairs("arms"), collision::Margin::kPlanning, mp).valid)
          << "segment " << i;
      EXPECT_TRUE(checker.CheckMotion(a, b, *world_->AllPairs(), collision::Margin::kNone, mp).valid)
          << "segment " << i;
    }
  }
  static void Print(const std::string& what, const PlanningResult& r) {
    std::printf("%-26s %-9s total %.3f s winner %d cost %.4f it %lld nodes %lld checks %lld waypoints %zu "
                "motion %.2f rad in-box %.2f\n",
                what.c_str(), ToString(r.status), r.total_seconds, r.winning_instance, r.cost,
                static_cast<long long>(r.iterations), static_cast<long long>(r.tree_nodes),
                static_cast<long long>(r.collision_checks), r.path.size(), r.metrics.joint_motion_rad,
                r.metrics.fraction_in_box);
  }

  static robot::RobotModelPtr model_;
  static collision::CollisionWorldPtr world_;
  static ThreadPool* pool_;
};

robot::RobotModelPtr HdMadar::model_;
collision::CollisionWorldPtr HdMadar::world_;
ThreadPool* HdMadar::pool_ = nullptr;

TEST_F(HdMadar, ArmDistancesFromTheCollisionWorld) {
  CollisionArmDistances d(world_, "arms", Home());
  EXPECT_EQ(d.num_arms(), 2);
  EXPECT_EQ(d.num_obstacles(), 0);
  WorkspaceDistanceValues v;
  d.Compute(HomeArms(), v);
  const auto t0 = Clock::now();
  for (int i = 0; i < 200; ++i) d.Compute(HomeArms(), v);
  std::printf("home: d(L, R) = %.3f m, %.1f us per distance query\n", v.arm_arm, SecondsSince(t0) / 200 * 1e6);
  EXPECT_GT(v.arm_arm, 0.0);
  EXPECT_TRUE(std::isfinite(v.arm_arm));
  const auto table = collision::CollisionWorld::Build(
      model_, scene::Scene::Load(std::string(SYNERGOS_TEST_ROBOTS_DIR) + "/madar/scenes/table.json"));
  CollisionArmDistances t(table, "arms", Home());
  EXPECT_GT(t.num_obstacles(), 0);
  t.Compute(HomeArms(), v);
  ASSERT_EQ(v.arm_obstacle.size(), static_cast<std::size_t>(2 * t.num_obstacles()));
  for (double x : v.arm_obstacle) EXPECT_GE(x, 0.0);
}

TEST_F(HdMadar, SolvesInCAndInBkDeterministically) {
  MotionPlanner planner(world_, *pool_);
  const auto box = LineBox();
  for (bool in_box : {false, true}) {
    PlanningRequest req = Request(kHdRrtStar, in_box);
    req.deterministic = true;
    req.params.max_iterations = in_box ? 300 : 400;
    const PlanningResult a = planner.Plan(req);
    Print(in_box ? "hd_rrtstar B_k det" : "hd_rrtstar C det", a);
    ASSERT_EQ(a.status, PlanningStatus::kSolved) << a.message;
    ExpectValidPath(a.path);
    EXPECT_GT(a.cost, 0.0);
    EXPECT_EQ(a.iterations, req.params.max_iterations);
    for (const auto& inst : a.instances) {
      if (inst.solved) {
        EXPECT_GE(inst.cost, a.cost) << "the lowest cost wins";
      }
    }
    if (in_box) {
      for (std::size_t i = 1; i + 1 < a.path.size(); ++i) {
        EXPECT_TRUE(box->Contains(a.path[i], 1e-6)) << "waypoint " << i << " outside B_k";
      }
      const PlanningResult b = planner.Plan(req);
      ASSERT_EQ(b.status, PlanningStatus::kSolved);
      EXPECT_EQ(a.winning_instance, b.winning_instance);
      ASSERT_EQ(a.path.size(), b.path.size());
      for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ((a.path[i] - b.path[i]).norm(), 0.0);
      EXPECT_EQ(a.cost, b.cost);
    }
  }
}

TEST_F(HdMadar, AnytimeRaceRunsToTheDeadlineAndTheLowestCostWins) {
  MotionPlanner planner(world_, *pool_);
  PlanningRequest req = Request(kHdRrtStar, true);
  req.allowed_time = 1.0;
  const PlanningResult r = planner.Plan(req);
  Print("hd_rrtstar B_k race", r);
  ASSERT_EQ(r.status, PlanningStatus::kSolved) << r.message;
  ExpectValidPath(r.path);
  EXPECT_GE(r.total_seconds, 0.95);
  EXPECT_LT(r.total_seconds, 1.3);
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& inst : r.instances) {
    if (inst.solved) lowest = std::min(lowest, inst.cost);
    std::printf("  instance %d solved %d cost %.4f first solution %.3f s stopped %d\n", inst.index, inst.solved,
                inst.cost, inst.first_solution_seconds, inst.stopped);
  }
  EXPECT_EQ(r.cost, lowest);
  EXPECT_EQ(r.cost, r.instances[static_cast<std::size_t>(r.winning_instance)].cost);
}

TEST_F(HdMadar, CostTargetEndsTheRace) {
  MotionPlanner planner(world_, *pool_);
  PlanningRequest req = Request(kHdRrtStar, true);
  req.allowed_time = 20.0;
  req.params.cost_target = 1e6;  // any solution meets it
  const PlanningResult r = planner.Plan(req);
  Print("hd_rrtstar B_k target", r);
  ASSERT_EQ(r.status, PlanningStatus::kSolved) << r.message;
  EXPECT_LT(r.total_seconds, 5.0);
  EXPECT_LT(r.cost, 1e6);
}

TEST_F(HdMadar, DeadlineAndCancelStopMidPlan) {
  MotionPlanner planner(world_, *pool_);
  // Deadline: a 12-D plan in C that runs to it.
  PlanningRequest req = Request(kHdRrtStar, false);
  req.allowed_time = 0.4;
  auto t = Clock::now();
  const PlanningResult timed = planner.Plan(req);
  const double took = SecondsSince(t);
  Print("hd_rrtstar C deadline", timed);
  EXPECT_TRUE(timed.status == PlanningStatus::kSolved || timed.status == PlanningStatus::kTimeout) << timed.message;
  // Generous upper bounds: ctest runs other suites beside this one on two cores; how promptly the
  // race stops is measured by synergos-bench, not asserted here.
  EXPECT_GE(took, 0.39);
  EXPECT_LT(took, 0.9);
  // Caller's cancel at 0.2 s of a 60 s budget.
  CancellationToken cancel;
  req.allowed_time = 60.0;
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    cancel.Cancel();
  });
  t = Clock::now();
  const PlanningResult cancelled = planner.Plan(req, &cancel);
  const double took_c = SecondsSince(t);
  canceller.join();
  Print("hd_rrtstar C cancel", cancelled);
  EXPECT_GE(took_c, 0.19);
  EXPECT_LT(took_c, 0.7);
  // Anytime: a solution found before the cancel is returned, else the call reports the cancel.
  EXPECT_TRUE(cancelled.status == PlanningStatus::kSolved || cancelled.status == PlanningStatus::kCancelled);
  for (const auto& inst : cancelled.instances) EXPECT_TRUE(inst.stopped || inst.solved);
}

TEST_F(HdMadar, RrtStarBaselineSolves) {
  MotionPlanner planner(world_, *pool_);
  PlanningRequest req = Request(kRrtStar, false);
  req.deterministic = true;
  req.params.max_iterations = 400;
  const PlanningResult r = planner.Plan(req);
  Print("rrtstar C det", r);
  ASSERT_EQ(r.status, PlanningStatus::kSolved) << r.message;
  ExpectValidPath(r.path);
  EXPECT_GT(r.cost, 0.0);
}

TEST_F(HdMadar, RejectsBadOptions) {
  MotionPlanner planner(world_, *pool_);
  PlanningRequest req = Request(kHdRrtStar, true);
  req.box = nullptr;
  EXPECT_THROW(planner.Plan(req), InvalidArgument);
  req = Request(kHdRrtStar, false);
  req.hd.p_grad = 1.5;
  EXPECT_THROW(planner.Plan(req), InvalidArgument);
  req = Request(kHdRrtStar, false);
  req.hd.demonstrations.push_back({Eigen::VectorXd::Zero(3)});
  EXPECT_THROW(planner.Plan(req), InvalidArgument);
  req = Request(kRrtStar, false);
  req.params.cost_target = -1;
  EXPECT_THROW(planner.Plan(req), InvalidArgument);
}

}  // namespace
}  // namespace synergos::planning
