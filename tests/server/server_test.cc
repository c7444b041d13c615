// Integration tests of synergosd: the real binary on a loopback port, every implemented RPC called
// through the generated C++ client, then the bad-input suite (each status code, the message naming
// the field, and the server still answering afterwards).

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <random>

#include "core/common/hash.h"
#include "core/robot/robot_model.h"
#include "core/synergy/storage.h"
#include "server_process.h"
#include "synergos/v1/evaluation.grpc.pb.h"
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
    server_ = new test::ServerProcess(*models_dir_, {"--scene", "table", "--workers", "2", "--queue-limit", "16",
                                                     "--max-message-bytes", "1048576"});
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
    EXPECT_EQ(status.error_code(), code) << status.error_message();
    EXPECT_NE(status.error_message().find(needle), std::string::npos)
        << "message '" << status.error_message() << "' should name '" << needle << "'";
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
}

// ---------------------------------------------------------------- Synergies

TEST_F(ServerTest, ModelsListGetPutLikenessDelete) {
  v1::ListModelsRequest l;
  v1::ListModelsResponse lo;
  ASSERT_TRUE(synergies_->ListModels(Ctx().get(), l, &lo).ok());
  ASSERT_EQ(lo.models_size(), 1);  // loaded from the models folder at start
  EXPECT_EQ(lo.models(0).name(), "assembly");
  EXPECT_EQ(lo.models(0).group(), "left_arm");
  EXPECT_TRUE(lo.models(0).has_synergy_tree());

  v1::PutModelRequest put;
  put.set_name("pouring");
  put.set_file(MakeModelFile("pouring", 0.3));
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
  gm.set_name("pouring");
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
  tl.set_model_b("pouring");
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
  del.set_name("pouring");
  v1::DeleteModelResponse dout;
  ASSERT_TRUE(synergies_->DeleteModel(Ctx().get(), del, &dout).ok());
  EXPECT_TRUE(dout.file_deleted());
  ExpectError(synergies_->DeleteModel(Ctx().get(), del, &dout), grpc::StatusCode::NOT_FOUND, "pouring");

  // A file dropped into the models folder appears on reload.
  std::ofstream(*models_dir_ + "/box.synm", std::ios::binary) << MakeModelFile("box", -0.2);
  v1::ReloadModelsRequest rl;
  v1::ReloadModelsResponse ro;
  ASSERT_TRUE(synergies_->ReloadModels(Ctx().get(), rl, &ro).ok());
  ASSERT_EQ(ro.added_size(), 1);
  EXPECT_EQ(ro.added(0), "box");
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
}

// ---------------------------------------------------------------- not yet served

TEST_F(ServerTest, PlanningWaitsForItsCore) {
  auto planning = v1::Planning::NewStub(server_->channel());
  v1::PlanRequest r;
  v1::PlanResponse out;
  EXPECT_EQ(planning->Plan(Ctx().get(), r, &out).error_code(), grpc::StatusCode::UNIMPLEMENTED);
  v1::TaskLikenessRequest unused;
  (void)unused;
  v1::LearnRequest lr;
  v1::LearnResponse lo;
  EXPECT_EQ(synergies_->Learn(Ctx().get(), lr, &lo).error_code(), grpc::StatusCode::UNIMPLEMENTED);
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
  const grpc::Status s = robot_->GetRobot(Ctx(1e-6).get(), r, &out);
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
