// Integration tests of the `synergos` CLI: one real synergosd (table scene) for the suite, the CLI
// binary run as a child process; exit codes, human output and --json output are checked.

#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "server_process.h"

namespace synergos {
namespace {

struct Result {
  int code = -1;
  std::string out;
  std::string err;
};

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs the CLI with `args`; `env` entries NAME=VALUE are added to the child's environment.
Result RunCli(const std::vector<std::string>& args, const std::vector<std::string>& env = {}) {
  static const std::string dir = test::MakeTempDir("synergos-cli-test");
  const std::string out_path = dir + "/stdout", err_path = dir + "/stderr";
  std::vector<std::string> all = {SYNERGOS_CLI_PATH};
  all.insert(all.end(), args.begin(), args.end());
  Result r;
  r.code = test::RunCaptured(all, out_path, err_path, [&] {
    ::unsetenv("SYNERGOS_SERVER");
    ::unsetenv("SYNERGOS_TOKEN");
    for (const std::string& e : env) ::putenv(const_cast<char*>(e.c_str()));
  });
  r.out = Slurp(out_path);
  r.err = Slurp(err_path);
  return r;
}

nlohmann::json Json(const Result& r) {
  try {
    return nlohmann::json::parse(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "stdout is not JSON (" << e.what() << "):\n" << r.out << "\nstderr:\n" << r.err;
    return nlohmann::json::object();
  }
}

bool Has(const std::string& text, const std::string& needle) { return text.find(needle) != std::string::npos; }

// A loopback port nobody listens on: bound, read back, closed.
int ClosedPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  socklen_t len = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  ::close(fd);
  return ntohs(addr.sin_port);
}

class CliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    models_dir_ = new std::string(test::MakeTempDir("synergos-cli-models"));
    server_ = new test::ServerProcess(*models_dir_, {"--scene", "table", "--workers", "2"});
  }
  static void TearDownTestSuite() {
    delete server_;
    std::system(("rm -rf '" + *models_dir_ + "'").c_str());
    delete models_dir_;
  }
  // The CLI against the suite's server.
  static Result Cli(std::vector<std::string> args) {
    args.insert(args.begin(), {"--server", server_->address(), "--timeout", "20"});
    return RunCli(args);
  }
  static std::string Describe(const Result& r) {
    return "exit " + std::to_string(r.code) + "\nstdout:\n" + r.out + "\nstderr:\n" + r.err;
  }

  static std::string* models_dir_;
  static test::ServerProcess* server_;
};
std::string* CliTest::models_dir_ = nullptr;
test::ServerProcess* CliTest::server_ = nullptr;

TEST_F(CliTest, HealthServing) {
  Result r = Cli({"health"});
  EXPECT_EQ(r.code, 0) << Describe(r);
  EXPECT_TRUE(Has(r.out, "SERVING")) << Describe(r);
  r = Cli({"health", "--json"});
  ASSERT_EQ(r.code, 0) << Describe(r);
  EXPECT_EQ(Json(r)["status"], "SERVING");
  // The address from the environment instead of --server.
  r = RunCli({"health", "--wait"}, {"SYNERGOS_SERVER=" + server_->address()});
  EXPECT_EQ(r.code, 0) << Describe(r);
}

TEST_F(CliTest, RobotInfoGroupsStates) {
  Result r = Cli({"robot", "info"});
  ASSERT_EQ(r.code, 0) << Describe(r);
  EXPECT_TRUE(Has(r.out, "madar")) << Describe(r);
  EXPECT_TRUE(Has(r.out, "left_arm (6)")) << Describe(r);
  EXPECT_TRUE(Has(r.out, "home (whole_body)")) << Describe(r);

  r = Cli({"--json", "--request-id", "cli-test.info", "robot", "info"});
  ASSERT_EQ(r.code, 0) << Describe(r);
  const auto j = Json(r);
  EXPECT_EQ(j["name"], "madar");
  EXPECT_EQ(j["variables"].size(), 47u);
  EXPECT_EQ(j["header"]["request_id"], "cli-test.info");

  r = Cli({"robot", "groups", "arms"});
  ASSERT_EQ(r.code, 0) << Describe(r);
  EXPECT_TRUE(Has(r.out, "group arms: 12 coordinates")) << Describe(r);
  EXPECT_TRUE(Has(r.out, "left_shoulder_pan_joint")) << Describe(r);

  r = Cli({"robot", "states", "ready", "--json"});  // global flag after the subcommand
  ASSERT_EQ(r.code, 0) << Describe(r);
  EXPECT_EQ(Json(r)["state"]["name"], "ready");
}

TEST_F(CliTest, FkThenIkRoundTrip) {
  Result r = Cli({"--json", "robot", "fk", "--state", "home", "--link", "left_flange"});
  ASSERT_EQ(r.code, 0) << Describe(r);
  const auto fk = Json(r);
  ASSERT_EQ(fk["poses"].size(), 1u);
  EXPECT_EQ(fk["poses"][0]["link"], "left_flange");
  const auto& p = fk["poses"][0]["pose"];
  std::ostringstream pose;
  pose.precision(17);
  pose << p["position"]["x"].get<double>() << "," << p["position"]["y"].get<double>() << ","
       << p["position"]["z"].get<double>() << "," << p["orientation"]["w"].get<double>() << ","
       << p["orientation"]["x"].get<double>() << "," << p["orientation"]["y"].get<double>() << ","
       << p["orientation"]["z"].get<double>();

  r = Cli({"robot", "fk", "--state", "ready", "--link", "left_flange", "--link", "right_flange"});
  ASSERT_EQ(r.code, 0) << Describe(r);
  EXPECT_TRUE(Has(r.out, "left_flange") && Has(r.out, "right_flange")) << Describe(r);

  r = Cli({"--json", "robot", "ik", "--group", "left_arm", "--pose", pose.str(), "--seed", "home"});
  ASSERT_EQ(r.code, 0) << Describe(r);
  const auto ik = Json(r);
  EXPECT_EQ(ik["status"], "IK_SOLVED");
  ASSERT_GE(ik["solutions"].size(), 1u);
  EXPECT_LT(ik["solutions"][0]["seed_distance"].get<double>(), 1e-6);  // home itself is the nearest

  r = Cli({"robot", "ik", "--group", "left_arm", "--pose", "5,0,1"});  // far out of reach
  EXPECT_EQ(r.code, 1) << Describe(r);
  EXPECT_TRUE(Has(r.out, "IK_UNREACHABLE")) << Describe(r);
}

TEST_F(CliTest, SceneAddGetMoveRemove) {
  Result r = Cli({"scene", "add", "cli_crate", "--box", "0.1,0.2,0.3", "--pose", "2,2,0.5"});
  ASSERT_EQ(r.code, 0) << Describe(r);
  EXPECT_TRUE(Has(r.out, "scene version")) << Describe(r);

  r = Cli({"scene", "get", "--json", "--summary"});
  ASSERT_EQ(r.code, 0) << Describe(r);
  auto scene = Json(r);
  bool found = false;
  for (const auto& o : scene["objects"]) found = found || o["name"] == "cli_crate";
  EXPECT_TRUE(found) << r.out;

  r = Cli({"scene", "get"});
  ASSERT_EQ(r.code, 0) << Describe(r);
  EXPECT_TRUE(Has(r.out, "cli_crate") && Has(r.out, "box 0.1 x 0.2 x 0.3")) << Describe(r);

  r = Cli({"scene", "move", "cli_crate", "--pose", "2,-2,0.5"});
  EXPECT_EQ(r.code, 0) << Describe(r);

  r = Cli({"scene", "remove", "cli_crate"});
  ASSERT_EQ(r.code, 0) << Describe(r);
  r = Cli({"scene", "get", "--json", "--summary"});
  ASSERT_EQ(r.code, 0) << Describe(r);
  for (const auto& o : Json(r)["objects"]) EXPECT_NE(o["name"], "cli_crate");

  // Removing it again: the server's NOT_FOUND names the object.
  r = Cli({"scene", "remove", "cli_crate"});
  EXPECT_EQ(r.code, 3) << Describe(r);
  EXPECT_TRUE(Has(r.err, "NOT_FOUND") && Has(r.err, "cli_crate")) << Describe(r);

  r = Cli({"scene", "version"});
  EXPECT_EQ(r.code, 0) << Describe(r);
  r = Cli({"scene", "padding"});
  EXPECT_EQ(r.code, 0) << Describe(r);
  EXPECT_TRUE(Has(r.out, "planning margin")) << Describe(r);
}

TEST_F(CliTest, SceneApplyFileAndPointCloud) {
  const std::string dir = test::MakeTempDir("synergos-cli-files");
  std::ofstream(dir + "/diff.json") << R"({"changes": [{"add": {"object": {"name": "cli_ball",
      "pose": {"position": {"x": 3, "y": 0, "z": 1}, "orientation": {"w": 1}},
      "shapes": [{"geometry": {"sphere": {"radius": 0.1}}}]}}}, {"remove": {"name": "cli_ball"}}]})";
  Result r = Cli({"scene", "apply", dir + "/diff.json"});
  EXPECT_EQ(r.code, 0) << Describe(r);
  EXPECT_TRUE(Has(r.out, "2 changes")) << Describe(r);

  std::ofstream(dir + "/bad.json") << R"({"changes": [{"ad": {}}]})";
  r = Cli({"scene", "apply", dir + "/bad.json"});
  EXPECT_EQ(r.code, 2) << Describe(r);
  EXPECT_TRUE(Has(r.err, "bad.json")) << Describe(r);

  std::ofstream(dir + "/cloud.xyz") << "# a wall far in front\n3.0 -0.2 1.0\n3.0 0.0 1.0\n3.0 0.2 1.2\n";
  r = Cli({"scene", "cloud", dir + "/cloud.xyz", "--sensor-pose", "0,0,1.5", "--octree", "cli_octree"});
  EXPECT_EQ(r.code, 0) << Describe(r);
  EXPECT_TRUE(Has(r.out, "3 points inserted")) << Describe(r);
  r = Cli({"scene", "clear", "--min", "2.5,-1,0", "--max", "3.5,1,2", "--octree", "cli_octree"});
  EXPECT_EQ(r.code, 0) << Describe(r);
  EXPECT_TRUE(Has(r.out, "voxels cleared")) << Describe(r);
  std::system(("rm -rf '" + dir + "'").c_str());
}

TEST_F(CliTest, ModelsListPutGetDelete) {
  Result r = Cli({"models", "list"});
  ASSERT_EQ(r.code, 0) << Describe(r);
  EXPECT_TRUE(Has(r.out, "assembly")) << Describe(r);  // a shipped default

  r = Cli({"models", "list", "--json"});
  ASSERT_EQ(r.code, 0) << Describe(r);
  const auto list = Json(r);
  ASSERT_GE(list["models"].size(), 1u);

  const std::string shipped = std::string(SYNERGOS_TEST_ROBOTS_DIR) + "/madar/models/lego_task1.synm";
  r = Cli({"models", "put", "cli_copy", shipped});
  ASSERT_EQ(r.code, 0) << Describe(r);
  EXPECT_TRUE(Has(r.out, "added cli_copy")) << Describe(r);
  r = Cli({"models", "put", "cli_copy", shipped});  // exists, no --replace
  EXPECT_EQ(r.code, 3) << Describe(r);
  EXPECT_TRUE(Has(r.err, "FAILED_PRECONDITION")) << Describe(r);

  r = Cli({"models", "get", "cli_copy"});
  EXPECT_EQ(r.code, 0) << Describe(r);
  EXPECT_TRUE(Has(r.out, "cli_copy")) << Describe(r);

  r = Cli({"likeness", "cli_copy", "lego_task1", "--json"});
  ASSERT_EQ(r.code, 0) << Describe(r);
  EXPECT_NEAR(Json(r)["likeness"].get<double>(), 1.0, 1e-9);  // the same basis

  r = Cli({"models", "delete", "cli_copy"});
  EXPECT_EQ(r.code, 0) << Describe(r);
  r = Cli({"models", "get", "cli_copy"});
  EXPECT_EQ(r.code, 3) << Describe(r);
  EXPECT_TRUE(Has(r.err, "cli_copy")) << Describe(r);

  r = Cli({"models", "reload"});
  EXPECT_EQ(r.code, 0) << Describe(r);
}

TEST_F(CliTest, EvaluateShortPath) {
  // home, then home with the left shoulder pan 0.1 rad further.
  const std::string moved = "0.1,-2.183,1.864,-0.629,1.046,-0.959";
  Result r = Cli({"evaluate", "--group", "left_arm", "--point", "home", "--point", moved});
  ASSERT_EQ(r.code, 0) << Describe(r);
  EXPECT_TRUE(Has(r.out, "valid:") && Has(r.out, "yes")) << Describe(r);

  r = Cli({"--json", "evaluate", "--group", "left_arm", "--point", "home", "--point", moved});
  ASSERT_EQ(r.code, 0) << Describe(r);
  const auto j = Json(r);
  EXPECT_EQ(j["valid"], true);
  EXPECT_NEAR(j["length"].get<double>(), 0.1, 1e-6);

  // A point outside the joint limits: an invalid path, exit 1.
  r = Cli({"evaluate", "--group", "left_arm", "--point", "home", "--point", "7,-2.183,1.864,-0.629,1.046,-0.959"});
  EXPECT_EQ(r.code, 1) << Describe(r);
  EXPECT_TRUE(Has(r.out, "JOINT_LIMIT")) << Describe(r);

  // Wrong size: the server's INVALID_ARGUMENT names the field.
  r = Cli({"evaluate", "--group", "left_arm", "--point", "0.1,0.2"});
  EXPECT_EQ(r.code, 3) << Describe(r);
  EXPECT_TRUE(Has(r.err, "INVALID_ARGUMENT") && Has(r.err, "path")) << Describe(r);
}

TEST_F(CliTest, BadUsageExitsTwo) {
  Result r = Cli({"robot", "info", "--bogus"});
  EXPECT_EQ(r.code, 2) << Describe(r);
  EXPECT_TRUE(Has(r.err, "--bogus")) << Describe(r);

  r = Cli({"robot", "ik", "--group", "left_arm", "--pose", "1,2"});
  EXPECT_EQ(r.code, 2) << Describe(r);
  EXPECT_TRUE(Has(r.err, "--pose")) << Describe(r);

  r = Cli({"plan", "--request", "/nonexistent/plan.json"});
  EXPECT_EQ(r.code, 2) << Describe(r);
  EXPECT_TRUE(Has(r.err, "plan.json")) << Describe(r);

  r = Cli({"--json", "scene", "add", "x"});  // no shape: usage, as JSON on stdout too
  EXPECT_EQ(r.code, 2) << Describe(r);
  EXPECT_EQ(Json(r)["error"]["code"], "USAGE");

  r = RunCli({});
  EXPECT_EQ(r.code, 2) << Describe(r);

  r = RunCli({"plan", "--help"});
  EXPECT_EQ(r.code, 0) << Describe(r);
  EXPECT_TRUE(Has(r.out, "Examples:") && Has(r.out, "synergos plan --group arms")) << Describe(r);
  r = RunCli({"--help"});
  EXPECT_EQ(r.code, 0) << Describe(r);
  EXPECT_TRUE(Has(r.out, "Exit codes:")) << Describe(r);
}

TEST_F(CliTest, UnknownGroupExitsThreeNamingTheField) {
  Result r = Cli({"robot", "groups", "left_armm"});
  EXPECT_EQ(r.code, 3) << Describe(r);
  EXPECT_TRUE(Has(r.err, "NOT_FOUND") && Has(r.err, "group") && Has(r.err, "left_armm")) << Describe(r);

  r = Cli({"--json", "robot", "ik", "--group", "left_armm", "--pose", "0.5,0.3,1"});
  EXPECT_EQ(r.code, 3) << Describe(r);
  const auto j = Json(r);
  EXPECT_EQ(j["error"]["code"], "NOT_FOUND");
  EXPECT_TRUE(Has(j["error"]["message"].get<std::string>(), "group")) << r.out;
}

TEST(CliNoServer, ServerDownExitsFour) {
  const std::string address = "127.0.0.1:" + std::to_string(ClosedPort());
  Result r = RunCli({"--server", address, "health"});
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_TRUE(Has(r.err, "UNAVAILABLE") && Has(r.err, address)) << r.err;
  r = RunCli({"--server", address, "--json", "robot", "info"});
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["error"]["code"], "UNAVAILABLE");
  r = RunCli({"health", "--wait", "--timeout", "0.3"}, {"SYNERGOS_SERVER=" + address});
  EXPECT_EQ(r.code, 4) << r.err;
}

// Plan lands in the server in parallel: a solved plan (exit 0), a negative outcome of the planner
// (exit 1, e.g. UNREACHABLE with its reason) and UNIMPLEMENTED (exit 5) are all accepted, each with
// well-formed output. The CLI is under test here, not the planner.
void ExpectPlanOutcome(const Result& r, const std::string& what) {
  ASSERT_TRUE(r.code == 0 || r.code == 1 || r.code == 5) << what << "\nexit " << r.code << "\n" << r.out << "\n" << r.err;
  if (r.code == 5) {
    EXPECT_TRUE(Has(r.err, "UNIMPLEMENTED") && Has(r.err, "Planning.")) << r.err;
  } else {
    EXPECT_TRUE(Has(r.out, "status:") && Has(r.out, "path:") && Has(r.out, "seed:")) << r.out;
    EXPECT_EQ(Has(r.out, "status:            SUCCESS"), r.code == 0) << r.out;
    EXPECT_TRUE(Has(r.out, "seed:              7")) << r.out;
  }
}

TEST_F(CliTest, PlanSolvedOrUnimplemented) {
  Result r = Cli({"plan", "--group", "arms", "--start", "home", "--goal", "ready", "--planner", "zos_rrtconnect",
                  "--model", "auto", "--time", "1", "--instances", "2", "--seed", "7"});
  ExpectPlanOutcome(r, "plan from flags");

  // The README's demonstration plan, unary, as JSON; the request file's id is kept.
  r = Cli({"--json", "plan", "--request", std::string(SYNERGOS_CLI_EXAMPLES_DIR) + "/demo_plan.json", "--unary"});
  ASSERT_TRUE(r.code == 0 || r.code == 1 || r.code == 5) << "exit " << r.code << "\n" << r.out << "\n" << r.err;
  const auto j = Json(r);
  if (r.code == 5) {
    EXPECT_EQ(j["error"]["code"], "UNIMPLEMENTED");
    EXPECT_EQ(j["error"]["rpc"], "Planning.Plan");
  } else {
    EXPECT_EQ(j["header"]["request_id"], "demo-plan");
    EXPECT_EQ(j["result"]["seed"], "7");
    EXPECT_EQ(j["result"]["status"]["code"] == "SUCCESS", r.code == 0) << r.out;
    if (r.code == 0) {
      EXPECT_GE(j["result"]["trajectory"]["points"].size(), 2u);
    }
  }
}

// The plan's own padding and allowed contacts, the timed trajectory and the planner list.
TEST_F(CliTest, PlanPaddingAllowedContactsAndTrajectory) {
  const std::vector<std::string> demo = {"plan",  "--group",     "arms",       "--start", "home", "--goal",
                                         "ready", "--planner",   "rrtconnect", "--model", "none", "--time",
                                         "5",     "--instances", "2",          "--seed",  "7"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> all = demo;
    all.insert(all.end(), extra.begin(), extra.end());
    return Cli(all);
  };
  Result r = with({"--trajectory", "--rate", "50", "--velocity-scaling", "0.5"});
  ASSERT_EQ(r.code, 0) << Describe(r);
  EXPECT_TRUE(Has(r.out, "trajectory") && Has(r.out, "at 50 Hz, duration")) << Describe(r);
  EXPECT_TRUE(Has(r.out, "t=  0.0200")) << Describe(r);  // the second point of the 50 Hz samples
  r = with({"--json", "--no-timing"});
  ASSERT_EQ(r.code, 0) << Describe(r);
  const auto j = Json(r);
  EXPECT_GE(j["result"]["trajectory"]["points"].size(), 2u);
  EXPECT_FALSE(j["result"].contains("timed_trajectory")) << r.out;  // an unset message is left out

  // 0.3 m of padding for this plan only: the arms at home are closer than that to the body.
  r = with({"--padding", "0.3"});
  EXPECT_EQ(r.code, 1) << Describe(r);
  EXPECT_TRUE(Has(r.out, "UNREACHABLE")) << Describe(r);
  r = Cli({"scene", "padding", "--json"});
  ASSERT_EQ(r.code, 0) << Describe(r);
  EXPECT_TRUE(Has(r.out, "0.01")) << Describe(r);
  r = with({"--padding", "0.3,0.4"});
  EXPECT_EQ(r.code, 3) << Describe(r);
  EXPECT_TRUE(Has(r.err, "padding.validation_margin")) << Describe(r);
  r = with({"--padding", "a,b,c"});
  EXPECT_EQ(r.code, 2) << Describe(r);

  r = with({"--allow", "left_palm_link:no_such_object"});
  EXPECT_EQ(r.code, 3) << Describe(r);
  EXPECT_TRUE(Has(r.err, "allowed_collisions[0]")) << Describe(r);
  r = with({"--allow", "left_palm_link:*"});
  EXPECT_EQ(r.code, 0) << Describe(r);

  r = Cli({"plan", "--group", "arms", "--goal", "ready", "--planner", "warp_drive", "--model", "none"});
  EXPECT_EQ(r.code, 3) << Describe(r);
  EXPECT_TRUE(Has(r.err, "fos_bkpiece") && Has(r.err, "rrtconnect")) << Describe(r);
}

// A task goal: the objects the hands carry are printed, and bound to other scene objects on request.
TEST_F(CliTest, PlanTaskPrintsTheCarriedObjects) {
  const std::vector<std::string> plan = {"plan",    "--group",     "arms",      "--task",     "pouring",
                                         "--model", "none",        "--planner", "rrtconnect", "--time",
                                         "1",       "--instances", "2",         "--seed",     "3"};
  auto with = [&](std::vector<std::string> extra, bool json = false) {
    std::vector<std::string> all = plan;
    all.insert(all.end(), extra.begin(), extra.end());
    if (json) all.insert(all.begin(), "--json");
    return Cli(all);
  };
  Result r = with({});
  ASSERT_TRUE(r.code == 0 || r.code == 1) << Describe(r);
  EXPECT_TRUE(
      Has(r.out, "carried") &&
      Has(r.out,
          "bottle in the left hand (grasp bottle_side_wrap, on left_flange; scene object 'bottle' carried)"))
      << Describe(r);
  EXPECT_TRUE(Has(r.out, "glass in the right hand (grasp glass_side_wrap, on right_flange;")) << Describe(r);

  r = with({"--task-object", "bottle=assembly_can"}, true);
  ASSERT_TRUE(r.code == 0 || r.code == 1) << Describe(r);
  const auto j = Json(r);
  ASSERT_EQ(j["result"]["carried_objects"].size(), 2u) << r.out;
  EXPECT_EQ(j["result"]["carried_objects"][0]["object"], "bottle");
  EXPECT_EQ(j["result"]["carried_objects"][0]["scene_object"], "assembly_can");
  EXPECT_EQ(j["result"]["carried_objects"][0]["attached"]["link"], "left_flange");

  r = with({"--task-object", "nope=table"});
  EXPECT_EQ(r.code, 3) << Describe(r);
  EXPECT_TRUE(Has(r.err, "goal.task.scene_objects[nope]")) << Describe(r);
  r = Cli({"plan", "--group", "arms", "--goal", "ready", "--task-object", "bottle=table"});
  EXPECT_EQ(r.code, 2) << Describe(r);
  EXPECT_TRUE(Has(r.err, "--task-object")) << Describe(r);
}

TEST_F(CliTest, YamlRequestFilesWhenSupported) {
  const std::string dir = test::MakeTempDir("synergos-cli-yaml");
  std::ofstream(dir + "/eval.yaml") << "group: left_arm\npath:\n  points:\n"
                                       "    - positions: [0.0, -2.183, 1.864, -0.629, 1.046, -0.959]\n"
                                       "    - positions: [0.1, -2.183, 1.864, -0.629, 1.046, -0.959]\n"
                                       "compute_clearance: false\n";
  const bool yaml = Has(RunCli({"--help"}).out, "or YAML");
  Result r = Cli({"evaluate", "--request", dir + "/eval.yaml"});
  if (yaml) {
    EXPECT_EQ(r.code, 0) << Describe(r);
    EXPECT_TRUE(Has(r.out, "yes")) << Describe(r);
  } else {
    EXPECT_EQ(r.code, 2) << Describe(r);
    EXPECT_TRUE(Has(r.err, "YAML")) << Describe(r);
  }
  std::system(("rm -rf '" + dir + "'").c_str());
}

}  // namespace
}  // namespace synergos
