#include <gtest/gtest.h>

#include <random>
#include <string>

#include "core/common/angles.h"
#include "core/common/error.h"
#include "core/ik/ur5.h"
#include "core/robot/kinematics.h"
#include "core/robot/robot_model.h"

namespace synergos::robot {
namespace {

const std::string kRobotsDir = SYNERGOS_TEST_ROBOTS_DIR;

RobotModelPtr Madar() {
  static const RobotModelPtr model =
      RobotModel::Load(kRobotsDir + "/madar/madar.urdf", kRobotsDir + "/madar/madar.groups.xml");
  return model;
}

Eigen::VectorXd RandomState(const RobotModel& m, std::mt19937_64& rng) {
  Eigen::VectorXd q(m.num_variables());
  for (int i = 0; i < m.num_variables(); ++i) {
    const auto& l = m.variables()[i].limits;
    q[i] = std::uniform_real_distribution<double>(l.lower, l.upper)(rng);
  }
  return q;
}

TEST(RobotModel, MadarHasTheDocumentedJointsAndGroups) {
  const RobotModel& m = *Madar();
  EXPECT_EQ(m.name(), "madar");
  EXPECT_EQ(m.num_variables(), 47);
  const std::vector<std::pair<std::string, size_t>> sizes = {
      {"left_arm", 6},       {"right_arm", 6},       {"arms", 12},      {"upper_body", 13},
      {"base", 3},           {"left_hand", 16},      {"right_hand", 16}, {"left_hand_arm", 22},
      {"right_hand_arm", 22}, {"whole_body", 47}};
  for (const auto& [name, size] : sizes) EXPECT_EQ(m.FindGroup(name).variables.size(), size) << name;
  // The state vector is the whole_body group's order.
  const Group& whole = m.FindGroup("whole_body");
  for (int i = 0; i < 47; ++i) EXPECT_EQ(whole.variables[i], i);
  EXPECT_EQ(m.variables()[m.FindVariable("base_yaw_joint")].topology, Topology::kContinuous);
  int continuous = 0;
  for (const auto& v : m.variables()) {
    continuous += v.topology == Topology::kContinuous;
    EXPECT_GT(v.limits.max_velocity, 0) << v.name;
    EXPECT_GT(v.limits.max_acceleration, 0) << v.name;
  }
  EXPECT_EQ(continuous, 1);
  for (const std::string side : {"left_", "right_"}) {
    for (const std::string j : {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
                                "wrist_2_joint", "wrist_3_joint"}) {
      const auto& l = m.variables()[m.FindVariable(side + j)].limits;
      EXPECT_NEAR(l.lower, -kTwoPi, 1e-12);
      EXPECT_NEAR(l.upper, kTwoPi, 1e-12);
      EXPECT_NEAR(l.max_velocity, 3.15, 1e-12);
    }
  }
  for (const std::string s : {"home", "ready", "left_hand_open", "left_hand_closed", "right_hand_open",
                              "right_hand_closed"}) {
    EXPECT_NO_THROW(m.FindNamedState(s)) << s;
  }
  EXPECT_NO_THROW(m.CheckState(m.HomeState(), "home"));
  EXPECT_EQ(m.description_hash().size(), 64u);
}

TEST(RobotModel, ArmBasesFollowTheThesisMounting) {
  const RobotModel& m = *Madar();
  Kinematics k(Madar());
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(m.num_variables());
  for (const double side : {1.0, -1.0}) {
    const std::string name = side > 0 ? "left_arm_base_link" : "right_arm_base_link";
    const Eigen::Isometry3d pose = k.RelativePose(q, m.FindLink("base_link"), m.FindLink(name));
    EXPECT_NEAR((pose.translation() - Eigen::Vector3d(0, side * 0.23963, 1.22994)).norm(), 0, 1e-9) << name;
    const Eigen::Vector3d z = pose.linear().col(2);
    EXPECT_NEAR((z - Eigen::Vector3d(0, side * M_SQRT1_2, -M_SQRT1_2)).norm(), 0, 1e-6) << name;
  }
}

// FK of each UR5 chain equals the published UR5 DH forward kinematics.
TEST(Kinematics, ArmChainsEqualUr5DhForwardKinematics) {
  const RobotModel& m = *Madar();
  Kinematics k(Madar());
  std::mt19937_64 rng(7);
  for (const std::string side : {"left", "right"}) {
    const Group& arm = m.FindGroup(side + "_arm");
    const int base = m.FindLink(side + "_arm_base_link");
    const int flange = m.FindLink(side + "_flange");
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::VectorXd state = RandomState(m, rng);
      const Eigen::VectorXd q_arm = m.GetGroupValues(arm, state);
      const Eigen::Isometry3d dh = ik::Ur5ForwardKinematics(ik::Vector6d(q_arm));
      const Eigen::Isometry3d urdf = k.RelativePose(state, base, flange);
      ASSERT_LT((dh.matrix() - urdf.matrix()).cwiseAbs().maxCoeff(), 1e-9) << side << " trial " << trial;
    }
  }
}

TEST(Kinematics, OnePassAgreesWithSingleLinkAndIsRepeatable) {
  const RobotModel& m = *Madar();
  Kinematics k(Madar());
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = RandomState(m, rng);
    const auto& poses = k.ComputeLinkPoses(q);
    ASSERT_EQ(poses.size(), m.links().size());
    for (size_t l = 0; l < poses.size(); ++l) {
      ASSERT_LT((poses[l].matrix() - k.LinkPose(q, static_cast<int>(l)).matrix()).cwiseAbs().maxCoeff(), 1e-12)
          << m.links()[l].name;
    }
  }
}

TEST(Kinematics, JacobianMatchesFiniteDifferences) {
  const RobotModel& m = *Madar();
  Kinematics k(Madar());
  std::mt19937_64 rng(3);
  const Eigen::Vector3d point(0.01, -0.02, 0.03);
  Eigen::Matrix<double, 6, Eigen::Dynamic> jac;
  for (const std::string link : {"left_flange", "right_index_tip_link", "base_link"}) {
    const int l = m.FindLink(link);
    const Eigen::VectorXd q = RandomState(m, rng);
    k.Jacobian(q, l, point, jac);
    const double h = 1e-6;
    for (int i = 0; i < m.num_variables(); ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const Eigen::Isometry3d tp = k.LinkPose(qp, l), tm = k.LinkPose(qm, l);
      const Eigen::Vector3d dv = (tp * point - tm * point) / (2 * h);
      const Eigen::Matrix3d dr = (tp.linear() - tm.linear()) / (2 * h) * k.LinkPose(q, l).linear().transpose();
      const Eigen::Vector3d w(dr(2, 1), dr(0, 2), dr(1, 0));
      EXPECT_NEAR((jac.col(i).head<3>() - dv).norm(), 0, 1e-6) << link << " joint " << m.variables()[i].name;
      EXPECT_NEAR((jac.col(i).tail<3>() - w).norm(), 0, 1e-6) << link << " joint " << m.variables()[i].name;
    }
  }
}

TEST(RobotModel, StateChecksNameTheProblem) {
  const RobotModel& m = *Madar();
  Eigen::VectorXd q = m.HomeState();
  try {
    m.CheckState(Eigen::VectorXd::Zero(12), "start_state");
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), "start_state");
    EXPECT_NE(std::string(e.what()).find("expected 47 joint values, got 12"), std::string::npos) << e.what();
  }
  q[m.FindVariable("left_elbow_joint")] = std::nan("");
  try {
    m.CheckState(q, "start_state");
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("left_elbow_joint"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("finite"), std::string::npos) << e.what();
  }
  q = m.HomeState();
  q[m.FindVariable("right_index_1_joint")] = 3.0;
  try {
    m.CheckState(q, "goal");
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("right_index_1_joint"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("got 3"), std::string::npos) << e.what();
  }
  // The continuous yaw is never out of limits.
  q = m.HomeState();
  q[m.FindVariable("base_yaw_joint")] = 12.0;
  EXPECT_NO_THROW(m.CheckState(q, "goal"));
  EXPECT_THROW(m.FindGroup("left_leg"), NotFound);
  EXPECT_THROW(m.FindVariable("left_knee_joint"), NotFound);
  EXPECT_THROW(m.FindLink("tail"), NotFound);
}

// ---- malformed descriptions --------------------------------------------------------------------

const char* kTinyUrdf = R"(<?xml version="1.0"?>
<robot name="tiny">
  <link name="world"/>
  <link name="a"><collision><geometry><cylinder radius="0.05" length="0.3"/></geometry></collision></link>
  <joint name="j1" type="revolute">
    <parent link="world"/><child link="a"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="2" effort="1"/>
  </joint>
</robot>)";

const char* kTinyGroups = R"(<robot_groups robot="tiny" state_group="all">
  <group name="all"><joint name="j1"/></group>
  <acceleration_limit joints="j*" value="5"/>
  <group_state name="home" group="all"><joint name="j1" value="0.5"/></group_state>
  <capsule link="a"/>
</robot_groups>)";

std::string LoadError(const std::string& urdf, const std::string& groups) {
  try {
    RobotModel::FromStrings(urdf, groups, ".");
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

TEST(RobotModelErrors, TinyRobotLoadsAndAppliesTheCapsuleRule) {
  const RobotModelPtr m = RobotModel::FromStrings(kTinyUrdf, kTinyGroups, ".");
  EXPECT_EQ(m->num_variables(), 1);
  EXPECT_EQ(m->links()[m->FindLink("a")].collision.at(0).type, ShapeType::kCapsule);
  EXPECT_DOUBLE_EQ(m->variables()[0].limits.max_acceleration, 5.0);
  EXPECT_DOUBLE_EQ(m->HomeState()[0], 0.5);
}

TEST(RobotModelErrors, MalformedFilesNameTheProblem) {
  const std::string urdf = kTinyUrdf, groups = kTinyGroups;
  EXPECT_NE(LoadError(Replace(urdf, "</robot>", ""), groups).find("malformed XML"), std::string::npos);
  EXPECT_NE(LoadError(Replace(urdf, "type=\"revolute\"", "type=\"planar\""), groups).find("unsupported joint type 'planar'"),
            std::string::npos);
  EXPECT_NE(LoadError(Replace(urdf, "<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 1\"/><mimic joint=\"j0\"/>"), groups)
                .find("unsupported element <mimic>"),
            std::string::npos);
  EXPECT_NE(LoadError(Replace(urdf, "<limit lower=\"-1\" upper=\"1\" velocity=\"2\" effort=\"1\"/>", ""), groups)
                .find("needs a <limit>"),
            std::string::npos);
  EXPECT_NE(LoadError(Replace(urdf, "<cylinder radius=\"0.05\" length=\"0.3\"/>", "<capsule radius=\"0.05\" length=\"0.3\"/>"), groups)
                .find("unsupported geometry <capsule>"),
            std::string::npos);
  EXPECT_NE(LoadError(urdf, Replace(groups, "<joint name=\"j1\"/>", "<joint name=\"j9\"/>")).find("'j9' is not an actuated joint"),
            std::string::npos);
  EXPECT_NE(LoadError(urdf, Replace(groups, "<acceleration_limit joints=\"j*\" value=\"5\"/>", "")).find("no <acceleration_limit>"),
            std::string::npos);
  EXPECT_NE(LoadError(urdf, Replace(groups, "value=\"0.5\"", "value=\"1.5\"")).find("expected a value in [-1, 1], got 1.5"),
            std::string::npos);
  EXPECT_NE(LoadError(urdf, Replace(groups, "value=\"0.5\"", "value=\"nan\"")).find("expected a finite number"),
            std::string::npos);
  EXPECT_NE(LoadError(urdf, Replace(groups, "state_group=\"all\"", "state_group=\"none\"")).find("state_group 'none' is not defined"),
            std::string::npos);
  EXPECT_NE(LoadError(urdf, Replace(groups, "<capsule link=\"a\"/>", "<capsules link=\"a\"/>")).find("unknown element <capsules>"),
            std::string::npos);
  // Errors carry the line number of the offending element.
  EXPECT_NE(LoadError(urdf, Replace(groups, "<joint name=\"j1\"/>", "<joint name=\"j9\"/>")).find("groups:2"),
            std::string::npos);
}

TEST(RobotModelErrors, MissingFileIsNotFound) {
  EXPECT_THROW(RobotModel::Load("no-such.urdf", "no-such.groups.xml"), NotFound);
}

}  // namespace
}  // namespace synergos::robot
