// The chapter 5 planners through the Plan API, with the real synergosd over a real socket: the
// hand-arm multi-goal planner towards the grasps of the bookshelf task (thesis Section 5.2.4, the
// shipped grasp models) and the approach planner along the sector tree of the shipped `approach`
// model (Section 5.1.3), then bad input naming the field, the server answering afterwards.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/collision/collision_world.h"
#include "core/robot/kinematics.h"
#include "core/robot/robot_model.h"
#include "core/scene/scene.h"
#include "core/tasks/random.h"
#include "core/tasks/sampling.h"
#include "core/tasks/task_file.h"
#include "plan_cases.h"
#include "server_process.h"
#include "synergos/v1/planning.grpc.pb.h"
#include "synergos/v1/scene.grpc.pb.h"
#include "tests/planning/bookshelf_problem.h"

namespace synergos {
namespace {

namespace v1 = synergos::v1;
const std::string kDir = std::string(SYNERGOS_TEST_ROBOTS_DIR) + "/madar";

robot::RobotModelPtr Madar() {
  static robot::RobotModelPtr model =
      robot::RobotModel::Load(kDir + "/madar.urdf", kDir + "/madar.groups.xml");
  return model;
}

std::unique_ptr<grpc::ClientContext> Ctx(double seconds = 30.0) {
  auto ctx = std::make_unique<grpc::ClientContext>();
  ctx->set_deadline(std::chrono::system_clock::now() +
                    std::chrono::duration_cast<std::chrono::system_clock::duration>(
                        std::chrono::duration<double>(seconds)));
  return ctx;
}

void ExpectError(const grpc::Status& status, grpc::StatusCode code, const std::string& needle) {
  test::ExpectStatus(status, code, needle);
}

void SetPose(const Eigen::Isometry3d& t, v1::Pose* out) {
  const Eigen::Quaterniond q(t.linear());
  out->mutable_position()->set_x(t.translation().x());
  out->mutable_position()->set_y(t.translation().y());
  out->mutable_position()->set_z(t.translation().z());
  out->mutable_orientation()->set_w(q.w());
  out->mutable_orientation()->set_x(q.x());
  out->mutable_orientation()->set_y(q.y());
  out->mutable_orientation()->set_z(q.z());
}

void AddNamed(v1::JointState* s, const std::string& joint, double value) {
  s->add_names(joint);
  s->add_positions(value);
}

// One synergosd per scene; the shipped models are its defaults, the models folder is empty.
class Chapter5Api : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    models_dir_ = new std::string(test::MakeTempDir("synergos-ch5-models"));
    shelf_ = new test::ServerProcess(*models_dir_, {"--scene", "bookshelf", "--workers", "2"});
    table_ = new test::ServerProcess(*models_dir_, {"--scene", "table", "--workers", "2"});
  }
  static void TearDownTestSuite() {
    delete shelf_;
    delete table_;
    std::system(("rm -rf '" + *models_dir_ + "'").c_str());
    delete models_dir_;
  }
  static void ExpectAlive(test::ServerProcess& server) {
    v1::GetSceneVersionRequest r;
    v1::GetSceneVersionResponse out;
    ASSERT_TRUE(v1::Scene::NewStub(server.channel())->GetSceneVersion(Ctx().get(), r, &out).ok());
  }

  // The bookshelf task of Table 5.3 (one draw): the grasps' pre-contact configurations, found as
  // the experiment finds them (tests/planning/bookshelf_problem.h), sent as a GraspSet: each grasp's
  // palm pose relative to the cylinder, its hand values and family. The server solves the IK again.
  struct GraspProblem {
    v1::PlanRequest request;
    Eigen::Isometry3d object = Eigen::Isometry3d::Identity();
  };
  static GraspProblem Bookshelf() {
    const auto model = Madar();
    const tasks::Task task = tasks::LoadTask(kDir + "/tasks/bookshelf_grasp.json");
    collision::CollisionParams params;
    params.planning_margin = planning::bookshelf::kPlanningMargin;
    const auto world = collision::CollisionWorld::Build(model, scene::Scene::Load(task.scene_path), params);
    const auto postures = planning::bookshelf::MapGraspPostures(model, task, model->HomeState());
    tasks::TaskRng rng(5300);
    const tasks::TaskPoses poses = tasks::SampleTaskPoses(task, rng);
    const auto run =
        planning::bookshelf::BookshelfGoals(model, world, task, poses, postures, "right_hand_arm");
    EXPECT_GE(run.goals.configurations.size(), 4u);

    GraspProblem p;
    p.object = poses.goal.objects.at("target_cylinder");
    v1::PlanRequest& r = p.request;
    r.set_group("right_hand_arm");
    for (const char* j : {"base_x_joint", "base_y_joint", "base_yaw_joint"}) {
      AddNamed(r.mutable_start_state(), j, run.start[model->FindVariable(j)]);
    }
    auto* set = r.mutable_goal()->mutable_grasps();
    set->set_object("target_cylinder");
    set->set_hand("right");
    const robot::Group& group = model->FindGroup("right_hand_arm");
    const robot::Group& hand = model->FindGroup("right_hand");
    robot::Kinematics kin(model);
    for (std::size_t i = 0; i < run.goals.configurations.size(); ++i) {
      Eigen::VectorXd full = run.start;
      model->SetGroupValues(group, run.goals.configurations[i], full);
      auto* g = set->add_grasps();
      SetPose(p.object.inverse() * kin.LinkPose(full, model->FindLink("right_palm_link")),
              g->mutable_palm_in_object());
      const Eigen::VectorXd h = model->GetGroupValues(hand, full);
      for (Eigen::Index j = 0; j < h.size(); ++j) g->mutable_hand()->add_positions(h[j]);
      g->set_family(run.goals.families[i]);
      g->set_name(run.names[i]);
    }
    r.set_planner("hand_arm");
    r.mutable_padding()->set_planning_margin(planning::bookshelf::kPlanningMargin);
    r.mutable_padding()->set_validation_margin(0.002);
    r.set_seed(11);
    r.set_deterministic(true);
    r.set_num_instances(2);
    r.set_allowed_time_s(20);
    return p;
  }

  // Small approach problem: from behind and beside the home base position (facing the table at
  // x = 0.8) to `home`, arms at home.
  static v1::PlanRequest Approach() {
    v1::PlanRequest r;
    r.set_group("mobile_upper_body");
    AddNamed(r.mutable_start_state(), "base_x_joint", -1.0);
    AddNamed(r.mutable_start_state(), "base_y_joint", 0.3);
    AddNamed(r.mutable_start_state(), "base_yaw_joint", -0.2);
    r.mutable_goal()->set_named_state("home");
    r.set_planner("approach");
    r.set_model("approach");
    r.set_seed(5);
    r.set_deterministic(true);
    r.set_num_instances(2);
    r.set_allowed_time_s(20);
    return r;
  }

  static std::string* models_dir_;
  static test::ServerProcess* shelf_;
  static test::ServerProcess* table_;
};
std::string* Chapter5Api::models_dir_ = nullptr;
test::ServerProcess* Chapter5Api::shelf_ = nullptr;
test::ServerProcess* Chapter5Api::table_ = nullptr;

TEST_F(Chapter5Api, HandArmGraspPlanNamesTheGraspReached) {
  const GraspProblem p = Bookshelf();
  auto planning = v1::Planning::NewStub(shelf_->channel());
  v1::PlanResponse a, b;
  const grpc::Status s = planning->Plan(Ctx().get(), p.request, &a);
  ASSERT_TRUE(s.ok()) << s.error_message();
  const v1::PlanResult& res = a.result();
  ASSERT_EQ(res.status().code(), v1::Status::SUCCESS) << res.status().reason();
  EXPECT_EQ(res.planner(), "hand_arm");
  // The shipped grasp models, by "auto".
  ASSERT_TRUE(res.has_hand_arm());
  const v1::HandArmResult& h = res.hand_arm();
  EXPECT_EQ(h.pregrasp_model(), "grasp_pregrasp");
  int largest = 0;
  for (const auto& g : p.request.goal().grasps().grasps()) largest = std::max(largest, g.family());
  ASSERT_EQ(h.family_models_size(), largest);
  for (int f = 0; f < largest; ++f) EXPECT_EQ(h.family_models(f), "grasp_family" + std::to_string(f + 1));
  // Every grasp gives its IK branches (up to 8) as goal configurations.
  EXPECT_GE(h.num_goal_configurations(), p.request.goal().grasps().grasps_size());
  // The grasp reached: its family and name, and the path's end puts the palm at that grasp.
  ASSERT_GE(h.grasp_index(), 0);
  ASSERT_LT(h.grasp_index(), p.request.goal().grasps().grasps_size());
  const v1::Grasp& g = p.request.goal().grasps().grasps(h.grasp_index());
  EXPECT_EQ(h.family(), g.family());
  EXPECT_EQ(h.grasp_name(), g.name());
  const auto model = Madar();
  Eigen::VectorXd full = model->HomeState();
  for (int i = 0; i < p.request.start_state().names_size(); ++i) {
    full[model->FindVariable(p.request.start_state().names(i))] = p.request.start_state().positions(i);
  }
  const auto& last = res.trajectory().points(res.trajectory().points_size() - 1);
  const robot::Group& group = model->FindGroup("right_hand_arm");
  ASSERT_EQ(last.positions_size(), static_cast<int>(group.variables.size()));
  for (int i = 0; i < last.positions_size(); ++i)
    full[group.variables[static_cast<std::size_t>(i)]] = last.positions(i);
  const Eigen::Isometry3d palm = robot::Kinematics(model).LinkPose(full, model->FindLink("right_palm_link"));
  const Eigen::Vector3d t(g.palm_in_object().position().x(), g.palm_in_object().position().y(),
                          g.palm_in_object().position().z());
  EXPECT_LT((palm.translation() - p.object * t).norm(), 1e-6);
  for (int j = 0; j < g.hand().positions_size(); ++j) {
    EXPECT_NEAR(last.positions(6 + j), g.hand().positions(j), 1e-9) << "hand joint " << j;
  }
  EXPECT_GE(res.timed_trajectory().points_size(), 2);

  // Deterministic: the same request gives the same path.
  ASSERT_TRUE(planning->Plan(Ctx().get(), p.request, &b).ok());
  ASSERT_EQ(b.result().trajectory().points_size(), res.trajectory().points_size());
  for (int i = 0; i < res.trajectory().points_size(); ++i) {
    for (int j = 0; j < last.positions_size(); ++j) {
      EXPECT_EQ(b.result().trajectory().points(i).positions(j), res.trajectory().points(i).positions(j));
    }
  }
  EXPECT_EQ(b.result().hand_arm().grasp_index(), h.grasp_index());

  // No boxes for any role ("none"): multi-goal RRT-Connect with the less greedy connection.
  v1::PlanRequest none = p.request;
  none.mutable_hand_arm()->set_pregrasp_model("none");
  for (int f = 0; f < largest; ++f) none.mutable_hand_arm()->add_family_models("none");
  ASSERT_TRUE(planning->Plan(Ctx().get(), none, &b).ok());
  EXPECT_EQ(b.result().status().code(), v1::Status::SUCCESS) << b.result().status().reason();
  EXPECT_EQ(b.result().hand_arm().pregrasp_model(), "none");
  EXPECT_EQ(b.result().hand_arm().family_models(0), "none");
}

TEST_F(Chapter5Api, HandArmBadInputNamesTheField) {
  const GraspProblem p = Bookshelf();
  auto planning = v1::Planning::NewStub(shelf_->channel());
  using Case = test::PlanCase;
  const std::vector<Case> cases = {
      {"unknown family model",
       [](v1::PlanRequest& r) {
         r.mutable_hand_arm()->add_family_models("no_such_model");
         for (int f = 2; f <= 4; ++f) r.mutable_hand_arm()->add_family_models("auto");
       },
       grpc::StatusCode::NOT_FOUND, "hand_arm.family_models[0]"},
      {"family model of another group",
       [](v1::PlanRequest& r) {
         r.mutable_hand_arm()->add_family_models("grasp_family1");
         r.mutable_hand_arm()->add_family_models("approach");
         for (int f = 3; f <= 4; ++f) r.mutable_hand_arm()->add_family_models("auto");
       },
       grpc::StatusCode::INVALID_ARGUMENT, "hand_arm.family_models[1]"},
      {"pre-grasp model of another group",
       [](v1::PlanRequest& r) { r.mutable_hand_arm()->set_pregrasp_model("approach"); },
       grpc::StatusCode::INVALID_ARGUMENT, "hand_arm.pregrasp_model"},
      {"family beyond the models given",
       [](v1::PlanRequest& r) {
         r.mutable_hand_arm()->add_family_models("grasp_family1");
         r.mutable_goal()->mutable_grasps()->mutable_grasps(0)->set_family(2);
       },
       grpc::StatusCode::INVALID_ARGUMENT, "goal.grasps.grasps[0].family"},
      {"grasp without family",
       [](v1::PlanRequest& r) { r.mutable_goal()->mutable_grasps()->mutable_grasps(1)->set_family(0); },
       grpc::StatusCode::INVALID_ARGUMENT, "goal.grasps.grasps[1].family"},
      {"group without the hand", [](v1::PlanRequest& r) { r.set_group("right_arm"); },
       grpc::StatusCode::INVALID_ARGUMENT, "group"},
      {"group of the other hand", [](v1::PlanRequest& r) { r.set_group("left_hand_arm"); },
       grpc::StatusCode::INVALID_ARGUMENT, "goal.grasps.hand"},
      {"goal not a grasp set", [](v1::PlanRequest& r) { r.mutable_goal()->set_named_state("home"); },
       grpc::StatusCode::INVALID_ARGUMENT, "goal"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    v1::PlanRequest r = p.request;
    c.edit(r);
    v1::PlanResponse out;
    ExpectError(planning->Plan(Ctx().get(), r, &out), c.code, c.needle);
  }
  ExpectAlive(*shelf_);
  v1::PlanResponse out;
  ASSERT_TRUE(planning->Plan(Ctx().get(), p.request, &out).ok());
  EXPECT_EQ(out.result().status().code(), v1::Status::SUCCESS) << out.result().status().reason();
}

TEST_F(Chapter5Api, ApproachPlanSolves) {
  auto planning = v1::Planning::NewStub(table_->channel());
  const v1::PlanRequest r = Approach();
  v1::PlanResponse a, b;
  const grpc::Status s = planning->Plan(Ctx().get(), r, &a);
  ASSERT_TRUE(s.ok()) << s.error_message();
  const v1::PlanResult& res = a.result();
  ASSERT_EQ(res.status().code(), v1::Status::SUCCESS) << res.status().reason();
  EXPECT_EQ(res.planner(), "approach");
  EXPECT_EQ(res.model(), "approach");
  EXPECT_EQ(res.model_sha256().size(), 64u);
  EXPECT_EQ(res.metrics().fraction_in_box(), -1.0);  // no B_k of the 15-coordinate group
  EXPECT_FALSE(res.direct_motion());                 // the approach planner always searches
  EXPECT_GT(res.metrics().iterations(), 0);
  EXPECT_GT(res.metrics().tree_nodes(), 2);
  ASSERT_GE(res.trajectory().points_size(), 2);
  EXPECT_EQ(res.trajectory().joint_names_size(), 15);
  EXPECT_EQ(res.trajectory().joint_names(0), "base_x_joint");
  const auto& first = res.trajectory().points(0);
  const auto& last = res.trajectory().points(res.trajectory().points_size() - 1);
  EXPECT_NEAR(first.positions(0), -1.0, 1e-9);
  EXPECT_NEAR(first.positions(1), 0.3, 1e-9);
  const auto model = Madar();
  const Eigen::VectorXd home =
      model->GetGroupValues(model->FindGroup("mobile_upper_body"), model->HomeState());
  for (int j = 0; j < 15; ++j) EXPECT_NEAR(last.positions(j), home[j], 1e-9) << "joint " << j;
  EXPECT_GE(res.timed_trajectory().points_size(), 2);
  // Deterministic mode: the same path again; "auto" chooses the shipped approach model.
  v1::PlanRequest again = r;
  again.set_model("auto");
  ASSERT_TRUE(planning->Plan(Ctx().get(), again, &b).ok());
  EXPECT_EQ(b.result().model(), "approach");
  ASSERT_EQ(b.result().trajectory().points_size(), res.trajectory().points_size());
  for (int i = 0; i < res.trajectory().points_size(); ++i) {
    for (int j = 0; j < 15; ++j) {
      EXPECT_EQ(b.result().trajectory().points(i).positions(j), res.trajectory().points(i).positions(j));
    }
  }
}

TEST_F(Chapter5Api, ApproachBadInputNamesTheField) {
  auto planning = v1::Planning::NewStub(table_->channel());
  using Case = test::PlanCase;
  const std::vector<Case> cases = {
      {"model none", [](v1::PlanRequest& r) { r.set_model("none"); }, grpc::StatusCode::FAILED_PRECONDITION,
       "model"},
      {"model without a sector tree", [](v1::PlanRequest& r) { r.set_model("grasp_pregrasp"); },
       grpc::StatusCode::FAILED_PRECONDITION, "sector tree"},
      {"unknown model", [](v1::PlanRequest& r) { r.set_model("no_such_model"); }, grpc::StatusCode::NOT_FOUND,
       "model"},
      {"group without the base",
       [](v1::PlanRequest& r) {
         r.set_group("upper_body");
         r.clear_start_state();
       },
       grpc::StatusCode::INVALID_ARGUMENT, "group"},
      {"base step", [](v1::PlanRequest& r) { r.mutable_approach()->set_base_step_m(-0.1); },
       grpc::StatusCode::INVALID_ARGUMENT, "approach.base_step_m"},
      {"upper-body step", [](v1::PlanRequest& r) { r.mutable_approach()->set_upper_body_step_rad(0.001); },
       grpc::StatusCode::INVALID_ARGUMENT, "approach.upper_body_step_rad"},
      {"unknown table frame", [](v1::PlanRequest& r) { r.mutable_approach()->set_table_frame("nowhere"); },
       grpc::StatusCode::NOT_FOUND, "approach.table_frame"},
      {"task goal", [](v1::PlanRequest& r) { r.mutable_goal()->mutable_task()->set_task("approach"); },
       grpc::StatusCode::INVALID_ARGUMENT, "goal.task"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    v1::PlanRequest r = Approach();
    c.edit(r);
    v1::PlanResponse out;
    ExpectError(planning->Plan(Ctx().get(), r, &out), c.code, c.needle);
  }
  ExpectAlive(*table_);
}

}  // namespace
}  // namespace synergos
