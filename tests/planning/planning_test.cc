// core/planning: thread pool and cancellation, the query procedure, RRTConnect and ZOS-RRTConnect
// on MADAR's arms (home -> ready) in the empty and the table scene, determinism, deadline and
// cancellation.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "core/collision/collision_checker.h"
#include "core/collision/collision_world.h"
#include "core/common/error.h"
#include "core/planning/cancel.h"
#include "core/planning/group_checker.h"
#include "core/planning/planner.h"
#include "core/planning/thread_pool.h"
#include "core/robot/kinematics.h"
#include "core/robot/robot_model.h"
#include "core/scene/scene.h"
#include "core/synergy/basis.h"
#include "core/synergy/box.h"

namespace synergos::planning {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// ---- thread pool and cancellation ----------------------------------------------------------

TEST(ThreadPool, RunsEveryTaskWithoutOversubscribing) {
  ThreadPool pool(3);
  EXPECT_EQ(pool.size(), 3u);
  std::atomic<int> running{0}, peak{0}, done{0};
  std::mutex m;
  std::set<std::thread::id> threads;
  pool.RunJob(12, [&](std::size_t) {
    const int now = ++running;
    int p = peak.load();
    while (now > p && !peak.compare_exchange_weak(p, now)) {
    }
    {
      std::lock_guard<std::mutex> lock(m);
      threads.insert(std::this_thread::get_id());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    --running;
    ++done;
  });
  EXPECT_EQ(done.load(), 12);
  EXPECT_LE(peak.load(), 3);
  EXPECT_LE(threads.size(), 3u);
  EXPECT_EQ(threads.count(std::this_thread::get_id()), 0u);
}

TEST(ThreadPool, TwoJobsShareThePoolAndNestedJobsRunInline) {
  ThreadPool pool(2);
  std::atomic<int> running{0}, peak{0}, done{0};
  auto task = [&](std::size_t) {
    const int now = ++running;
    int p = peak.load();
    while (now > p && !peak.compare_exchange_weak(p, now)) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(3));
    --running;
    ++done;
  };
  std::thread other([&] { pool.RunJob(6, task); });
  pool.RunJob(6, task);
  other.join();
  EXPECT_EQ(done.load(), 12);
  EXPECT_LE(peak.load(), 2);

  std::atomic<int> inner{0};
  pool.RunJob(2, [&](std::size_t) {
    EXPECT_TRUE(pool.IsWorkerThread());
    pool.RunJob(3, [&](std::size_t) { ++inner; });
  });
  EXPECT_EQ(inner.load(), 6);
  EXPECT_FALSE(pool.IsWorkerThread());
}

TEST(ThreadPool, RethrowsATaskException) {
  ThreadPool pool(2);
  std::atomic<int> done{0};
  EXPECT_THROW(pool.RunJob(4,
                           [&](std::size_t i) {
                             ++done;
                             if (i == 2) throw InvalidArgument("x", "boom");
                           }),
               InvalidArgument);
  EXPECT_EQ(done.load(), 4);
}

TEST(Cancellation, ReachesRunningTasks) {
  ThreadPool pool(2);
  CancellationToken token;
  std::atomic<int> started{0};
  std::vector<double> latency(2, -1.0);
  std::thread canceller([&] {
    while (started.load() < 2) std::this_thread::yield();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    token.Cancel();
  });
  pool.RunJob(2, [&](std::size_t i) {
    ++started;
    while (!token.ShouldStop()) {
    }
    latency[i] = std::chrono::duration<double>(Clock::now() - token.StopTime()).count();
  });
  canceller.join();
  EXPECT_TRUE(token.IsCancelled());
  EXPECT_FALSE(token.IsExpired());
  for (double l : latency) {
    std::printf("cancel -> task return: %.3f ms\n", l * 1e3);
    EXPECT_GE(l, 0.0);
  }
}

TEST(Cancellation, DeadlineAndParent) {
  CancellationToken parent;
  CancellationToken child(&parent);
  EXPECT_FALSE(child.ShouldStop());
  EXPECT_EQ(child.StopTime(), CancellationToken::Clock::time_point::max());
  parent.Cancel();
  EXPECT_TRUE(child.IsCancelled());

  CancellationToken timed;
  timed.SetTimeout(0.02);
  EXPECT_TRUE(timed.has_deadline());
  const auto t = Clock::now();
  while (!timed.ShouldStop()) {
  }
  EXPECT_GE(SecondsSince(t), 0.015);
  EXPECT_TRUE(timed.IsExpired());
  EXPECT_FALSE(timed.IsCancelled());
  CancellationToken grandchild(&timed);
  EXPECT_TRUE(grandchild.IsExpired());

  CancellationToken forever;
  forever.SetTimeout(std::numeric_limits<double>::infinity());
  EXPECT_FALSE(forever.has_deadline());
}

// ---- planning on MADAR ----------------------------------------------------------------------

std::string RobotsDir() {
  return SYNERGOS_TEST_ROBOTS_DIR;
}

class PlanningTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ =
        robot::RobotModel::Load(RobotsDir() + "/madar/madar.urdf", RobotsDir() + "/madar/madar.groups.xml");
    pool_ = new ThreadPool(4);
  }
  static void TearDownTestSuite() {
    delete pool_;
    pool_ = nullptr;
    model_.reset();
  }

  const robot::Group& Arms() const { return model_->FindGroup("arms"); }
  Eigen::VectorXd Home() const { return model_->HomeState(); }
  Eigen::VectorXd Named(const std::string& name) const {
    const auto& s = model_->FindNamedState(name);
    Eigen::VectorXd full = Home();
    model_->SetGroupValues(model_->FindGroup(s.group), s.values, full);
    return full;
  }
  Eigen::VectorXd HomeArms() const { return model_->GetGroupValues(Arms(), Home()); }
  Eigen::VectorXd ReadyArms() const { return model_->GetGroupValues(Arms(), Named("ready")); }

  /// Synthetic demonstrations around the straight line home -> ready: q = home + t (ready - home)
  /// + noise, with a larger noise along two fixed directions so that B_k has k > 1, and isotropic
  /// noise of `iso` rad.
  std::shared_ptr<const synergy::SynergyBox> LineBox(double beta = 0.05, double iso = 0.01) const {
    const Eigen::VectorXd h = HomeArms(), r = ReadyArms();
    std::mt19937_64 rng(42);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    Eigen::VectorXd d1(12), d2(12);
    for (int i = 0; i < 12; ++i) {
      d1[i] = normal(rng);
      d2[i] = normal(rng);
    }
    d1.normalize();
    d2 -= d2.dot(d1) * d1;
    d2.normalize();
    Eigen::MatrixXd samples(400, 12);
    for (int s = 0; s < 400; ++s) {
      const double t = uniform(rng);
      Eigen::VectorXd q = h + t * (r - h) + 0.5 * normal(rng) * d1 + 0.3 * normal(rng) * d2;
      for (int i = 0; i < 12; ++i) q[i] += iso * normal(rng);
      samples.row(s) = q.transpose();
    }
    const auto basis = synergy::ComputeBasis(
        samples, std::vector<synergy::CoordinateKind>(12, synergy::CoordinateKind::kAngular));
    synergy::SynergyBoxParams params;
    params.beta = beta;
    return std::make_shared<synergy::SynergyBox>(basis, params);
  }

  PlanningRequest HomeToReady(const std::string& planner,
                              std::shared_ptr<const synergy::SynergyBox> box) const {
    PlanningRequest r;
    r.group = "arms";
    r.start_state = Home();
    r.goal = ConfigurationSet::Single(ReadyArms());
    r.planner = planner;
    r.box = std::move(box);
    r.allowed_time = 30.0;
    r.seed = 7;
    r.params.instances = 4;
    return r;
  }

  /// Every state inside the limits, every segment collision-free, checked at 0.01 rad (twice as
  /// dense as planning).
  void ExpectValidPath(const collision::CollisionWorldPtr& world, const std::vector<Eigen::VectorXd>& path,
                       const Eigen::VectorXd& start, const Eigen::VectorXd& goal) const {
    ASSERT_GE(path.size(), 2u);
    EXPECT_LT((path.front() - start).norm(), 1e-9);
    EXPECT_LT((path.back() - goal).norm(), 1e-9);
    collision::CollisionChecker checker(world);
    collision::MotionParams mp;
    mp.max_step_rad = 0.01;
    mp.check_start = true;
    Eigen::VectorXd a = Home(), b = Home();
    for (std::size_t i = 0; i < path.size(); ++i) {
      EXPECT_NO_THROW(model_->CheckGroupValues(Arms(), path[i], "path", 1e-9)) << "state " << i;
      if (i + 1 == path.size()) break;
      model_->SetGroupValues(Arms(), path[i], a);
      model_->SetGroupValues(Arms(), path[i + 1], b);
      // The arms' pairs at the planning margin, every pair without margin (the open thumbs touch
      // the planning margin of their palms everywhere: docs/madar.md).
      const auto r = checker.CheckMotion(a, b, *world->GroupPairs("arms"), collision::Margin::kPlanning, mp);
      EXPECT_TRUE(r.valid) << "segment " << i << " collides at " << r.collision_fraction;
      const auto all = checker.CheckMotion(a, b, *world->AllPairs(), collision::Margin::kNone, mp);
      EXPECT_TRUE(all.valid) << "segment " << i << " touches at " << all.collision_fraction;
    }
  }

  /// Empty scene: B_k (k = 2) of the line samples. Table scene: the straight line home -> ready
  /// sweeps the fingers through the table edge and the can (t = 0.6 ... 0.95), and the 2-D B_k of
  /// the line samples holds no way around them; wider samples (0.3 rad isotropic noise) and β = 0
  /// give the full 12-D box B, in which ZOS-RRTConnect finds one.
  std::shared_ptr<const synergy::SynergyBox> ForScene(const std::string& scene) const {
    return scene == "empty" ? LineBox() : LineBox(0.0, 0.3);
  }

  collision::CollisionWorldPtr World(const std::string& scene) const {
    return collision::CollisionWorld::Build(
        model_, scene == "empty" ? scene::Scene::Empty()
                                 : scene::Scene::Load(RobotsDir() + "/madar/scenes/" + scene + ".json"));
  }

  static void Print(const std::string& what, const PlanningResult& r) {
    std::printf(
        "%-28s %-10s total %.3f s (query %.3f, search %.3f) winner %d seed %llu it %lld nodes %lld "
        "checks %lld waypoints %zu motion %.2f rad in-box %.2f\n",
        what.c_str(), ToString(r.status), r.total_seconds, r.query_seconds, r.search_seconds,
        r.winning_instance, static_cast<unsigned long long>(r.winning_seed),
        static_cast<long long>(r.iterations), static_cast<long long>(r.tree_nodes),
        static_cast<long long>(r.collision_checks), r.path.size(), r.metrics.joint_motion_rad,
        r.metrics.fraction_in_box);
  }

  static robot::RobotModelPtr model_;
  static ThreadPool* pool_;
};

robot::RobotModelPtr PlanningTest::model_;
ThreadPool* PlanningTest::pool_ = nullptr;

TEST_F(PlanningTest, SyntheticBoxContainsHomeAndReadyNearly) {
  const auto box = LineBox();
  std::printf("B_k: k = %d, lambda = %.3f, half-widths:", box->dimension(), box->lambda());
  for (int j = 0; j < box->dimension(); ++j) std::printf(" %.3f", box->half_widths()[j]);
  std::printf("\n");
  EXPECT_GE(box->dimension(), 2);
  EXPECT_LT(box->dimension(), 12);
  EXPECT_TRUE(box->ContainsProjection(HomeArms()));
  EXPECT_TRUE(box->ContainsProjection(ReadyArms()));
}

class PlanningScenes : public PlanningTest, public ::testing::WithParamInterface<const char*> {};

TEST_P(PlanningScenes, BothPlannersSolveDeterministically) {
  const auto world = World(GetParam());
  MotionPlanner planner(world, *pool_);
  const auto box = ForScene(GetParam());
  for (const char* id : {kRrtConnect, kZosRrtConnect}) {
    PlanningRequest req = HomeToReady(id, box);
    req.deterministic = true;
    const PlanningResult a = planner.Plan(req);
    const PlanningResult b = planner.Plan(req);
    Print(std::string(GetParam()) + " " + id + " det", a);
    ASSERT_EQ(a.status, PlanningStatus::kSolved) << a.message;
    ASSERT_EQ(b.status, PlanningStatus::kSolved) << b.message;
    EXPECT_EQ(a.winning_instance, b.winning_instance);
    EXPECT_EQ(a.winning_seed, b.winning_seed);
    ASSERT_EQ(a.path.size(), b.path.size());
    for (std::size_t i = 0; i < a.path.size(); ++i) {
      EXPECT_EQ((a.path[i] - b.path[i]).norm(), 0.0) << "waypoint " << i;
    }
    ExpectValidPath(world, a.path, HomeArms(), ReadyArms());
    EXPECT_GT(a.collision_checks, 0);
    EXPECT_GT(a.tree_nodes, 0);
    EXPECT_GT(a.metrics.joint_motion_rad, 0.0);
    EXPECT_GE(a.metrics.fraction_in_box, 0.0);
    // The winner checked motions (at least the connecting one was valid); the rate is theirs.
    const InstanceReport& w = a.instances[static_cast<std::size_t>(a.winning_instance)];
    ASSERT_GT(w.valid_motions, 0);
    EXPECT_DOUBLE_EQ(a.valid_motion_rate, static_cast<double>(w.valid_motions) /
                                              static_cast<double>(w.valid_motions + w.invalid_motions));
    EXPECT_EQ(a.valid_motion_rate, b.valid_motion_rate);
    if (std::string(id) == kZosRrtConnect) {
      // Fig 4.3: q_start -> q'_start and q'_goal -> q_goal leave B_k, the plan between does not.
      for (std::size_t i = 1; i + 1 < a.path.size(); ++i) {
        EXPECT_TRUE(box->Contains(a.path[i], 1e-6)) << "waypoint " << i << " outside B_k";
      }
    }
  }
}

TEST_P(PlanningScenes, RacingSolvesAndLosersStop) {
  const auto world = World(GetParam());
  MotionPlanner planner(world, *pool_);
  const auto box = ForScene(GetParam());
  for (const char* id : {kRrtConnect, kZosRrtConnect}) {
    PlanningRequest req = HomeToReady(id, box);
    req.seed = 11;
    const PlanningResult r = planner.Plan(req);
    Print(std::string(GetParam()) + " " + id + " race", r);
    ASSERT_EQ(r.status, PlanningStatus::kSolved) << r.message;
    ExpectValidPath(world, r.path, HomeArms(), ReadyArms());
    ASSERT_EQ(r.instances.size(), 4u);
    double worst = 0.0;
    for (const auto& inst : r.instances) {
      if (inst.index == r.winning_instance) {
        EXPECT_TRUE(inst.solved);
        continue;
      }
      // A loser either solved at the same moment, or returned because it was told to stop.
      EXPECT_TRUE(inst.solved || inst.stopped) << "instance " << inst.index;
      if (inst.stopped) worst = std::max(worst, inst.stop_latency_seconds);
    }
    std::printf("  worst loser stop latency: %.3f ms\n", worst * 1e3);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, PlanningScenes, ::testing::Values("empty", "table"));

TEST_F(PlanningTest, CollidingGoalRegionTimesOut) {
  const auto world = World("empty");
  MotionPlanner planner(world, *pool_);
  // Goal region: both forearms folded into the torso (shoulder lift and elbow pushed inwards), a
  // set whose every sample collides.
  PlanningRequest req = HomeToReady(kRrtConnect, nullptr);
  const Eigen::VectorXd h = HomeArms();
  collision::CollisionChecker checker(world);
  Eigen::VectorXd bad = Home();
  Eigen::VectorXd colliding = h;
  colliding[1] = 0.0;
  colliding[2] = 2.8;
  colliding[7] = -3.14;
  colliding[8] = -2.8;
  model_->SetGroupValues(Arms(), colliding, bad);
  ASSERT_TRUE(checker.InCollision(bad, collision::Margin::kNone)) << "the goal region must collide";
  req.goal = ConfigurationSet::Sampled([colliding](std::mt19937_64& rng) {
    Eigen::VectorXd q = colliding;
    q[0] += 1e-3 * static_cast<double>(rng() % 100) / 100.0;
    return q;
  });
  req.allowed_time = 0.2;
  req.params.query.max_attempts = 100000000;
  const auto t = Clock::now();
  const PlanningResult r = planner.Plan(req);
  const double took = SecondsSince(t);
  Print("colliding goal region", r);
  EXPECT_EQ(r.status, PlanningStatus::kTimeout) << r.message;
  EXPECT_TRUE(r.path.empty());
  EXPECT_GE(took, 0.19);
  std::printf("  returned %.1f ms after a 200 ms deadline\n", (took - 0.2) * 1e3);
}

class BlockedLine : public PlanningTest {
 protected:
  /// A 1-D B_k (the line home -> ready) with a sphere on the right palm's path at the box centre:
  /// the start and goal are free, but no path exists inside B_k.
  void SetUp() override {
    box_ = LineBox(0.5);
    ASSERT_EQ(box_->dimension(), 1);
    Eigen::VectorXd mid = Home();
    model_->SetGroupValues(Arms(), box_->mean(), mid);
    robot::Kinematics kin(model_);
    const Eigen::Vector3d palm = kin.LinkPose(mid, model_->FindLink("right_palm_link")).translation();
    auto object = std::make_shared<scene::Object>();
    object->name = "blocker";
    object->pose = Eigen::Isometry3d::Identity();
    object->pose.translation() = palm;
    object->shapes.push_back({scene::Geometry::Sphere(0.08), Eigen::Isometry3d::Identity()});
    world_ = collision::CollisionWorld::Build(
        model_, scene::Scene::Empty()->Apply({scene::SceneChange::Add(object)}));
    collision::CollisionChecker checker(world_);
    const auto& pairs = *world_->GroupPairs("arms");
    ASSERT_FALSE(checker.InCollision(Home(), pairs, collision::Margin::kPlanning));
    ASSERT_FALSE(checker.InCollision(Named("ready"), pairs, collision::Margin::kPlanning));
    ASSERT_TRUE(checker.InCollision(mid, pairs, collision::Margin::kPlanning));
  }
  std::shared_ptr<const synergy::SynergyBox> box_;
  collision::CollisionWorldPtr world_;
};

TEST_F(BlockedLine, DeadlineStopsTheRace) {
  MotionPlanner planner(world_, *pool_);
  PlanningRequest req = HomeToReady(kZosRrtConnect, box_);
  req.allowed_time = 0.3;
  const auto t = Clock::now();
  const PlanningResult r = planner.Plan(req);
  const double took = SecondsSince(t);
  Print("blocked B_k, deadline", r);
  EXPECT_EQ(r.status, PlanningStatus::kTimeout) << r.message;
  EXPECT_GE(r.num_valid_queries, 1);
  for (const auto& inst : r.instances) {
    EXPECT_FALSE(inst.solved);
    EXPECT_TRUE(inst.stopped);
    EXPECT_GT(inst.iterations, 0);
  }
  std::printf("  returned %.1f ms after a 300 ms deadline\n", (took - 0.3) * 1e3);
}

TEST_F(BlockedLine, CancellationMidPlanStopsTheRace) {
  MotionPlanner planner(world_, *pool_);
  PlanningRequest req = HomeToReady(kZosRrtConnect, box_);
  req.allowed_time = 30.0;
  CancellationToken cancel;
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    cancel.Cancel();
  });
  const auto t = Clock::now();
  const PlanningResult r = planner.Plan(req, &cancel);
  const double took = SecondsSince(t);
  canceller.join();
  Print("blocked B_k, cancelled", r);
  EXPECT_EQ(r.status, PlanningStatus::kCancelled) << r.message;
  EXPECT_LT(took, 10.0);
  double worst = 0.0;
  for (const auto& inst : r.instances) {
    EXPECT_TRUE(inst.stopped);
    worst = std::max(worst, inst.stop_latency_seconds);
  }
  std::printf("  worst instance stop latency after cancel: %.3f ms\n", worst * 1e3);
}

// More instances than workers: the race is time-sliced, so an instance whose query has no path
// in B_k (home -> ready through the blocker) cannot hold the only worker until the deadline while
// an instance with an easy query waits. Without slicing this plan times out.
TEST_F(BlockedLine, TimeSlicedRaceLetsAnEasyQueryWinOnOneWorker) {
  ThreadPool one(1);
  MotionPlanner planner(world_, one);
  // The easy goal: 10 % of the way from home to ready, on home's side of the blocker, moved off
  // B_k a little farther than ready is, so that the query procedure ranks it second.
  const Eigen::VectorXd ready = ReadyArms();
  const double ready_distance = (ready - box_->Project(ready)).norm();
  Eigen::VectorXd easy = box_->Project(HomeArms() + 0.1 * (ready - HomeArms()));
  easy[0] += ready_distance + 0.05;
  ASSERT_GT((easy - box_->Project(easy)).norm(), ready_distance);
  GroupChecker checker(world_, "arms", Home(), 0.02);
  ASSERT_TRUE(checker.IsValid(easy));
  ASSERT_TRUE(checker.CheckMotion(easy, box_->Project(easy)));
  PlanningRequest req = HomeToReady(kZosRrtConnect, box_);
  req.goal = ConfigurationSet::List({ready, easy});
  req.params.instances = 4;  // instances 0 and 2 get ready, 1 and 3 the easy goal
  req.allowed_time = 5.0;
  const PlanningResult r = planner.Plan(req);
  Print("blocked B_k and an easy goal, one worker", r);
  ASSERT_EQ(r.status, PlanningStatus::kSolved) << r.message;
  ASSERT_EQ(r.num_valid_queries, 2);
  EXPECT_EQ(r.winning_query, 1);
  EXPECT_EQ(r.winning_instance % 2, 1);
  EXPECT_TRUE((r.path.back() - easy).cwiseAbs().maxCoeff() < 1e-9);
  const InstanceReport& hard = r.instances[0];
  EXPECT_FALSE(hard.solved);
  EXPECT_TRUE(hard.stopped);
  // It had its slices before the easy query won (time, not iterations: on a loaded machine a
  // 5 ms slice can end before its first iteration).
  EXPECT_GT(hard.search_seconds, 0.0);
  ExpectValidPath(world_, r.path, HomeArms(), easy);
}

// PlanningParams::try_direct_motion: a free straight motion is the plan and no instance runs; for
// ZOS-RRTConnect the straight part joins the projections, so the path keeps the shape of Fig 4.3.
TEST_F(PlanningTest, FreeStraightMotionIsThePlanWithoutARace) {
  const auto world = World("empty");
  MotionPlanner planner(world, *pool_);
  PlanningRequest req = HomeToReady(kRrtConnect, nullptr);
  req.params.try_direct_motion = true;
  const PlanningResult r = planner.Plan(req);
  Print("direct, RRTConnect", r);
  ASSERT_EQ(r.status, PlanningStatus::kSolved) << r.message;
  EXPECT_TRUE(r.direct_motion);
  EXPECT_EQ(r.winning_instance, -1);
  EXPECT_TRUE(r.instances.empty());
  EXPECT_EQ(r.iterations, 0);
  ASSERT_EQ(r.path.size(), 2u);
  EXPECT_NEAR(r.metrics.joint_motion_rad, (ReadyArms() - HomeArms()).lpNorm<1>(), 1e-9);
  EXPECT_GT(r.collision_checks, 10);  // the straight motion was checked, not assumed
  ExpectValidPath(world, r.path, HomeArms(), ReadyArms());

  // A 1-D B_k of samples on the straight line home -> ready (1 mrad noise): the projections of
  // home and ready lie next to them, and the line between them is free like the line itself.
  std::shared_ptr<const synergy::SynergyBox> box;
  {
    std::mt19937_64 rng(5);
    std::normal_distribution<double> normal(0.0, 1e-3);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    Eigen::MatrixXd samples(200, 12);
    for (int i = 0; i < 200; ++i) {
      Eigen::VectorXd q = HomeArms() + uniform(rng) * (ReadyArms() - HomeArms());
      for (int j = 0; j < 12; ++j) q[j] += normal(rng);
      samples.row(i) = q.transpose();
    }
    box = std::make_shared<synergy::SynergyBox>(
        synergy::ComputeBasis(samples,
                              std::vector<synergy::CoordinateKind>(12, synergy::CoordinateKind::kAngular)),
        synergy::SynergyBoxParams{});
  }
  ASSERT_EQ(box->dimension(), 1);
  PlanningRequest zos = HomeToReady(kZosRrtConnect, box);
  zos.params.try_direct_motion = true;
  const PlanningResult z = planner.Plan(zos);
  Print("direct, ZOS-RRTConnect", z);
  ASSERT_EQ(z.status, PlanningStatus::kSolved) << z.message;
  EXPECT_TRUE(z.direct_motion);
  ASSERT_GE(z.path.size(), 3u);
  EXPECT_LE(z.path.size(), 4u);
  EXPECT_LT((z.path[1] - box->Project(HomeArms())).norm(), 1e-9);
  EXPECT_LT((z.path[z.path.size() - 2] - box->Project(ReadyArms())).norm(), 1e-9);
  EXPECT_GT(z.metrics.fraction_in_box, 0.8);
  ExpectValidPath(world, z.path, HomeArms(), ReadyArms());

  // Off (the core's default): the planners race as before.
  req.params.try_direct_motion = false;
  const PlanningResult raced = planner.Plan(req);
  ASSERT_EQ(raced.status, PlanningStatus::kSolved) << raced.message;
  EXPECT_FALSE(raced.direct_motion);
  EXPECT_GE(raced.winning_instance, 0);
}

// A blocked straight motion costs one check and the race solves as without it.
TEST_F(BlockedLine, BlockedStraightMotionFallsBackToTheRace) {
  MotionPlanner planner(world_, *pool_);
  PlanningRequest req = HomeToReady(kRrtConnect, nullptr);
  req.params.try_direct_motion = true;
  const PlanningResult r = planner.Plan(req);
  Print("blocked line, direct tried", r);
  ASSERT_EQ(r.status, PlanningStatus::kSolved) << r.message;
  EXPECT_FALSE(r.direct_motion);
  EXPECT_GE(r.winning_instance, 0);
  EXPECT_FALSE(r.instances.empty());
  ExpectValidPath(world_, r.path, HomeArms(), ReadyArms());
}

// Allowed contacts of one request: a ball around the right palm at `home` makes the start invalid;
// allowed to touch anything it plans; the world is unchanged and the next request without them is
// refused again. The allowed set must come from the planner's world.
TEST_F(PlanningTest, AllowedContactsAreTheRequestsOwn) {
  robot::Kinematics kin(model_);
  auto ball = std::make_shared<scene::Object>();
  ball->name = "held";
  ball->pose = Eigen::Isometry3d::Identity();
  ball->pose.translation() = kin.LinkPose(Home(), model_->FindLink("right_palm_link")).translation();
  ball->shapes.push_back({scene::Geometry::Sphere(0.06), Eigen::Isometry3d::Identity()});
  const auto world =
      collision::CollisionWorld::Build(model_, scene::Scene::Empty()->Apply({scene::SceneChange::Add(ball)}));
  auto allowed = std::make_shared<collision::AllowedCollisions>(*world);
  allowed->Allow("held", "*");
  GroupChecker strict(world, "arms", Home(), 0.02);
  GroupChecker lenient(world, "arms", Home(), 0.02, allowed.get());
  EXPECT_FALSE(strict.IsValid(HomeArms()));
  EXPECT_TRUE(lenient.IsValid(HomeArms()));

  MotionPlanner planner(world, *pool_);
  PlanningRequest req = HomeToReady(kRrtConnect, nullptr);
  req.allowed_time = 5.0;
  req.seed = 5;
  PlanningResult r = planner.Plan(req);
  EXPECT_EQ(r.status, PlanningStatus::kInvalidStart);
  EXPECT_NE(r.message.find("held"), std::string::npos) << r.message;
  req.allowed_collisions = allowed;
  r = planner.Plan(req);
  Print("ball at the palm, allowed", r);
  EXPECT_EQ(r.status, PlanningStatus::kSolved) << r.message;
  req.allowed_collisions = nullptr;
  EXPECT_EQ(planner.Plan(req).status, PlanningStatus::kInvalidStart);

  // Resolved against another world: refused.
  MotionPlanner elsewhere(World("empty"), *pool_);
  req.allowed_collisions = allowed;
  try {
    elsewhere.Plan(req);
    ADD_FAILURE() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), "allowed_collisions");
  }
}

TEST(PlannerIds, OneListForCheckAndErrors) {
  const std::vector<std::string>& ids = PlannerIds();
  EXPECT_EQ(ids.size(), 10u);
  for (const char* id : {kZosRrtConnect, kRrtConnect, kHdRrtStar, kRrtStar, kVfRrt, kVfRrtOriginal,
                         kFosKpiece, kFosBkpiece, kApproach, kHandArm}) {
    EXPECT_TRUE(IsPlannerId(id)) << id;
    EXPECT_NE(PlannerIdList().find(std::string("\"") + id + "\""), std::string::npos) << id;
  }
  EXPECT_FALSE(IsPlannerId("prm"));
  EXPECT_FALSE(IsPlannerId("RRTConnect"));  // exact, lower case
  EXPECT_TRUE(NeedsSynergyTree(kFosBkpiece));
  EXPECT_TRUE(NeedsSynergyTree(kVfRrt));
  EXPECT_FALSE(NeedsSynergyTree(kZosRrtConnect));
}

TEST_F(PlanningTest, StartInCollisionAndBadRequests) {
  const auto world = World("empty");
  MotionPlanner planner(world, *pool_);
  PlanningRequest req = HomeToReady(kRrtConnect, nullptr);
  Eigen::VectorXd bad = Home();
  Eigen::VectorXd colliding = HomeArms();
  colliding[1] = 0.0;
  colliding[2] = 2.8;
  colliding[7] = -3.14;
  colliding[8] = -2.8;
  model_->SetGroupValues(Arms(), colliding, bad);
  req.start_state = bad;
  const PlanningResult r = planner.Plan(req);
  EXPECT_EQ(r.status, PlanningStatus::kInvalidStart);
  EXPECT_NE(r.message.find("start_state in collision"), std::string::npos) << r.message;

  PlanningRequest no_box = HomeToReady(kZosRrtConnect, nullptr);
  try {
    planner.Plan(no_box);
    ADD_FAILURE() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), "box");
  }
  PlanningRequest unknown = HomeToReady("prm", nullptr);
  EXPECT_THROW(planner.Plan(unknown), InvalidArgument);
  PlanningRequest nan_time = HomeToReady(kRrtConnect, nullptr);
  nan_time.allowed_time = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(planner.Plan(nan_time), InvalidArgument);
  PlanningRequest bad_goal = HomeToReady(kRrtConnect, nullptr);
  bad_goal.goal = ConfigurationSet::Single(Eigen::VectorXd::Zero(5));
  try {
    planner.Plan(bad_goal);
    ADD_FAILURE() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), "goal");
  }
  PlanningRequest group = HomeToReady(kRrtConnect, nullptr);
  group.group = "tentacles";
  EXPECT_THROW(planner.Plan(group), NotFound);
}

TEST_F(PlanningTest, QueryProcedureKeepsTheClosestQueries) {
  const auto world = World("empty");
  const auto box = LineBox();
  GroupChecker checker(world, "arms", Home(), 0.02);
  const Eigen::VectorXd h = HomeArms(), r = ReadyArms();
  // Goal set: ready plus a random offset of growing size; the closest to B_k come first.
  const ConfigurationSet goals = ConfigurationSet::Sampled([r](std::mt19937_64& rng) {
    std::normal_distribution<double> n(0.0, 0.05);
    Eigen::VectorXd q = r;
    for (int i = 0; i < q.size(); ++i) q[i] += n(rng);
    return q;
  });
  QueryParams qp;
  qp.num_sampled_queries = 30;
  std::mt19937_64 rng(3);
  CancellationToken never;
  const QuerySelection sel =
      SelectQueries(ConfigurationSet::Single(h), goals, box.get(), qp, 5, checker, rng, never);
  EXPECT_EQ(sel.num_valid, 30);
  ASSERT_EQ(sel.queries.size(), 5u);
  for (std::size_t i = 1; i < sel.queries.size(); ++i) {
    EXPECT_LE(sel.queries[i - 1].box_distance, sel.queries[i].box_distance);
  }
  for (const auto& q : sel.queries) {
    EXPECT_TRUE(box->Contains(q.start_in_box, 1e-6));
    EXPECT_TRUE(box->Contains(q.goal_in_box, 1e-6));
    EXPECT_NEAR((q.start - q.start_in_box).norm() + (q.goal - q.goal_in_box).norm(), q.box_distance, 1e-9);
  }
  EXPECT_GT(checker.collision_checks(), 0);
}

}  // namespace
}  // namespace synergos::planning
