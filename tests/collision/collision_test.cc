#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <random>
#include <thread>

#include "core/collision/collision_checker.h"
#include "core/collision/collision_world.h"
#include "core/collision/self_filter.h"
#include "core/common/error.h"
#include "core/robot/kinematics.h"

namespace synergos::collision {
namespace {

using robot::RobotModel;
using robot::RobotModelPtr;
using scene::Geometry;
using scene::Object;
using scene::ObjectShape;
using scene::Scene;
using scene::SceneChange;
using scene::ScenePtr;

// ---- a probe robot with closed-form geometry -----------------------------------------------------
// world -> post (fixed cylinder r 0.05, z 0..1) -> arm (revolute z at z = 1; capsule r 0.05 along
// +x from x = 0 to x = 1); world -> slider (prismatic x at z = 2; sphere r 0.1).
const char* kProbeUrdf = R"(<robot name="probe">
  <link name="world"/>
  <link name="post"><collision><origin xyz="0 0 0.5"/><geometry><cylinder radius="0.05" length="1.0"/></geometry></collision></link>
  <joint name="post_joint" type="fixed"><parent link="world"/><child link="post"/></joint>
  <link name="arm"><collision><origin xyz="0.5 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.05" length="1.0"/></geometry></collision></link>
  <joint name="yaw" type="revolute"><parent link="post"/><child link="arm"/><origin xyz="0 0 1.0"/><axis xyz="0 0 1"/><limit lower="-3.14" upper="3.14" velocity="1" effort="1"/></joint>
  <link name="slider"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
  <joint name="slide" type="prismatic"><parent link="world"/><child link="slider"/><origin xyz="0 0 2.0"/><axis xyz="1 0 0"/><limit lower="-5" upper="5" velocity="1" effort="1"/></joint>
</robot>)";
const char* kProbeGroups = R"(<robot_groups robot="probe" state_group="all">
  <group name="arm"><joint name="yaw"/></group>
  <group name="slider"><joint name="slide"/></group>
  <group name="all"><group name="arm"/><group name="slider"/></group>
  <acceleration_limit joints="*" value="1.0"/>
  <capsule link="arm"/>
  <group_state name="home" group="all"><joint name="yaw" value="0"/><joint name="slide" value="3"/></group_state>
  <disable_collisions link1="post" link2="arm" reason="adjacent"/>
</robot_groups>)";

RobotModelPtr Probe() {
  return RobotModel::FromStrings(kProbeUrdf, kProbeGroups, ".");
}

scene::ObjectPtr SphereAt(const std::string& name, const Eigen::Vector3d& p, double r) {
  auto o = std::make_shared<Object>();
  o->name = name;
  o->pose.translation() = p;
  o->shapes.push_back(ObjectShape{Geometry::Sphere(r), Eigen::Isometry3d::Identity()});
  return o;
}

Eigen::VectorXd ProbeState(double yaw, double slide) {
  Eigen::VectorXd q(2);
  q << yaw, slide;
  return q;
}

TEST(ProbeRobot, MinimumDistanceMatchesClosedForm) {
  auto model = Probe();
  auto scene = Scene::Empty()->Apply({SceneChange::Add(SphereAt("ball", {0.5, 0.6, 1.0}, 0.1))});
  auto world = CollisionWorld::Build(model, scene);
  CollisionChecker checker(world);
  const int arm = world->FindBody("arm");
  const int ball = world->FindBody("ball");
  const int slider = world->FindBody("slider");
  const int post = world->FindBody("post");
  // Capsule axis from (0,0,1) to (1,0,1): the ball centre is 0.6 from it.
  EXPECT_NEAR(checker.MinDistance(ProbeState(0, 3), {arm}, {ball}).distance, 0.6 - 0.05 - 0.1, 1e-12);
  // Arm along +y: segment (0,0,1)-(0,1,1), closest point (0,0.6,1), distance 0.5.
  EXPECT_NEAR(checker.MinDistance(ProbeState(M_PI / 2, 3), {arm}, {ball}).distance, 0.5 - 0.15, 1e-12);
  // Slider sphere above the arm: 1 m apart in z.
  EXPECT_NEAR(checker.MinDistance(ProbeState(0, 0.5), {slider}, {arm}).distance, 1.0 - 0.15, 1e-12);
  // Post (an FCL cylinder, GJK) to the slider at x = 3: nearest is the top rim (0.05, 0, 1).
  EXPECT_NEAR(checker.MinDistance(ProbeState(0, 3), {slider}, {post}).distance, std::hypot(2.95, 1.0) - 0.1,
              2e-3);
  // Set distance = minimum over members.
  const auto r = checker.MinDistance(ProbeState(0, 3), {arm, slider}, {ball});
  EXPECT_NEAR(r.distance, 0.45, 1e-12);
  EXPECT_EQ(r.body_a, arm);
  // Penetration is reported as 0.
  EXPECT_EQ(checker.MinDistance(ProbeState(0, 0.5), {slider}, {ball}).distance >= 0.0, true);
}

TEST(ProbeRobot, MarginsPadTheContactTest) {
  auto model = Probe();
  // Ball surface 5 mm from the capsule surface.
  auto scene =
      Scene::Empty()->Apply({SceneChange::Add(SphereAt("ball", {0.5, 0.05 + 0.1 + 0.005, 1.0}, 0.1))});
  CollisionParams params;
  params.planning_margin = 0.01;
  params.validation_margin = 0.002;
  auto world = CollisionWorld::Build(model, scene, params);
  CollisionChecker checker(world);
  const auto q = ProbeState(0, 3);
  EXPECT_TRUE(checker.InCollision(q, Margin::kPlanning));
  EXPECT_FALSE(checker.InCollision(q, Margin::kValidation));
  EXPECT_FALSE(checker.InCollision(q, Margin::kNone));
  // A box (FCL path, inflated) 5 mm from the capsule: same verdicts.
  auto box = std::make_shared<Object>();
  box->name = "block";
  box->pose.translation() << 0.5, -(0.05 + 0.005 + 0.1), 1.0;
  box->shapes.push_back(ObjectShape{Geometry::Box({0.2, 0.2, 0.2}), Eigen::Isometry3d::Identity()});
  auto world2 = CollisionWorld::Build(model, Scene::Empty()->Apply({SceneChange::Add(box)}), params);
  CollisionChecker c2(world2);
  EXPECT_TRUE(c2.InCollision(q, Margin::kPlanning));
  EXPECT_FALSE(c2.InCollision(q, Margin::kValidation));
  EXPECT_FALSE(c2.InCollision(q, Margin::kNone));
}

TEST(ProbeRobot, MotionCheckFindsCollisionInsideAFreeSegment) {
  auto model = Probe();
  auto scene = Scene::Empty()->Apply({SceneChange::Add(SphereAt("ball", {0.7, 0.0, 1.0}, 0.05))});
  auto world = CollisionWorld::Build(model, scene);
  CollisionChecker checker(world);
  const auto from = ProbeState(-M_PI / 2, 3);
  const auto to = ProbeState(M_PI / 2, 3);
  ASSERT_FALSE(checker.InCollision(from, Margin::kNone));
  ASSERT_FALSE(checker.InCollision(to, Margin::kNone));
  MotionParams mp;
  mp.max_step_rad = 0.01;
  const MotionResult r = checker.CheckMotion(from, to, *world->AllPairs(), Margin::kNone, mp);
  EXPECT_FALSE(r.valid);
  EXPECT_NEAR(r.collision_fraction, 0.5, 0.1);
  // Bisection order: the end, then the midpoint, which already collides.
  EXPECT_EQ(r.states_checked, 2);
  // A segment that stays on one side is free; every state is visited.
  const MotionResult free =
      checker.CheckMotion(from, ProbeState(-0.5, 3), *world->AllPairs(), Margin::kNone, mp);
  EXPECT_TRUE(free.valid);
  EXPECT_EQ(free.states_checked, static_cast<int>(std::ceil((M_PI / 2 - 0.5) / 0.01)));
  EXPECT_THROW(checker.CheckMotion(from, to, *world->AllPairs(), Margin::kNone, MotionParams{0.0}),
               InvalidArgument);
}

TEST(ProbeRobot, OctreeObstacleIsDetected) {
  auto model = Probe();
  // Occupied voxels around the arm tip (1, 0, 1), from a point cloud.
  std::vector<Eigen::Vector3d> cloud;
  for (double y = -0.05; y <= 0.05; y += 0.02) cloud.emplace_back(1.01, y + 0.001, 1.011);
  auto scene = Scene::Empty()->Apply({SceneChange::InsertPointCloud("map", cloud, {1.01, 0.0, 1.8}, 0.02)});
  auto world = CollisionWorld::Build(model, scene);
  CollisionChecker checker(world);
  EXPECT_TRUE(checker.InCollision(ProbeState(0, 3), Margin::kNone));
  EXPECT_FALSE(checker.InCollision(ProbeState(M_PI / 2, 3), Margin::kNone));
  const auto contacts = checker.Contacts(ProbeState(0, 3), *world->AllPairs(), Margin::kNone);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].body_a, "arm");
  EXPECT_EQ(contacts[0].body_b, "map");
}

TEST(ProbeRobot, AttachedObjectMovesWithItsLinkAndTouchesItsLinkFreely) {
  auto model = Probe();
  auto held = std::make_shared<Object>();
  held->name = "held";
  held->pose.translation() << 1.1, 0.0, 0.0;  // in the arm frame: at the tip, overlapping the arm
  held->shapes.push_back(ObjectShape{Geometry::Box({0.3, 0.3, 0.3}), Eigen::Isometry3d::Identity()});
  auto scene = Scene::Empty()
                   ->Apply({SceneChange::Add(SphereAt("ball", {0.0, 1.2, 1.0}, 0.05))})
                   ->Apply({SceneChange::AttachNew(held, "arm", {})});
  auto world = CollisionWorld::Build(model, scene);
  CollisionChecker checker(world);
  EXPECT_FALSE(checker.InCollision(ProbeState(0, 3), Margin::kNone));  // touches only its own link
  // Turned +90 degrees the held box spans y 0.95..1.25 and reaches the ball; the arm (to y 1.05) does not.
  const auto contacts = checker.Contacts(ProbeState(M_PI / 2, 3), *world->AllPairs(), Margin::kNone);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].body_a, "ball");
  EXPECT_EQ(contacts[0].body_b, "held");
  // A per-query allowance silences it.
  AllowedCollisions allowed(*world);
  allowed.Allow("held", "ball");
  EXPECT_FALSE(checker.InCollision(ProbeState(M_PI / 2, 3), *world->AllPairs(), Margin::kNone, &allowed));
  EXPECT_THROW(allowed.Allow("held", "unicorn"), NotFound);
}

TEST(ProbeRobot, BadInputIsRejectedWithItsName) {
  auto world = CollisionWorld::Build(Probe(), Scene::Empty());
  CollisionChecker checker(world);
  try {
    checker.InCollision(Eigen::VectorXd::Zero(3));
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("state: expected 2 values, got 3"), std::string::npos) << e.what();
  }
  try {
    checker.InCollision(ProbeState(std::numeric_limits<double>::quiet_NaN(), 0));
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("state: expected finite values, element 0"), std::string::npos)
        << e.what();
  }
  try {
    checker.CheckMotion(ProbeState(0, 0), ProbeState(0, std::numeric_limits<double>::infinity()),
                        *world->AllPairs(), Margin::kNone);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), "to");
  }
  CollisionParams bad;
  bad.validation_margin = 0.05;
  bad.planning_margin = 0.01;
  EXPECT_THROW(CollisionWorld::Build(Probe(), Scene::Empty(), bad), InvalidArgument);
  auto att = Scene::Empty()->Apply({SceneChange::AttachNew(SphereAt("x", {0, 0, 0}, 0.1), "nolink", {})});
  try {
    CollisionWorld::Build(Probe(), att);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("nolink"), std::string::npos) << e.what();
  }
}

// ---- MADAR --------------------------------------------------------------------------------------

// SYNERGOS_ROBOTS_DIR overrides the compiled-in robots folder, as for the server.
const std::string kRobots =
    std::getenv("SYNERGOS_ROBOTS_DIR") ? std::getenv("SYNERGOS_ROBOTS_DIR") : SYNERGOS_TEST_ROBOTS_DIR;

RobotModelPtr Madar() {
  static RobotModelPtr model =
      RobotModel::Load(kRobots + "/madar/madar.urdf", kRobots + "/madar/madar.groups.xml");
  return model;
}

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

class Madar : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = ::synergos::collision::Madar();
    world_ = CollisionWorld::Build(model_, Scene::Empty());
    home_ = model_->HomeState();
  }
  // Random state: every coordinate uniform in its limits (the continuous yaw in -pi..pi).
  Eigen::VectorXd Random(std::mt19937& rng) const {
    Eigen::VectorXd q(model_->num_variables());
    for (int v = 0; v < model_->num_variables(); ++v) {
      const auto& lim = model_->variables()[v].limits;
      q[v] = std::uniform_real_distribution<double>(lim.lower, lim.upper)(rng);
    }
    return q;
  }
  Eigen::VectorXd Named(const std::string& name) const {
    Eigen::VectorXd q = home_;
    const auto& s = model_->FindNamedState(name);
    model_->SetGroupValues(model_->FindGroup(s.group), s.values, q);
    return q;
  }
  // `center` with every arm joint moved uniformly by at most `spread` rad (hands fixed).
  Eigen::VectorXd NearArms(const Eigen::VectorXd& center, double spread, std::mt19937& rng) const {
    Eigen::VectorXd q = center;
    for (int v : model_->FindGroup("arms").variables) {
      q[v] += std::uniform_real_distribution<double>(-spread, spread)(rng);
    }
    return q;
  }
  // Sweeps variables `vars` from home towards `targets` in 200 steps; returns the first state with
  // a contact satisfying `pred`, and the state before it (which must not have that contact).
  template <typename Pred>
  bool Sweep(const std::vector<std::string>& vars, const std::vector<double>& targets,
             const Eigen::VectorXd& start, Pred pred, Eigen::VectorXd* hit, Eigen::VectorXd* before) {
    CollisionChecker checker(world_);
    Eigen::VectorXd q = start;
    Eigen::VectorXd prev = q;
    for (int k = 0; k <= 200; ++k) {
      for (std::size_t i = 0; i < vars.size(); ++i) {
        const int v = model_->FindVariable(vars[i]);
        q[v] = start[v] + (targets[i] - start[v]) * k / 200.0;
      }
      for (const auto& c : checker.Contacts(q, *world_->AllRobotLinkPairs(), Margin::kNone)) {
        if (model_->IsPairDisabled(model_->FindLink(c.body_a), model_->FindLink(c.body_b))) continue;
        if (pred(c)) {
          *hit = q;
          *before = prev;
          return true;
        }
      }
      prev = q;
    }
    return false;
  }

  RobotModelPtr model_;
  CollisionWorldPtr world_;
  Eigen::VectorXd home_;
};

TEST_F(Madar, HomeIsCollisionFreeWithTheShippedPairs) {
  CollisionChecker checker(world_);
  EXPECT_FALSE(checker.InCollision(home_, Margin::kNone));
  for (const auto& s : model_->named_states()) {
    if (s.group != model_->FindGroup("whole_body").name) continue;
    Eigen::VectorXd q = home_;
    model_->SetGroupValues(model_->FindGroup(s.group), s.values, q);
    EXPECT_FALSE(checker.InCollision(q, Margin::kNone)) << s.name;
    // What the arms can change is clear of both margins.
    EXPECT_FALSE(checker.InCollision(q, *world_->GroupPairs("arms"), Margin::kPlanning)) << s.name;
    // Under the margins the only pairs left are the open thumbs' knuckle caps, 0.59 mm from the
    // palm (docs/madar.md, "Collision pairs"): palm-proximal pairs of the fingers, at a constant
    // 0.7-0.8 mm, are disabled as `always`.
    for (const Margin m : {Margin::kValidation, Margin::kPlanning}) {
      for (const auto& c : checker.Contacts(q, *world_->AllPairs(), m)) {
        const bool knuckle = (c.body_a == "left_palm_link" && c.body_b == "left_thumb_2_link") ||
                             (c.body_a == "right_palm_link" && c.body_b == "right_thumb_2_link");
        if (!knuckle) ADD_FAILURE() << s.name << ": " << c.body_a << " - " << c.body_b;
      }
    }
  }
  // torso-upper arm is 0.0113 m apart at home: outside the 0.01 m planning margin, and the exact
  // margin rule (round side grown by the whole margin, box-box in closed form) says so.
  for (const std::string side : {"left", "right"}) {
    const int torso = world_->FindBody("torso_link");
    const int upper = world_->FindBody(side + "_upper_arm_link");
    EXPECT_GT(checker.MinDistance(home_, {torso}, {upper}).distance, 0.01);
    for (const auto& c : checker.Contacts(home_, *world_->AllPairs(), Margin::kPlanning)) {
      EXPECT_FALSE(c.body_a == "torso_link" && c.body_b == side + "_upper_arm_link");
    }
  }
}

TEST_F(Madar, CheckerPosesMatchKinematics) {
  CollisionChecker checker(world_);
  robot::Kinematics kin(model_);
  std::mt19937 rng(3);
  for (int i = 0; i < 20; ++i) {
    const Eigen::VectorXd q = Random(rng);
    const auto& a = checker.LinkPoses(q);
    const auto& b = kin.ComputeLinkPoses(q);
    for (std::size_t l = 0; l < a.size(); ++l) {
      EXPECT_LT((a[l].matrix() - b[l].matrix()).norm(), 1e-9) << model_->links()[l].name;
    }
  }
}

TEST_F(Madar, HandIntoTorsoIsDetected) {
  Eigen::VectorXd hit, before;
  // Right elbow folding the hand back towards the body.
  const bool found = Sweep(
      {"right_elbow_joint", "right_shoulder_lift_joint"}, {2.9, 1.5}, home_,
      [](const Contact& c) {
        const bool hand = StartsWith(c.body_a, "right_palm") || StartsWith(c.body_b, "right_palm") ||
                          c.body_a.find("right_index") == 0 || c.body_b.find("right_index") == 0 ||
                          c.body_a.find("right_middle") == 0 || c.body_b.find("right_middle") == 0 ||
                          c.body_a.find("right_ring") == 0 || c.body_b.find("right_ring") == 0 ||
                          c.body_a.find("right_thumb") == 0 || c.body_b.find("right_thumb") == 0;
        const bool torso = c.body_a == "torso_link" || c.body_b == "torso_link" || c.body_a == "body_link" ||
                           c.body_b == "body_link" || c.body_a == "base_link" || c.body_b == "base_link";
        return hand && torso;
      },
      &hit, &before);
  ASSERT_TRUE(found) << "no hand-torso contact along the sweep";
  CollisionChecker checker(world_);
  EXPECT_TRUE(checker.InCollision(hit, Margin::kNone));
  EXPECT_TRUE(checker.InCollision(hit, *world_->GroupPairs("right_arm"), Margin::kNone));
  EXPECT_TRUE(checker.InCollision(hit, *world_->GroupPairs("arms"), Margin::kNone));
}

TEST_F(Madar, ArmsCrossingIsDetected) {
  // From `ready` (forearms horizontal in front of the body, thumbs pointing inwards) both shoulder
  // pans swing the arms inwards, mirror images of each other. The thumbs meet first, in front of
  // the torso, after 0.29 rad: left_thumb_3_link - right_thumb_3_link.
  const Eigen::VectorXd ready = Named("ready");
  const int lp = model_->FindVariable("left_shoulder_pan_joint");
  const int rp = model_->FindVariable("right_shoulder_pan_joint");
  auto arm_arm = [](const Contact& c) {
    return (StartsWith(c.body_a, "left_") && StartsWith(c.body_b, "right_")) ||
           (StartsWith(c.body_a, "right_") && StartsWith(c.body_b, "left_"));
  };
  Eigen::VectorXd hit, before;
  bool found = false;
  for (const double sense : {1.0, -1.0}) {
    if (Sweep({"left_shoulder_pan_joint", "right_shoulder_pan_joint"},
              {ready[lp] + sense * 1.5, ready[rp] - sense * 1.5}, ready, arm_arm, &hit, &before)) {
      found = true;
      break;
    }
  }
  ASSERT_TRUE(found) << "no arm-arm contact while the pans swing the arms across";
  CollisionChecker checker(world_);
  EXPECT_FALSE(checker.InCollision(ready, Margin::kNone));
  const auto contacts = checker.Contacts(hit, *world_->GroupPairs("arms"), Margin::kNone);
  std::string names;
  for (const auto& c : contacts) {
    if (arm_arm(c)) names += c.body_a + " - " + c.body_b + "; ";
  }
  ASSERT_FALSE(names.empty());
  EXPECT_NE(names.find("left_thumb_3_link - right_thumb_3_link"), std::string::npos) << names;
  RecordProperty("arm_arm_contact", names);
  std::printf("arms crossing: first contact at pans %+.3f / %+.3f rad: %s\n", hit[lp], hit[rp],
              names.c_str());
  EXPECT_TRUE(checker.InCollision(hit, *world_->GroupPairs("arms"), Margin::kNone));
  const auto left = world_->BodiesMovedBy("left_arm");
  const auto right = world_->BodiesMovedBy("right_arm");
  EXPECT_EQ(checker.MinDistance(hit, left, right).distance, 0.0);
  EXPECT_GT(checker.MinDistance(before, left, right).distance, 0.0);
}

TEST_F(Madar, FingersIntoTheOtherHandAreDetected) {
  // Random arm configurations until a left finger touches a right hand link; the distance query
  // (a separate code path) must agree.
  CollisionChecker checker(world_);
  std::mt19937 rng(7);
  const auto& arms = model_->FindGroup("arms");
  bool found = false;
  for (int i = 0; i < 200000 && !found; ++i) {
    Eigen::VectorXd q = home_;
    const Eigen::VectorXd r = Random(rng);
    for (int v : arms.variables) q[v] = r[v];
    for (const auto& c : checker.Contacts(q, *world_->GroupPairs("arms"), Margin::kNone)) {
      const bool lf = StartsWith(c.body_a, "left_index") || StartsWith(c.body_a, "left_middle") ||
                      StartsWith(c.body_a, "left_ring") || StartsWith(c.body_a, "left_thumb");
      const bool rh = StartsWith(c.body_b, "right_palm") || StartsWith(c.body_b, "right_index") ||
                      StartsWith(c.body_b, "right_middle") || StartsWith(c.body_b, "right_ring") ||
                      StartsWith(c.body_b, "right_thumb");
      const bool lf2 = StartsWith(c.body_b, "left_index") || StartsWith(c.body_b, "left_middle") ||
                       StartsWith(c.body_b, "left_ring") || StartsWith(c.body_b, "left_thumb");
      const bool rh2 = StartsWith(c.body_a, "right_palm") || StartsWith(c.body_a, "right_index") ||
                       StartsWith(c.body_a, "right_middle") || StartsWith(c.body_a, "right_ring") ||
                       StartsWith(c.body_a, "right_thumb");
      if ((lf && rh) || (lf2 && rh2)) {
        found = true;
        EXPECT_TRUE(checker.InCollision(q, Margin::kNone));
        EXPECT_EQ(checker.MinDistance(q, {world_->FindBody(c.body_a)}, {world_->FindBody(c.body_b)}).distance,
                  0.0);
        break;
      }
    }
  }
  EXPECT_TRUE(found) << "no finger-hand contact in the samples";
}

TEST_F(Madar, GroupPairsAgreeWithAllPairsWhenOnlyTheGroupMoves) {
  CollisionChecker checker(world_);
  std::mt19937 rng(11);
  // Precondition of GroupPairs: the start passes an AllPairs check at the margin. With the thumb
  // joints at 0 the thumb_2 capsule is within 1 cm of the palm or the flange for every thumb_0
  // (docs/madar.md, "Collision pairs"), so no open-hand state passes the planning margin; the
  // validation margin (2 mm) with the thumbs turned away (thumb_0 at its upper limit) does.
  Eigen::VectorXd start = home_;
  for (const std::string side : {"left", "right"}) {
    const int v = model_->FindVariable(side + "_thumb_0_joint");
    start[v] = model_->variables()[v].limits.upper;
  }
  ASSERT_FALSE(checker.InCollision(start, Margin::kValidation)) << "precondition: start free at the margin";
  EXPECT_LT(CollisionWorld::NumPairs(*world_->GroupPairs("arms")),
            CollisionWorld::NumPairs(*world_->AllPairs()));
  int colliding = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::VectorXd q = NearArms(i % 2 ? start : Named("ready"), 0.6, rng);
    Eigen::VectorXd qs = q;
    for (const std::string side : {"left", "right"}) {
      const int v = model_->FindVariable(side + "_thumb_0_joint");
      qs[v] = start[v];
    }
    const bool group = checker.InCollision(qs, *world_->GroupPairs("arms"), Margin::kValidation);
    ASSERT_EQ(group, checker.InCollision(qs, *world_->AllPairs(), Margin::kValidation)) << i;
    colliding += group;
  }
  EXPECT_GT(colliding, 0);
  EXPECT_LT(colliding, 2000);
}

TEST_F(Madar, OctreeAtTheHandIsDetected) {
  CollisionChecker probe(world_);
  const auto& poses = probe.LinkPoses(home_);
  const Eigen::Vector3d palm = poses[model_->FindLink("right_palm_link")].translation();
  std::vector<Eigen::Vector3d> cloud;
  for (double dx = -0.03; dx <= 0.03; dx += 0.01)
    for (double dy = -0.03; dy <= 0.03; dy += 0.01)
      for (double dz = -0.03; dz <= 0.03; dz += 0.01) cloud.push_back(palm + Eigen::Vector3d(dx, dy, dz));
  auto scene = Scene::Empty()->Apply(
      {SceneChange::InsertPointCloud("camera_map", cloud, palm + Eigen::Vector3d(0.5, 0, 0.5), 0.02)});
  auto world = CollisionWorld::Build(model_, scene);
  CollisionChecker checker(world);
  const auto contacts = checker.Contacts(home_, *world->AllPairs(), Margin::kNone);
  bool palm_hit = false;
  for (const auto& c : contacts) palm_hit |= (c.body_a == "right_palm_link" || c.body_b == "right_palm_link");
  EXPECT_TRUE(palm_hit);
  // Far from the map (left arm only moves): still checked against it through the group pairs.
  EXPECT_TRUE(checker.InCollision(home_, *world->GroupPairs("right_arm"), Margin::kNone));
}

TEST_F(Madar, GraspedObjectTouchesItsFingersButNotTheTable) {
  CollisionChecker probe(world_);
  const auto& poses = probe.LinkPoses(home_);
  const int palm_link = model_->FindLink("right_palm_link");
  const Eigen::Isometry3d palm = poses[palm_link];
  // A cylinder through the palm and between the fingers: in contact with hand links.
  auto bottle = std::make_shared<Object>();
  bottle->name = "bottle";
  bottle->pose = Eigen::Isometry3d::Identity();
  bottle->shapes.push_back(ObjectShape{Geometry::Cylinder(0.035, 0.2), Eigen::Isometry3d::Identity()});
  std::vector<std::string> touch = {"right_palm_link", "right_flange", "right_wrist_3_link"};
  for (const char* f : {"index", "middle", "ring", "thumb"}) {
    for (int k = 0; k < 4; ++k)
      touch.push_back(std::string("right_") + f + "_" + std::to_string(k) + "_link");
    touch.push_back(std::string("right_") + f + "_tip_link");
  }
  std::vector<std::string> present;
  for (const auto& t : touch) {
    try {
      model_->FindLink(t);
      present.push_back(t);
    } catch (const NotFound&) {
    }
  }
  auto scene = Scene::Empty()->Apply({SceneChange::AttachNew(bottle, "right_palm_link", present)});
  auto world = CollisionWorld::Build(model_, scene);
  CollisionChecker checker(world);
  EXPECT_FALSE(checker.InCollision(home_, Margin::kNone));
  // Without the touch links it does collide with the hand.
  auto scene_no_touch = Scene::Empty()->Apply({SceneChange::AttachNew(bottle, "right_palm_link", {})});
  CollisionChecker strict(CollisionWorld::Build(model_, scene_no_touch));
  EXPECT_TRUE(strict.InCollision(home_, Margin::kNone));
  // A table object placed at the bottle: collides with the bottle.
  const Eigen::Vector3d at = palm.translation();
  auto box = std::make_shared<Object>();
  box->name = "block";
  box->pose.translation() = at;
  box->shapes.push_back(ObjectShape{Geometry::Box({0.02, 0.02, 0.02}), Eigen::Isometry3d::Identity()});
  auto with_block = scene->Apply({SceneChange::Add(box)});
  auto world2 = CollisionWorld::Build(model_, with_block);
  CollisionChecker c2(world2);
  bool bottle_block = false;
  for (const auto& c : c2.Contacts(home_, *world2->AllPairs(), Margin::kNone)) {
    bottle_block |=
        (c.body_a == "bottle" && c.body_b == "block") || (c.body_a == "block" && c.body_b == "bottle");
  }
  EXPECT_TRUE(bottle_block);
}

TEST_F(Madar, MotionThroughTheOtherArmIsCaught) {
  // Find a colliding arms state, then ends on either side of it along one joint.
  CollisionChecker checker(world_);
  std::mt19937 rng(5);
  const auto& arms = model_->FindGroup("arms");
  const PairSet& pairs = *world_->GroupPairs("arms");
  for (int i = 0; i < 100000; ++i) {
    Eigen::VectorXd mid = home_;
    const Eigen::VectorXd r = Random(rng);
    for (int v : arms.variables) mid[v] = r[v];
    if (!checker.InCollision(mid, pairs, Margin::kNone)) continue;
    for (int v : arms.variables) {
      Eigen::VectorXd a = mid, b = mid;
      a[v] -= 0.4;
      b[v] += 0.4;
      if (checker.InCollision(a, pairs, Margin::kNone) || checker.InCollision(b, pairs, Margin::kNone))
        continue;
      if (checker.InCollision(a, Margin::kNone) || checker.InCollision(b, Margin::kNone)) continue;
      const auto res = checker.CheckMotion(a, b, pairs, Margin::kNone);
      EXPECT_FALSE(res.valid);
      EXPECT_GT(res.collision_fraction, 0.0);
      EXPECT_LT(res.collision_fraction, 1.0);
      return;
    }
  }
  FAIL() << "no free-ends segment through a collision found";
}

TEST_F(Madar, TwoThreadsAgreeWithOneThread) {
  auto table = Scene::Load(kRobots + "/madar/scenes/table.json");
  auto world = CollisionWorld::Build(model_, table);
  std::mt19937 rng(1);
  std::vector<Eigen::VectorXd> states;
  const auto& arms = model_->FindGroup("arms");
  // Arms within 0.6 rad of ready or home, hands fixed: a mix of free and colliding states.
  const Eigen::VectorXd centers[2] = {Named("ready"), home_};
  for (int i = 0; i < 2000; ++i) states.push_back(NearArms(centers[i % 2], 0.6, rng));
  ASSERT_EQ(arms.variables.size(), 12u);
  std::vector<char> single(states.size()), single_all(states.size());
  std::vector<double> single_d(states.size());
  const auto left = world->BodiesMovedBy("left_arm");
  const auto objects = world->SceneObjectBodies();
  {
    CollisionChecker c(world);
    for (std::size_t i = 0; i < states.size(); ++i) {
      single[i] = c.InCollision(states[i], *world->GroupPairs("arms"), Margin::kPlanning);
      single_all[i] = c.InCollision(states[i], Margin::kNone);
      single_d[i] = c.MinDistance(states[i], left, objects).distance;
    }
  }
  std::vector<char> multi(states.size()), multi_all(states.size());
  std::vector<double> multi_d(states.size());
  auto work = [&](std::size_t begin) {
    CollisionChecker c(world);
    for (std::size_t i = begin; i < states.size(); i += 2) {
      multi[i] = c.InCollision(states[i], *world->GroupPairs("arms"), Margin::kPlanning);
      multi_all[i] = c.InCollision(states[i], Margin::kNone);
      multi_d[i] = c.MinDistance(states[i], left, objects).distance;
    }
  };
  std::thread t0(work, 0), t1(work, 1);
  t0.join();
  t1.join();
  int collisions = 0;
  for (std::size_t i = 0; i < states.size(); ++i) {
    EXPECT_EQ(single[i], multi[i]) << i;
    EXPECT_EQ(single_all[i], multi_all[i]) << i;
    EXPECT_EQ(single_d[i], multi_d[i]) << i;
    collisions += single[i];
  }
  EXPECT_GT(collisions, 0);
  EXPECT_LT(collisions, static_cast<int>(states.size()));
}

// The fast path (culling, closed forms, lazy FK) against plain FCL (every pair, every shape pair,
// one FCL call each) on the same states: the same colliding pairs, at zero margin and at the
// planning margin.
TEST_F(Madar, FastPathAgreesWithPlainFcl) {
  auto world = CollisionWorld::Build(model_, Scene::Load(kRobots + "/madar/scenes/table.json"));
  CollisionChecker fast(world);
  CollisionChecker plain(world);
  std::mt19937 rng(17);
  const Eigen::VectorXd centers[2] = {Named("ready"), home_};
  std::vector<std::pair<int, int>> a, b;
  int free_states[2] = {0, 0};
  int contacts = 0;
  for (int i = 0; i < 2000; ++i) {
    // Three in four near ready/home (mostly free), one in four uniform over the whole body.
    const Eigen::VectorXd q = i % 4 == 3 ? Random(rng) : NearArms(centers[i % 2], 0.6, rng);
    for (const Margin m : {Margin::kNone, Margin::kPlanning}) {
      const int k = m == Margin::kNone ? 0 : 1;
      fast.ContactPairs(q, *world->AllPairs(), m, a);
      plain.ContactPairsPlainFcl(q, *world->AllPairs(), m, b);
      std::sort(a.begin(), a.end());
      std::sort(b.begin(), b.end());
      ASSERT_EQ(a, b) << "state " << i << " margin " << k;
      const bool hit = fast.InCollision(q, *world->AllPairs(), m);
      ASSERT_EQ(hit, plain.InCollisionPlainFcl(q, *world->AllPairs(), m)) << i;
      ASSERT_EQ(hit, !a.empty()) << i;
      const auto& arms = *world->GroupPairs("arms");
      const bool arms_hit = fast.InCollision(q, arms, m);
      ASSERT_EQ(arms_hit, plain.InCollisionPlainFcl(q, arms, m)) << i;
      free_states[k] += !arms_hit;
      contacts += static_cast<int>(a.size());
    }
  }
  std::printf(
      "fast vs plain FCL: 2000 states, arms pairs free in %d (zero margin) / %d (planning), %d contacts\n",
      free_states[0], free_states[1], contacts);
  EXPECT_GT(free_states[1], 100);
}

// The same agreement for the whole body, where the hands move between queries too (the checker
// rebuilds each hand's cached geometry): every joint moved near ready/home, and uniform random
// states, in the empty and the table scene, at zero, validation and planning margin; the arms
// pairs on top.
TEST_F(Madar, FastPathAgreesWithPlainFclOnTheWholeBody) {
  std::mt19937 rng(23);
  const Eigen::VectorXd centers[2] = {Named("ready"), home_};
  const auto& arms_group = model_->FindGroup("arms");
  int free_states = 0;
  int contacts = 0;
  for (const bool table : {false, true}) {
    auto world = CollisionWorld::Build(
        model_, table ? Scene::Load(kRobots + "/madar/scenes/table.json") : Scene::Empty());
    CollisionChecker fast(world);
    CollisionChecker plain(world);
    std::vector<std::pair<int, int>> a, b;
    for (int i = 0; i < 600; ++i) {
      Eigen::VectorXd q = i % 3 == 2 ? Random(rng) : NearArms(centers[i % 2], 0.6, rng);
      if (i % 3 != 2) {
        for (int v = 0; v < model_->num_variables(); ++v) {
          if (std::find(arms_group.variables.begin(), arms_group.variables.end(), v) !=
              arms_group.variables.end()) {
            continue;
          }
          const auto& lim = model_->variables()[v].limits;
          q[v] =
              std::clamp(q[v] + std::uniform_real_distribution<double>(-0.3, 0.3)(rng), lim.lower, lim.upper);
        }
      }
      for (const Margin m : {Margin::kNone, Margin::kValidation, Margin::kPlanning}) {
        fast.ContactPairs(q, *world->AllPairs(), m, a);
        plain.ContactPairsPlainFcl(q, *world->AllPairs(), m, b);
        std::sort(a.begin(), a.end());
        std::sort(b.begin(), b.end());
        ASSERT_EQ(a, b) << "table " << table << " state " << i << " margin " << static_cast<int>(m);
        ASSERT_EQ(fast.InCollision(q, *world->AllPairs(), m), !b.empty()) << i;
        const auto& arms = *world->GroupPairs("arms");
        ASSERT_EQ(fast.InCollision(q, arms, m), plain.InCollisionPlainFcl(q, arms, m)) << i;
        free_states += b.empty();
        contacts += static_cast<int>(b.size());
      }
    }
  }
  std::printf("fast vs plain FCL, whole body: 2 x 600 states x 3 margins, %d free, %d contacts\n",
              free_states, contacts);
  EXPECT_GT(free_states, 100);
}

// Near-contact states, where culling and closed forms are closest to changing a verdict: a free
// arms state and a farther one that collides are bisected to 1e-12 of the segment under one
// margin, and both sides of the boundary are compared with plain FCL at every margin, for the
// arms pairs, the upper-arm pairs (torso and mount boxes against the upper arms' boxes: the
// closed-form box-box test) and all pairs, in the empty and the table scene.
TEST_F(Madar, FastPathAgreesWithPlainFclNearContact) {
  std::mt19937 rng(31);
  const Eigen::VectorXd centers[2] = {Named("ready"), home_};
  const Margin margins[3] = {Margin::kNone, Margin::kValidation, Margin::kPlanning};
  const std::vector<int> upper_arms = {model_->FindLink("left_upper_arm_link"),
                                       model_->FindLink("right_upper_arm_link")};
  // 2^-16 of a segment of at most 1.2 rad per joint: the two sides are at most ~20 micrometres
  // apart, above the tolerance of FCL's GJK solver (within a micrometre of the boundary FCL and
  // the closed forms may round a touching pair differently: seen for box-capsule and
  // cylinder-capsule pairs, with the checker before the chain groups as well).
  constexpr int kBisections = 16;
  int boundaries = 0;
  for (const bool table : {false, true}) {
    auto world = CollisionWorld::Build(
        model_, table ? Scene::Load(kRobots + "/madar/scenes/table.json") : Scene::Empty());
    CollisionChecker fast(world);
    CollisionChecker plain(world);
    const PairSetPtr sets[3] = {world->GroupPairs("arms"), world->PairsForActiveLinks(upper_arms),
                                world->AllPairs()};
    std::vector<std::pair<int, int>> a, b;
    for (int i = 0; i < 150; ++i) {
      const PairSet& set = *sets[i % 3];
      const Margin margin = margins[(i / 3) % 3];
      const Eigen::VectorXd q0 = NearArms(centers[i % 2], 0.6, rng);
      if (fast.InCollision(q0, set, margin)) continue;
      const Eigen::VectorXd q1 = NearArms(q0, 1.2, rng);
      if (!fast.InCollision(q1, set, margin)) continue;
      double lo = 0.0;
      double hi = 1.0;
      for (int k = 0; k < kBisections; ++k) {
        const double mid = 0.5 * (lo + hi);
        (fast.InCollision(q0 + mid * (q1 - q0), set, margin) ? hi : lo) = mid;
      }
      ++boundaries;
      for (const double t : {lo, hi}) {
        const Eigen::VectorXd q = q0 + t * (q1 - q0);
        for (const Margin m : margins) {
          fast.ContactPairs(q, set, m, a);
          plain.ContactPairsPlainFcl(q, set, m, b);
          std::sort(a.begin(), a.end());
          std::sort(b.begin(), b.end());
          ASSERT_EQ(a, b) << "table " << table << " case " << i << " t " << t << " margin "
                          << static_cast<int>(m);
          ASSERT_EQ(fast.InCollision(q, set, m), !b.empty()) << i;
        }
      }
    }
  }
  std::printf("fast vs plain FCL near contact: %d boundaries\n", boundaries);
  EXPECT_GT(boundaries, 100);
}

TEST_F(Madar, WrongSizeAndNaNStatesAreNamed) {
  CollisionChecker checker(world_);
  try {
    checker.InCollision(Eigen::VectorXd::Zero(12));
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(
        std::string(e.what()).find("expected " + std::to_string(model_->num_variables()) + " values, got 12"),
        std::string::npos)
        << e.what();
  }
  Eigen::VectorXd q = home_;
  q[5] = std::numeric_limits<double>::quiet_NaN();
  try {
    checker.InCollision(q, *world_->GroupPairs("arms"), Margin::kPlanning);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), "state");
    EXPECT_NE(std::string(e.what()).find("element 5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(world_->GroupPairs("tentacle"), NotFound);
}

// ---- self filter (RemoveRobotPoints) ----------------------------------------------------------------

/// The points of `points` that RemoveRobotPoints keeps at 0.02 m padding, and how many it removed.
std::pair<std::vector<Eigen::Vector3d>, std::size_t> SelfFiltered(
    const CollisionWorldPtr& world, const Eigen::VectorXd& state,
    const std::vector<Eigen::Vector3d>& points) {
  std::size_t removed = 99;
  std::vector<Eigen::Vector3d> kept = RemoveRobotPoints(world, state, points, 0.02, &removed);
  return {kept, removed};
}

TEST(SelfFilter, RemovesPointsWithinThePaddingOfEachPrimitive) {
  const auto world = CollisionWorld::Build(Probe(), Scene::Empty());
  // Post: a cylinder r 0.05 over z 0..1 (round, not a box: (0.06, 0.06) is 0.035 m off it), its rim
  // rounded by the padding.
  // Arm at yaw 0: a capsule r 0.05 along x 0..1 at z 1. Slider at 3: a sphere r 0.1 at (3, 0, 2).
  const std::vector<Eigen::Vector3d> near = {{0.069, 0, 0.5}, {0, 0, -0.019},  {0.06, 0, -0.01},
                                             {1.069, 0, 1.0}, {0.5, 0, 1.069}, {3, 0, 2.119}};
  const std::vector<Eigen::Vector3d> far = {{0.071, 0, 0.5},    {0.06, 0.06, 0.5}, {0, 0, -0.021},
                                            {0.065, 0, -0.015}, {1.071, 0, 1.0},   {0.5, 0, 1.071},
                                            {3, 0, 2.121}};
  for (const auto& p : near)
    EXPECT_EQ(SelfFiltered(world, ProbeState(0, 3), {p}).second, 1u) << p.transpose();
  for (const auto& p : far) EXPECT_EQ(SelfFiltered(world, ProbeState(0, 3), {p}).second, 0u) << p.transpose();
  // Without the count: the kept points come back in their order.
  const std::vector<Eigen::Vector3d> mixed = {far[0], near[0], far[1], near[1], far[2]};
  const std::vector<Eigen::Vector3d> kept = RemoveRobotPoints(world, ProbeState(0, 3), mixed, 0.02);
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_EQ(kept[0], far[0]);
  EXPECT_EQ(kept[1], far[1]);
  EXPECT_EQ(kept[2], far[2]);
}

TEST(SelfFilter, FollowsTheRobotStateAndAttachedObjects) {
  const auto model = Probe();
  const auto bare = CollisionWorld::Build(model, Scene::Empty());
  // The arm turned +90 degrees reaches y 1.05; the slider moved to x = -3.
  const Eigen::Vector3d tip(0, 1.069, 1.0), ball(3, 0, 2.119);
  EXPECT_EQ(SelfFiltered(bare, ProbeState(M_PI / 2, 3), {tip, ball}).second, 2u);
  EXPECT_EQ(SelfFiltered(bare, ProbeState(0, -3), {tip, ball}).second, 0u);
  // A 0.3 m box held at the arm's tip spans x 0.95..1.25 at yaw 0.
  auto held = std::make_shared<Object>();
  held->name = "held";
  held->pose.translation() << 1.1, 0.0, 0.0;
  held->shapes.push_back(ObjectShape{Geometry::Box({0.3, 0.3, 0.3}), Eigen::Isometry3d::Identity()});
  const auto holding =
      CollisionWorld::Build(model, Scene::Empty()->Apply({SceneChange::AttachNew(held, "arm", {})}));
  const Eigen::Vector3d by_box(1.26, 0.16, 1.0), past_box(1.28, 0.0, 1.0);
  EXPECT_EQ(SelfFiltered(bare, ProbeState(0, 3), {by_box}).second, 0u);
  EXPECT_EQ(SelfFiltered(holding, ProbeState(0, 3), {by_box, past_box}).second, 1u);
  EXPECT_EQ(SelfFiltered(holding, ProbeState(0, 3), {past_box}).first.size(), 1u);
  // Turned away, the box goes with the arm.
  EXPECT_EQ(SelfFiltered(holding, ProbeState(M_PI, 3), {by_box}).second, 0u);
}

}  // namespace
}  // namespace synergos::collision
