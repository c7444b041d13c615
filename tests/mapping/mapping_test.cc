// Tests of core/mapping (thesis Section 3.1.4, Eq 3.9-3.11): recordings generated from known robot
// motions map back to them; flags and failures carry their reasons; the hand mapping; bad input.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "core/collision/collision_checker.h"
#include "core/common/angles.h"
#include "core/common/error.h"
#include "core/mapping/arm_points.h"
#include "core/mapping/hand_mapper.h"
#include "core/mapping/human_frame.h"
#include "core/mapping/mapper.h"
#include "core/robot/kinematics.h"
#include "core/robot/robot_model.h"
#include "core/scene/scene.h"

namespace synergos::mapping {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

const std::string kRobots = SYNERGOS_TEST_ROBOTS_DIR;

robot::RobotModelPtr Madar() {
  static const robot::RobotModelPtr model =
      robot::RobotModel::Load(kRobots + "/madar/madar.urdf", kRobots + "/madar/madar.groups.xml");
  return model;
}

VectorXd ReadyState() {
  const auto& m = *Madar();
  VectorXd q = m.HomeState();
  const auto& ready = m.FindNamedState("ready");
  m.SetGroupValues(m.FindGroup(ready.group), ready.values, q);
  return q;
}

const Side kSides[2] = {Side::kLeft, Side::kRight};

// A smooth motion near `ready`: every arm joint oscillates by up to 0.15 rad; the base is fixed at
// `base` or, with `base_velocity`, moves linearly (x, y, yaw per second).
std::vector<VectorXd> Motion(int frames, const Vector3d& base, const Vector3d& base_velocity = Vector3d::Zero()) {
  const auto& m = *Madar();
  std::vector<VectorXd> out;
  const VectorXd ready = ReadyState();
  for (int k = 0; k < frames; ++k) {
    const double t = 0.04 * k;
    VectorXd q = ready;
    for (int s = 0; s < 2; ++s) {
      const auto& g = m.FindGroup(std::string(SideName(kSides[s])) + "_arm");
      for (int j = 0; j < 6; ++j) {
        q[g.variables[j]] += 0.15 * std::sin(1.3 * t + 0.7 * j + 1.9 * s);
      }
    }
    const auto& b = m.FindGroup("base");
    for (int j = 0; j < 3; ++j) q[b.variables[j]] = base[j] + base_velocity[j] * t;
    out.push_back(q);
  }
  return out;
}

Matrix3d FlangeInHand() { return MappingParams().flange_in_hand; }

// The "human" of a robot state: shoulder, elbow and wrist at the robot's own points 0, 3, 8
// (arm_points.h) and the hand orientation of its flange, in a canonical frame whose origin is the
// shoulder midpoint of `origin_state` (human_in_world returns it to the world).
struct Generated {
  std::vector<HumanFrame> frames;
  Isometry3d human_in_world = Isometry3d::Identity();
};

Generated Humanise(const std::vector<VectorXd>& states, bool with_orientation = true) {
  const auto& m = *Madar();
  robot::Kinematics kin(Madar());
  Generated g;
  std::vector<std::array<ArmPoints, 2>> points;
  std::vector<std::array<Isometry3d, 2>> flanges;
  for (const VectorXd& q : states) {
    std::array<ArmPoints, 2> p;
    std::array<Isometry3d, 2> fl;
    for (int s = 0; s < 2; ++s) {
      const std::string side = SideName(kSides[s]);
      const Isometry3d base = kin.LinkPose(q, m.FindLink(side + "_arm_base_link"));
      ik::Vector6d a = m.GetGroupValues(m.FindGroup(side + "_arm"), q);
      ComputeRobotArmPoints(base, a, ik::Ur5Parameters{}, p[s], fl[s]);
    }
    points.push_back(p);
    flanges.push_back(fl);
  }
  g.human_in_world.translation() = 0.5 * (points[0][0][kShoulderPoint] + points[0][1][kShoulderPoint]);
  const Isometry3d to_human = g.human_in_world.inverse();
  for (std::size_t k = 0; k < states.size(); ++k) {
    HumanFrame f;
    f.time = 0.04 * k;
    f.left_valid = f.right_valid = true;
    for (int s = 0; s < 2; ++s) {
      HumanArmFrame& a = s == 0 ? f.left : f.right;
      a.shoulder = to_human * points[k][s][kShoulderPoint];
      a.elbow = to_human * points[k][s][kElbowPoint];
      a.wrist = to_human * points[k][s][kWristPoint];
      if (with_orientation) {
        a.wrist_orientation = Eigen::Quaterniond(flanges[k][s].linear() * FlangeInHand().transpose());
      }
    }
    g.frames.push_back(f);
  }
  return g;
}

MappingParams ExactParams(const Generated& g) {
  MappingParams p;
  p.human_in_world = g.human_in_world;
  p.calibration = HumanCalibration{};  // scale 1, no offset: the "human" is the robot
  return p;
}

double MaxArmDifference(const VectorXd& a, const VectorXd& b) {
  const auto& m = *Madar();
  double d = 0.0;
  for (const char* g : {"left_arm", "right_arm"}) {
    for (int v : m.FindGroup(g).variables) d = std::max(d, std::abs(a[v] - b[v]));
  }
  return d;
}

// Collision-free as docs/mapping.md defines it: the pairs the arms move at the planning margin,
// the hands' own pairs at contact (the Allegro palm and phalanges are built 0.7 mm apart).
void ExpectValid(const FrameMapping& r, collision::CollisionChecker& checker) {
  EXPECT_NO_THROW(Madar()->CheckState(r.state, "state"));
  EXPECT_FALSE(checker.InCollision(r.state, *checker.world().GroupPairs("arms"), collision::Margin::kPlanning));
  for (const char* hand : {"left_hand", "right_hand"}) {
    EXPECT_FALSE(checker.InCollision(r.state, *checker.world().GroupPairs(hand), collision::Margin::kNone));
  }
}

// ---- Eq 3.9 / 3.10 terms ---------------------------------------------------------------------

TEST(ArmPoints, FractionsFollowTheRobotPolylineAndTheDissimilarityIsZeroOnItself) {
  const auto& f = HumanPointFractions(ik::Ur5Parameters{});
  EXPECT_DOUBLE_EQ(f[kShoulderPoint], 0.0);
  EXPECT_DOUBLE_EQ(f[kElbowPoint], 1.0);
  EXPECT_DOUBLE_EQ(f[kWristPoint], 1.0);
  for (int j = 1; j <= kElbowPoint; ++j) EXPECT_GT(f[j], f[j - 1]);
  for (int j = kElbowPoint + 2; j < kArmPoints; ++j) EXPECT_GT(f[j], f[j - 1]);
  ArmPoints a;
  for (int j = 0; j < kArmPoints; ++j) a[j] = Vector3d(j, 2.0 * j, 0.5);
  PointWeights w;
  w.fill(1.0);
  EXPECT_EQ(AnthropomorphicDissimilarity(a, a, w), 0.0);
  ArmPoints b = a;
  b[4] += Vector3d(0.1, 0, 0);
  w[4] = 3.0;
  EXPECT_NEAR(AnthropomorphicDissimilarity(a, b, w), 3.0 * 0.01, 1e-15);  // Eq 3.10
}

TEST(ArmPoints, TrackingErrorIsEq39) {
  const Matrix3d r = Eigen::AngleAxisd(0.3, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Vector3d p(0.1, 0.2, 0.3), q(0.1, 0.25, 0.3);
  // ||ln(R)||_F² = 2θ² for a rotation by θ.
  EXPECT_NEAR(TrackingError(p, r, q, Matrix3d::Identity(), 0.9), 0.9 * 0.0025 + 0.1 * 2 * 0.09, 1e-12);
  EXPECT_NEAR(TrackingError(p, r, q, Matrix3d::Identity(), 1.0), 0.0025, 1e-15);
  EXPECT_NEAR(RotationAngle(Matrix3d::Identity(), r), 0.3, 1e-12);
}

// ---- arms ------------------------------------------------------------------------------------

TEST(ArmMapping, KnownMotionWithFixedBaseMapsBack) {
  for (const Vector3d& base : {Vector3d(0, 0, 0), Vector3d(0.4, -0.3, 0.6)}) {
    const auto states = Motion(50, base);
    const Generated g = Humanise(states);
    MappingParams p = ExactParams(g);
    p.base_pose = base;
    Mapper mapper(Madar(), p);
    collision::CollisionChecker checker(mapper.world());
    const MappingResult r = mapper.MapRecording(g.frames);
    ASSERT_EQ(r.frames.size(), states.size());
    EXPECT_EQ(r.failed, 0);
    EXPECT_EQ(r.jumps, 0);
    double max_p = 0, max_r = 0, max_q = 0;
    for (std::size_t k = 0; k < states.size(); ++k) {
      const FrameMapping& f = r.frames[k];
      ASSERT_TRUE(f.ok) << k << ": " << f.message;
      for (Side s : kSides) {
        max_p = std::max(max_p, f.arm(s).position_error_m);
        max_r = std::max(max_r, f.arm(s).orientation_error_rad);
        EXPECT_FALSE(f.arm(s).position_only);
        EXPECT_FALSE(f.arm(s).relaxed);
        EXPECT_NEAR(f.arm(s).tracking_error, 0.0, 1e-12);
      }
      max_q = std::max(max_q, MaxArmDifference(f.state, states[k]));
      ExpectValid(f, checker);
    }
    EXPECT_LT(max_p, 1e-3);
    EXPECT_LT(max_r, 0.01);
    EXPECT_LT(max_q, 1e-3);
    std::printf("fixed base (%.1f, %.1f, %.1f): max wrist error %.2e m, %.2e rad, max joint error %.2e rad\n",
                base[0], base[1], base[2], max_p, max_r, max_q);
  }
}

TEST(ArmMapping, KnownMotionWithMobileBaseTracksTheWrists) {
  const Vector3d base0(0.1, 0.05, 0.2), velocity(0.1, -0.05, 0.15);
  const auto states = Motion(30, base0, velocity);
  const Generated g = Humanise(states);
  MappingParams p = ExactParams(g);
  p.base_mode = BaseMode::kMobile;
  p.base_pose = base0;
  Mapper mapper(Madar(), p);
  collision::CollisionChecker checker(mapper.world());
  const MappingResult r = mapper.MapRecording(g.frames);
  EXPECT_EQ(r.failed, 0);
  double max_p = 0, max_r = 0, max_base = 0, max_yaw = 0;
  for (std::size_t k = 0; k < states.size(); ++k) {
    const FrameMapping& f = r.frames[k];
    ASSERT_TRUE(f.ok) << k << ": " << f.message;
    for (Side s : kSides) {
      max_p = std::max(max_p, f.arm(s).position_error_m);
      max_r = std::max(max_r, f.arm(s).orientation_error_rad);
    }
    const Vector3d truth = base0 + velocity * (0.04 * k);
    max_base = std::max(max_base, (f.base.head<2>() - truth.head<2>()).norm());
    max_yaw = std::max(max_yaw, std::abs(WrapToPi(f.base[2] - truth[2])));
    ExpectValid(f, checker);
    EXPECT_EQ(f.state[Madar()->FindVariable("base_yaw_joint")], f.base[2]);
  }
  EXPECT_LT(max_p, 1e-3);
  EXPECT_LT(max_r, 0.01);
  // The base is free in Eq 3.11: it settles where A_l + A_r is least, near the generating base.
  EXPECT_LT(max_base, 0.05);
  EXPECT_LT(max_yaw, 0.05);
  std::printf("mobile base: max wrist error %.2e m, %.2e rad; base off by %.3f m, %.3f rad\n", max_p, max_r,
              max_base, max_yaw);
}

TEST(ArmMapping, PositionOnlyTracksThePositions) {
  const auto states = Motion(30, Vector3d::Zero());
  const Generated g = Humanise(states, /*with_orientation=*/false);
  Mapper mapper(Madar(), ExactParams(g));
  collision::CollisionChecker checker(mapper.world());
  const MappingResult r = mapper.MapRecording(g.frames);
  EXPECT_EQ(r.failed, 0);
  EXPECT_EQ(r.position_only, 30);
  double max_p = 0;
  for (const FrameMapping& f : r.frames) {
    ASSERT_TRUE(f.ok) << f.message;
    for (Side s : kSides) {
      EXPECT_TRUE(f.arm(s).position_only);
      EXPECT_TRUE(std::isnan(f.arm(s).orientation_error_rad));
      max_p = std::max(max_p, f.arm(s).position_error_m);
    }
    EXPECT_NE(f.provenance.find("position-only (rho = 1"), std::string::npos) << f.provenance;
    ExpectValid(f, checker);
  }
  EXPECT_LT(max_p, 1e-3);
  bool noted = false;
  for (const auto& n : r.notes) noted |= n.find("position-only") != std::string::npos;
  EXPECT_TRUE(noted);
  std::printf("position-only: max wrist error %.2e m, jumps %d\n", max_p, r.jumps);
}

TEST(ArmMapping, FixedBaseOptimisedOverTheRecording) {
  const auto states = Motion(20, Vector3d::Zero());
  const Generated g = Humanise(states);
  MappingParams p = ExactParams(g);
  p.base_mode = BaseMode::kFixedOptimised;
  p.base_pose = Vector3d(0.1, -0.08, 0.1);  // a start away from the generating base
  Mapper mapper(Madar(), p);
  const MappingResult r = mapper.MapRecording(g.frames);
  EXPECT_EQ(r.failed, 0);
  for (const FrameMapping& f : r.frames) {
    EXPECT_EQ(f.base, r.fixed_base);
    for (Side s : kSides) EXPECT_LT(f.arm(s).position_error_m, 1e-3);
  }
  // The search moves the base from its start towards the generating base (0, 0, 0).
  EXPECT_LT(r.fixed_base.norm(), 0.5 * p.base_pose.norm());
  std::printf("fixed optimised base: (%.3f, %.3f, %.3f)\n", r.fixed_base[0], r.fixed_base[1], r.fixed_base[2]);
}

TEST(ArmMapping, AJumpIsFlagged) {
  const auto states = Motion(2, Vector3d::Zero());
  Generated g = Humanise(states);
  // Turn the second frame's left hand by 1 rad about the flange axis: wrist 3 must jump 1 rad.
  HumanArmFrame& a = g.frames[1].left;
  const Matrix3d flange = a.wrist_orientation->toRotationMatrix() * FlangeInHand();
  const Matrix3d turned = flange * Eigen::AngleAxisd(1.0, Vector3d::UnitZ()).toRotationMatrix();
  a.wrist_orientation = Eigen::Quaterniond(turned * FlangeInHand().transpose());
  Mapper mapper(Madar(), ExactParams(g));
  const MappingResult r = mapper.MapRecording(g.frames);
  ASSERT_TRUE(r.frames[1].ok) << r.frames[1].message;
  EXPECT_FALSE(r.frames[0].jump);
  EXPECT_TRUE(r.frames[1].jump);
  EXPECT_TRUE(r.frames[1].left.jump);
  EXPECT_FALSE(r.frames[1].right.jump);
  EXPECT_GT(r.frames[1].left.max_joint_step, 0.9);
  EXPECT_NE(r.frames[1].provenance.find("jump"), std::string::npos);
  EXPECT_EQ(r.jumps, 1);
}

HumanFrame FarFrame(const Generated& g) {
  HumanFrame f = g.frames[0];
  f.left.wrist = f.left.shoulder + Vector3d(2.0, 0.5, 0.0);  // 2 m: far beyond the UR5's reach
  f.left.elbow = f.left.shoulder + Vector3d(1.0, 0.25, 0.0);
  return f;
}

TEST(ArmMapping, AnUnreachableTargetRelaxesOrFailsWithTheReason) {
  const Generated g = Humanise(Motion(1, Vector3d::Zero()));
  {
    Mapper mapper(Madar(), ExactParams(g));
    mapper.SetCalibration(HumanCalibration{});
    const FrameMapping r = mapper.MapFrame(FarFrame(g));
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_TRUE(r.left.relaxed);
    EXPECT_FALSE(r.right.relaxed);
    EXPECT_GT(r.left.tracking_error, 0.1);
    EXPECT_GT(r.left.position_error_m, 1.0);
    EXPECT_NE(r.provenance.find("relaxed target (out of reach"), std::string::npos) << r.provenance;
    // The relaxed arm points at the target: stretched, flange as close as the arm gets.
    const double reach = (r.left.flange_target.translation() - Vector3d::Zero()).norm();
    EXPECT_GT(reach, 0.0);
    collision::CollisionChecker checker(mapper.world());
    ExpectValid(r, checker);
  }
  {
    MappingParams p = ExactParams(g);
    p.allow_relaxation = false;
    Mapper mapper(Madar(), p);
    mapper.SetCalibration(HumanCalibration{});
    const FrameMapping r = mapper.MapFrame(FarFrame(g));
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.failure, FailureReason::kUnreachable);
    EXPECT_EQ(r.left.failure, FailureReason::kUnreachable);
    EXPECT_NE(r.message.find("left arm: wrist target out of reach"), std::string::npos) << r.message;
  }
}

TEST(ArmMapping, ATargetInsideAnObstacleIsRelaxedOutOfItOrFailsInCollision) {
  const auto states = Motion(1, Vector3d::Zero());
  const Generated g = Humanise(states);
  const Vector3d flange = g.human_in_world * g.frames[0].left.wrist;
  auto ball = std::make_shared<scene::Object>();
  ball->name = "ball";
  ball->pose.translation() = flange;
  ball->shapes.push_back(scene::ObjectShape{scene::Geometry::Sphere(0.08), Isometry3d::Identity()});
  MappingParams p = ExactParams(g);
  p.relax_collisions = true;
  p.scene = scene::Scene::Empty()->Apply({scene::SceneChange::Add(ball)});
  for (const bool relax : {false, true}) {
    // Without relax_collisions (the default), and without any relaxation, the frame fails.
    MappingParams strict = p;
    if (relax) strict.allow_relaxation = false;
    else strict.relax_collisions = false;
    Mapper mapper(Madar(), strict);
    const FrameMapping r = mapper.MapFrame(g.frames[0]);
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.failure, FailureReason::kInCollision);
    EXPECT_NE(r.message.find("collides"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("ball"), std::string::npos) << r.message;
  }
  // Eq 3.11 over C_free: the nearest collision-free configuration. The flange (with the hand
  // around it) leaves the 8 cm ball, so it ends more than 8 cm from the target, orientation kept.
  Mapper mapper(Madar(), p);
  const FrameMapping r = mapper.MapFrame(g.frames[0]);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_TRUE(r.left.relaxed);
  EXPECT_TRUE(r.left.collision_relaxed);
  EXPECT_FALSE(r.right.relaxed);
  EXPECT_GT(r.left.position_error_m, 0.08);
  EXPECT_LT(r.left.position_error_m, 0.4);
  EXPECT_LT(r.left.orientation_error_rad, 1e-9);
  EXPECT_NEAR(r.left.tracking_error, p.rho * r.left.position_error_m * r.left.position_error_m, 1e-12);
  EXPECT_NE(r.provenance.find("every configuration at the target collides"), std::string::npos)
      << r.provenance;
  EXPECT_NE(r.provenance.find("ball"), std::string::npos) << r.provenance;
  collision::CollisionChecker checker(mapper.world());
  ExpectValid(r, checker);
}

// The human arms hanging beside the thighs: scaled onto MADAR, the wrists land inside the round
// base (`body_link`, r 0.36 m, up to 0.45 m high) on every inverse-kinematics branch.
Generated HangingArms(int frames) {
  const auto& m = *Madar();
  VectorXd home = m.HomeState();
  const auto& named = m.FindNamedState("home");
  m.SetGroupValues(m.FindGroup(named.group), named.values, home);
  Generated g = Humanise(std::vector<VectorXd>(frames, home));
  const Isometry3d to_human = g.human_in_world.inverse();
  for (int k = 0; k < frames; ++k) {
    for (int s = 0; s < 2; ++s) {
      HumanArmFrame& a = s == 0 ? g.frames[k].left : g.frames[k].right;
      // The wrist at 0.3 m above the floor, 0.25 m to the side of the base centre.
      const Vector3d w = g.human_in_world * a.wrist;
      a.wrist = to_human * Vector3d(w.x() + 0.002 * k, (s == 0 ? 1.0 : -1.0) * 0.25, 0.3);
    }
  }
  return g;
}

TEST(ArmMapping, HangingArmsInsideTheBaseMapToTheNearestCollisionFreeConfiguration) {
  const Generated g = HangingArms(6);
  MappingParams p = ExactParams(g);
  p.relax_collisions = true;
  std::array<double, 2> exact_a{};
  {
    MappingParams strict = p;
    strict.allow_relaxation = false;
    Mapper mapper(Madar(), strict);
    const FrameMapping r = mapper.MapFrame(g.frames[0]);
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.failure, FailureReason::kInCollision);
    EXPECT_NE(r.message.find("body_link"), std::string::npos) << r.message;
    exact_a = {r.left.dissimilarity, r.right.dissimilarity};  // A of the colliding exact tracking
  }
  Mapper mapper(Madar(), p);
  collision::CollisionChecker checker(mapper.world());
  const MappingResult result = mapper.MapRecording(g.frames);
  EXPECT_EQ(result.failed, 0);
  EXPECT_EQ(result.collision_relaxed, 6);
  EXPECT_EQ(result.jumps, 0);
  for (const FrameMapping& r : result.frames) {
    ASSERT_TRUE(r.ok) << r.message;
    ExpectValid(r, checker);
    for (Side s : kSides) {
      const ArmMapping& a = r.arm(s);
      EXPECT_TRUE(a.collision_relaxed);
      // Bounded: out of the base by the hand's size, never far (the thesis's "minimum E").
      EXPECT_GT(a.position_error_m, 0.05);
      EXPECT_LT(a.position_error_m, 0.3);
      EXPECT_LT(a.orientation_error_rad, 1e-9);
      EXPECT_NEAR(a.tracking_error, p.rho * a.position_error_m * a.position_error_m, 1e-12);
      // The moved arm is a little less human-like than the colliding exact one.
      EXPECT_LT(a.dissimilarity, exact_a[s == Side::kLeft ? 0 : 1] + 0.2);
    }
  }
  // Nearest: 1 cm closer to the target on the same line collides (to the search's 2 mm).
  const FrameMapping& r = result.frames[0];
  robot::Kinematics kin(Madar());
  const Vector3d reached = kin.LinkPose(r.state, Madar()->FindLink("left_flange")).translation();
  const Vector3d target = r.left.flange_target.translation();
  const double d = (reached - target).norm();
  MappingParams closer_p = p;
  HumanFrame closer = g.frames[0];
  closer.left.wrist = g.human_in_world.inverse() * (target + (reached - target) * (d - 0.01) / d);
  closer_p.allow_relaxation = false;
  Mapper strict(Madar(), closer_p);
  EXPECT_FALSE(strict.MapFrame(closer).ok);
  std::printf(
      "hanging arms: wrist moved %.3f m (left), %.3f m (right); E %.4f; A %.4f m^2 (colliding exact %.4f)\n",
      r.left.position_error_m, r.right.position_error_m, r.left.tracking_error + r.right.tracking_error,
      r.left.dissimilarity + r.right.dissimilarity, exact_a[0] + exact_a[1]);
}

// The relaxation runs only for frames that would fail without it: a recording that maps maps
// bit for bit the same with it, fixed and mobile base.
TEST(ArmMapping, FramesThatMapWithoutTheCollisionRelaxationAreUnchanged) {
  for (const bool mobile : {false, true}) {
    const Generated g = Humanise(Motion(20, Vector3d(0.1, 0.05, 0.2), Vector3d(0.1, -0.05, 0.15)));
    MappingParams p = ExactParams(g);
    p.relax_collisions = true;
    p.base_pose = Vector3d(0.1, 0.05, 0.2);
    if (mobile) p.base_mode = BaseMode::kMobile;
    MappingParams strict = p;
    strict.allow_relaxation = false;
    Mapper a(Madar(), p), b(Madar(), strict);
    const MappingResult ra = a.MapRecording(g.frames), rb = b.MapRecording(g.frames);
    ASSERT_EQ(ra.failed, 0);
    ASSERT_EQ(rb.failed, 0);
    for (std::size_t k = 0; k < ra.frames.size(); ++k) {
      EXPECT_EQ(ra.frames[k].state, rb.frames[k].state) << k;
      EXPECT_EQ(ra.frames[k].left.dissimilarity, rb.frames[k].left.dissimilarity) << k;
    }
  }
}

// kMobile: the base keeps tracking through failed frames, so the frame after a run of failures
// is tracked exactly instead of left behind (bounded to base_step_m per frame).
TEST(ArmMapping, TheMobileBaseKeepsTrackingThroughFailedFrames) {
  const Vector3d base0(0.1, 0.05, 0.0), velocity(2.0, 0.0, 0.0);  // 8 cm per frame
  const auto states = Motion(16, base0, velocity);
  Generated g = Humanise(states);
  const Generated hanging = HangingArms(1);
  const Isometry3d to_human = g.human_in_world.inverse();
  for (int k = 4; k < 12; ++k) {  // 8 frames with both wrists inside the base, 0.64 m of travel
    for (int s = 0; s < 2; ++s) {
      HumanArmFrame& a = s == 0 ? g.frames[k].left : g.frames[k].right;
      const HumanArmFrame& h = s == 0 ? hanging.frames[0].left : hanging.frames[0].right;
      const Vector3d shift = base0 + velocity * (0.04 * k);
      const Vector3d w = hanging.human_in_world * h.wrist;
      a.wrist =
          to_human * (Eigen::AngleAxisd(shift[2], Vector3d::UnitZ()) * w + Vector3d(shift[0], shift[1], 0.0));
    }
  }
  MappingParams p = ExactParams(g);
  p.base_mode = BaseMode::kMobile;
  p.base_pose = base0;
  p.allow_relaxation = false;
  Mapper mapper(Madar(), p);
  const MappingResult r = mapper.MapRecording(g.frames);
  for (int k = 4; k < 12; ++k) EXPECT_FALSE(r.frames[k].ok) << k;
  for (int k = 12; k < 16; ++k) {
    ASSERT_TRUE(r.frames[k].ok) << k << ": " << r.frames[k].message;
    const Vector3d truth = base0 + velocity * (0.04 * k);
    EXPECT_LT((r.frames[k].base.head<2>() - truth.head<2>()).norm(), 0.05) << k;
    for (Side s : kSides) EXPECT_LT(r.frames[k].arm(s).position_error_m, 1e-6) << k;
  }
}

TEST(ArmMapping, UntrackedArmsHoldTheirConfiguration) {
  const auto states = Motion(3, Vector3d::Zero());
  Generated g = Humanise(states);
  g.frames[1].right_valid = false;
  g.frames[1].right.wrist = Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Mapper mapper(Madar(), ExactParams(g));
  const MappingResult r = mapper.MapRecording(g.frames);
  ASSERT_TRUE(r.frames[1].ok) << r.frames[1].message;
  EXPECT_FALSE(r.frames[1].right.tracked);
  EXPECT_EQ(r.frames[1].right.q, r.frames[0].right.q);
  EXPECT_NE(r.frames[1].provenance.find("right: not tracked"), std::string::npos);
}

TEST(ArmMapping, CalibrationScalesByArmLength) {
  const Generated g = Humanise(Motion(1, Vector3d::Zero()));
  Mapper mapper(Madar(), ExactParams(g));
  std::vector<HumanFrame> frames(3);
  for (int k = 0; k < 3; ++k) {
    HumanFrame& f = frames[k];
    f.left_valid = f.right_valid = true;
    f.left.shoulder = Vector3d(0, 0.18, 0);
    f.left.elbow = Vector3d(0, 0.18, -0.3);
    f.left.wrist = Vector3d(0.27, 0.18, -0.3);  // arm length 0.57 m
    f.right = f.left;
    f.right.shoulder.y() = f.right.elbow.y() = f.right.wrist.y() = -0.18;
  }
  const HumanCalibration c = mapper.Calibrate(frames);
  EXPECT_NEAR(c.scale[0], mapper.robot_arm_length() / 0.57, 1e-12);
  EXPECT_NEAR(c.scale[1], mapper.robot_arm_length() / 0.57, 1e-12);
  // The offset takes the human shoulder onto the robot shoulder at the reference base.
  const Vector3d robot_shoulder = g.human_in_world * g.frames[0].left.shoulder;
  EXPECT_LT((g.human_in_world * frames[0].left.shoulder + c.shoulder_offset[0] - robot_shoulder).norm(), 1e-9);
  EXPECT_GT(mapper.robot_arm_length(), 0.9);
  EXPECT_LT(mapper.robot_arm_length(), 1.3);
  std::printf("robot arm length %.4f m\n", mapper.robot_arm_length());
}

TEST(ArmMapping, MappersInThreadsAgreeWithOneThread) {
  const Generated g = Humanise(Motion(12, Vector3d::Zero()), false);
  const MappingParams p = ExactParams(g);
  Mapper reference(Madar(), p);
  const MappingResult expected = reference.MapRecording(g.frames);
  std::vector<MappingResult> results(2);
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t) {
    threads.emplace_back([&, t] {
      Mapper m(reference.world(), p);
      results[t] = m.MapRecording(g.frames);
    });
  }
  for (auto& t : threads) t.join();
  for (const auto& r : results) {
    ASSERT_EQ(r.frames.size(), expected.frames.size());
    for (std::size_t k = 0; k < r.frames.size(); ++k) EXPECT_EQ(r.frames[k].state, expected.frames[k].state);
  }
}

// ---- hands -----------------------------------------------------------------------------------

std::vector<double> HumanHand() {
  std::vector<double> h(kHumanHandJoints, 0.0);
  h[kThumbCmcAbduction] = 0.5;
  h[kThumbCmcOpposition] = 0.8;
  h[kThumbMcpFlexion] = 0.4;
  h[kThumbIpFlexion] = 0.3;
  h[kIndexAbduction] = 0.15;
  h[kIndexMcpFlexion] = 0.6;
  h[kIndexPipFlexion] = 0.7;
  h[kIndexDipFlexion] = 0.4;
  h[kMiddleMcpFlexion] = 0.5;
  h[kMiddlePipFlexion] = 0.8;
  h[kMiddleDipFlexion] = 0.5;
  h[kRingAbduction] = -0.1;
  h[kRingMcpFlexion] = 0.9;
  h[kRingPipFlexion] = 1.0;
  h[kRingDipFlexion] = 0.6;
  h[kLittleMcpFlexion] = 1.2;  // dropped (rule 1)
  return h;
}

TEST(HandMapping, FlexionsAreJointToJointAndClampedWhenOutsideTheLimits) {
  for (Side side : kSides) {
    HandMapper hm(Madar(), side);
    std::vector<double> h = HumanHand();
    const HandMapping r = hm.Map(h, VectorXd());
    EXPECT_TRUE(r.clamped.empty());
    for (const auto& m : hm.joint_to_joint()) EXPECT_EQ(r.q[m.group_index], h[m.human_index]);
    h[kIndexMcpFlexion] = 2.0;  // above the Allegro's 1.61
    const HandMapping c = hm.Map(h, VectorXd());
    ASSERT_EQ(c.clamped.size(), 1u);
    EXPECT_EQ(c.clamped[0], "index_mcp_flexion");
    EXPECT_DOUBLE_EQ(c.q[1], 1.61);  // left/right_index_1_joint
    const robot::Group& g = Madar()->FindGroup(std::string(SideName(side)) + "_hand");
    for (int i = 0; i < 16; ++i) {
      const auto& lim = Madar()->variables()[g.variables[i]].limits;
      EXPECT_GE(r.q[i], lim.lower);
      EXPECT_LE(r.q[i], lim.upper);
    }
  }
}

TEST(HandMapping, FingertipMappingReducesTheFingertipError) {
  for (Side side : kSides) {
    HandMapper hm(Madar(), side);
    const HandMapping r = hm.Map(HumanHand(), VectorXd());
    EXPECT_LT(r.fingertip_error_m, r.fingertip_error_start_m);
    EXPECT_LT(r.fingertip_error_m, 0.8 * r.fingertip_error_start_m);
    const Fingertips h = hm.HumanFingertips(HumanHand());
    const Fingertips t = hm.RobotFingertips(r.q);
    std::printf("%s hand: fingertip RMS error %.4f m -> %.4f m (thumb %.4f, index %.4f, middle %.4f, ring %.4f)\n",
                SideName(side), r.fingertip_error_start_m, r.fingertip_error_m, (h[0] - t[0]).norm(),
                (h[1] - t[1]).norm(), (h[2] - t[2]).norm(), (h[3] - t[3]).norm());
    // With every human angle at zero and the abductions free, the fingers' own tips are matched
    // by the straight robot fingers up to the 5° splay.
    const HandMapping straight = hm.Map(std::vector<double>(kHumanHandJoints, 0.0), VectorXd());
    const Fingertips human = hm.HumanFingertips(std::vector<double>(kHumanHandJoints, 0.0));
    const Fingertips robot = hm.RobotFingertips(straight.q);
    for (int f = 1; f < kMappedFingers; ++f) EXPECT_LT((human[f] - robot[f]).norm(), 0.012) << f;
  }
}

TEST(HandMapping, HandsInAFrameEnterTheState) {
  const Generated g = Humanise(Motion(1, Vector3d::Zero()));
  HumanFrame f = g.frames[0];
  f.left_hand = HumanHand();
  Mapper mapper(Madar(), ExactParams(g));
  const FrameMapping r = mapper.MapFrame(f);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_TRUE(r.left_hand.mapped);
  EXPECT_FALSE(r.right_hand.mapped);
  EXPECT_EQ(Madar()->GetGroupValues(Madar()->FindGroup("left_hand"), r.state), r.left_hand.q);
  EXPECT_EQ(r.state[Madar()->FindVariable("left_index_2_joint")], HumanHand()[kIndexPipFlexion]);
  // Inside the Mapper the fingertip search avoids hand collisions and still reduces the error.
  EXPECT_LT(r.left_hand.fingertip_error_m, r.left_hand.fingertip_error_start_m);
  collision::CollisionChecker checker(mapper.world());
  ExpectValid(r, checker);
  std::printf("hand in a frame: fingertip RMS error %.4f m -> %.4f m\n", r.left_hand.fingertip_error_start_m,
              r.left_hand.fingertip_error_m);
}

// ---- bad input -------------------------------------------------------------------------------

template <typename F>
std::string FieldOf(F&& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.field();
  }
  return "<no InvalidArgument>";
}

TEST(BadInput, RaisesInvalidArgumentNamingTheField) {
  const Generated g = Humanise(Motion(2, Vector3d::Zero()));
  Mapper mapper(Madar(), ExactParams(g));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  HumanFrame f = g.frames[0];
  f.left.shoulder.x() = nan;
  EXPECT_EQ(FieldOf([&] { mapper.MapFrame(f); }), "frame.left.shoulder");
  f = g.frames[0];
  f.right.wrist_orientation = Eigen::Quaterniond(0, 0, 0, 0);
  EXPECT_EQ(FieldOf([&] { mapper.MapFrame(f); }), "frame.right.wrist_orientation");
  f = g.frames[0];
  f.right_hand = std::vector<double>(19, 0.0);
  EXPECT_EQ(FieldOf([&] { mapper.MapFrame(f); }), "frame.right_hand");
  f.right_hand = std::vector<double>(kHumanHandJoints, 0.0);
  (*f.right_hand)[kRingPipFlexion] = nan;
  EXPECT_EQ(FieldOf([&] { mapper.MapFrame(f); }), "frame.right_hand.ring_pip_flexion");
  f = g.frames[0];
  f.time = std::numeric_limits<double>::infinity();
  EXPECT_EQ(FieldOf([&] { mapper.MapFrame(f); }), "frame.time");
  std::vector<HumanFrame> frames = g.frames;
  frames[1].left.wrist.z() = nan;
  EXPECT_EQ(FieldOf([&] { mapper.MapRecording(frames); }), "frames[1].left.wrist");
  try {
    f = g.frames[0];
    f.right_hand = std::vector<double>(19, 0.0);
    mapper.MapFrame(f);
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("expected 20 human hand angles"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("got 19"), std::string::npos) << e.what();
  }
  // A NaN on an untracked arm is not an error: it is not used.
  f = g.frames[0];
  f.left_valid = false;
  f.left.wrist.x() = nan;
  EXPECT_NO_THROW(mapper.MapFrame(f));
}

TEST(BadInput, InvalidParamsAreNamed) {
  MappingParams p;
  p.rho = 0.0;
  EXPECT_EQ(FieldOf([&] { Mapper m(Madar(), p); }), "params.rho");
  p = MappingParams();
  p.point_weights[2] = -1.0;
  EXPECT_EQ(FieldOf([&] { Mapper m(Madar(), p); }), "params.point_weights[2]");
  p = MappingParams();
  p.jump_threshold_rad = 0.0;
  EXPECT_EQ(FieldOf([&] { Mapper m(Madar(), p); }), "params.jump_threshold_rad");
  p = MappingParams();
  p.base_pose.x() = 7.0;
  EXPECT_EQ(FieldOf([&] { Mapper m(Madar(), p); }), "params.base_pose");
  p = MappingParams();
  p.flange_in_hand = Matrix3d::Identity() * 2.0;
  EXPECT_EQ(FieldOf([&] { Mapper m(Madar(), p); }), "params.flange_in_hand");
  p = MappingParams();
  HumanCalibration c;
  c.scale[1] = 0.0;
  p.calibration = c;
  EXPECT_EQ(FieldOf([&] { Mapper m(Madar(), p); }), "params.calibration.scale[1]");
  HandMappingParams h;
  h.max_evaluations = 1;
  EXPECT_EQ(FieldOf([&] { HandMapper m(Madar(), Side::kLeft, h); }), "params.hand.max_evaluations");
}

}  // namespace
}  // namespace synergos::mapping
