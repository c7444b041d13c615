// Chapter 5 planners (docs/planning.md, "Chapter 5 planners"): the approach planner with the sector
// tree (Section 5.1.3, Algorithm 12), the hand-arm multi-goal planner (Section 5.2.3, Algorithms
// 13-14) and the shortcutting that keeps a path in B_k. Small MADAR problems, fixed seeds.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <random>
#include <thread>

#include "core/collision/collision_checker.h"
#include "core/collision/collision_world.h"
#include "core/common/angles.h"
#include "core/common/error.h"
#include "core/planning/group_checker.h"
#include "core/planning/hand_arm_planner.h"
#include "core/planning/planner.h"
#include "core/planning/shortcut.h"
#include "core/planning/thread_pool.h"
#include "core/robot/kinematics.h"
#include "core/robot/robot_model.h"
#include "core/scene/scene.h"
#include "core/synergy/basis.h"
#include "core/synergy/box.h"
#include "core/synergy/sector_tree.h"

namespace synergos::planning {
namespace {

using Clock = std::chrono::steady_clock;
constexpr const char* kMobile = "mobile_upper_body";  // base (x, y, yaw) + arms (madar.groups.xml)

std::shared_ptr<const synergy::SynergyBox> BoxOf(const Eigen::MatrixXd& samples, double beta = 0.05) {
  const auto basis = synergy::ComputeBasis(
      samples, std::vector<synergy::CoordinateKind>(static_cast<std::size_t>(samples.cols()),
                                                    synergy::CoordinateKind::kAngular));
  synergy::SynergyBoxParams p;
  p.beta = beta;
  return std::make_shared<synergy::SynergyBox>(basis, p);
}

class Chapter5Test : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string dir = std::string(SYNERGOS_TEST_ROBOTS_DIR) + "/madar";
    model_ = robot::RobotModel::Load(dir + "/madar.urdf", dir + "/madar.groups.xml");
    pool_ = new ThreadPool(2);
    table_world_ = collision::CollisionWorld::Build(model_, scene::Scene::Load(dir + "/scenes/table.json"));
    empty_world_ = collision::CollisionWorld::Build(model_, scene::Scene::Empty());
  }
  static void TearDownTestSuite() {
    delete pool_;
    pool_ = nullptr;
    table_world_.reset();
    empty_world_.reset();
    model_.reset();
  }

  Eigen::VectorXd Home() const { return model_->HomeState(); }
  Eigen::VectorXd Ready() const {
    const auto& s = model_->FindNamedState("ready");
    Eigen::VectorXd full = Home();
    model_->SetGroupValues(model_->FindGroup(s.group), s.values, full);
    return full;
  }
  const robot::Group& G(const std::string& name) const { return model_->FindGroup(name); }

  // ---- approach: a sector tree of synthetic upper-body samples (arms at rest far from the table,
  // ready near it, the torso facing the table), table frame at world (0.8, 0), yaw 0.
  static std::shared_ptr<const synergy::SectorTree> SectorTreeFor(const Chapter5Test& t) {
    const Eigen::VectorXd h = t.model_->GetGroupValues(t.G("arms"), t.Home());
    const Eigen::VectorXd r = t.model_->GetGroupValues(t.G("arms"), t.Ready());
    std::mt19937_64 rng(11);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    const int m = 3000;
    Eigen::MatrixXd xy(m, 2), theta(m, 13);
    for (int s = 0; s < m; ++s) {
      const double rho = 0.7 + 2.6 * uniform(rng), phi = kPi + 0.9 * (2 * uniform(rng) - 1);
      xy(s, 0) = rho * std::cos(phi);
      xy(s, 1) = rho * std::sin(phi);
      const double reach = std::clamp((2.2 - rho) / 1.4, 0.0, 1.0);
      theta(s, 0) = WrapToPi(phi - kPi) + 0.1 * normal(rng);
      const Eigen::VectorXd arms = h + reach * (r - h);
      for (int j = 0; j < 12; ++j) theta(s, 1 + j) = arms[j] + 0.08 * normal(rng);
    }
    synergy::SectorTreeParams p;
    p.min_samples = 400;
    return std::make_shared<const synergy::SectorTree>(synergy::BuildSectorTree(
        xy, theta, std::vector<synergy::CoordinateKind>(13, synergy::CoordinateKind::kAngular), p));
  }

  PlanningRequest ApproachRequest(const std::string& planner) const {
    static const auto tree = SectorTreeFor(*this);
    PlanningRequest r;
    r.group = kMobile;
    Eigen::VectorXd start = Home();
    start[model_->FindVariable("base_x_joint")] = -1.3;
    start[model_->FindVariable("base_y_joint")] = 0.25;
    start[model_->FindVariable("base_yaw_joint")] = -0.2;
    r.start_state = start;
    r.goal = ConfigurationSet::Single(model_->GetGroupValues(G(kMobile), Ready()));
    r.planner = planner;
    r.approach.sector_tree = tree;
    r.approach.table_pose = Eigen::Vector3d(0.8, 0.0, 0.0);
    r.allowed_time = 20.0;
    r.seed = 5;
    r.params.instances = 2;
    return r;
  }

  // ---- hand-arm: goals from IK of flange poses reached by known right-arm configurations, the
  // hand closed per family; synthetic pre-grasp and family boxes over the 16 hand joints.
  /// The right arm halfway from home to ready: the arm pose the grasp targets vary about.
  Eigen::VectorXd GraspArm() const {
    return Home() + 0.5 * (Ready() - Home());
  }
  Eigen::VectorXd HandHome() const { return model_->GetGroupValues(G("right_hand"), Home()); }
  Eigen::VectorXd Closed(int family) const {
    const robot::Group& hand = G("right_hand");
    Eigen::VectorXd q = HandHome();
    for (int j = 0; j < 16; ++j) {
      const auto& lim = model_->variables()[static_cast<std::size_t>(hand.variables[static_cast<std::size_t>(j)])].limits;
      const int finger = j / 4, joint = j % 4;  // index, middle, ring, thumb
      const bool closes = family == 1 || (family == 2 && (finger == 0 || finger == 3)) ||
                          (family == 3 && finger != 2) || (family == 4 && finger == 3);
      const double amount = 0.3;  // nearer the limits the closed fingers touch each other at the margin
      if (closes && (joint > 0 || finger == 3)) q[j] += amount * (0.25 + 0.08 * family) * (lim.upper - q[j]);
    }
    return q;
  }
  std::shared_ptr<const synergy::SynergyBox> FamilyBox(const Eigen::VectorXd& from, const Eigen::VectorXd& to,
                                                       std::uint64_t seed) const {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    Eigen::VectorXd d1(16), d2(16);
    for (int j = 0; j < 16; ++j) {
      d1[j] = normal(rng);
      d2[j] = normal(rng);
    }
    d1.normalize();
    d2.normalize();
    Eigen::MatrixXd s(300, 16);
    for (int i = 0; i < 300; ++i) {
      Eigen::VectorXd q = from + uniform(rng) * (to - from) + 0.05 * normal(rng) * d1 + 0.03 * normal(rng) * d2;
      for (int j = 0; j < 16; ++j) q[j] += 0.005 * normal(rng);
      s.row(i) = q.transpose();
    }
    return BoxOf(s);
  }

  PlanningRequest HandArmRequest(const std::string& variant) const {
    const Eigen::VectorXd ready = GraspArm();
    robot::Kinematics kin(model_);
    const int flange = model_->FindLink("right_flange");
    std::vector<GraspTarget> targets;
    const robot::Group& arm = G("right_arm");
    for (int g = 0; g < 4; ++g) {
      Eigen::VectorXd s = ready;
      s[arm.variables[0]] += 0.15 * (g - 1.5);
      s[arm.variables[2]] -= 0.05 * g;
      GraspTarget t;
      t.name = "g" + std::to_string(g + 1);
      t.family = g + 1;
      t.flange_world = kin.LinkPose(s, flange);
      t.hand = Closed(g + 1);
      targets.push_back(t);
    }
    const GraspGoals goals = GraspGoalConfigurations(model_, "right_hand_arm", "right_arm", "right_hand", Home(), targets);
    PlanningRequest r;
    r.group = "right_hand_arm";
    r.start_state = Home();
    r.goal = ConfigurationSet::List(goals.configurations);
    r.planner = kHandArm;
    r.hand_arm.goal_families = goals.families;
    if (variant != "none") {
      r.hand_arm.pregrasp_box = FamilyBox(HandHome(), HandHome(), 100);
      for (int f = 1; f <= 4; ++f) {
        const int use = variant == "mismatched" ? f % 4 + 1 : f;
        r.hand_arm.family_boxes.push_back(FamilyBox(HandHome(), Closed(use), 100 + static_cast<std::uint64_t>(use)));
      }
    }
    r.allowed_time = 20.0;
    r.seed = 9;
    r.params.instances = 2;
    return r;
  }

  /// Limits and collisions of every segment at 0.005 rad (4x denser than planning): the group's
  /// pairs at the planning margin and every pair at contact.
  void ExpectValidPath(const collision::CollisionWorldPtr& world, const std::string& group,
                       const std::vector<Eigen::VectorXd>& path, const Eigen::VectorXd& full_start) const {
    ASSERT_GE(path.size(), 2u);
    const robot::Group& g = G(group);
    collision::CollisionChecker checker(world);
    collision::MotionParams mp;
    mp.max_step_rad = 0.005;
    mp.check_start = true;
    Eigen::VectorXd a = full_start, b = full_start;
    for (std::size_t i = 0; i < path.size(); ++i) {
      EXPECT_NO_THROW(model_->CheckGroupValues(g, path[i], "path", 1e-9)) << "state " << i;
      if (i + 1 == path.size()) break;
      model_->SetGroupValues(g, path[i], a);
      model_->SetGroupValues(g, path[i + 1], b);
      EXPECT_TRUE(checker.CheckMotion(a, b, *world->GroupPairs(group), collision::Margin::kPlanning, mp).valid)
          << "segment " << i;
      EXPECT_TRUE(checker.CheckMotion(a, b, *world->AllPairs(), collision::Margin::kNone, mp).valid) << "segment " << i;
    }
  }

  static void Print(const std::string& what, const PlanningResult& r) {
    std::printf("%-30s %-9s %.3f s it %lld nodes %lld checks %lld waypoints %zu motion %.2f rad\n", what.c_str(),
                ToString(r.status), r.total_seconds, static_cast<long long>(r.iterations),
                static_cast<long long>(r.tree_nodes), static_cast<long long>(r.collision_checks), r.path.size(),
                r.metrics.joint_motion_rad);
  }

  static robot::RobotModelPtr model_;
  static ThreadPool* pool_;
  static collision::CollisionWorldPtr table_world_, empty_world_;
};

robot::RobotModelPtr Chapter5Test::model_;
ThreadPool* Chapter5Test::pool_ = nullptr;
collision::CollisionWorldPtr Chapter5Test::table_world_, Chapter5Test::empty_world_;

// ---- approach planner ---------------------------------------------------------------------------

TEST_F(Chapter5Test, SectorTreeHasSeveralSectors) {
  const auto r = ApproachRequest(kApproach);
  EXPECT_GE(r.approach.sector_tree->num_leaves(), 2);
}

TEST_F(Chapter5Test, ApproachSolvesDeterministicallyWithValidPath) {
  MotionPlanner planner(table_world_, *pool_);
  PlanningRequest r = ApproachRequest(kApproach);
  r.deterministic = true;
  const PlanningResult a = planner.Plan(r);
  Print("approach", a);
  ASSERT_EQ(a.status, PlanningStatus::kSolved) << a.message;
  const PlanningResult b = planner.Plan(r);
  ASSERT_EQ(b.status, PlanningStatus::kSolved);
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i], b.path[i]) << "state " << i;
  EXPECT_LT((a.path.front() - model_->GetGroupValues(G(kMobile), r.start_state)).norm(), 1e-9);
  EXPECT_LT((a.path.back() - r.goal.configurations[0]).norm(), 1e-9);
  ExpectValidPath(table_world_, kMobile, a.path, r.start_state);
}

TEST_F(Chapter5Test, ApproachBaselineRrtConnectSolvesTheSameProblem) {
  MotionPlanner planner(table_world_, *pool_);
  const PlanningResult a = planner.Plan(ApproachRequest(kRrtConnect));
  Print("rrtconnect (approach problem)", a);
  ASSERT_EQ(a.status, PlanningStatus::kSolved) << a.message;
  ExpectValidPath(table_world_, kMobile, a.path, ApproachRequest(kRrtConnect).start_state);
}

TEST_F(Chapter5Test, ApproachRejectsMissingSectorTree) {
  MotionPlanner planner(table_world_, *pool_);
  PlanningRequest r = ApproachRequest(kApproach);
  r.approach.sector_tree.reset();
  EXPECT_THROW(planner.Plan(r), InvalidArgument);
  r = ApproachRequest(kApproach);
  r.planner = "no_such";
  try {
    planner.Plan(r);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("\"hand_arm\""), std::string::npos);
  }
}

TEST_F(Chapter5Test, ApproachStopsAtTheDeadlineAndOnCancel) {
  MotionPlanner planner(table_world_, *pool_);
  PlanningRequest r = ApproachRequest(kApproach);
  r.approach.base_range = 1e-4;  // steps too small to get anywhere in time
  r.approach.upper_body_range = 1e-4;
  r.allowed_time = 0.3;
  Clock::time_point t0 = Clock::now();
  PlanningResult res = planner.Plan(r);
  EXPECT_EQ(res.status, PlanningStatus::kTimeout);
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 1.0);
  r.allowed_time = 30.0;
  CancellationToken cancel;
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    cancel.Cancel();
  });
  t0 = Clock::now();
  res = planner.Plan(r, &cancel);
  canceller.join();
  EXPECT_EQ(res.status, PlanningStatus::kCancelled);
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 1.0);
}

// ---- hand-arm planner ---------------------------------------------------------------------------

TEST_F(Chapter5Test, GraspGoalsComeFromIk) {
  const PlanningRequest r = HandArmRequest("proper");
  ASSERT_EQ(r.goal.configurations.size(), 4u);
  robot::Kinematics kin(model_);
  const robot::Group& g = G("right_hand_arm");
  for (std::size_t i = 0; i < 4; ++i) {
    Eigen::VectorXd s = Home();
    model_->SetGroupValues(g, r.goal.configurations[i], s);
    Eigen::VectorXd expect = GraspArm();
    expect[G("right_arm").variables[0]] += 0.15 * (static_cast<double>(i) - 1.5);
    expect[G("right_arm").variables[2]] -= 0.05 * static_cast<double>(i);
    const Eigen::Isometry3d want = kin.LinkPose(expect, model_->FindLink("right_flange"));
    const Eigen::Isometry3d got = kin.LinkPose(s, model_->FindLink("right_flange"));
    EXPECT_LT((want.matrix() - got.matrix()).norm(), 1e-6);
    EXPECT_LT((model_->GetGroupValues(G("right_hand"), s) - Closed(static_cast<int>(i) + 1)).norm(), 1e-12);
  }
}

TEST_F(Chapter5Test, HandArmSolvesEveryVariantDeterministically) {
  MotionPlanner planner(empty_world_, *pool_);
  for (const std::string variant : {"none", "proper", "mismatched"}) {
    PlanningRequest r = HandArmRequest(variant);
    r.deterministic = true;
    const PlanningResult a = planner.Plan(r);
    Print("hand_arm " + variant, a);
    ASSERT_EQ(a.status, PlanningStatus::kSolved) << variant << ": " << a.message;
    const PlanningResult b = planner.Plan(r);
    ASSERT_EQ(a.path.size(), b.path.size()) << variant;
    for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i], b.path[i]) << variant << " state " << i;
    bool at_goal = false;
    for (const auto& q : r.goal.configurations) at_goal = at_goal || (a.path.back() - q).norm() < 1e-9;
    EXPECT_TRUE(at_goal) << variant;
    ExpectValidPath(empty_world_, "right_hand_arm", a.path, r.start_state);
  }
}

TEST_F(Chapter5Test, HandArmStopsOnCancel) {
  MotionPlanner planner(empty_world_, *pool_);
  PlanningRequest r = HandArmRequest("proper");
  r.params.range = 1e-4;
  CancellationToken cancel;
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    cancel.Cancel();
  });
  const Clock::time_point t0 = Clock::now();
  const PlanningResult res = planner.Plan(r, &cancel);
  canceller.join();
  EXPECT_EQ(res.status, PlanningStatus::kCancelled);
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 1.0);
  r.allowed_time = 0.3;
  EXPECT_EQ(planner.Plan(r).status, PlanningStatus::kTimeout);
}

// ---- shortcutting ---------------------------------------------------------------------------------

class ShortcutTest : public Chapter5Test {
 protected:
  /// B_k (k = 2) of samples around the straight line home -> ready of the arms.
  void SetUp() override {
    line_start_ = model_->GetGroupValues(G("arms"), Home());
    line_end_ = model_->GetGroupValues(G("arms"), Ready());
  }
  Eigen::VectorXd line_start_, line_end_;
  /// home + t (ready - home): near home the arms hang close to the body, so the zig-zag starts at 0.3.
  Eigen::VectorXd Line(double t) const { return line_start_ + t * (line_end_ - line_start_); }
  std::shared_ptr<const synergy::SynergyBox> LineBox() const {
    const Eigen::VectorXd h = line_start_, r = line_end_;
    std::mt19937_64 rng(3);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    Eigen::VectorXd d(12), e(12);
    for (int j = 0; j < 12; ++j) {
      d[j] = normal(rng);
      e[j] = normal(rng);
    }
    d.normalize();
    e -= e.dot(d) * d;
    e.normalize();
    Eigen::MatrixXd s(400, 12);
    for (int i = 0; i < 400; ++i) {
      Eigen::VectorXd q = h + uniform(rng) * (r - h) + 0.5 * normal(rng) * d + 0.3 * normal(rng) * e;
      for (int j = 0; j < 12; ++j) q[j] += 0.01 * normal(rng);
      s.row(i) = q.transpose();
    }
    return BoxOf(s, 0.05);
  }
  /// home, a zig-zag in B_k (z alternating about the projected line), ready: the ends lie off B_k's
  /// flat, as ZOS-RRTConnect's q -> q' segments.
  std::vector<Eigen::VectorXd> ZigZag(const synergy::SynergyBox& box) const {
    std::vector<Eigen::VectorXd> path;
    const int k = box.dimension();
    for (int i = 0; i <= 8; ++i) {
      Eigen::VectorXd z = Eigen::VectorXd::Zero(k);
      // Along the line home -> ready (projected), zig-zagging by 0.1 rad along the other axes.
      const Eigen::VectorXd on_line = box.ToBoxCoordinates(Line(0.3 + 0.7 * i / 8.0));
      z = on_line;
      for (int j = 1; j < k && i > 0 && i < 8; ++j) z[j] += (i % 2 ? 0.1 : -0.1);
      for (int j = 0; j < k; ++j) z[j] = std::clamp(z[j], -box.half_widths()[j], box.half_widths()[j]);
      path.push_back(i == 0 ? Line(0.3) : i == 8 ? line_end_ : box.ToConfiguration(z));
    }
    return path;
  }
};

TEST_F(ShortcutTest, ShortensAZigZagAndKeepsItValid) {
  const auto box = LineBox();
  ASSERT_GE(box->dimension(), 2);
  GroupChecker checker(empty_world_, "arms", Home(), 0.02);
  std::vector<Eigen::VectorXd> path = ZigZag(*box);
  for (std::size_t i = 0; i + 1 < path.size(); ++i) ASSERT_TRUE(checker.CheckMotion(path[i], path[i + 1])) << i;
  const auto start = path.front(), goal = path.back();
  std::mt19937_64 rng(1);
  ShortcutOptions o;
  o.enabled = true;
  const ShortcutReport rep = ShortcutPath(path, checker, nullptr, o, rng);
  std::printf("zig-zag: %.3f -> %.3f rad, %d of %d accepted\n", rep.length_before, rep.length_after, rep.accepted,
              rep.attempts);
  EXPECT_LT(rep.length_after, 0.9 * rep.length_before);
  EXPECT_EQ(path.front(), start);
  EXPECT_EQ(path.back(), goal);
  ExpectValidPath(empty_world_, "arms", path, Home());
}

TEST_F(ShortcutTest, KeepsThePathInBkWhenAsked) {
  const auto box = LineBox();
  GroupChecker checker(empty_world_, "arms", Home(), 0.02);
  std::vector<Eigen::VectorXd> path = ZigZag(*box);
  for (std::size_t i = 0; i + 1 < path.size(); ++i) ASSERT_TRUE(checker.CheckMotion(path[i], path[i + 1])) << i;
  const PathMetrics before = ComputePathMetrics(*model_, G("arms"), path, box.get());
  std::mt19937_64 rng(2);
  ShortcutOptions o;
  o.enabled = true;
  o.keep_in_box = true;
  o.attempts = 200;
  std::vector<Eigen::VectorXd> kept = path;
  const ShortcutReport rep = ShortcutPath(kept, checker, box.get(), o, rng);
  const PathMetrics after = ComputePathMetrics(*model_, G("arms"), kept, box.get());
  std::printf("in B_k: %.3f -> %.3f rad, in-box %.3f -> %.3f\n", rep.length_before, rep.length_after,
              before.fraction_in_box, after.fraction_in_box);
  EXPECT_LT(rep.length_after, rep.length_before);
  EXPECT_GE(after.fraction_in_box, before.fraction_in_box - 0.02);
  // Every state sampled on the inner stretch (between the two off-flat end segments) is in B_k.
  for (std::size_t i = 1; i + 2 < kept.size(); ++i) {
    for (int s = 0; s <= 20; ++s) {
      const Eigen::VectorXd q = kept[i] + (s / 20.0) * (kept[i + 1] - kept[i]);
      EXPECT_TRUE(box->Contains(q, 1e-6)) << "segment " << i;
    }
  }
  ExpectValidPath(empty_world_, "arms", kept, Home());
  // Without the constraint the ends are cut off the flat.
  std::mt19937_64 rng2(2);
  o.keep_in_box = false;
  std::vector<Eigen::VectorXd> free = path;
  ShortcutPath(free, checker, box.get(), o, rng2);
  EXPECT_LE(JointMotion(free, checker.continuous()), rep.length_before);
}

TEST_F(ShortcutTest, PlanningRequestOption) {
  MotionPlanner planner(empty_world_, *pool_);
  PlanningRequest r;
  r.group = "arms";
  r.start_state = Home();
  r.goal = ConfigurationSet::Single(model_->GetGroupValues(G("arms"), Ready()));
  r.planner = kZosRrtConnect;
  r.box = LineBox();
  r.seed = 4;
  r.params.instances = 2;
  r.deterministic = true;
  r.shortcut.enabled = true;
  r.shortcut.keep_in_box = true;
  const PlanningResult res = planner.Plan(r);
  ASSERT_EQ(res.status, PlanningStatus::kSolved) << res.message;
  EXPECT_TRUE(res.shortcut.applied);
  EXPECT_LE(res.shortcut.length_after, res.shortcut.length_before + 1e-12);
  EXPECT_GE(res.shortcut.fraction_in_box_after, res.shortcut.fraction_in_box_before - 0.05);
  std::printf("zos + shortcut: %.3f -> %.3f rad, in-box %.3f -> %.3f\n", res.shortcut.length_before,
              res.shortcut.length_after, res.shortcut.fraction_in_box_before, res.shortcut.fraction_in_box_after);
  ExpectValidPath(empty_world_, "arms", res.path, Home());
  r.box.reset();
  r.planner = kRrtConnect;
  EXPECT_THROW(planner.Plan(r), InvalidArgument);  // keep_in_box without a box
}

}  // namespace
}  // namespace synergos::planning
