// Integration tests of synergosd: the real binary on a loopback port, every implemented RPC called
// through the generated C++ client, then the bad-input suite (each status code, the message naming
// the field, and the server still answering afterwards).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <memory>
#include <random>
#include <thread>

#include "core/common/hash.h"
#include "core/robot/robot_model.h"
#include "core/synergy/storage.h"
#include "plan_cases.h"
#include "server_process.h"
#include "synergos/v1/evaluation.grpc.pb.h"
#include "synergos/v1/mapping.grpc.pb.h"
#include "synergos/v1/planning.grpc.pb.h"
#include "synergos/v1/robot.grpc.pb.h"
#include "synergos/v1/scene.grpc.pb.h"
#include "synergos/v1/synergies.grpc.pb.h"

namespace synergos {
namespace {

namespace v1 = synergos::v1;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

robot::RobotModelPtr Madar() {
  static robot::RobotModelPtr model = robot::RobotModel::Load(
      std::string(SYNERGOS_TEST_ROBOTS_DIR) + "/madar/madar.urdf",
      std::string(SYNERGOS_TEST_ROBOTS_DIR) + "/madar/madar.groups.xml");
  return model;
}

// A left-arm model around `home`, with zero- and first-order synergies and a synergy tree.
std::string MakeModelFile(const std::string& task, double shift) {
  const robot::RobotModel& robot = *Madar();
  const robot::Group& g = robot.FindGroup("left_arm");
  const Eigen::VectorXd home = robot.GetGroupValues(g, robot.HomeState());
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  const int count = 600;
  Eigen::MatrixXd q(count, 6), v(count, 6);
  for (int i = 0; i < count; ++i) {
    const double a = n(rng), b = n(rng);
    for (int j = 0; j < 6; ++j) q(i, j) = home[j] + shift + 0.2 * a * (j % 2 ? 1 : -1) + 0.05 * b * j + 0.01 * n(rng);
    for (int j = 0; j < 6; ++j) v(i, j) = 0.3 * n(rng) + (j == 0 ? 0.2 : 0.0);
  }
  synergy::SynergyModel m;
  m.task = task;
  m.provenance.robot_name = robot.name();
  m.provenance.group_name = "left_arm";
  for (int var : g.variables) m.provenance.joint_names.push_back(robot.variables()[static_cast<std::size_t>(var)].name);
  m.provenance.robot_description_sha256 = robot.description_hash();
  m.provenance.recordings = {{"generated-" + task + ".csv", Sha256Hex(task)}};
  m.provenance.finite_difference_order = 2;
  const std::vector<synergy::CoordinateKind> kinds(6, synergy::CoordinateKind::kAngular);
  m.zero_order = synergy::ZeroOrderSynergies{synergy::ComputeBasis(q, kinds), synergy::SynergyBoxParams{}};
  m.first_order = synergy::ComputeFirstOrderBasis(v);
  synergy::SynergyTreeParams tp;
  tp.min_samples = 150;
  m.synergy_tree = synergy::BuildSynergyTree(q, v, m.zero_order->Box(), tp);
  return synergy::SerializeModel(m);
}

class ServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    models_dir_ = new std::string(test::MakeTempDir("synergos-models"));
    // One model shipped in the models folder before start: the server must load it.
    std::ofstream(*models_dir_ + "/assembly.synm", std::ios::binary) << MakeModelFile("assembly", 0.0);
    server_ = new test::ServerProcess(*models_dir_, {"--scene", "table", "--workers", "2", "--queue-limit", "32",
                                                     "--max-message-bytes", "1048576", "--data-dir",
                                                     std::string(SYNERGOS_TEST_DATA_DIR) + "/demo"});
  }
  static void TearDownTestSuite() {
    delete server_;
    std::system(("rm -rf '" + *models_dir_ + "'").c_str());
    delete models_dir_;
  }
  void SetUp() override {
    robot_ = v1::Robot::NewStub(server_->channel());
    scene_ = v1::Scene::NewStub(server_->channel());
    synergies_ = v1::Synergies::NewStub(server_->channel());
    evaluation_ = v1::Evaluation::NewStub(server_->channel());
    planning_ = v1::Planning::NewStub(server_->channel());
    mapping_ = v1::Mapping::NewStub(server_->channel());
  }
  static std::unique_ptr<grpc::ClientContext> Ctx(double seconds = 20.0) {
    auto ctx = std::make_unique<grpc::ClientContext>();
    ctx->set_deadline(std::chrono::system_clock::now() +
                      std::chrono::duration_cast<std::chrono::system_clock::duration>(std::chrono::duration<double>(seconds)));
    return ctx;
  }
  template <typename Req>
  static void Id(Req& r, const std::string& id) {
    r.mutable_header()->set_request_id(id);
  }
  // Expects `status` to have `code` and a message containing `needle` (the field).
  static void ExpectError(const grpc::Status& status, grpc::StatusCode code, const std::string& needle) {
    test::ExpectStatus(status, code, needle);
  }
  // The server answers a valid call.
  void ExpectAlive() {
    v1::GetSceneVersionRequest r;
    v1::GetSceneVersionResponse out;
    ASSERT_TRUE(scene_->GetSceneVersion(Ctx().get(), r, &out).ok());
    EXPECT_GE(out.version(), 1u);
  }
  static v1::JointState Named(const std::string& joint, double value) {
    v1::JointState s;
    s.add_names(joint);
    s.add_positions(value);
    return s;
  }

  static std::string* models_dir_;
  static test::ServerProcess* server_;
  std::unique_ptr<v1::Robot::Stub> robot_;
  std::unique_ptr<v1::Scene::Stub> scene_;
  std::unique_ptr<v1::Synergies::Stub> synergies_;
  std::unique_ptr<v1::Evaluation::Stub> evaluation_;
  std::unique_ptr<v1::Planning::Stub> planning_;
  std::unique_ptr<v1::Mapping::Stub> mapping_;
};
std::string* ServerTest::models_dir_ = nullptr;
test::ServerProcess* ServerTest::server_ = nullptr;

// ---------------------------------------------------------------- Robot

TEST_F(ServerTest, GetRobotDescribesMadar) {
  v1::GetRobotRequest r;
  Id(r, "get-robot-1");
  v1::GetRobotResponse out;
  ASSERT_TRUE(robot_->GetRobot(Ctx().get(), r, &out).ok());
  EXPECT_EQ(out.header().request_id(), "get-robot-1");
  EXPECT_EQ(out.name(), Madar()->name());
  EXPECT_EQ(out.variables_size(), 47);
  EXPECT_EQ(out.description_sha256(), Madar()->description_hash());
  bool has_home = false;
  for (const auto& s : out.named_states()) has_home = has_home || s.name() == "home";
  EXPECT_TRUE(has_home);
  bool yaw_continuous = false;
  for (const auto& v : out.variables()) {
    if (v.name() == "base_yaw_joint") yaw_continuous = v.topology() == v1::CONTINUOUS;
  }
  EXPECT_TRUE(yaw_continuous);
}

TEST_F(ServerTest, GetGroupAndNamedState) {
  v1::GetGroupRequest r;
  r.set_group("left_arm");
  v1::GetGroupResponse out;
  ASSERT_TRUE(robot_->GetGroup(Ctx().get(), r, &out).ok());
  EXPECT_EQ(out.group().joint_names_size(), 6);
  EXPECT_EQ(out.group().variables_size(), 6);
  EXPECT_FALSE(out.header().request_id().empty());  // assigned by the server

  v1::GetNamedStateRequest n;
  n.set_name("home");
  v1::GetNamedStateResponse ns;
  ASSERT_TRUE(robot_->GetNamedState(Ctx().get(), n, &ns).ok());
  EXPECT_EQ(ns.full_state().positions_size(), 47);
}

TEST_F(ServerTest, FkAndIkAgree) {
  v1::ComputeFkRequest fk;
  fk.add_links("left_flange");
  *fk.mutable_state() = Named("left_elbow_joint", 1.2);
  v1::ComputeFkResponse fo;
  ASSERT_TRUE(robot_->ComputeFk(Ctx().get(), fk, &fo).ok());
  ASSERT_EQ(fo.poses_size(), 1);

  v1::ComputeIkRequest ik;
  ik.set_group("left_arm");
  *ik.mutable_target() = fo.poses(0).pose();
  v1::ComputeIkResponse io;
  ASSERT_TRUE(robot_->ComputeIk(Ctx().get(), ik, &io).ok());
  ASSERT_EQ(io.status(), v1::IK_SOLVED) << io.reason();
  ASSERT_GE(io.solutions_size(), 1);
  EXPECT_LE(io.num_base_solutions(), 8);
  // Every solution reaches the pose.
  for (const auto& s : io.solutions()) {
    v1::ComputeFkRequest check;
    check.add_links("left_flange");
    *check.mutable_state() = s.values();
    v1::ComputeFkResponse co;
    ASSERT_TRUE(robot_->ComputeFk(Ctx().get(), check, &co).ok());
    const auto& a = co.poses(0).pose().position();
    const auto& b = fo.poses(0).pose().position();
    EXPECT_NEAR(a.x(), b.x(), 1e-6);
    EXPECT_NEAR(a.y(), b.y(), 1e-6);
    EXPECT_NEAR(a.z(), b.z(), 1e-6);
  }
  // A non-unit quaternion is normalised: the same solutions.
  v1::ComputeIkRequest scaled = ik;
  auto* q = scaled.mutable_target()->mutable_orientation();
  q->set_w(q->w() * 3);
  q->set_x(q->x() * 3);
  q->set_y(q->y() * 3);
  q->set_z(q->z() * 3);
  v1::ComputeIkResponse so;
  ASSERT_TRUE(robot_->ComputeIk(Ctx().get(), scaled, &so).ok());
  ASSERT_EQ(so.solutions_size(), io.solutions_size());
  for (int j = 0; j < 6; ++j) {
    EXPECT_NEAR(so.solutions(0).values().positions(j), io.solutions(0).values().positions(j), 1e-9);
  }
  // Far away: a response status, not an error.
  v1::ComputeIkRequest far = ik;
  far.mutable_target()->mutable_position()->set_x(5.0);
  v1::ComputeIkResponse fa;
  ASSERT_TRUE(robot_->ComputeIk(Ctx().get(), far, &fa).ok());
  EXPECT_EQ(fa.status(), v1::IK_UNREACHABLE);
}

// ---------------------------------------------------------------- Scene

TEST_F(ServerTest, SceneDiffAttachDetachAndVersions) {
  v1::GetSceneRequest g;
  v1::GetSceneResponse s0;
  ASSERT_TRUE(scene_->GetScene(Ctx().get(), g, &s0).ok());
  EXPECT_GT(s0.objects_size(), 0);  // the table scene
  const auto v0 = s0.version();

  v1::ApplySceneDiffRequest d;
  auto* add = d.add_changes()->mutable_add()->mutable_object();
  add->set_name("probe");
  add->mutable_pose()->mutable_position()->set_x(2.0);
  add->add_shapes()->mutable_geometry()->mutable_sphere()->set_radius(0.05);
  auto* mesh_obj = d.add_changes()->mutable_add()->mutable_object();
  mesh_obj->set_name("wedge");
  mesh_obj->mutable_pose()->mutable_position()->set_x(-2.0);
  auto* mesh = mesh_obj->add_shapes()->mutable_geometry()->mutable_mesh();
  for (double c : {0.0, 0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 0.1}) mesh->add_vertices(c);
  for (unsigned i : {0u, 1u, 2u, 0u, 1u, 3u, 0u, 2u, 3u, 1u, 2u, 3u}) mesh->add_triangles(i);
  auto* mv = d.add_changes()->mutable_move();
  mv->set_name("probe");
  mv->mutable_pose()->mutable_position()->set_x(2.5);
  d.set_expected_version(v0);
  v1::ApplySceneDiffResponse dr;
  ASSERT_TRUE(scene_->ApplySceneDiff(Ctx().get(), d, &dr).ok());
  EXPECT_EQ(dr.version(), v0 + 1);

  // Stale expected version: refused, nothing applied.
  v1::ApplySceneDiffRequest stale;
  stale.add_changes()->mutable_remove()->set_name("probe");
  stale.set_expected_version(v0);
  v1::ApplySceneDiffResponse sr;
  ExpectError(scene_->ApplySceneDiff(Ctx().get(), stale, &sr), grpc::StatusCode::FAILED_PRECONDITION, "expected_version");

  // Attach to the left palm (pose kept from the robot state), then detach where it is.
  v1::ApplySceneDiffRequest at;
  auto* a = at.add_changes()->mutable_attach();
  a->set_name("probe");
  a->set_link("left_palm_link");
  a->add_touch_links("left_index_3_link");
  v1::ApplySceneDiffResponse ar;
  ASSERT_TRUE(scene_->ApplySceneDiff(Ctx().get(), at, &ar).ok());
  v1::GetSceneResponse s1;
  ASSERT_TRUE(scene_->GetScene(Ctx().get(), g, &s1).ok());
  ASSERT_EQ(s1.attached_size(), 1);
  EXPECT_EQ(s1.attached(0).link(), "left_palm_link");
  v1::ApplySceneDiffRequest de;
  de.add_changes()->mutable_detach()->set_name("probe");
  ASSERT_TRUE(scene_->ApplySceneDiff(Ctx().get(), de, &ar).ok());
  v1::GetSceneResponse s2;
  ASSERT_TRUE(scene_->GetScene(Ctx().get(), g, &s2).ok());
  bool found = false;
  for (const auto& o : s2.objects()) {
    if (o.name() == "probe") {
      found = true;
      EXPECT_NEAR(o.pose().position().x(), 2.5, 1e-9);
    }
    if (o.name() == "wedge") {
      EXPECT_EQ(o.shapes(0).geometry().mesh().triangles_size(), 12);
    }
  }
  EXPECT_TRUE(found);
  // An older version is still held.
  v1::GetSceneRequest old;
  old.set_version(v0);
  v1::GetSceneResponse so;
  ASSERT_TRUE(scene_->GetScene(Ctx().get(), old, &so).ok());
  EXPECT_EQ(so.version(), v0);
  EXPECT_EQ(so.current_version(), s2.version());
}

TEST_F(ServerTest, PointCloudRemovesRobotPointsAndClearRegion) {
  v1::ComputeFkRequest fk;
  fk.add_links("left_forearm_link");
  v1::ComputeFkResponse fo;
  ASSERT_TRUE(robot_->ComputeFk(Ctx().get(), fk, &fo).ok());
  const auto& on_robot = fo.poses(0).pose().position();

  v1::InsertPointCloudRequest pc;
  pc.set_octree("camera");
  pc.set_resolution(0.05);
  pc.mutable_sensor()->mutable_world()->mutable_position()->set_z(1.5);
  // 20 points of a wall 1.5 m ahead plus one point on the forearm (sensor at z = 1.5).
  for (int i = 0; i < 20; ++i) {
    for (double c : {1.5, -0.5 + 0.05 * i, -0.5}) pc.add_points(c);
  }
  for (double c : {on_robot.x(), on_robot.y(), on_robot.z() - 1.5}) pc.add_points(c);
  v1::InsertPointCloudResponse pr;
  ASSERT_TRUE(scene_->InsertPointCloud(Ctx().get(), pc, &pr).ok());
  EXPECT_EQ(pr.points_on_robot(), 1u);
  EXPECT_EQ(pr.points_inserted(), 20u);
  EXPECT_GT(pr.occupied_voxels(), 0u);

  // A link-mounted sensor works too.
  v1::InsertPointCloudRequest linked = pc;
  linked.mutable_sensor()->mutable_link()->set_link("torso_link");
  linked.clear_points();
  for (double c : {3.0, 0.0, 0.0}) linked.add_points(c);
  ASSERT_TRUE(scene_->InsertPointCloud(Ctx().get(), linked, &pr).ok());

  v1::ClearRegionRequest cr;
  cr.mutable_min()->set_x(1.0);
  cr.mutable_min()->set_y(-1.0);
  cr.mutable_min()->set_z(0.0);
  cr.mutable_max()->set_x(2.0);
  cr.mutable_max()->set_y(1.0);
  cr.mutable_max()->set_z(2.0);
  v1::ClearRegionResponse crr;
  ASSERT_TRUE(scene_->ClearRegion(Ctx().get(), cr, &crr).ok());
  EXPECT_GT(crr.voxels_cleared(), 0u);
  v1::GetSceneRequest g;
  g.set_summary_only(true);
  v1::GetSceneResponse s;
  ASSERT_TRUE(scene_->GetScene(Ctx().get(), g, &s).ok());
  for (const auto& o : s.objects()) {
    if (o.name() == "camera") {
      EXPECT_GE(o.shapes(0).geometry().octree().num_occupied(), 0u);
    }
  }
}

TEST_F(ServerTest, PaddingMakesANewVersion) {
  v1::SetPaddingRequest p;
  p.mutable_padding()->set_planning_margin(0.02);
  p.mutable_padding()->set_validation_margin(0.005);
  v1::SetPaddingResponse pr;
  ASSERT_TRUE(scene_->SetPadding(Ctx().get(), p, &pr).ok());
  v1::GetSceneRequest g;
  v1::GetSceneResponse s;
  ASSERT_TRUE(scene_->GetScene(Ctx().get(), g, &s).ok());
  EXPECT_EQ(s.version(), pr.version());
  EXPECT_DOUBLE_EQ(s.padding().planning_margin(), 0.02);
  v1::GetSceneVersionRequest vr;
  v1::GetSceneVersionResponse vo;
  ASSERT_TRUE(scene_->GetSceneVersion(Ctx().get(), vr, &vo).ok());
  EXPECT_EQ(vo.version(), pr.version());
  // Back to the start-up padding for the tests that follow on the shared server.
  p.mutable_padding()->set_planning_margin(0.01);
  p.mutable_padding()->set_validation_margin(0.002);
  ASSERT_TRUE(scene_->SetPadding(Ctx().get(), p, &pr).ok());
}

// ---------------------------------------------------------------- Synergies

TEST_F(ServerTest, ModelsListGetPutLikenessDelete) {
  v1::ListModelsRequest l;
  v1::ListModelsResponse lo;
  l.set_group("left_arm");
  ASSERT_TRUE(synergies_->ListModels(Ctx().get(), l, &lo).ok());
  std::vector<v1::ModelSummary> own;  // shipped defaults (robots/madar/models) aside
  for (const auto& m : lo.models()) {
    if (m.source() != "defaults") own.push_back(m);
  }
  ASSERT_EQ(own.size(), 1u);  // loaded from the models folder at start
  EXPECT_EQ(own[0].name(), "assembly");
  EXPECT_EQ(own[0].group(), "left_arm");
  EXPECT_TRUE(own[0].has_synergy_tree());

  v1::PutModelRequest put;
  put.set_name("srv_test_pouring");
  put.set_file(MakeModelFile("srv_test_pouring", 0.3));
  v1::PutModelResponse po;
  ASSERT_TRUE(synergies_->PutModel(Ctx().get(), put, &po).ok());
  EXPECT_FALSE(po.replaced());
  EXPECT_EQ(po.summary().revision(), 1u);
  // Again without replace: refused; with replace: revision 2.
  ExpectError(synergies_->PutModel(Ctx().get(), put, &po), grpc::StatusCode::FAILED_PRECONDITION, "replace");
  put.set_replace(true);
  ASSERT_TRUE(synergies_->PutModel(Ctx().get(), put, &po).ok());
  EXPECT_TRUE(po.replaced());
  EXPECT_EQ(po.summary().revision(), 2u);

  v1::GetModelRequest gm;
  gm.set_name("srv_test_pouring");
  gm.set_include_file(true);
  v1::GetModelResponse go;
  ASSERT_TRUE(synergies_->GetModel(Ctx().get(), gm, &go).ok());
  EXPECT_EQ(go.mean_size(), 6);
  EXPECT_FALSE(go.file().empty());
  EXPECT_EQ(Sha256Hex(go.file()), go.summary().sha256());

  v1::TaskLikenessRequest tl;
  tl.set_model_a("assembly");
  tl.set_model_b("assembly");
  v1::TaskLikenessResponse to;
  ASSERT_TRUE(synergies_->TaskLikeness(Ctx().get(), tl, &to).ok());
  EXPECT_NEAR(to.likeness(), 1.0, 1e-6);
  tl.set_model_b("srv_test_pouring");
  ASSERT_TRUE(synergies_->TaskLikeness(Ctx().get(), tl, &to).ok());
  EXPECT_LT(to.likeness(), 1.0);
  EXPECT_NEAR(to.proximity(), 1.0 - to.likeness(), 1e-12);
  tl.set_order(v1::FIRST_ORDER);
  ASSERT_TRUE(synergies_->TaskLikeness(Ctx().get(), tl, &to).ok());

  // A model learned on another robot description: refused.
  synergy::SynergyModel other = synergy::ParseModel(put.file(), "test");
  other.provenance.robot_description_sha256 = Sha256Hex("another robot");
  v1::PutModelRequest bad;
  bad.set_name("foreign");
  bad.set_file(synergy::SerializeModel(other));
  ExpectError(synergies_->PutModel(Ctx().get(), bad, &po), grpc::StatusCode::FAILED_PRECONDITION, "robot description");

  v1::DeleteModelRequest del;
  del.set_name("srv_test_pouring");
  v1::DeleteModelResponse dout;
  ASSERT_TRUE(synergies_->DeleteModel(Ctx().get(), del, &dout).ok());
  EXPECT_TRUE(dout.file_deleted());
  ExpectError(synergies_->DeleteModel(Ctx().get(), del, &dout), grpc::StatusCode::NOT_FOUND, "srv_test_pouring");

  // A file dropped into the models folder appears on reload.
  std::ofstream(*models_dir_ + "/srv_test_box.synm", std::ios::binary) << MakeModelFile("srv_test_box", -0.2);
  v1::ReloadModelsRequest rl;
  v1::ReloadModelsResponse ro;
  ASSERT_TRUE(synergies_->ReloadModels(Ctx().get(), rl, &ro).ok());
  ASSERT_EQ(ro.added_size(), 1);
  EXPECT_EQ(ro.added(0), "srv_test_box");
}

// ---------------------------------------------------------------- Evaluation

v1::JointTrajectory HomeArmPath(const robot::RobotModel& robot, double delta) {
  const robot::Group& g = robot.FindGroup("left_arm");
  const Eigen::VectorXd home = robot.GetGroupValues(g, robot.HomeState());
  v1::JointTrajectory t;
  for (int k = 0; k < 3; ++k) {
    auto* p = t.add_points();
    for (int j = 0; j < 6; ++j) p->add_positions(home[j] + (j == 0 ? delta * k / 2.0 : 0.0));
  }
  return t;
}

TEST_F(ServerTest, EvaluatePathMetrics) {
  v1::EvaluatePathRequest r;
  r.set_group("left_arm");
  *r.mutable_path() = HomeArmPath(*Madar(), 0.2);
  r.set_model("assembly");
  v1::EvaluatePathResponse out;
  ASSERT_TRUE(evaluation_->EvaluatePath(Ctx().get(), r, &out).ok());
  EXPECT_TRUE(out.valid()) << out.status().reason();
  EXPECT_EQ(out.status().code(), v1::Status::SUCCESS);
  EXPECT_NEAR(out.length(), 0.2, 1e-9);
  EXPECT_GT(out.states_checked(), 2);
  EXPECT_GE(out.clearance(), 0.0);  // the table scene has objects
  EXPECT_GE(out.human_likeness(), 0.0);
  EXPECT_LE(out.human_likeness(), 1.0);
  EXPECT_GE(out.upstream(), 0.0);
  EXPECT_GE(out.fraction_in_box(), 0.0);
  EXPECT_LE(out.fraction_in_box(), 1.0);
  EXPECT_EQ(out.model(), "assembly");

  // Out of the joint limits: an invalid path, reported.
  r.mutable_path()->mutable_points(1)->set_positions(1, 7.0);
  ASSERT_TRUE(evaluation_->EvaluatePath(Ctx().get(), r, &out).ok());
  EXPECT_FALSE(out.valid());
  EXPECT_EQ(out.violation().kind(), v1::PathViolation::JOINT_LIMIT);
  EXPECT_EQ(out.violation().point(), 1);

  // Into an obstacle put where the forearm is: a collision, with the pair named.
  v1::ComputeFkRequest fk;
  fk.add_links("left_forearm_link");
  v1::ComputeFkResponse fo;
  ASSERT_TRUE(robot_->ComputeFk(Ctx().get(), fk, &fo).ok());
  v1::ApplySceneDiffRequest d;
  auto* o = d.add_changes()->mutable_add()->mutable_object();
  o->set_name("blocker");
  *o->mutable_pose()->mutable_position() = fo.poses(0).pose().position();
  o->add_shapes()->mutable_geometry()->mutable_sphere()->set_radius(0.1);
  v1::ApplySceneDiffResponse dr;
  ASSERT_TRUE(scene_->ApplySceneDiff(Ctx().get(), d, &dr).ok());
  *r.mutable_path() = HomeArmPath(*Madar(), 0.2);
  r.set_scene_version(dr.version());
  ASSERT_TRUE(evaluation_->EvaluatePath(Ctx().get(), r, &out).ok());
  EXPECT_FALSE(out.valid());
  EXPECT_EQ(out.violation().kind(), v1::PathViolation::COLLISION);
  EXPECT_GT(out.violation().contacts_size(), 0);
  EXPECT_EQ(out.scene_version(), dr.version());
  // The same path against the version before the obstacle: valid.
  r.set_scene_version(dr.version() - 1);
  ASSERT_TRUE(evaluation_->EvaluatePath(Ctx().get(), r, &out).ok());
  EXPECT_TRUE(out.valid()) << out.status().reason();
  // The shared server's scene is left as it was for the tests that follow.
  v1::ApplySceneDiffRequest rm;
  rm.add_changes()->mutable_remove()->set_name("blocker");
  ASSERT_TRUE(scene_->ApplySceneDiff(Ctx().get(), rm, &dr).ok());
}

// ---------------------------------------------------------------- not yet served

// ---------------------------------------------------------------- Planning

double HomeValue(const std::string& joint) { return Madar()->HomeState()[Madar()->FindVariable(joint)]; }

// The demonstration plan: group arms from `home` to the named state `ready`.
v1::PlanRequest DemoPlan(const std::string& id) {
  v1::PlanRequest r;
  r.mutable_header()->set_request_id(id);
  r.set_group("arms");
  r.mutable_goal()->set_named_state("ready");
  r.set_planner("rrtconnect");
  r.set_model("none");
  r.set_allowed_time_s(10);
  r.set_num_instances(2);
  return r;
}

// A trivial plan: the left arm from `home` to `home` with the elbow moved by 0.05 rad.
v1::PlanRequest TrivialPlan(const std::string& id) {
  v1::PlanRequest r;
  r.mutable_header()->set_request_id(id);
  r.set_group("left_arm");
  auto* js = r.mutable_goal()->mutable_joint_state();
  js->add_names("left_elbow_joint");
  js->add_positions(HomeValue("left_elbow_joint") + 0.05);
  r.set_planner("rrtconnect");
  r.set_model("none");
  r.set_num_instances(1);
  r.set_seed(7);
  return r;
}

// A plan that runs until its allowed time ends (or it is cancelled): RRT*, an anytime planner,
// from home to ready.
v1::PlanRequest SlowPlan(const std::string& id, double allowed_time) {
  v1::PlanRequest r = DemoPlan(id);
  r.set_planner("rrtstar");
  r.set_allowed_time_s(allowed_time);
  return r;
}

// An arms model around the straight line from home to ready.
std::string MakeArmsModelFile(const std::string& task) {
  const robot::RobotModel& robot = *Madar();
  const robot::Group& g = robot.FindGroup("arms");
  const Eigen::VectorXd a = robot.GetGroupValues(g, robot.HomeState());
  Eigen::VectorXd ready_state = robot.HomeState();
  const robot::NamedState& ready = robot.FindNamedState("ready");
  robot.SetGroupValues(robot.FindGroup(ready.group), ready.values, ready_state);
  const Eigen::VectorXd b = robot.GetGroupValues(g, ready_state);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(-0.1, 1.1);
  const int count = 800;
  Eigen::MatrixXd q(count, a.size());
  for (int i = 0; i < count; ++i) {
    const double t = u(rng);
    q.row(i) = (a + t * (b - a)).transpose();
    for (Eigen::Index j = 0; j < a.size(); ++j) q(i, j) += 0.3 * n(rng);
  }
  synergy::SynergyModel m;
  m.task = task;
  m.provenance.robot_name = robot.name();
  m.provenance.group_name = "arms";
  for (int var : g.variables) m.provenance.joint_names.push_back(robot.variables()[static_cast<std::size_t>(var)].name);
  m.provenance.robot_description_sha256 = robot.description_hash();
  m.provenance.recordings = {{"generated-" + task + ".csv", Sha256Hex(task)}};
  m.provenance.finite_difference_order = 0;
  const std::vector<synergy::CoordinateKind> kinds(static_cast<std::size_t>(a.size()), synergy::CoordinateKind::kAngular);
  synergy::SynergyBoxParams box;
  box.beta = 0.0;  // k = n: B_k spans every coordinate, the box holds the whole home-ready stretch
  m.provenance.beta = 0.0;
  m.zero_order = synergy::ZeroOrderSynergies{synergy::ComputeBasis(q, kinds), box};
  return synergy::SerializeModel(m);
}

TEST_F(ServerTest, PlanArmsHomeToReady) {
  const v1::PlanRequest r = DemoPlan("plan-demo-1");
  v1::PlanResponse out;
  const grpc::Status s = planning_->Plan(Ctx().get(), r, &out);
  ASSERT_TRUE(s.ok()) << s.error_message();
  const v1::PlanResult& res = out.result();
  EXPECT_EQ(out.header().request_id(), "plan-demo-1");
  ASSERT_EQ(res.status().code(), v1::Status::SUCCESS) << res.status().reason();
  EXPECT_EQ(res.trajectory().joint_names_size(), 12);
  ASSERT_GE(res.trajectory().points_size(), 2);
  const robot::Group& arms = Madar()->FindGroup("arms");
  const Eigen::VectorXd home = Madar()->GetGroupValues(arms, Madar()->HomeState());
  for (int j = 0; j < 12; ++j) EXPECT_NEAR(res.trajectory().points(0).positions(j), home[j], 1e-9);
  const auto& ready = Madar()->FindNamedState("ready");
  Eigen::VectorXd ready_state = Madar()->HomeState();
  Madar()->SetGroupValues(Madar()->FindGroup(ready.group), ready.values, ready_state);
  const Eigen::VectorXd goal = Madar()->GetGroupValues(arms, ready_state);
  const auto& last = res.trajectory().points(res.trajectory().points_size() - 1);
  for (int j = 0; j < 12; ++j) EXPECT_NEAR(last.positions(j), goal[j], 1e-9);
  EXPECT_GE(res.scene_version(), 1u);
  EXPECT_NE(res.seed(), 0u);
  EXPECT_GE(res.winning_instance(), 0);
  EXPECT_EQ(res.model(), "none");
  EXPECT_EQ(res.planner(), "rrtconnect");
  EXPECT_GT(res.metrics().path_length(), 0.0);
  EXPECT_GT(res.metrics().planning_time_s(), 0.0);
  EXPECT_LE(res.metrics().solve_time_s(), res.metrics().planning_time_s());
  EXPECT_GT(res.metrics().collision_checks(), 0);
  // The winner's share of valid motion checks: a real rate, not the -1 of "not counted".
  EXPECT_GT(res.metrics().valid_motion_rate(), 0.0);
  EXPECT_LE(res.metrics().valid_motion_rate(), 1.0);

  // Model and planner "auto": the best arms model by task likeness (shipped defaults may have
  // one) with the synergy planner, or RRTConnect without synergies when there is none.
  v1::PlanRequest a = r;
  a.set_model("auto");
  a.set_planner("auto");
  ASSERT_TRUE(planning_->Plan(Ctx().get(), a, &out).ok());
  EXPECT_NE(out.result().status().code(), v1::Status::CODE_UNSPECIFIED);
  if (out.result().model_choices_size() == 0) {
    EXPECT_EQ(out.result().model(), "none");
    EXPECT_EQ(out.result().planner(), "rrtconnect");
  } else {
    EXPECT_EQ(out.result().model(), out.result().model_choices(0).model());
    EXPECT_EQ(out.result().planner(), "zos_rrtconnect");
  }
}

TEST_F(ServerTest, PlanWithSynergyModelAndAuto) {
  v1::PutModelRequest put;
  put.set_name("arms_demo");
  put.set_file(MakeArmsModelFile("arms_demo"));
  put.set_persist(false);
  v1::PutModelResponse po;
  ASSERT_TRUE(synergies_->PutModel(Ctx().get(), put, &po).ok());

  v1::PlanRequest r = DemoPlan("plan-zos");
  r.set_planner("zos_rrtconnect");
  r.set_model("arms_demo");
  v1::PlanResponse out;
  ASSERT_TRUE(planning_->Plan(Ctx().get(), r, &out).ok());
  EXPECT_EQ(out.result().status().code(), v1::Status::SUCCESS) << out.result().status().reason();
  EXPECT_EQ(out.result().model(), "arms_demo");
  EXPECT_EQ(out.result().model_sha256(), po.summary().sha256());
  EXPECT_EQ(out.result().model_revision(), po.summary().revision());
  EXPECT_GE(out.result().metrics().fraction_in_box(), 0.0);

  // "auto": the arms models ranked by task likeness (best first), the best one used.
  r.set_model("auto");
  r.set_planner("auto");
  ASSERT_TRUE(planning_->Plan(Ctx().get(), r, &out).ok());
  EXPECT_EQ(out.result().planner(), "zos_rrtconnect");
  ASSERT_GE(out.result().model_choices_size(), 1);
  EXPECT_EQ(out.result().model(), out.result().model_choices(0).model());
  bool listed = false;
  for (int i = 0; i < out.result().model_choices_size(); ++i) {
    listed = listed || out.result().model_choices(i).model() == "arms_demo";
    if (i > 0) {
      EXPECT_LE(out.result().model_choices(i).likeness(), out.result().model_choices(i - 1).likeness());
    }
  }
  EXPECT_TRUE(listed);

  v1::DeleteModelRequest del;
  del.set_name("arms_demo");
  v1::DeleteModelResponse dout;
  ASSERT_TRUE(synergies_->DeleteModel(Ctx().get(), del, &dout).ok());
}

TEST_F(ServerTest, PlanDeterministicIsReproducible) {
  v1::PlanRequest r = DemoPlan("plan-det");
  r.set_deterministic(true);
  r.set_seed(42);
  v1::PlanResponse a, b;
  ASSERT_TRUE(planning_->Plan(Ctx().get(), r, &a).ok());
  ASSERT_TRUE(planning_->Plan(Ctx().get(), r, &b).ok());
  ASSERT_EQ(a.result().status().code(), v1::Status::SUCCESS) << a.result().status().reason();
  EXPECT_EQ(a.result().seed(), 42u);
  EXPECT_EQ(a.result().trajectory().SerializeAsString(), b.result().trajectory().SerializeAsString());
  EXPECT_EQ(a.result().winning_instance(), b.result().winning_instance());
}

// A free straight motion is answered without racing (PlanRequest.try_direct_motion, default on);
// turned off, the planners race for the same goal.
TEST_F(ServerTest, PlanFreeStraightMotionIsDirect) {
  v1::PlanRequest r = TrivialPlan("plan-direct");
  v1::PlanResponse out;
  ASSERT_TRUE(planning_->Plan(Ctx().get(), r, &out).ok());
  ASSERT_EQ(out.result().status().code(), v1::Status::SUCCESS) << out.result().status().reason();
  EXPECT_TRUE(out.result().direct_motion());
  EXPECT_EQ(out.result().winning_instance(), -1);
  EXPECT_EQ(out.result().metrics().iterations(), 0);
  EXPECT_EQ(out.result().trajectory().points_size(), 2);
  EXPECT_NEAR(out.result().metrics().path_length(), 0.05, 1e-9);
  EXPECT_GE(out.result().timed_trajectory().points_size(), 2);

  r.set_try_direct_motion(false);
  ASSERT_TRUE(planning_->Plan(Ctx().get(), r, &out).ok());
  ASSERT_EQ(out.result().status().code(), v1::Status::SUCCESS) << out.result().status().reason();
  EXPECT_FALSE(out.result().direct_motion());
  EXPECT_GE(out.result().winning_instance(), 0);
}

TEST_F(ServerTest, PlanPoseGoalAndProgressStream) {
  v1::ComputeFkRequest fk;
  fk.add_links("left_flange");
  *fk.mutable_state() = Named("left_elbow_joint", HomeValue("left_elbow_joint") + 0.4);
  v1::ComputeFkResponse fo;
  ASSERT_TRUE(robot_->ComputeFk(Ctx().get(), fk, &fo).ok());
  v1::PlanRequest r;
  r.set_group("left_arm");
  auto* g = r.mutable_goal()->mutable_pose()->add_goals();
  g->set_link("left_flange");
  *g->mutable_pose() = fo.poses(0).pose();
  r.set_planner("rrtconnect");
  r.set_model("none");
  r.set_num_instances(2);
  v1::PlanResponse out;
  ASSERT_TRUE(planning_->Plan(Ctx().get(), r, &out).ok());
  EXPECT_EQ(out.result().status().code(), v1::Status::SUCCESS) << out.result().status().reason();

  // The same as a stream: progress events, then exactly one result, last.
  auto ctx = Ctx();
  std::unique_ptr<grpc::ClientReader<v1::PlanEvent>> reader = planning_->PlanWithProgress(ctx.get(), DemoPlan("stream-1"));
  v1::PlanEvent e;
  int progress = 0, results = 0;
  bool result_last = false;
  while (reader->Read(&e)) {
    EXPECT_EQ(e.header().request_id(), "stream-1");
    if (e.has_progress()) {
      ++progress;
      result_last = false;
    }
    if (e.has_result()) {
      ++results;
      result_last = true;
      EXPECT_EQ(e.result().status().code(), v1::Status::SUCCESS) << e.result().status().reason();
    }
  }
  ASSERT_TRUE(reader->Finish().ok());
  EXPECT_GE(progress, 1);
  EXPECT_EQ(results, 1);
  EXPECT_TRUE(result_last);
}

TEST_F(ServerTest, PlanTaskGoalAssembly) {
  v1::PlanRequest r;
  r.set_group("arms");
  r.mutable_goal()->mutable_task()->set_task("assembly");
  r.set_planner("rrtconnect");
  r.set_model("none");
  r.set_allowed_time_s(5);
  r.set_num_instances(2);
  r.set_seed(3);
  v1::PlanResponse out;
  const grpc::Status s = planning_->Plan(Ctx(30).get(), r, &out);
  ASSERT_TRUE(s.ok()) << s.error_message();
  const auto code = out.result().status().code();
  EXPECT_TRUE(code == v1::Status::SUCCESS || code == v1::Status::NO_SOLUTION_IN_TIME || code == v1::Status::UNREACHABLE)
      << out.result().status().reason();
  // The hands carry the can and the holder (attached at their grasps, their scene copies left out),
  // but the branch nearest to the start of some sampled grasps brings arm links into the table:
  // UNREACHABLE with the reason is an answer too.
  ASSERT_EQ(out.result().carried_objects_size(), 2);
  EXPECT_EQ(out.result().carried_objects(0).object(), "assembly_can");
  EXPECT_EQ(out.result().carried_objects(0).hand(), "left");
  EXPECT_EQ(out.result().carried_objects(1).object(), "assembly_holder");
  EXPECT_EQ(out.result().carried_objects(1).attached().link(), "right_flange");
  if (code == v1::Status::SUCCESS) {
    EXPECT_GE(out.result().trajectory().points_size(), 2);
  }
  if (code == v1::Status::UNREACHABLE) {
    EXPECT_FALSE(out.result().status().reason().empty());
  }
  // With the table allowed for this plan as well, the start and goal sets hold valid queries.
  auto* table = r.add_allowed_collisions();
  table->set_a("table");
  table->set_b("*");
  ASSERT_TRUE(planning_->Plan(Ctx(30).get(), r, &out).ok());
  EXPECT_NE(out.result().status().code(), v1::Status::UNREACHABLE) << out.result().status().reason();
  EXPECT_GE(out.result().metrics().num_valid_queries(), 1);
  if (out.result().status().code() == v1::Status::SUCCESS) {
    EXPECT_GE(out.result().timed_trajectory().points_size(), 2);
  }
  r.clear_allowed_collisions();

  // With the Assembly model named, each draw takes the collision-free IK branch nearest to the
  // model's B_k mean (the human-like branch of its demonstrations): the queries project onto B_k
  // and ZOS-RRTConnect solves, where the branch nearest to the start gave no valid projection.
  // (The shipped Assembly model, under another name: this server's own "assembly" is a test model.)
  {
    std::ifstream in(std::string(SYNERGOS_TEST_ROBOTS_DIR) + "/madar/models/assembly.synm", std::ios::binary);
    v1::PutModelRequest put;
    put.set_name("srv_shipped_assembly");
    put.set_file(std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()));
    v1::PutModelResponse po;
    const grpc::Status s = synergies_->PutModel(Ctx().get(), put, &po);
    ASSERT_TRUE(s.ok()) << s.error_message();
  }
  r.set_model("srv_shipped_assembly");
  r.set_planner("zos_rrtconnect");
  r.set_num_instances(4);
  const grpc::Status own = planning_->Plan(Ctx(30).get(), r, &out);
  ASSERT_TRUE(own.ok()) << own.error_message();
  EXPECT_EQ(out.result().status().code(), v1::Status::SUCCESS) << out.result().status().reason();
  EXPECT_GE(out.result().metrics().num_valid_queries(), 1);
  EXPECT_GE(out.result().timed_trajectory().points_size(), 2);
  {
    v1::DeleteModelRequest del;
    del.set_name("srv_shipped_assembly");
    v1::DeleteModelResponse dout;
    ASSERT_TRUE(synergies_->DeleteModel(Ctx().get(), del, &dout).ok());
  }
  r.set_model("none");
  r.set_planner("rrtconnect");

  r.mutable_goal()->mutable_task()->set_task("no_such_task");
  ExpectError(planning_->Plan(Ctx().get(), r, &out), grpc::StatusCode::NOT_FOUND, "goal.task.task");
}

// ---------------------------------------------------------------- task plans carry their objects

v1::SceneChange RemoveChange(const std::string& name) {
  v1::SceneChange c;
  c.mutable_remove()->set_name(name);
  return c;
}
v1::SceneChange AddChange(const v1::CollisionObject& object) {
  v1::SceneChange c;
  *c.mutable_add()->mutable_object() = object;
  return c;
}
// Attaches a carried object as the plan did: its geometry at its pose on its link.
v1::SceneChange AttachChange(const v1::AttachedObject& a) {
  v1::SceneChange c;
  *c.mutable_attach()->mutable_object() = a.object();
  c.mutable_attach()->set_link(a.link());
  *c.mutable_attach()->mutable_touch_links() = a.touch_links();
  return c;
}

Eigen::Isometry3d FromProto(const v1::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position().x(), p.position().y(), p.position().z());
  t.linear() =
      Eigen::Quaterniond(p.orientation().w(), p.orientation().x(), p.orientation().y(), p.orientation().z())
          .normalized()
          .toRotationMatrix();
  return t;
}

const v1::CarriedObject* Carried(const v1::PlanResult& r, const std::string& object) {
  for (const v1::CarriedObject& c : r.carried_objects()) {
    if (c.object() == object) return &c;
  }
  return nullptr;
}

// Pouring planned through the server with its own shipped model: the bottle and the glass are
// carried (attached at their grasps, the scene copies left out for the plan only), the path is
// collision-free in that world (re-checked by Evaluation with the objects attached through the
// Scene API), an obstacle the empty hand passes but the carried bottle hits is seen, and the plan
// with it avoids it or says why not.
TEST_F(ServerTest, PlanTaskGoalCarriesItsObjects) {
  auto apply = [&](const std::vector<v1::SceneChange>& changes) {
    v1::ApplySceneDiffRequest d;
    for (const v1::SceneChange& c : changes) *d.add_changes() = c;
    v1::ApplySceneDiffResponse dr;
    const grpc::Status s = scene_->ApplySceneDiff(Ctx().get(), d, &dr);
    EXPECT_TRUE(s.ok()) << s.error_message();
    return dr.version();
  };
  auto current = [&] {
    v1::GetSceneRequest g;
    v1::GetSceneResponse s;
    EXPECT_TRUE(scene_->GetScene(Ctx().get(), g, &s).ok());
    return s;
  };
  auto evaluate = [&](const v1::JointTrajectory& path, std::uint64_t version) {
    v1::EvaluatePathRequest e;
    e.set_group("arms");
    *e.mutable_path() = path;
    e.mutable_path()->clear_joint_names();
    for (auto& pt : *e.mutable_path()->mutable_points()) {
      pt.clear_velocities();
      pt.clear_time_from_start_s();
    }
    e.set_scene_version(version);
    e.set_compute_clearance(false);
    v1::EvaluatePathResponse out;
    const grpc::Status s = evaluation_->EvaluatePath(Ctx().get(), e, &out);
    EXPECT_TRUE(s.ok()) << s.error_message();
    return out;
  };

  // The table scene holds every table task's objects at nominal places, the Assembly ones inside the
  // Pouring areas: the Pouring scene keeps the table, the bottle and the glass.
  const v1::GetSceneResponse before = current();
  std::vector<v1::CollisionObject> others;
  std::vector<v1::SceneChange> remove_others;
  v1::CollisionObject bottle_copy, glass_copy;
  for (const v1::CollisionObject& o : before.objects()) {
    if (o.name() == "bottle") bottle_copy = o;
    if (o.name() == "glass") glass_copy = o;
    // (An octree left by the point-cloud test stays: octrees cannot be re-added by a diff.)
    const bool octree = o.shapes_size() == 1 && o.shapes(0).geometry().has_octree();
    if (o.name() == "table" || o.name() == "bottle" || o.name() == "glass" || octree) continue;
    others.push_back(o);
    remove_others.push_back(RemoveChange(o.name()));
  }
  ASSERT_FALSE(bottle_copy.name().empty());
  const std::uint64_t pouring_scene = apply(remove_others);

  // The shipped Pouring model is among the server's models (the shipped defaults are loaded).
  v1::PlanRequest r;
  r.set_group("arms");
  r.mutable_goal()->mutable_task()->set_task("pouring");
  r.set_planner("zos_rrtconnect");
  r.set_model("pouring");
  r.set_allowed_time_s(10);
  r.set_num_instances(4);
  r.set_seed(5);
  v1::PlanResponse out;
  grpc::Status s = planning_->Plan(Ctx(40).get(), r, &out);
  ASSERT_TRUE(s.ok()) << s.error_message();
  const v1::PlanResult& res = out.result();
  ASSERT_EQ(res.status().code(), v1::Status::SUCCESS) << res.status().reason();
  EXPECT_GE(res.metrics().num_valid_queries(), 1);
  EXPECT_GE(res.timed_trajectory().points_size(), 2);
  {
    std::ifstream in(std::string(SYNERGOS_TEST_ROBOTS_DIR) + "/madar/models/pouring.synm", std::ios::binary);
    EXPECT_EQ(res.model_sha256(),
              Sha256Hex(std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>())));
  }
  ASSERT_EQ(res.carried_objects_size(), 2);
  const v1::CarriedObject* bottle = Carried(res, "bottle");
  const v1::CarriedObject* glass = Carried(res, "glass");
  ASSERT_TRUE(bottle && glass);
  EXPECT_EQ(bottle->hand(), "left");
  EXPECT_EQ(bottle->grasp(), "bottle_side_wrap");
  EXPECT_EQ(bottle->scene_object(), "bottle");
  EXPECT_EQ(bottle->geometry_source(), "scene");
  EXPECT_EQ(bottle->attached().link(), "left_flange");
  EXPECT_EQ(bottle->attached().object().shapes_size(), 2);  // the scene bottle's body and neck
  EXPECT_EQ(glass->hand(), "right");
  EXPECT_EQ(glass->attached().link(), "right_flange");
  // The plan changed nothing: same version, the bottle and the glass still on the table.
  EXPECT_EQ(res.scene_version(), pouring_scene);
  const v1::GetSceneResponse after = current();
  EXPECT_EQ(after.version(), pouring_scene);
  EXPECT_EQ(after.attached_size(), 0);
  EXPECT_EQ(after.objects_size(), before.objects_size() - static_cast<int>(others.size()));
  EXPECT_TRUE(std::any_of(after.objects().begin(), after.objects().end(),
                          [](const v1::CollisionObject& o) { return o.name() == "bottle"; }));

  // Against the scene alone the carried objects are not seen; with them attached as the plan had
  // them (Scene API, a new version), the path and the timed trajectory are collision-free.
  const std::uint64_t carried_scene =
      apply({RemoveChange("bottle"), RemoveChange("glass"), AttachChange(bottle->attached()),
             AttachChange(glass->attached())});
  v1::EvaluatePathResponse e = evaluate(res.trajectory(), carried_scene);
  EXPECT_TRUE(e.valid()) << e.status().reason();
  e = evaluate(res.timed_trajectory(), carried_scene);
  EXPECT_TRUE(e.valid()) << e.status().reason();

  // An obstacle just beyond the bottle's opening (0.125 m along its axis) halfway along the
  // trajectory, overlapping the opening by 4 mm: the carried bottle hits it, the hand alone
  // (nothing attached) passes it.
  constexpr double kObstacleRadius = 0.01;
  const v1::TrajectoryPoint& mid = res.timed_trajectory().points(res.timed_trajectory().points_size() / 2);
  v1::ComputeFkRequest fk;
  for (int j = 0; j < res.timed_trajectory().joint_names_size(); ++j) {
    fk.mutable_state()->add_names(res.timed_trajectory().joint_names(j));
    fk.mutable_state()->add_positions(mid.positions(j));
  }
  fk.add_links("left_flange");
  v1::ComputeFkResponse fo;
  ASSERT_TRUE(robot_->ComputeFk(Ctx().get(), fk, &fo).ok());
  const Eigen::Vector3d neck = FromProto(fo.poses(0).pose()) * FromProto(bottle->attached().object().pose()) *
                               Eigen::Vector3d(0, 0, 0.125 + kObstacleRadius - 0.004);
  v1::CollisionObject obstacle;
  obstacle.set_name("neck_obstacle");
  obstacle.mutable_pose()->mutable_position()->set_x(neck.x());
  obstacle.mutable_pose()->mutable_position()->set_y(neck.y());
  obstacle.mutable_pose()->mutable_position()->set_z(neck.z());
  obstacle.add_shapes()->mutable_geometry()->mutable_sphere()->set_radius(kObstacleRadius);
  const std::uint64_t blocked = apply({AddChange(obstacle)});
  e = evaluate(res.timed_trajectory(), blocked);
  ASSERT_FALSE(e.valid());
  EXPECT_EQ(e.violation().kind(), v1::PathViolation::COLLISION);
  bool bottle_hits = false;
  for (const v1::AllowedCollision& c : e.violation().contacts()) {
    bottle_hits |=
        (c.a() == "bottle" && c.b() == "neck_obstacle") || (c.a() == "neck_obstacle" && c.b() == "bottle");
  }
  EXPECT_TRUE(bottle_hits) << e.violation().reason();
  // Nothing attached and neither object in the scene: the robot alone passes the obstacle.
  const std::uint64_t empty_hands = apply({RemoveChange("bottle"), RemoveChange("glass")});
  e = evaluate(res.timed_trajectory(), empty_hands);
  EXPECT_TRUE(e.valid()) << e.status().reason() << " " << e.violation().ShortDebugString();

  // Planned again there (the scene no longer holds the bottle and the glass: their geometry comes
  // from the task's scene file): the path avoids the obstacle with the bottle carried, or the
  // answer says why there is none.
  s = planning_->Plan(Ctx(40).get(), r, &out);
  ASSERT_TRUE(s.ok()) << s.error_message();
  ASSERT_EQ(out.result().carried_objects_size(), 2);
  EXPECT_EQ(Carried(out.result(), "bottle")->geometry_source(), "task_scene");
  EXPECT_TRUE(Carried(out.result(), "bottle")->scene_object().empty());
  if (out.result().status().code() == v1::Status::SUCCESS) {
    const std::uint64_t recheck = apply({AttachChange(Carried(out.result(), "bottle")->attached()),
                                         AttachChange(Carried(out.result(), "glass")->attached())});
    e = evaluate(out.result().timed_trajectory(), recheck);
    EXPECT_TRUE(e.valid()) << e.status().reason();
    apply({RemoveChange("bottle"), RemoveChange("glass")});
  } else {
    EXPECT_FALSE(out.result().status().reason().empty());
  }

  // Bindings: a task object named after another scene object, and the bad ones.
  r.set_allowed_time_s(0.5);
  r.set_model("none");
  r.set_planner("rrtconnect");
  (*r.mutable_goal()->mutable_task()->mutable_scene_objects())["nope"] = "table";
  ExpectError(planning_->Plan(Ctx().get(), r, &out), grpc::StatusCode::NOT_FOUND,
              "goal.task.scene_objects[nope]");
  r.mutable_goal()->mutable_task()->clear_scene_objects();
  (*r.mutable_goal()->mutable_task()->mutable_scene_objects())["bottle"] =
      "bottle";  // no longer in the scene
  ExpectError(planning_->Plan(Ctx().get(), r, &out), grpc::StatusCode::NOT_FOUND,
              "goal.task.scene_objects[bottle]");

  // The shared server's scene as it was: the obstacle out, the objects back.
  std::vector<v1::SceneChange> restore = {RemoveChange("neck_obstacle"), AddChange(bottle_copy),
                                          AddChange(glass_copy)};
  for (const v1::CollisionObject& o : others) restore.push_back(AddChange(o));
  apply(restore);
  const v1::GetSceneResponse restored = current();
  EXPECT_EQ(restored.objects_size(), before.objects_size());
  EXPECT_EQ(restored.attached_size(), before.attached_size());
  ExpectAlive();
}

TEST_F(ServerTest, PlanBadInput) {
  using Case = test::PlanCase;
  const std::vector<Case> cases = {
      {"NaN start", [](v1::PlanRequest& r) { *r.mutable_start_state() = Named("left_elbow_joint", kNaN); },
       grpc::StatusCode::INVALID_ARGUMENT, "start_state.positions[0]"},
      {"wrong size",
       [](v1::PlanRequest& r) {
         for (int i = 0; i < 5; ++i) r.mutable_start_state()->add_positions(0);
       },
       grpc::StatusCode::INVALID_ARGUMENT, "start_state"},
      {"unknown joint", [](v1::PlanRequest& r) { *r.mutable_start_state() = Named("left_elbw_joint", 0.0); },
       grpc::StatusCode::NOT_FOUND, "start_state.names[0]"},
      {"out-of-limit start",
       [](v1::PlanRequest& r) { *r.mutable_start_state() = Named("left_elbow_joint", 9.0); },
       grpc::StatusCode::INVALID_ARGUMENT, "left_elbow_joint"},
      {"unknown group", [](v1::PlanRequest& r) { r.set_group("armz"); }, grpc::StatusCode::NOT_FOUND,
       "group"},
      {"no group", [](v1::PlanRequest& r) { r.clear_group(); }, grpc::StatusCode::INVALID_ARGUMENT, "group"},
      {"unknown model", [](v1::PlanRequest& r) { r.set_model("no_such_model"); }, grpc::StatusCode::NOT_FOUND,
       "model"},
      {"unknown planner", [](v1::PlanRequest& r) { r.set_planner("warp_drive"); },
       grpc::StatusCode::NOT_FOUND, "planner"},
      {"unknown named goal", [](v1::PlanRequest& r) { r.mutable_goal()->set_named_state("nowhere"); },
       grpc::StatusCode::NOT_FOUND, "goal.named_state"},
      {"no goal", [](v1::PlanRequest& r) { r.clear_goal(); }, grpc::StatusCode::INVALID_ARGUMENT, "goal"},
      {"empty goal set", [](v1::PlanRequest& r) { r.mutable_goal()->mutable_queries(); },
       grpc::StatusCode::INVALID_ARGUMENT, "goal.queries.goal_set"},
      {"empty pose goals", [](v1::PlanRequest& r) { r.mutable_goal()->mutable_pose(); },
       grpc::StatusCode::INVALID_ARGUMENT, "goal.pose.goals"},
      {"NaN goal",
       [](v1::PlanRequest& r) {
         *r.mutable_goal()->mutable_joint_state() = Named("right_elbow_joint", kNaN);
       },
       grpc::StatusCode::INVALID_ARGUMENT, "goal.joint_state"},
      {"zero quaternion",
       [](v1::PlanRequest& r) {
         auto* g = r.mutable_goal()->mutable_pose()->add_goals();
         g->set_link("left_flange");
         g->mutable_pose()->mutable_orientation();
       },
       grpc::StatusCode::INVALID_ARGUMENT, "goal.pose.goals[0].pose"},
      {"negative instances", [](v1::PlanRequest& r) { r.set_num_instances(-1); },
       grpc::StatusCode::INVALID_ARGUMENT, "num_instances"},
      {"NaN time", [](v1::PlanRequest& r) { r.set_allowed_time_s(kNaN); }, grpc::StatusCode::INVALID_ARGUMENT,
       "allowed_time_s"},
      {"unknown planner parameter", [](v1::PlanRequest& r) { (*r.mutable_planner_params())["warp"] = "1"; },
       grpc::StatusCode::INVALID_ARGUMENT, "planner_params[warp]"},
      {"planner parameter not a number",
       [](v1::PlanRequest& r) { (*r.mutable_planner_params())["range"] = "0.1x"; },
       grpc::StatusCode::INVALID_ARGUMENT, "expected a finite number, got '0.1x'"},
      {"synergy planner without model", [](v1::PlanRequest& r) { r.set_planner("zos_rrtconnect"); },
       grpc::StatusCode::FAILED_PRECONDITION, "model"},
      {"first-order planner without model", [](v1::PlanRequest& r) { r.set_planner("fos_bkpiece"); },
       grpc::StatusCode::FAILED_PRECONDITION, "synergy tree"},
      {"unknown allowed body",
       [](v1::PlanRequest& r) {
         auto* a = r.add_allowed_collisions();
         a->set_a("left_palm_link");
         a->set_b("no_such_body");
       },
       grpc::StatusCode::NOT_FOUND, "allowed_collisions[0]"},
      {"empty allowed body", [](v1::PlanRequest& r) { r.add_allowed_collisions()->set_b("*"); },
       grpc::StatusCode::INVALID_ARGUMENT, "allowed_collisions[0].a"},
      {"padding out of range",
       [](v1::PlanRequest& r) {
         r.mutable_padding()->set_planning_margin(0.01);
         r.mutable_padding()->set_validation_margin(0.02);
       },
       grpc::StatusCode::INVALID_ARGUMENT, "padding.validation_margin"},
      {"NaN padding", [](v1::PlanRequest& r) { r.mutable_padding()->set_planning_margin(kNaN); },
       grpc::StatusCode::INVALID_ARGUMENT, "padding.planning_margin"},
      {"velocity scaling above 1", [](v1::PlanRequest& r) { r.set_velocity_scaling(1.5); },
       grpc::StatusCode::INVALID_ARGUMENT, "velocity_scaling"},
      {"negative trajectory rate", [](v1::PlanRequest& r) { r.set_trajectory_rate_hz(-1); },
       grpc::StatusCode::INVALID_ARGUMENT, "trajectory_rate_hz"},
  };
  for (const Case& c : cases) {
    v1::PlanRequest r = DemoPlan(std::string("bad-") + std::to_string(&c - cases.data()));
    c.edit(r);
    v1::PlanResponse out;
    SCOPED_TRACE(c.what);
    ExpectError(planning_->Plan(Ctx().get(), r, &out), c.code, c.needle);
  }
  // Oversized: a 2 MB request against the 1 MiB limit.
  v1::PlanRequest big = DemoPlan("bad-big");
  (*big.mutable_planner_params())["range"] = std::string(2 << 20, '1');
  v1::PlanResponse out;
  EXPECT_EQ(planning_->Plan(Ctx().get(), big, &out).error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  // A 3 ms deadline (below the 5 ms a plan needs to start): DEADLINE_EXCEEDED; no deadline at all: the server's default, and a plan.
  EXPECT_EQ(planning_->Plan(Ctx(0.003).get(), DemoPlan("bad-tiny"), &out).error_code(),
            grpc::StatusCode::DEADLINE_EXCEEDED);
  grpc::ClientContext no_deadline;
  ASSERT_TRUE(planning_->Plan(&no_deadline, TrivialPlan("no-deadline"), &out).ok());
  EXPECT_EQ(out.result().status().code(), v1::Status::SUCCESS) << out.result().status().reason();
  // Still answering a valid plan.
  const grpc::Status after = planning_->Plan(Ctx().get(), DemoPlan("after-bad"), &out);
  ASSERT_TRUE(after.ok()) << after.error_message();
  EXPECT_EQ(out.result().status().code(), v1::Status::SUCCESS) << out.result().status().reason();
}

TEST_F(ServerTest, PlanStartInCollisionIsFailedPrecondition) {
  // A box around the left flange at `home`.
  v1::ComputeFkRequest fk;
  fk.add_links("left_flange");
  v1::ComputeFkResponse fo;
  ASSERT_TRUE(robot_->ComputeFk(Ctx().get(), fk, &fo).ok());
  v1::ApplySceneDiffRequest d;
  auto* obj = d.add_changes()->mutable_add()->mutable_object();
  obj->set_name("blocker");
  *obj->mutable_pose()->mutable_position() = fo.poses(0).pose().position();
  obj->mutable_pose()->mutable_orientation()->set_w(1);
  obj->add_shapes()->mutable_geometry()->mutable_sphere()->set_radius(0.08);
  v1::ApplySceneDiffResponse dr;
  ASSERT_TRUE(scene_->ApplySceneDiff(Ctx().get(), d, &dr).ok());
  v1::PlanResponse out;
  ExpectError(planning_->Plan(Ctx().get(), DemoPlan("in-collision"), &out), grpc::StatusCode::FAILED_PRECONDITION,
              "start_state in collision");
  v1::ApplySceneDiffRequest rm;
  rm.add_changes()->mutable_remove()->set_name("blocker");
  ASSERT_TRUE(scene_->ApplySceneDiff(Ctx().get(), rm, &dr).ok());
  ASSERT_TRUE(planning_->Plan(Ctx().get(), DemoPlan("after-collision"), &out).ok());
  EXPECT_EQ(out.result().status().code(), v1::Status::SUCCESS);
}

// The first-order planners follow the synergy tree of the request's model (the `assembly` model
// of the models folder has one; its B_k selects the queries, so the goal stays near home); a model
// without a tree is refused naming it.
TEST_F(ServerTest, PlanFirstOrderPlannersGetTheModelsSynergyTree) {
  for (const char* planner : {"fos_bkpiece", "fos_kpiece", "vf_rrt"}) {
    v1::PlanRequest r = TrivialPlan(std::string("first-order-") + planner);
    r.set_planner(planner);
    r.set_model("assembly");
    r.set_num_instances(2);
    r.set_allowed_time_s(10);
    v1::PlanResponse out;
    const grpc::Status s = planning_->Plan(Ctx(30).get(), r, &out);
    ASSERT_TRUE(s.ok()) << planner << ": " << s.error_message();
    EXPECT_EQ(out.result().status().code(), v1::Status::SUCCESS)
        << planner << ": " << out.result().status().reason();
    EXPECT_EQ(out.result().planner(), planner);
    EXPECT_EQ(out.result().model(), "assembly");
    EXPECT_GE(out.result().trajectory().points_size(), 2);
  }
  // A left-arm model with zero-order synergies only.
  synergy::SynergyModel m = synergy::ParseModel(MakeModelFile("no_tree", 0.0), "no_tree");
  m.synergy_tree.reset();
  v1::PutModelRequest put;
  put.set_name("no_tree");
  put.set_file(synergy::SerializeModel(m));
  put.set_persist(false);
  v1::PutModelResponse po;
  ASSERT_TRUE(synergies_->PutModel(Ctx().get(), put, &po).ok());
  v1::PlanRequest r = TrivialPlan("first-order-no-tree");
  r.set_planner("fos_bkpiece");
  r.set_model("no_tree");
  v1::PlanResponse out;
  ExpectError(planning_->Plan(Ctx().get(), r, &out), grpc::StatusCode::FAILED_PRECONDITION, "synergy tree");
  v1::DeleteModelRequest del;
  del.set_name("no_tree");
  v1::DeleteModelResponse dout;
  ASSERT_TRUE(synergies_->DeleteModel(Ctx().get(), del, &dout).ok());
}

// Allowed contacts and padding are the plan's own: the scene (its objects, padding and version) is
// not changed, and the next plan without them sees every contact and the scene's padding again.
TEST_F(ServerTest, PlanAllowedCollisionsAndPaddingArePerPlan) {
  v1::ComputeFkRequest fk;
  fk.add_links("left_flange");
  v1::ComputeFkResponse fo;
  ASSERT_TRUE(robot_->ComputeFk(Ctx().get(), fk, &fo).ok());
  v1::ApplySceneDiffRequest d;
  auto* obj = d.add_changes()->mutable_add()->mutable_object();
  obj->set_name("held");
  *obj->mutable_pose()->mutable_position() = fo.poses(0).pose().position();
  obj->mutable_pose()->mutable_orientation()->set_w(1);
  obj->add_shapes()->mutable_geometry()->mutable_sphere()->set_radius(0.08);
  v1::ApplySceneDiffResponse dr;
  ASSERT_TRUE(scene_->ApplySceneDiff(Ctx().get(), d, &dr).ok());
  v1::PlanResponse out;
  ExpectError(planning_->Plan(Ctx().get(), DemoPlan("held-1"), &out), grpc::StatusCode::FAILED_PRECONDITION,
              "start_state in collision");
  // The object touches the left hand and wrist at the start: allowed for this plan, it plans.
  v1::PlanRequest allowed = DemoPlan("held-2");
  auto* a = allowed.add_allowed_collisions();
  a->set_a("held");
  a->set_b("*");
  ASSERT_TRUE(planning_->Plan(Ctx().get(), allowed, &out).ok());
  ASSERT_EQ(out.result().status().code(), v1::Status::SUCCESS) << out.result().status().reason();
  EXPECT_EQ(out.result().scene_version(), dr.version());
  EXPECT_GE(out.result().timed_trajectory().points_size(), 2);  // the gate took the allowed contact too
  // Nothing of it stayed: the same version, and the next plan without it is refused again.
  v1::GetSceneVersionRequest vr;
  v1::GetSceneVersionResponse vo;
  ASSERT_TRUE(scene_->GetSceneVersion(Ctx().get(), vr, &vo).ok());
  EXPECT_EQ(vo.version(), dr.version());
  ExpectError(planning_->Plan(Ctx().get(), DemoPlan("held-3"), &out), grpc::StatusCode::FAILED_PRECONDITION,
              "start_state in collision");
  v1::ApplySceneDiffRequest rm;
  rm.add_changes()->mutable_remove()->set_name("held");
  ASSERT_TRUE(scene_->ApplySceneDiff(Ctx().get(), rm, &dr).ok());

  // A padding of 0.3 m: the arms at `home` are closer than that to the body, so no start candidate
  // is valid under this plan's padding; the scene's own padding (0.01 m) is unchanged.
  v1::PlanRequest padded = DemoPlan("padded-1");
  padded.mutable_padding()->set_planning_margin(0.3);
  padded.mutable_padding()->set_validation_margin(0.002);
  ASSERT_TRUE(planning_->Plan(Ctx().get(), padded, &out).ok());
  EXPECT_EQ(out.result().status().code(), v1::Status::UNREACHABLE) << out.result().status().reason();
  EXPECT_NE(out.result().status().reason().find("no start candidate"), std::string::npos)
      << out.result().status().reason();
  v1::GetSceneRequest gs;
  v1::GetSceneResponse gso;
  ASSERT_TRUE(scene_->GetScene(Ctx().get(), gs, &gso).ok());
  EXPECT_DOUBLE_EQ(gso.padding().planning_margin(), 0.01);
  EXPECT_EQ(gso.version(), dr.version());
  // A smaller padding than the scene's for this plan: it plans.
  padded.mutable_padding()->set_planning_margin(0.005);
  padded.mutable_padding()->set_validation_margin(0.001);
  ASSERT_TRUE(planning_->Plan(Ctx().get(), padded, &out).ok());
  EXPECT_EQ(out.result().status().code(), v1::Status::SUCCESS) << out.result().status().reason();
  ASSERT_TRUE(planning_->Plan(Ctx().get(), DemoPlan("after-padded"), &out).ok());
  EXPECT_EQ(out.result().status().code(), v1::Status::SUCCESS) << out.result().status().reason();
}

// The timed trajectory: starts at the path's start, ends at rest at its goal, sampled at the rate,
// within the group's velocity limits times the scaling; slower limits stretch it.
TEST_F(ServerTest, PlanReturnsTimedTrajectory) {
  v1::PlanRequest r = DemoPlan("timed-1");
  r.set_deterministic(true);
  r.set_seed(42);
  v1::PlanResponse full, slow, none, coarse;
  ASSERT_TRUE(planning_->Plan(Ctx().get(), r, &full).ok());
  ASSERT_EQ(full.result().status().code(), v1::Status::SUCCESS) << full.result().status().reason();
  const v1::JointTrajectory& path = full.result().trajectory();
  const v1::JointTrajectory& t = full.result().timed_trajectory();
  ASSERT_EQ(t.joint_names_size(), 12);
  for (int j = 0; j < 12; ++j) EXPECT_EQ(t.joint_names(j), path.joint_names(j));
  ASSERT_GE(t.points_size(), 3);
  EXPECT_DOUBLE_EQ(full.result().trajectory_rate_hz(), 125.0);
  const double duration = full.result().trajectory_duration_s();
  EXPECT_GT(duration, 0.0);
  EXPECT_DOUBLE_EQ(t.points(t.points_size() - 1).time_from_start_s(), duration);
  EXPECT_GT(full.result().metrics().time_parameterisation_s(), 0.0);
  const robot::RobotModel& robot = *Madar();
  std::vector<double> vmax;
  for (const std::string& name : t.joint_names()) {
    vmax.push_back(robot.variables()[static_cast<std::size_t>(robot.FindVariable(name))].limits.max_velocity);
  }
  double fastest = 0.0;  // largest |velocity| / limit
  for (int i = 0; i < t.points_size(); ++i) {
    const auto& pt = t.points(i);
    ASSERT_EQ(pt.positions_size(), 12);
    ASSERT_EQ(pt.velocities_size(), 12);
    if (i > 0) {
      EXPECT_GT(pt.time_from_start_s(), t.points(i - 1).time_from_start_s());
    }
    if (i > 0 && i + 1 < t.points_size()) {
      EXPECT_NEAR(pt.time_from_start_s(), i / 125.0, 1e-9);
    }
    for (int j = 0; j < 12; ++j)
      fastest = std::max(fastest, std::abs(pt.velocities(j)) / vmax[static_cast<std::size_t>(j)]);
  }
  EXPECT_LE(fastest, 1.0 + 1e-6);
  EXPECT_GT(fastest, 0.3);  // time-optimal: some joint runs near its limit
  const auto& first = t.points(0);
  const auto& last = t.points(t.points_size() - 1);
  for (int j = 0; j < 12; ++j) {
    EXPECT_NEAR(first.positions(j), path.points(0).positions(j), 1e-9);
    EXPECT_NEAR(last.positions(j), path.points(path.points_size() - 1).positions(j), 1e-6);
    EXPECT_NEAR(first.velocities(j), 0.0, 1e-9);
    EXPECT_NEAR(last.velocities(j), 0.0, 1e-9);
  }

  // Velocity x 0.5 and acceleration x 0.25 stretch the same path's time by exactly 2.
  r.set_velocity_scaling(0.5);
  r.set_acceleration_scaling(0.25);
  ASSERT_TRUE(planning_->Plan(Ctx().get(), r, &slow).ok());
  ASSERT_EQ(slow.result().status().code(), v1::Status::SUCCESS);
  ASSERT_EQ(slow.result().trajectory().SerializeAsString(), path.SerializeAsString());
  EXPECT_NEAR(slow.result().trajectory_duration_s(), 2.0 * duration, 2e-3 * duration);

  // Another rate; and no timing at all.
  r.set_trajectory_rate_hz(50);
  ASSERT_TRUE(planning_->Plan(Ctx().get(), r, &coarse).ok());
  ASSERT_GE(coarse.result().timed_trajectory().points_size(), 3);
  EXPECT_NEAR(coarse.result().timed_trajectory().points(1).time_from_start_s(), 0.02, 1e-12);
  r.set_time_parameterise(false);
  ASSERT_TRUE(planning_->Plan(Ctx().get(), r, &none).ok());
  ASSERT_EQ(none.result().status().code(), v1::Status::SUCCESS);
  EXPECT_EQ(none.result().timed_trajectory().points_size(), 0);
  EXPECT_EQ(none.result().trajectory_duration_s(), 0.0);
  EXPECT_EQ(none.result().metrics().time_parameterisation_s(), 0.0);
  EXPECT_EQ(none.result().trajectory().SerializeAsString(), path.SerializeAsString());
}

TEST_F(ServerTest, CancelMidPlanFreesThePlanningThreads) {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  grpc::Status status;
  v1::PlanResponse out;
  std::thread t([&] { status = planning_->Plan(&ctx, SlowPlan("to-cancel", 20), &out); });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ctx.TryCancel();
  t.join();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::CANCELLED) << status.error_message();
  // Both planning threads are free again: a plan racing two instances is served at once.
  v1::PlanRequest next = TrivialPlan("after-cancel");
  next.set_num_instances(2);
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(planning_->Plan(Ctx().get(), next, &out).ok());
  EXPECT_EQ(out.result().status().code(), v1::Status::SUCCESS);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  EXPECT_LT(out.header().queue_time_s(), 0.05);
}

TEST_F(ServerTest, ConcurrentPlansAllAnswered) {
  // 16 clients x 50 plans, the queue (32) at least as long as the clients.
  constexpr int kClients = 16, kPlans = 50;
  std::atomic<int> ok{0}, wrong{0};
  std::vector<std::thread> threads;
  for (int c = 0; c < kClients; ++c) {
    threads.emplace_back([&, c] {
      auto client = v1::Planning::NewStub(server_->channel());
      for (int i = 0; i < kPlans; ++i) {
        const std::string id = "load-plan-" + std::to_string(c) + "-" + std::to_string(i);
        v1::PlanResponse out;
        const grpc::Status s = client->Plan(Ctx(60).get(), TrivialPlan(id), &out);
        if (s.ok() && out.header().request_id() == id && out.result().status().code() == v1::Status::SUCCESS &&
            out.result().trajectory().points_size() >= 2) {
          ++ok;
        } else {
          ++wrong;
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_EQ(ok.load(), kClients * kPlans);
}

TEST_F(ServerTest, OverloadIsResourceExhaustedPromptly) {
  // One worker and a queue of 2 against 16 clients: 3 plans are taken, the rest refused at once.
  test::ServerProcess own(*models_dir_, {"--workers", "1", "--queue-limit", "2"});
  constexpr int kClients = 16;
  std::atomic<int> completed{0}, exhausted{0}, other{0};
  std::atomic<double> slowest_refusal{0.0};
  std::vector<std::thread> threads;
  for (int c = 0; c < kClients; ++c) {
    threads.emplace_back([&, c] {
      auto client = v1::Planning::NewStub(own.channel());
      v1::PlanResponse out;
      const auto t0 = std::chrono::steady_clock::now();
      const grpc::Status s = client->Plan(Ctx(30).get(), SlowPlan("overload-" + std::to_string(c), 0.3), &out);
      const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (s.ok()) {
        const auto code = out.result().status().code();
        (code == v1::Status::SUCCESS || code == v1::Status::NO_SOLUTION_IN_TIME ? completed : other)++;
      } else if (s.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) {
        ++exhausted;
        double prev = slowest_refusal.load();
        while (took > prev && !slowest_refusal.compare_exchange_weak(prev, took)) {
        }
      } else {
        ++other;
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(other.load(), 0);
  EXPECT_EQ(completed.load() + exhausted.load(), kClients);
  EXPECT_GE(completed.load(), 1);
  EXPECT_GE(exhausted.load(), kClients - 8);
  EXPECT_LT(slowest_refusal.load(), 0.25);
}

// ---------------------------------------------------------------- Mapping

TEST_F(ServerTest, MapFileAssemblyAndVicon) {
  v1::MapFileRequest r;
  r.set_file("assembly/Task9/Human1/synthetic1.txt");
  v1::MapResponse out;
  grpc::Status s = mapping_->MapFile(Ctx(60).get(), r, &out);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_GT(out.frames_size(), 0);
  EXPECT_TRUE(out.status().code() == v1::Status::SUCCESS || out.status().code() == v1::Status::PARTIAL);
  EXPECT_EQ(out.recording_sha256().size(), 64u);
  EXPECT_GT(out.notes_size(), 0);
  int mapped = 0;
  for (const auto& f : out.frames()) {
    if (f.failure() == v1::FRAME_FAILURE_NONE) {
      ++mapped;
      EXPECT_EQ(f.configuration().positions_size(), 47);
      EXPECT_GE(f.position_error_m(), 0.0);
    } else if (f.failure() != v1::FRAME_JUMP) {
      EXPECT_FALSE(f.failure_reason().empty());
    }
  }
  EXPECT_GT(mapped, 0);
  EXPECT_EQ(out.num_failed() + mapped <= out.frames_size(), true);

  v1::MapFileRequest v;
  v.set_file("vicon/TST001DR1.csv");  // format from the content, static trial by the ue_adl naming
  v.mutable_options()->set_arms("right");
  s = mapping_->MapFile(Ctx(60).get(), v, &out);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_GT(out.frames_size(), 0);
}

TEST_F(ServerTest, MapFileBadInput) {
  v1::MapResponse out;
  auto map = [&](const std::string& file) {
    v1::MapFileRequest r;
    r.set_file(file);
    return mapping_->MapFile(Ctx().get(), r, &out);
  };
  ExpectError(map("../server/x.txt"), grpc::StatusCode::INVALID_ARGUMENT, "file");
  ExpectError(map("/etc/passwd"), grpc::StatusCode::INVALID_ARGUMENT, "file");
  ExpectError(map(""), grpc::StatusCode::INVALID_ARGUMENT, "file");
  ExpectError(map("assembly/none.txt"), grpc::StatusCode::NOT_FOUND, "file");
  ExpectError(map("assembly/Task9"), grpc::StatusCode::NOT_FOUND, "file");
  v1::MapFileRequest r;
  r.set_file("assembly/Task9/Human1/synthetic1.txt");
  r.mutable_options()->set_arms("middle");
  ExpectError(mapping_->MapFile(Ctx().get(), r, &out), grpc::StatusCode::INVALID_ARGUMENT, "options.arms");
  r.mutable_options()->set_arms("both");
  (*r.mutable_options()->mutable_extra())["warp"] = "1";
  ExpectError(mapping_->MapFile(Ctx().get(), r, &out), grpc::StatusCode::INVALID_ARGUMENT, "options.extra[warp]");
  ExpectAlive();
}

v1::MapStreamMessage Frame(double t, double dx, double nan_x = 0.0) {
  v1::MapStreamMessage m;
  auto* f = m.mutable_frame();
  f->set_time_s(t);
  auto add = [&](const char* name, double x, double y, double z) {
    auto* s = f->add_markers();
    s->set_name(name);
    s->mutable_position()->set_x(x);
    s->mutable_position()->set_y(y);
    s->mutable_position()->set_z(z);
  };
  add("left_shoulder", 0.0 + nan_x, 0.18, 0.0);
  add("left_elbow", 0.05, 0.22, -0.28);
  add("left_wrist", 0.30 + dx, 0.22, -0.30);
  return m;
}

TEST_F(ServerTest, MapStreamFrames) {
  auto ctx = Ctx(60);
  v1::MapResponse out;
  auto writer = mapping_->MapStream(ctx.get(), &out);
  v1::MapStreamMessage start;
  start.mutable_start()->mutable_header()->set_request_id("map-stream-1");
  start.mutable_start()->set_name("streamed-reach");
  start.mutable_start()->set_format(v1::RECORDING_SYNERGOS_CSV);
  start.mutable_start()->set_frame_rate_hz(30);
  start.mutable_start()->mutable_options()->set_arms("left");
  ASSERT_TRUE(writer->Write(start));
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(writer->Write(Frame(k / 30.0, 0.01 * k)));
  writer->WritesDone();
  const grpc::Status s = writer->Finish();
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(out.header().request_id(), "map-stream-1");
  EXPECT_EQ(out.frames_size(), 10);
  EXPECT_EQ(out.recording(), "streamed-reach");
  EXPECT_EQ(out.recording_sha256().size(), 64u);

  // A frame before the start, and a NaN position: INVALID_ARGUMENT naming the field.
  {
    auto c = Ctx();
    auto w = mapping_->MapStream(c.get(), &out);
    w->Write(Frame(0, 0));
    w->WritesDone();
    ExpectError(w->Finish(), grpc::StatusCode::INVALID_ARGUMENT, "start");
  }
  {
    auto c = Ctx();
    auto w = mapping_->MapStream(c.get(), &out);
    w->Write(start);
    w->Write(Frame(0, 0, kNaN));
    w->WritesDone();
    ExpectError(w->Finish(), grpc::StatusCode::INVALID_ARGUMENT, "frames[0].markers[0].position");
  }
  ExpectAlive();
}

// ---------------------------------------------------------------- Learn and SelectForTask

TEST_F(ServerTest, LearnAndSelectForTask) {
  const robot::Group& g = Madar()->FindGroup("left_arm");
  const Eigen::VectorXd home = Madar()->GetGroupValues(g, Madar()->HomeState());
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  v1::LearnRequest r;
  r.mutable_header()->set_request_id("learn-1");
  r.set_name("learned_reach");
  r.set_task("reach");
  r.set_group("left_arm");
  r.set_learn_first_order(true);
  auto* rec = r.add_recordings();
  rec->set_name("synthetic-reach");
  for (int k = 0; k < 300; ++k) {
    auto* p = rec->mutable_configurations()->add_points();
    const double phase = 0.02 * k;
    for (int j = 0; j < 6; ++j) p->add_positions(home[j] + 0.3 * std::sin(phase + j) + 0.01 * n(rng));
    p->set_time_from_start_s(0.01 * k);
  }
  v1::LearnResponse out;
  grpc::Status s = synergies_->Learn(Ctx(60).get(), r, &out);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(out.summary().name(), "learned_reach");
  EXPECT_TRUE(out.summary().has_zero_order());
  EXPECT_TRUE(out.summary().has_first_order());
  EXPECT_TRUE(std::ifstream(*models_dir_ + "/learned_reach.synm").good());  // written atomically, persisted

  // From a recording file of the data directory, mapped by the server.
  v1::LearnRequest f;
  f.set_name("learned_from_file");
  f.set_task("assembly_fixture");
  f.set_group("arms");
  f.add_files("assembly/Task9/Human1/synthetic1.txt");
  f.mutable_mapping_options()->set_resample_hz(120);  // the fixture is short: 4 samples per frame
  f.set_persist(false);
  s = synergies_->Learn(Ctx(60).get(), f, &out);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(out.summary().group(), "arms");

  // Select for samples near the learned task: every left-arm model ranked, best first.
  v1::SelectForTaskRequest sel;
  sel.set_group("left_arm");
  for (int k = 0; k < 20; ++k) {
    auto* q = sel.add_samples();
    for (int j = 0; j < 6; ++j) q->add_positions(home[j] + 0.3 * std::sin(0.3 * k + j));
  }
  v1::SelectForTaskResponse so;
  s = synergies_->SelectForTask(Ctx().get(), sel, &so);
  ASSERT_TRUE(s.ok()) << s.error_message();
  ASSERT_GE(so.ranking_size(), 2);
  EXPECT_EQ(so.ranking(0).model(), "learned_reach");
  for (int i = 1; i < so.ranking_size(); ++i) EXPECT_LE(so.ranking(i).likeness(), so.ranking(i - 1).likeness());
  // Against a known task's synergies.
  v1::SelectForTaskRequest ref;
  ref.set_group("left_arm");
  ref.set_reference_model("learned_reach");
  ASSERT_TRUE(synergies_->SelectForTask(Ctx().get(), ref, &so).ok());
  for (const auto& m : so.ranking()) EXPECT_NE(m.model(), "learned_reach");

  // Bad input.
  v1::SelectForTaskRequest none;
  none.set_group("left_arm");
  ExpectError(synergies_->SelectForTask(Ctx().get(), none, &so), grpc::StatusCode::INVALID_ARGUMENT, "samples");
  v1::LearnRequest empty = r;
  empty.clear_recordings();
  ExpectError(synergies_->Learn(Ctx().get(), empty, &out), grpc::StatusCode::INVALID_ARGUMENT, "recordings");
  v1::LearnRequest escape = f;
  escape.set_files(0, "../etc/passwd");
  ExpectError(synergies_->Learn(Ctx().get(), escape, &out), grpc::StatusCode::INVALID_ARGUMENT, "files[0]");
}


// ---------------------------------------------------------------- bad input

TEST_F(ServerTest, BadJointStates) {
  v1::ComputeFkRequest r;
  v1::ComputeFkResponse out;
  *r.mutable_state() = Named("left_elbow_joint", kNaN);
  ExpectError(robot_->ComputeFk(Ctx().get(), r, &out), grpc::StatusCode::INVALID_ARGUMENT, "state.positions[0]");
  *r.mutable_state() = Named("left_elbw_joint", 0.0);
  ExpectError(robot_->ComputeFk(Ctx().get(), r, &out), grpc::StatusCode::NOT_FOUND, "state.names[0]");
  *r.mutable_state() = Named("left_elbow_joint", 9.0);
  ExpectError(robot_->ComputeFk(Ctx().get(), r, &out), grpc::StatusCode::INVALID_ARGUMENT, "left_elbow_joint");
  r.mutable_state()->Clear();
  for (int i = 0; i < 12; ++i) r.mutable_state()->add_positions(0.0);
  ExpectError(robot_->ComputeFk(Ctx().get(), r, &out), grpc::StatusCode::INVALID_ARGUMENT, "expected 47");
  r.mutable_state()->Clear();
  r.add_links("no_such_link");
  ExpectError(robot_->ComputeFk(Ctx().get(), r, &out), grpc::StatusCode::NOT_FOUND, "links[0]");
  ExpectAlive();
}

TEST_F(ServerTest, BadNamesAndPoses) {
  v1::GetGroupRequest g;
  g.set_group("left_armm");
  v1::GetGroupResponse go;
  ExpectError(robot_->GetGroup(Ctx().get(), g, &go), grpc::StatusCode::NOT_FOUND, "group");
  v1::GetRobotRequest rr;
  rr.set_robot("r2d2");
  v1::GetRobotResponse ro;
  ExpectError(robot_->GetRobot(Ctx().get(), rr, &ro), grpc::StatusCode::NOT_FOUND, "robot");

  v1::ComputeIkRequest ik;
  ik.set_group("left_arm");
  ik.mutable_target()->mutable_orientation();  // present, all zero
  v1::ComputeIkResponse io;
  ExpectError(robot_->ComputeIk(Ctx().get(), ik, &io), grpc::StatusCode::INVALID_ARGUMENT, "target.orientation");
  ik.mutable_target()->mutable_orientation()->set_w(1.0);
  ik.mutable_target()->mutable_position()->set_x(kNaN);
  ExpectError(robot_->ComputeIk(Ctx().get(), ik, &io), grpc::StatusCode::INVALID_ARGUMENT, "target.position");
  ik.set_group("arms");
  ExpectError(robot_->ComputeIk(Ctx().get(), ik, &io), grpc::StatusCode::INVALID_ARGUMENT, "group");

  v1::ApplySceneDiffRequest d;
  d.add_changes()->mutable_remove()->set_name("no_such_object");
  v1::ApplySceneDiffResponse dr;
  ExpectError(scene_->ApplySceneDiff(Ctx().get(), d, &dr), grpc::StatusCode::NOT_FOUND, "no_such_object");
  v1::ApplySceneDiffRequest nan_pose;
  auto* o = nan_pose.add_changes()->mutable_add()->mutable_object();
  o->set_name("bad");
  o->mutable_pose()->mutable_position()->set_y(kNaN);
  o->add_shapes()->mutable_geometry()->mutable_box()->mutable_size()->set_x(1);
  ExpectError(scene_->ApplySceneDiff(Ctx().get(), nan_pose, &dr), grpc::StatusCode::INVALID_ARGUMENT,
              "changes[0].add.object.pose.position");
  v1::ApplySceneDiffRequest neg;
  auto* n = neg.add_changes()->mutable_add()->mutable_object();
  n->set_name("neg");
  n->add_shapes()->mutable_geometry()->mutable_sphere()->set_radius(-1);
  ExpectError(scene_->ApplySceneDiff(Ctx().get(), neg, &dr), grpc::StatusCode::INVALID_ARGUMENT, "changes[0].add.object.shapes[0]");
  v1::SetPaddingRequest p;
  p.mutable_padding()->set_planning_margin(0.01);
  p.mutable_padding()->set_validation_margin(0.05);
  v1::SetPaddingResponse pr;
  ExpectError(scene_->SetPadding(Ctx().get(), p, &pr), grpc::StatusCode::INVALID_ARGUMENT, "padding.validation_margin");
  v1::GetSceneRequest gs;
  gs.set_version(999999);
  v1::GetSceneResponse gso;
  ExpectError(scene_->GetScene(Ctx().get(), gs, &gso), grpc::StatusCode::NOT_FOUND, "version");

  v1::GetModelRequest gm;
  gm.set_name("no_such_model");
  v1::GetModelResponse gmo;
  ExpectError(synergies_->GetModel(Ctx().get(), gm, &gmo), grpc::StatusCode::NOT_FOUND, "no_such_model");
  gm.set_name("../etc");
  ExpectError(synergies_->GetModel(Ctx().get(), gm, &gmo), grpc::StatusCode::INVALID_ARGUMENT, "name");
  v1::PutModelRequest put;
  put.set_name("garbage");
  put.set_file("not a model file");
  v1::PutModelResponse po;
  ExpectError(synergies_->PutModel(Ctx().get(), put, &po), grpc::StatusCode::INVALID_ARGUMENT, "file");

  v1::EvaluatePathRequest e;
  e.set_group("left_arm");
  e.mutable_path()->add_points()->add_positions(0.0);
  v1::EvaluatePathResponse eo;
  ExpectError(evaluation_->EvaluatePath(Ctx().get(), e, &eo), grpc::StatusCode::INVALID_ARGUMENT, "path.points[0].positions");
  e.mutable_path()->mutable_points(0)->clear_positions();
  for (int j = 0; j < 6; ++j) e.mutable_path()->mutable_points(0)->add_positions(j == 3 ? kNaN : 0.0);
  ExpectError(evaluation_->EvaluatePath(Ctx().get(), e, &eo), grpc::StatusCode::INVALID_ARGUMENT, "path.points[0].positions[3]");
  *e.mutable_path() = HomeArmPath(*Madar(), 0.1);
  e.set_model("missing");
  ExpectError(evaluation_->EvaluatePath(Ctx().get(), e, &eo), grpc::StatusCode::NOT_FOUND, "model");
  e.clear_model();
  e.set_group("legs");
  ExpectError(evaluation_->EvaluatePath(Ctx().get(), e, &eo), grpc::StatusCode::NOT_FOUND, "group");

  v1::GetRobotRequest bad_id;
  bad_id.mutable_header()->set_request_id("has spaces");
  ExpectError(robot_->GetRobot(Ctx().get(), bad_id, &ro), grpc::StatusCode::INVALID_ARGUMENT, "header.request_id");
  ExpectAlive();
}

TEST_F(ServerTest, OversizedMessageIsResourceExhausted) {
  v1::InsertPointCloudRequest pc;
  pc.mutable_sensor()->mutable_world()->mutable_orientation()->set_w(1);
  for (int i = 0; i < 200000; ++i) pc.add_points(1.0);  // 1.6 MB > the 1 MiB limit
  v1::InsertPointCloudResponse out;
  const grpc::Status s = scene_->InsertPointCloud(Ctx().get(), pc, &out);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
  ExpectAlive();
}

TEST_F(ServerTest, TinyDeadlineIsDeadlineExceeded) {
  v1::GetRobotRequest r;
  v1::GetRobotResponse out;
  const grpc::Status s = robot_->GetRobot(Ctx(-1e-3).get(), r, &out);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << s.error_message();
  ExpectAlive();
}

TEST_F(ServerTest, ConcurrentCallsAllAnswered) {
  std::vector<std::thread> threads;
  std::atomic<int> ok{0}, exhausted{0}, other{0};
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&, t] {
      auto client = v1::Robot::NewStub(server_->channel());
      for (int i = 0; i < 20; ++i) {
        v1::ComputeFkRequest r;
        r.mutable_header()->set_request_id("load-" + std::to_string(t) + "-" + std::to_string(i));
        *r.mutable_state() = Named("left_elbow_joint", 0.01 * i);
        v1::ComputeFkResponse out;
        const grpc::Status s = client->ComputeFk(Ctx().get(), r, &out);
        if (s.ok() && out.header().request_id() == r.header().request_id()) {
          ++ok;
        } else if (s.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) {
          ++exhausted;
        } else {
          ++other;
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(other.load(), 0);
  EXPECT_EQ(ok.load() + exhausted.load(), 160);
  EXPECT_GT(ok.load(), 0);
}

TEST_F(ServerTest, CleanShutdownOnSigterm) {
  // A second server of its own, so the shared one keeps serving the other tests.
  test::ServerProcess own(*models_dir_, {"--drain", "2"});
  EXPECT_EQ(own.Stop(), 0);
}

}  // namespace
}  // namespace synergos
