// `synergos robot ...`: the Robot service (description, groups, named states, FK, IK).
#include <cstdio>
#include <iostream>

#include "cli/commands.h"
#include "cli/output.h"
#include "cli/values.h"

namespace synergos::cli {
namespace {

const char* TopologyName(v1::JointTopology t) {
  return t == v1::CONTINUOUS ? "continuous" : t == v1::BOUNDED ? "bounded" : "?";
}

v1::GetRobotResponse GetRobot(Session& s) {
  v1::GetRobotRequest req;
  s.Header(&req);
  req.set_robot(s.options().robot);
  return s.Call<v1::GetRobotResponse>(
      "Robot.GetRobot", [&](grpc::ClientContext* c, v1::GetRobotResponse* r) { return s.robot().GetRobot(c, req, r); });
}

int Info(Session& s) {
  const auto r = GetRobot(s);
  if (s.json()) {
    PrintJson(r);
    return kExitOk;
  }
  int actuated = 0;
  for (const auto& j : r.joints()) actuated += j.variable_index() >= 0 ? 1 : 0;
  std::vector<std::string> groups, states;
  for (const auto& g : r.groups()) groups.push_back(g.name() + " (" + std::to_string(g.joint_names_size()) + ")");
  for (const auto& n : r.named_states()) states.push_back(n.name() + " (" + n.group() + ")");
  Line("robot", r.name());
  Line("description sha256", r.description_sha256());
  Line("coordinates", std::to_string(r.variables_size()));
  Line("joints", std::to_string(r.joints_size()) + " (" + std::to_string(actuated) + " actuated)");
  Line("links", std::to_string(r.links_size()));
  Line("groups", Join(groups, ", "));
  Line("named states", Join(states, ", "));
  PrintHeader(s, r.header());
  return kExitOk;
}

void PrintGroup(const v1::GroupInfo& g) {
  std::cout << "group " << g.name() << ": " << g.joint_names_size() << " coordinates\n";
  std::printf("  %-3s %-28s %-10s %11s %11s %9s %7s\n", "#", "joint", "topology", "lower", "upper", "max vel", "weight");
  for (int i = 0; i < g.variables_size(); ++i) {
    const auto& v = g.variables(i);
    const double w = i < g.distance_weights_size() ? g.distance_weights(i) : 1.0;
    std::printf("  %-3d %-28s %-10s %11.5f %11.5f %9.4g %7.4g\n", i, v.name().c_str(), TopologyName(v.topology()),
                v.lower(), v.upper(), v.max_velocity(), w);
  }
  std::fflush(stdout);
}

int Groups(Session& s, const std::string& name) {
  if (name.empty()) {
    const auto r = GetRobot(s);
    if (s.json()) {
      v1::GetRobotResponse only;
      *only.mutable_header() = r.header();
      only.set_name(r.name());
      *only.mutable_groups() = r.groups();
      PrintJson(only);
      return kExitOk;
    }
    for (const auto& g : r.groups()) {
      std::vector<std::string> joints(g.joint_names().begin(), g.joint_names().end());
      std::cout << g.name() << " (" << g.joint_names_size() << "): "
                << (joints.size() > 8 ? Join({joints.begin(), joints.begin() + 8}, ", ") + ", ..." : Join(joints, ", "))
                << "\n";
    }
    PrintHeader(s, r.header());
    return kExitOk;
  }
  v1::GetGroupRequest req;
  s.Header(&req);
  req.set_robot(s.options().robot);
  req.set_group(name);
  const auto r = s.Call<v1::GetGroupResponse>(
      "Robot.GetGroup", [&](grpc::ClientContext* c, v1::GetGroupResponse* o) { return s.robot().GetGroup(c, req, o); });
  if (s.json()) {
    PrintJson(r);
    return kExitOk;
  }
  PrintGroup(r.group());
  PrintHeader(s, r.header());
  return kExitOk;
}

int States(Session& s, const std::string& name) {
  if (name.empty()) {
    const auto r = GetRobot(s);
    if (s.json()) {
      v1::GetRobotResponse only;
      *only.mutable_header() = r.header();
      only.set_name(r.name());
      *only.mutable_named_states() = r.named_states();
      PrintJson(only);
      return kExitOk;
    }
    for (const auto& n : r.named_states()) {
      std::cout << n.name() << " (" << n.group() << ", " << n.values().positions_size() << " values)\n";
    }
    PrintHeader(s, r.header());
    return kExitOk;
  }
  v1::GetNamedStateRequest req;
  s.Header(&req);
  req.set_robot(s.options().robot);
  req.set_name(name);
  const auto r = s.Call<v1::GetNamedStateResponse>(
      "Robot.GetNamedState",
      [&](grpc::ClientContext* c, v1::GetNamedStateResponse* o) { return s.robot().GetNamedState(c, req, o); });
  if (s.json()) {
    PrintJson(r);
    return kExitOk;
  }
  std::cout << "named state " << r.state().name() << " (group " << r.state().group() << ")\n";
  const auto& v = r.state().values();
  for (int i = 0; i < v.names_size() && i < v.positions_size(); ++i) {
    std::printf("  %-28s %11.6f\n", v.names(i).c_str(), v.positions(i));
  }
  std::fflush(stdout);
  PrintHeader(s, r.header());
  return kExitOk;
}

struct FkArgs {
  std::string state = "home";
  std::vector<std::string> links;
  std::string frame;
};

int Fk(Session& s, const FkArgs& a) {
  v1::ComputeFkRequest req;
  s.Header(&req);
  req.set_robot(s.options().robot);
  *req.mutable_state() = ResolveJointState(s, a.state, "--state");
  for (const auto& l : a.links) req.add_links(l);
  req.set_reference_link(a.frame);
  const auto r = s.Call<v1::ComputeFkResponse>(
      "Robot.ComputeFk", [&](grpc::ClientContext* c, v1::ComputeFkResponse* o) { return s.robot().ComputeFk(c, req, o); });
  if (s.json()) {
    PrintJson(r);
    return kExitOk;
  }
  std::cout << "link poses in " << r.reference_link() << " (state " << a.state << ")\n";
  for (const auto& p : r.poses()) std::printf("  %-26s %s\n", p.link().c_str(), FormatPose(p.pose()).c_str());
  std::fflush(stdout);
  PrintHeader(s, r.header());
  return kExitOk;
}

struct IkArgs {
  std::string group;
  std::string pose;
  std::string tip;
  std::string frame;
  std::string seed;
  bool all_copies = false;
  int max = 8;
};

int Ik(Session& s, const IkArgs& a) {
  v1::ComputeIkRequest req;
  s.Header(&req);
  req.set_robot(s.options().robot);
  req.set_group(a.group);
  req.set_tip_link(a.tip);
  *req.mutable_target() = ParsePose(a.pose, "--pose");
  req.set_reference_link(a.frame);
  if (!a.seed.empty()) *req.mutable_seed() = ResolveJointState(s, a.seed, "--seed");
  req.set_include_2pi_copies(a.all_copies);
  const auto r = s.Call<v1::ComputeIkResponse>(
      "Robot.ComputeIk", [&](grpc::ClientContext* c, v1::ComputeIkResponse* o) { return s.robot().ComputeIk(c, req, o); });
  const int code = r.status() == v1::IK_SOLVED ? kExitOk : kExitNegative;
  if (s.json()) {
    PrintJson(r);
    return code;
  }
  Line("status", v1::IkStatus_Name(r.status()) + (r.reason().empty() ? "" : ": " + r.reason()));
  Line("solutions", std::to_string(r.solutions_size()) + " within limits (" + std::to_string(r.num_base_solutions()) +
                        " base solutions)");
  for (int i = 0; i < r.solutions_size() && i < a.max; ++i) {
    const auto& sol = r.solutions(i);
    std::string flags;
    if (sol.wrist_singular()) flags += " wrist-singular";
    if (sol.shoulder_singular()) flags += " shoulder-singular";
    if (sol.elbow_singular()) flags += " elbow-singular";
    std::printf("  [%d] shoulder %+d wrist %+d elbow %+d  seed distance %.4g rad^2%s\n      %s\n", i, sol.shoulder(),
                sol.wrist(), sol.elbow(), sol.seed_distance(), flags.c_str(),
                FormatValues(sol.values().positions(), 5).c_str());
  }
  if (r.solutions_size() > a.max) std::printf("  ... %d more (--max, or --json for all)\n", r.solutions_size() - a.max);
  std::fflush(stdout);
  PrintHeader(s, r.header());
  return code;
}

}  // namespace

void AddRobotCommands(CLI::App& app, Commands& cmds) {
  Session& s = *cmds.session;
  CLI::App* robot = app.add_subcommand("robot", "The robot's description, groups, named states, FK and IK (Robot service)");
  robot->require_subcommand(1);
  robot->footer("Examples:\n  synergos robot info\n  synergos robot groups left_arm\n  synergos robot fk --state ready --link left_flange");

  CLI::App* info = robot->add_subcommand("info", "Summary of the robot: coordinates, joints, links, groups, named states");
  info->footer("Example:\n  synergos robot info --json | jq .groups[].name");
  cmds.On(info, [&s] { return Info(s); });

  auto group_name = std::make_shared<std::string>();
  CLI::App* groups = robot->add_subcommand("groups", "The planning groups, or one group's coordinates and limits");
  groups->add_option("group", *group_name, "a group name (e.g. left_arm); none: list every group");
  groups->footer("Examples:\n  synergos robot groups\n  synergos robot groups arms");
  cmds.On(groups, [&s, group_name] { return Groups(s, *group_name); });

  auto state_name = std::make_shared<std::string>();
  CLI::App* states = robot->add_subcommand("states", "The named states, or one named state's values");
  states->add_option("name", *state_name, "a named state (e.g. home, ready); none: list them");
  states->footer("Examples:\n  synergos robot states\n  synergos robot states ready");
  cmds.On(states, [&s, state_name] { return States(s, *state_name); });

  auto fk = std::make_shared<FkArgs>();
  CLI::App* fkc = robot->add_subcommand("fk", "Forward kinematics: link poses for a robot state");
  fkc->add_option("--state", fk->state,
                  "robot state: a named state, JOINT=VALUE,... over home, or all 47 values in order (default home)");
  fkc->add_option("--link", fk->links, "link whose pose to print (repeatable; default every link)");
  fkc->add_option("--frame", fk->frame, "frame of the poses: world (default) or a link name");
  fkc->footer(
      "Examples:\n  synergos robot fk --state ready --link left_flange --link right_flange\n"
      "  synergos robot fk --state left_shoulder_pan_joint=0.3 --link left_palm_link --frame torso_link");
  cmds.On(fkc, [&s, fk] { return Fk(s, *fk); });

  auto ik = std::make_shared<IkArgs>();
  CLI::App* ikc = robot->add_subcommand("ik", "Closed-form inverse kinematics of one UR5 arm (exit 1 when unreachable)");
  ikc->add_option("--group", ik->group, "group holding one arm: left_arm, right_arm, left_hand_arm, right_hand_arm")
      ->required();
  ikc->add_option("--pose", ik->pose, "target pose x,y,z[,qw,qx,qy,qz] of the tip link, m")->required();
  ikc->add_option("--tip", ik->tip, "tip link (default the arm's flange)");
  ikc->add_option("--frame", ik->frame, "frame of --pose: world (default) or a link");
  ikc->add_option("--seed", ik->seed, "state for the other coordinates and the nearest-solution order (default home)");
  ikc->add_flag("--all-copies", ik->all_copies, "also every 2 pi copy within the limits");
  ikc->add_option("--max", ik->max, "solutions to print (default 8; --json prints all)");
  ikc->footer(
      "Example (pose of left_flange at home, found with fk):\n"
      "  synergos robot ik --group left_arm --pose 0.4,0.3,1.2,0,1,0,0 --seed home");
  cmds.On(ikc, [&s, ik] { return Ik(s, *ik); });
}

}  // namespace synergos::cli
