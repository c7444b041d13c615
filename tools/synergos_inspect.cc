// synergos-inspect: loads a robot description and prints what the core makes of it: planning groups,
// named states, forward kinematics, a UR5 IK round trip and collision checks. The current main job
// of `deploy/run.sh`.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "core/collision/collision_checker.h"
#include "core/collision/collision_world.h"
#include "core/common/error.h"
#include "core/ik/ur5.h"
#include "core/robot/kinematics.h"
#include "core/robot/robot_model.h"
#include "core/scene/scene.h"

namespace {

constexpr const char* kUsage = R"(usage: synergos-inspect [options]

Loads a robot (default: the shipped MADAR) and prints its planning groups, named states, the pose of
each arm's flange, a closed-form UR5 IK round trip, and collision checks of a named state and of a
constructed self-collision.

options:
  --robots-dir DIR   folder holding <robot>/<robot>.urdf and <robot>.groups.xml
                     (default: $SYNERGOS_ROBOTS_DIR, else the source tree's robots/)
  --robot NAME       robot folder name (default: madar)
  --state NAME       named state to inspect (default: home)
  --scene FILE       scene file to check against (default: an empty scene)
  -h, --help         this text

exit codes: 0 success, 1 a check failed (the state collides), 2 bad arguments or input files
)";

struct Options {
  std::string robots_dir;
  std::string robot = "madar";
  std::string state = "home";
  std::string scene;
};

Options Parse(int argc, char** argv) {
  Options o;
  if (const char* env = std::getenv("SYNERGOS_ROBOTS_DIR")) o.robots_dir = env;
  if (o.robots_dir.empty()) o.robots_dir = SYNERGOS_DEFAULT_ROBOTS_DIR;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* flag) -> std::string {
      if (i + 1 >= argc) throw synergos::InvalidArgument(flag, "expected a value after the flag");
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (a == "--robots-dir") {
      o.robots_dir = value("--robots-dir");
    } else if (a == "--robot") {
      o.robot = value("--robot");
    } else if (a == "--state") {
      o.state = value("--state");
    } else if (a == "--scene") {
      o.scene = value("--scene");
    } else {
      throw synergos::InvalidArgument(a, "unknown option (see --help)");
    }
  }
  return o;
}

void PrintPose(const char* label, const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.linear());
  std::printf("  %-28s p = (%+.4f, %+.4f, %+.4f) m   q(w,x,y,z) = (%+.4f, %+.4f, %+.4f, %+.4f)\n", label,
              pose.translation().x(), pose.translation().y(), pose.translation().z(), q.w(), q.x(), q.y(),
              q.z());
}

int Run(const Options& o) {
  using namespace synergos;
  const std::string dir = o.robots_dir + "/" + o.robot + "/";
  const robot::RobotModelPtr model = robot::RobotModel::Load(dir + o.robot + ".urdf", dir + o.robot + ".groups.xml");
  std::printf("robot %s: %d joints, %zu links, description sha256 %s\n", model->name().c_str(),
              model->num_variables(), model->links().size(), model->description_hash().substr(0, 16).c_str());

  std::printf("\nplanning groups:\n");
  for (const auto& g : model->groups()) {
    std::printf("  %-16s %2zu joints: %s ... %s\n", g.name.c_str(), g.variables.size(),
                model->variables()[g.variables.front()].name.c_str(),
                model->variables()[g.variables.back()].name.c_str());
  }
  std::printf("\nnamed states:");
  for (const auto& s : model->named_states()) std::printf(" %s(%s)", s.name.c_str(), s.group.c_str());
  std::printf("\n");

  const robot::NamedState& named = model->FindNamedState(o.state);
  Eigen::VectorXd state = model->HomeState();
  model->SetGroupValues(model->FindGroup(named.group), named.values, state);

  robot::Kinematics kin(model);
  std::printf("\nforward kinematics at '%s' (base frame):\n", o.state.c_str());
  const int base_link = model->FindLink("base_link");
  for (const std::string side : {"left", "right"}) {
    const int flange = model->FindLink(side + "_flange");
    PrintPose((side + "_flange").c_str(), kin.RelativePose(state, base_link, flange));
    const int palm = model->FindLink(side + "_palm_link");
    PrintPose((side + "_palm_link").c_str(), kin.RelativePose(state, base_link, palm));
  }

  std::printf("\nUR5 inverse kinematics of the left flange at '%s':\n", o.state.c_str());
  const robot::Group& left_arm = model->FindGroup("left_arm");
  const ik::Vector6d q_arm = model->GetGroupValues(left_arm, state);
  const Eigen::Isometry3d target =
      kin.RelativePose(state, model->FindLink("left_arm_base_link"), model->FindLink("left_flange"));
  const ik::Ur5IkResult ik_result = ik::SolveUr5Ik(target);
  double worst = 0.0;
  for (const auto& s : ik_result.solutions) {
    worst = std::max(worst, (ik::Ur5ForwardKinematics(s.q).matrix() - target.matrix()).cwiseAbs().maxCoeff());
  }
  const auto nearest = ik::NearestSolution(ik_result, q_arm);
  std::printf("  %s: %zu solutions, worst pose error %.2e, nearest to the state differs by %.2e rad\n",
              ik::ToString(ik_result.status), ik_result.solutions.size(), worst,
              nearest ? (*nearest - q_arm).cwiseAbs().maxCoeff() : -1.0);

  const scene::ScenePtr scene = o.scene.empty() ? scene::Scene::Empty() : scene::Scene::Load(o.scene);
  const collision::CollisionWorldPtr world = collision::CollisionWorld::Build(model, scene);
  collision::CollisionChecker checker(world);
  std::printf("\ncollision checks (scene '%s', %d bodies, %zu enabled pairs, planning margin %.3f m):\n",
              o.scene.empty() ? "empty" : o.scene.c_str(), world->num_bodies(),
              collision::CollisionWorld::NumPairs(*world->AllPairs()), world->params().planning_margin);
  const auto contacts = checker.Contacts(state, *world->AllPairs(), collision::Margin::kPlanning);
  std::printf("  '%s': %s\n", o.state.c_str(), contacts.empty() ? "collision-free" : "IN COLLISION");
  for (const auto& c : contacts) std::printf("    %s -- %s\n", c.body_a.c_str(), c.body_b.c_str());

  // A constructed self-collision: fold the left elbow and raise the shoulder lift so that the hand
  // moves back into the body (the mirror image of the right-arm sweep in the collision tests), and
  // report the first contact.
  Eigen::VectorXd swept = state;
  const int lift = model->FindVariable("left_shoulder_lift_joint");
  const int elbow = model->FindVariable("left_elbow_joint");
  const double lift_target = -kPi - 1.5;
  const double elbow_target = -2.9;
  bool found = false;
  for (int k = 0; k <= 200 && !found; ++k) {
    const double f = k / 200.0;
    swept[lift] = state[lift] + (lift_target - state[lift]) * f;
    swept[elbow] = state[elbow] + (elbow_target - state[elbow]) * f;
    const auto c = checker.Contacts(swept, *world->AllPairs(), collision::Margin::kNone);
    if (!c.empty()) {
      std::printf("  left shoulder lift %+.3f, elbow %+.3f rad (%.0f %% of the sweep from '%s'): first contact %s -- %s\n",
                  swept[lift], swept[elbow], 100 * f, o.state.c_str(), c.front().body_a.c_str(),
                  c.front().body_b.c_str());
      found = true;
    }
  }
  if (!found) std::printf("  folding the left elbow and lift met no contact\n");
  return contacts.empty() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(Parse(argc, argv));
  } catch (const synergos::InvalidArgument& e) {
    std::fprintf(stderr, "synergos-inspect: %s\n", e.what());
  } catch (const synergos::NotFound& e) {
    std::fprintf(stderr, "synergos-inspect: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "synergos-inspect: %s\n", e.what());
  }
  return 2;
}
