// core/planning first-order planners (thesis Section 4.4): the Eq 4.11 blend and the Eq 4.12 λ,
// modified VF-RRT on the four unit-square fields (Table 4.8), FOS-KPIECE and FOS-BKPIECE on the
// four-region example (Fig 4.15) and on MADAR's arms (home -> ready), termination by deadline and by
// cancel mid-plan.

#include <gtest/gtest.h>

#include <ompl/base/PlannerData.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

#include "core/collision/collision_checker.h"
#include "core/collision/collision_world.h"
#include "core/planning/cancel.h"
#include "core/planning/first_order.h"
#include "core/planning/group_checker.h"
#include "core/planning/fos_kpiece.h"
#include "core/planning/ompl_bridge.h"
#include "core/planning/planner.h"
#include "core/planning/thread_pool.h"
#include "core/planning/vf_rrt.h"
#include "core/robot/kinematics.h"
#include "core/robot/robot_model.h"
#include "core/scene/scene.h"
#include "core/synergy/vector_field.h"
#include "tests/planning/fos_examples.h"

namespace synergos::planning {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace fx = fos_examples;
using Clock = std::chrono::steady_clock;

// OMPL's console into core/common/log.h (its info lines become debug).
[[maybe_unused]] const bool kOmplLogInstalled = (InstallOmplLogHandler(), true);

double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

double Length(const std::vector<Eigen::VectorXd>& path) {
  double l = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) l += (path[i + 1] - path[i]).norm();
  return l;
}

// ---- Eq 4.11 and Eq 4.12 ----------------------------------------------------------------------------

TEST(FirstOrder, BlendDirectionLimitsAndUnitLength) {
  const Eigen::VectorXd r = fx::Vec2(0.0, 1.0), f = fx::Vec2(1.0, 0.0);
  EXPECT_LT((BlendDirection(r, f, kLambdaMin) - r).norm(), 2e-3);
  // At λ_max the angle left is sqrt(2 ln(1 / (1 - s)) / λ) = 3.7e-3 rad for orthogonal inputs.
  EXPECT_LT((BlendDirection(r, f, kLambdaMax) - f).norm(), 5e-3);
  double previous_angle = M_PI;
  for (double lambda : {1e-3, 0.1, 0.5, 1.0, 2.0, 5.0, 20.0, 1e5}) {
    const Eigen::VectorXd v = BlendDirection(r, f, lambda);
    EXPECT_NEAR(v.norm(), 1.0, 1e-12);
    EXPECT_GE(v[0], -1e-12);  // ω_field >= 0
    EXPECT_GE(v[1], -1e-12);  // ω_rand >= 0
    const double angle = std::acos(std::clamp(v.dot(f), -1.0, 1.0));
    EXPECT_LE(angle, previous_angle + 1e-12) << "λ = " << lambda;  // larger λ: closer to the field
    previous_angle = angle;
  }
  // Opposite and parallel directions.
  EXPECT_LT((BlendDirection(f, f, 1.0) - f).norm(), 1e-12);
  EXPECT_LT((BlendDirection(-f, f, 1.0) + f).norm(), 1e-12);
  // In higher dimension the result stays in the plane of the two.
  Eigen::VectorXd r3(3), f3(3);
  r3 << 0.0, 0.6, 0.8;
  f3 << 1.0, 0.0, 0.0;
  const Eigen::VectorXd v3 = BlendDirection(r3, f3, 1.0);
  EXPECT_NEAR(v3[1] * 0.8 - v3[2] * 0.6, 0.0, 1e-12);
}

TEST(FirstOrder, AdaptiveLambdaOfEq412) {
  EXPECT_DOUBLE_EQ(UpdateLambda(1.0, true, 0.0, 0.1), std::exp(-1.0));
  EXPECT_DOUBLE_EQ(UpdateLambda(1.0, false, 0.1, 0.1), std::exp(1.0));   // δ = ε: grows by e
  EXPECT_DOUBLE_EQ(UpdateLambda(1.0, false, 0.0, 0.1), std::exp(-1.0));  // δ -> 0: shrinks by e
  EXPECT_NEAR(UpdateLambda(1.0, false, 0.05, 0.1), std::exp(1.0 - 2.0 * std::pow(0.5, 0.3)), 1e-15);
  EXPECT_DOUBLE_EQ(UpdateLambda(kLambdaMax, false, 0.1, 0.1), kLambdaMax);  // clamped
  EXPECT_DOUBLE_EQ(UpdateLambda(kLambdaMin, true, 0.0, 0.1), kLambdaMin);
  EXPECT_DOUBLE_EQ(UpdateLambda(1.0, false, 5.0, 0.1), std::exp(1.0));  // δ/ε clamped to 1
}

// ---- Table 4.8: modified VF-RRT on the unit square ----------------------------------------------------

constexpr double kSquareStep = 0.05;  // ε on the unit square

struct Solved {
  bool ok = false;
  std::vector<Eigen::VectorXd> path;
  double seconds = 0.0;
};

Solved SolveSquare(const fx::UnitSquare& u, const ob::PlannerPtr& planner, double seconds) {
  planner->setProblemDefinition(u.pdef);
  planner->setup();
  CancellationToken token;
  token.SetTimeout(seconds);
  const auto t = Clock::now();
  const ob::PlannerStatus status = planner->solve(TerminationCondition(token));
  Solved s;
  s.seconds = SecondsSince(t);
  s.ok = status == ob::PlannerStatus::EXACT_SOLUTION;
  if (s.ok) s.path = fx::PathPoints(*u.pdef);
  return s;
}

void ExpectInsideSquare(const std::vector<Eigen::VectorXd>& path, const Eigen::VectorXd& start,
                        const Eigen::VectorXd& goal) {
  ASSERT_GE(path.size(), 2u);
  EXPECT_LT((path.front() - start).norm(), 1e-12);
  EXPECT_LT((path.back() - goal).norm(), 1e-12);
  for (const auto& q : path) {
    EXPECT_GE(q.minCoeff(), 0.0);
    EXPECT_LE(q.maxCoeff(), 1.0);
  }
}

class FieldTest : public ::testing::TestWithParam<int> {};

TEST_P(FieldTest, ModifiedVfRrtSolvesDeterministicallyWithLowerUpstream) {
  const int which = GetParam();
  const auto field = std::make_shared<fx::UnitSquareField>(which);
  const Eigen::VectorXd start = fx::FieldStart(), goal = fx::FieldGoal();
  std::vector<Eigen::VectorXd> first;
  double u_sum = 0.0;
  const int runs = 5;
  for (int run = 0; run < runs; ++run) {
    const std::uint64_t seed = 100 + static_cast<std::uint64_t>(run);
    const auto u = fx::MakeUnitSquare(start, goal, seed);
    auto planner = std::make_shared<VfRrt>(u.si, field);
    planner->setRange(kSquareStep);
    planner->setMaxIterations(200000);
    const Solved s = SolveSquare(u, planner, 10.0);
    ASSERT_TRUE(s.ok) << fx::FieldName(which) << " seed " << seed;
    ExpectInsideSquare(s.path, start, goal);
    const double U = synergy::UpstreamCriterion(*field, s.path);
    u_sum += U;
    std::printf("%s seed %llu: %.3f s, %llu iterations, %zu nodes, lambda %.3g, U %.3f, length %.3f\n",
                fx::FieldName(which), static_cast<unsigned long long>(seed), s.seconds,
                static_cast<unsigned long long>(planner->iterations()), planner->tree_nodes(), planner->lambda(), U,
                Length(s.path));
    if (run == 0) {
      first = s.path;
      // Same seed, same path, bit for bit.
      const auto u2 = fx::MakeUnitSquare(start, goal, seed);
      auto again = std::make_shared<VfRrt>(u2.si, field);
      again->setRange(kSquareStep);
      again->setMaxIterations(200000);
      const Solved s2 = SolveSquare(u2, again, 10.0);
      ASSERT_TRUE(s2.ok);
      ASSERT_EQ(s2.path.size(), first.size());
      for (std::size_t i = 0; i < first.size(); ++i) EXPECT_EQ((first[i] - s2.path[i]).norm(), 0.0) << i;
    }
  }
  const double u_modified = u_sum / runs;

  // Baselines: the straight line and RRTConnect (same ε) on the same square.
  const double u_straight = synergy::UpstreamCriterion(*field, {start, goal});
  double u_connect = 0.0;
  for (int run = 0; run < runs; ++run) {
    const auto u = fx::MakeUnitSquare(start, goal, 200 + static_cast<std::uint64_t>(run));
    auto connect = std::make_shared<og::RRTConnect>(u.si);
    connect->setRange(kSquareStep);
    const Solved s = SolveSquare(u, connect, 10.0);
    ASSERT_TRUE(s.ok);
    u_connect += synergy::UpstreamCriterion(*field, s.path) / runs;
  }
  std::printf("%s: mean U modified VF-RRT %.3f, straight line %.3f, RRTConnect %.3f\n", fx::FieldName(which),
              u_modified, u_straight, u_connect);
  EXPECT_LT(u_modified, u_straight);
  EXPECT_LT(u_modified, u_connect);
}

INSTANTIATE_TEST_SUITE_P(Table48, FieldTest, ::testing::Range(0, fx::kNumFields),
                         [](const ::testing::TestParamInfo<int>& info) { return fx::FieldName(info.param); });

// A goal within one step of the start is joined at once (Algorithm 10, line 1, applied to the
// root), not left to the field: the vortex would carry the tree around the square first.
TEST(FirstOrder, ModifiedVfRrtJoinsAGoalWithinOneStepOfTheStart) {
  const auto field = std::make_shared<fx::UnitSquareField>(0);
  const Eigen::VectorXd start = fx::FieldStart();
  Eigen::VectorXd goal = start;
  goal[0] += 0.5 * kSquareStep;
  const auto u = fx::MakeUnitSquare(start, goal, 41);
  auto planner = std::make_shared<VfRrt>(u.si, field);
  planner->setRange(kSquareStep);
  planner->setMaxIterations(200000);
  const Solved s = SolveSquare(u, planner, 10.0);
  ASSERT_TRUE(s.ok);
  EXPECT_EQ(planner->iterations(), 0u);
  ASSERT_EQ(s.path.size(), 2u);
  EXPECT_EQ((s.path.front() - start).norm(), 0.0);
  EXPECT_EQ((s.path.back() - goal).norm(), 0.0);
  // One step and a half away, the tree has to grow.
  goal[0] = start[0] + 1.5 * kSquareStep;
  const auto far = fx::MakeUnitSquare(start, goal, 41);
  auto grown = std::make_shared<VfRrt>(far.si, field);
  grown->setRange(kSquareStep);
  grown->setMaxIterations(200000);
  ASSERT_TRUE(SolveSquare(far, grown, 10.0).ok);
  EXPECT_GT(grown->iterations(), 0u);
}

TEST(FirstOrder, OriginalVfRrtSolvesTheVortexWithAFixedSeed) {
  const auto field = std::make_shared<fx::UnitSquareField>(0);
  std::vector<Eigen::VectorXd> paths[2];
  for (int k = 0; k < 2; ++k) {
    const auto u = fx::MakeUnitSquare(fx::FieldStart(), fx::FieldGoal(), 31);
    auto planner = std::make_shared<VfRrtOriginal>(u.si, field);
    planner->setRange(kSquareStep);
    const Solved s = SolveSquare(u, planner, 10.0);
    ASSERT_TRUE(s.ok);
    ExpectInsideSquare(s.path, fx::FieldStart(), fx::FieldGoal());
    paths[k] = s.path;
    std::printf("original VF-RRT, vortex: %.3f s, U %.3f\n", s.seconds, synergy::UpstreamCriterion(*field, s.path));
  }
  // Goal bias and samples are seeded; GNAT's pivots are not (docs/planning.md, "Seeding"), which
  // changes the layout of the tree, not the nearest neighbours: the paths agree.
  ASSERT_EQ(paths[0].size(), paths[1].size());
  for (std::size_t i = 0; i < paths[0].size(); ++i) EXPECT_EQ((paths[0][i] - paths[1][i]).norm(), 0.0);
}

// ---- Fig 4.15: the four-region example ------------------------------------------------------------------

TEST(FourRegion, TreeSeparatesTheRegions) {
  const auto tree = fx::FourRegionTree();
  std::printf("four-region tree: %d leaves, depth %d, k = %d\n", tree->num_leaves(), tree->depth(),
              tree->box_dimension());
  EXPECT_GE(tree->num_leaves(), 3);
  auto direction = [&](double x, double y) { return tree->At(fx::Vec2(x, y)).normalized(); };
  EXPECT_LT(direction(0.15, 0.5)[1], -0.9);  // left: down
  EXPECT_GT(direction(0.5, 0.2)[0], 0.9);    // middle-bottom: right
  EXPECT_GT(direction(0.85, 0.5)[1], 0.9);   // right: up
}

class FosTest : public ::testing::TestWithParam<bool> {};

TEST_P(FosTest, SolvesTheFourRegionExampleDeterministically) {
  const bool bidirectional = GetParam();
  const auto tree = fx::FourRegionTree();
  const Eigen::VectorXd start = fx::RegionStart(), goal = fx::RegionGoal();
  double u_sum = 0.0, t_sum = 0.0;
  const int runs = 5;
  for (int run = 0; run < runs; ++run) {
    const std::uint64_t seed = 300 + static_cast<std::uint64_t>(run);
    std::vector<Eigen::VectorXd> paths[2];
    for (int k = 0; k < (run == 0 ? 2 : 1); ++k) {
      const auto u = fx::MakeUnitSquare(start, goal, seed);
      auto planner = std::make_shared<FosKpiece>(u.si, tree, TreeCellFrame::FromTree(*tree), bidirectional);
      planner->setRange(kSquareStep);
      planner->setMaxIterations(200000);
      const Solved s = SolveSquare(u, planner, 10.0);
      ASSERT_TRUE(s.ok) << planner->getName() << " seed " << seed;
      ExpectInsideSquare(s.path, start, goal);
      paths[k] = s.path;
      if (k == 0) {
        const double U = synergy::UpstreamCriterion(*tree, s.path);
        u_sum += U;
        t_sum += s.seconds;
        std::printf("%s seed %llu: %.4f s, %llu iterations, %zu nodes in %zu cells, U %.3f, length %.3f\n",
                    planner->getName().c_str(), static_cast<unsigned long long>(seed), s.seconds,
                    static_cast<unsigned long long>(planner->iterations()), planner->tree_nodes(),
                    planner->tree_cells(), U, Length(s.path));
      }
    }
    if (run == 0) {
      ASSERT_EQ(paths[0].size(), paths[1].size());
      for (std::size_t i = 0; i < paths[0].size(); ++i) EXPECT_EQ((paths[0][i] - paths[1][i]).norm(), 0.0) << i;
    }
  }
  const double u_straight = synergy::UpstreamCriterion(*tree, {start, goal});
  std::printf("%s: mean time %.4f s, mean U %.3f (straight line %.3f)\n",
              bidirectional ? "FOS-BKPIECE" : "FOS-KPIECE", t_sum / runs, u_sum / runs, u_straight);
}

INSTANTIATE_TEST_SUITE_P(Fig415, FosTest, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& info) {
                           return std::string(info.param ? "FosBkpiece" : "FosKpiece");
                         });

// ---- termination --------------------------------------------------------------------------------------

ob::PlannerPtr MakeSquarePlanner(const std::string& id, const fx::UnitSquare& u,
                                 const std::shared_ptr<const synergy::SynergyTree>& tree) {
  auto p = MakeFirstOrderPlanner(id, u.si, tree, kSquareStep, 0);
  EXPECT_TRUE(p != nullptr) << id;
  return p;
}

const char* const kIds[] = {kVfRrt, kVfRrtOriginal, kFosKpiece, kFosBkpiece};

TEST(Termination, DeadlineStopsEveryPlannerMidPlan) {
  const auto tree = fx::FourRegionTree();
  for (const char* id : kIds) {
    const auto u = fx::MakeUnitSquare(fx::RegionStart(), fx::RegionGoal(), 9, /*wall=*/true);
    auto planner = MakeSquarePlanner(id, u, tree);
    planner->setProblemDefinition(u.pdef);
    planner->setup();
    CancellationToken token;
    token.SetTimeout(0.2);
    const auto t = Clock::now();
    const ob::PlannerStatus status = planner->solve(TerminationCondition(token));
    const double took = SecondsSince(t);
    ob::PlannerData data(u.si);
    planner->getPlannerData(data);
    std::printf("%s walled square, 200 ms deadline: returned after %.1f ms, %u vertices\n", id, took * 1e3,
                data.numVertices());
    EXPECT_NE(status, ob::PlannerStatus::EXACT_SOLUTION) << id;
    EXPECT_GE(took, 0.195) << id;
    EXPECT_LT(took, 0.3) << id;
    EXPECT_GT(data.numVertices(), 10u) << id << " did not plan before the deadline";
  }
}

TEST(Termination, CancelStopsEveryPlannerMidPlan) {
  const auto tree = fx::FourRegionTree();
  for (const char* id : kIds) {
    const auto u = fx::MakeUnitSquare(fx::RegionStart(), fx::RegionGoal(), 10, /*wall=*/true);
    auto planner = MakeSquarePlanner(id, u, tree);
    planner->setProblemDefinition(u.pdef);
    planner->setup();
    CancellationToken token;
    token.SetTimeout(30.0);
    std::thread canceller([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      token.Cancel();
    });
    const auto t = Clock::now();
    const ob::PlannerStatus status = planner->solve(TerminationCondition(token));
    const double took = SecondsSince(t);
    const double latency = std::chrono::duration<double>(Clock::now() - token.StopTime()).count();
    canceller.join();
    std::printf("%s walled square, cancel at 100 ms: returned after %.1f ms (%.3f ms after the cancel)\n", id,
                took * 1e3, latency * 1e3);
    EXPECT_NE(status, ob::PlannerStatus::EXACT_SOLUTION) << id;
    EXPECT_GE(took, 0.095) << id;
    EXPECT_LT(latency, 0.05) << id;
  }
}

// ---- resuming solve() (the time-sliced race) -----------------------------------------------------------

// A termination condition that lets `iterations` iterations run (one evaluation each, plus the last).
ob::PlannerTerminationCondition Iterations(int iterations) {
  auto left = std::make_shared<int>(iterations);
  return ob::PlannerTerminationCondition([left] { return (*left)-- <= 0; });
}

// Vertex states of a planner's data, sorted (the order of a nearest-neighbour structure's listing
// depends on its own pivots, not on the tree).
std::vector<Eigen::VectorXd> Vertices(const ob::PlannerPtr& planner, const ob::SpaceInformationPtr& si) {
  ob::PlannerData data(si);
  planner->getPlannerData(data);
  std::vector<Eigen::VectorXd> out;
  for (unsigned int i = 0; i < data.numVertices(); ++i) {
    const auto* s = data.getVertex(i).getState()->as<ob::RealVectorStateSpace::StateType>();
    out.push_back(fx::Vec2(s->values[0], s->values[1]));
  }
  std::sort(out.begin(), out.end(), [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return std::lexicographical_compare(a.data(), a.data() + a.size(), b.data(), b.data() + b.size());
  });
  return out;
}

const char* const kResumingIds[] = {kVfRrt, kFosKpiece, kFosBkpiece};

// Three solves of 300 iterations grow the trees one solve of 900 grows, bit for bit (the trees,
// λ, the tree grown next and the generators are the planner's only state).
TEST(Resume, SlicedSolvesGrowTheTreeOfOneSolve) {
  const auto tree = fx::FourRegionTree();
  for (const char* id : kResumingIds) {
    const auto u1 = fx::MakeUnitSquare(fx::RegionStart(), fx::RegionGoal(), 21, /*wall=*/true);
    auto once = MakeSquarePlanner(id, u1, tree);
    once->setProblemDefinition(u1.pdef);
    once->setup();
    ASSERT_EQ(once->solve(Iterations(900)), ob::PlannerStatus::TIMEOUT) << id;
    const auto* once_counters = dynamic_cast<const PlannerCounters*>(once.get());
    ASSERT_NE(once_counters, nullptr) << id;
    EXPECT_EQ(once_counters->iterations(), 900u) << id;

    const auto u3 = fx::MakeUnitSquare(fx::RegionStart(), fx::RegionGoal(), 21, /*wall=*/true);
    auto sliced = MakeSquarePlanner(id, u3, tree);
    sliced->setProblemDefinition(u3.pdef);
    sliced->setup();
    const auto* counters = dynamic_cast<const PlannerCounters*>(sliced.get());
    std::uint64_t iterations = 0;
    std::vector<std::size_t> nodes;
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(sliced->solve(Iterations(300)), ob::PlannerStatus::TIMEOUT) << id << " slice " << k;
      iterations += counters->iterations();
      nodes.push_back(counters->tree_nodes());
    }
    std::printf("%s walled square: nodes after each 300-iteration solve %zu %zu %zu, one solve %zu\n", id,
                nodes[0], nodes[1], nodes[2], once_counters->tree_nodes());
    EXPECT_EQ(iterations, 900u) << id;
    EXPECT_GT(nodes[1], nodes[0]) << id;
    EXPECT_GT(nodes[2], nodes[1]) << id;
    const auto a = Vertices(once, u1.si), b = Vertices(sliced, u3.si);
    ASSERT_EQ(a.size(), b.size()) << id;
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ((a[i] - b[i]).norm(), 0.0) << id << " vertex " << i;
  }
}

// Solves of 25 iterations until one solves find the path of one solve, bit for bit.
TEST(Resume, SlicedSolvesFindThePathOfOneSolve) {
  const auto tree = fx::FourRegionTree();
  for (const char* id : kResumingIds) {
    const auto u1 = fx::MakeUnitSquare(fx::RegionStart(), fx::RegionGoal(), 22);
    auto once = MakeSquarePlanner(id, u1, tree);
    const Solved s = SolveSquare(u1, once, 10.0);
    ASSERT_TRUE(s.ok) << id;

    const auto u2 = fx::MakeUnitSquare(fx::RegionStart(), fx::RegionGoal(), 22);
    auto sliced = MakeSquarePlanner(id, u2, tree);
    sliced->setProblemDefinition(u2.pdef);
    sliced->setup();
    int slices = 0;
    ob::PlannerStatus status = ob::PlannerStatus::TIMEOUT;
    while (status == ob::PlannerStatus::TIMEOUT && slices < 100000) {
      status = sliced->solve(Iterations(25));
      ++slices;
    }
    ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION) << id;
    const auto path = fx::PathPoints(*u2.pdef);
    std::printf("%s square: solved in %d solves of 25 iterations, %zu waypoints\n", id, slices, path.size());
    EXPECT_GT(slices, 1) << id;
    ASSERT_EQ(path.size(), s.path.size()) << id;
    for (std::size_t i = 0; i < path.size(); ++i)
      EXPECT_EQ((path[i] - s.path[i]).norm(), 0.0) << id << " " << i;
  }
}

// ---- MADAR arms, home -> ready ------------------------------------------------------------------------

class MadarFos : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string dir = SYNERGOS_TEST_ROBOTS_DIR;
    model_ = robot::RobotModel::Load(dir + "/madar/madar.urdf", dir + "/madar/madar.groups.xml");
    pool_ = new ThreadPool(2);
    const robot::Group& arms = model_->FindGroup("arms");
    home_ = model_->GetGroupValues(arms, model_->HomeState());
    const auto& ready = model_->FindNamedState("ready");
    Eigen::VectorXd full = model_->HomeState();
    model_->SetGroupValues(model_->FindGroup(ready.group), ready.values, full);
    ready_ = model_->GetGroupValues(arms, full);
    tree_ = fx::LineTree(home_, ready_);
  }
  static void TearDownTestSuite() {
    delete pool_;
    pool_ = nullptr;
    tree_.reset();
    model_.reset();
  }

  PlanningRequest Request(const std::string& id) const {
    PlanningRequest r;
    r.group = "arms";
    r.start_state = model_->HomeState();
    r.goal = ConfigurationSet::Single(ready_);
    r.planner = id;
    r.synergy_tree = tree_;
    r.allowed_time = 30.0;
    r.seed = 7;
    r.params.instances = 2;
    r.params.range = 0.3;
    return r;
  }

  /// Every state inside the limits, every segment collision-free at 0.01 rad (as planning_test).
  void ExpectValidPath(const collision::CollisionWorldPtr& world, const std::vector<Eigen::VectorXd>& path) const {
    ASSERT_GE(path.size(), 2u);
    EXPECT_LT((path.front() - home_).norm(), 1e-9);
    EXPECT_LT((path.back() - ready_).norm(), 1e-9);
    const robot::Group& arms = model_->FindGroup("arms");
    collision::CollisionChecker checker(world);
    collision::MotionParams mp;
    mp.max_step_rad = 0.01;
    mp.check_start = true;
    Eigen::VectorXd a = model_->HomeState(), b = model_->HomeState();
    for (std::size_t i = 0; i < path.size(); ++i) {
      EXPECT_NO_THROW(model_->CheckGroupValues(arms, path[i], "path", 1e-9)) << "state " << i;
      if (i + 1 == path.size()) break;
      model_->SetGroupValues(arms, path[i], a);
      model_->SetGroupValues(arms, path[i + 1], b);
      const auto r = checker.CheckMotion(a, b, *world->GroupPairs("arms"), collision::Margin::kPlanning, mp);
      EXPECT_TRUE(r.valid) << "segment " << i << " collides at " << r.collision_fraction;
      const auto all = checker.CheckMotion(a, b, *world->AllPairs(), collision::Margin::kNone, mp);
      EXPECT_TRUE(all.valid) << "segment " << i << " touches at " << all.collision_fraction;
    }
  }

  static robot::RobotModelPtr model_;
  static ThreadPool* pool_;
  static Eigen::VectorXd home_, ready_;
  static std::shared_ptr<const synergy::SynergyTree> tree_;
};

robot::RobotModelPtr MadarFos::model_;
ThreadPool* MadarFos::pool_ = nullptr;
Eigen::VectorXd MadarFos::home_, MadarFos::ready_;
std::shared_ptr<const synergy::SynergyTree> MadarFos::tree_;

TEST_F(MadarFos, LineTreeHasBkFromThe95PercentRule) {
  std::printf("line tree: k = %d, %d leaves, field rank of leaf 0: %d\n", tree_->box_dimension(),
              tree_->num_leaves(), tree_->LeafFieldRank(0));
  EXPECT_GE(tree_->box_dimension(), 2);
  EXPECT_LT(tree_->box_dimension(), 12);
  // The field points from home to ready.
  EXPECT_GT(tree_->At(0.5 * (home_ + ready_)).normalized().dot((ready_ - home_).normalized()), 0.9);
}

TEST_F(MadarFos, EveryFirstOrderPlannerSolvesHomeToReadyDeterministically) {
  const auto world = collision::CollisionWorld::Build(model_, scene::Scene::Empty());
  MotionPlanner planner(world, *pool_);
  for (const char* id : kIds) {
    PlanningRequest req = Request(id);
    req.deterministic = true;
    const PlanningResult a = planner.Plan(req);
    const PlanningResult b = planner.Plan(req);
    ASSERT_EQ(a.status, PlanningStatus::kSolved) << id << ": " << a.message;
    ASSERT_EQ(b.status, PlanningStatus::kSolved) << id << ": " << b.message;
    const double U = synergy::UpstreamCriterion(*tree_, a.path);
    std::printf("%-16s det: %.3f s, winner %d, it %lld, nodes %lld, checks %lld, waypoints %zu, motion %.2f rad, "
                "U %.3f (straight %.3f)\n",
                id, a.total_seconds, a.winning_instance, static_cast<long long>(a.iterations),
                static_cast<long long>(a.tree_nodes), static_cast<long long>(a.collision_checks), a.path.size(),
                a.metrics.joint_motion_rad, U, synergy::UpstreamCriterion(*tree_, {home_, ready_}));
    EXPECT_EQ(a.winning_instance, b.winning_instance) << id;
    ASSERT_EQ(a.path.size(), b.path.size()) << id;
    for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ((a.path[i] - b.path[i]).norm(), 0.0) << id << " " << i;
    ExpectValidPath(world, a.path);
  }
}

// The time-sliced race (docs/planning.md, "Racing") for a first-order planner: on one worker, the
// first query's goal (ready) has the right palm inside a closed cage that only the palm may not
// cross, so its instances never solve; the second query's goal is a step from home. Unsliced, the
// first instance would hold the worker until the deadline; sliced, the easy query wins at once.
TEST_F(MadarFos, TimeSlicedRaceLetsAnEasyQueryWinOnOneWorker) {
  Eigen::VectorXd ready_full = model_->HomeState();
  model_->SetGroupValues(model_->FindGroup("arms"), ready_, ready_full);
  robot::Kinematics kin(model_);
  const int palm_link = model_->FindLink("right_palm_link");
  const Eigen::Vector3d palm = kin.LinkPose(ready_full, palm_link).translation();
  auto cage = std::make_shared<scene::Object>();
  cage->name = "cage";
  cage->pose = Eigen::Isometry3d::Identity();
  cage->pose.translation() = palm;
  const double inner = 0.2, wall = 0.05;  // half side inside, thickness (the palm cannot tunnel)
  for (int axis = 0; axis < 3; ++axis) {
    for (const double side : {-1.0, 1.0}) {
      Eigen::Vector3d size = Eigen::Vector3d::Constant(2.0 * (inner + wall));
      size[axis] = wall;
      Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
      at.translation()[axis] = side * (inner + 0.5 * wall);
      cage->shapes.push_back({scene::Geometry::Box(size), at});
    }
  }
  const auto world =
      collision::CollisionWorld::Build(model_, scene::Scene::Empty()->Apply({scene::SceneChange::Add(cage)}));
  auto allowed = std::make_shared<collision::AllowedCollisions>(*world);
  for (const auto& link : model_->links()) {
    if (link.name != "right_palm_link" && !link.collision.empty()) allowed->Allow("cage", link.name);
  }
  const Eigen::VectorXd easy = home_ + 0.1 * (ready_ - home_).normalized();  // 0.1 rad along the line
  GroupChecker checker(world, "arms", model_->HomeState(), 0.02, allowed.get());
  ASSERT_TRUE(checker.IsValid(ready_));
  ASSERT_TRUE(checker.IsValid(home_));
  ASSERT_TRUE(checker.IsValid(easy));
  PlanningRequest req = Request(kFosBkpiece);
  req.allowed_collisions = allowed;
  req.goal = ConfigurationSet::List({ready_, easy});
  req.params.instances = 4;  // instances 0 and 2 get ready, 1 and 3 the easy goal
  req.allowed_time = 3.0;
  ThreadPool one(1);
  MotionPlanner planner(world, one);
  for (const char* id : kResumingIds) {
    req.planner = id;
    const PlanningResult r = planner.Plan(req);
    std::printf(
        "%-12s caged ready and an easy goal, one worker: %s in %.3f s, winner %d (query %d), "
        "instance 0: %lld iterations, %lld nodes, %.3f s\n",
        id, ToString(r.status), r.total_seconds, r.winning_instance, r.winning_query,
        static_cast<long long>(r.instances.empty() ? 0 : r.instances[0].iterations),
        static_cast<long long>(r.instances.empty() ? 0 : r.instances[0].tree_nodes),
        r.instances.empty() ? 0.0 : r.instances[0].search_seconds);
    ASSERT_EQ(r.status, PlanningStatus::kSolved) << id << ": " << r.message;
    ASSERT_EQ(r.num_valid_queries, 2) << id;
    EXPECT_EQ(r.winning_query, 1) << id;
    EXPECT_EQ(r.winning_instance % 2, 1) << id;
    EXPECT_LT((r.path.back() - easy).cwiseAbs().maxCoeff(), 1e-9) << id;
    ASSERT_EQ(r.instances.size(), 4u) << id;
    EXPECT_FALSE(r.instances[0].solved) << id;
    EXPECT_TRUE(r.instances[0].stopped) << id;
  }
}

TEST_F(MadarFos, RequestWithoutTreeIsRejected) {
  const auto world = collision::CollisionWorld::Build(model_, scene::Scene::Empty());
  MotionPlanner planner(world, *pool_);
  PlanningRequest req = Request(kFosBkpiece);
  req.synergy_tree.reset();
  try {
    planner.Plan(req);
    ADD_FAILURE() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), "synergy_tree");
  }
}

}  // namespace
}  // namespace synergos::planning
