// Robot service: the robot model's description, forward kinematics (core/robot/kinematics.h) and
// the closed-form UR5 inverse kinematics (core/ik/ur5.h).

#include <algorithm>
#include <cmath>

#include "core/common/angles.h"
#include "core/common/error.h"
#include "core/ik/ur5.h"
#include "core/robot/kinematics.h"
#include "server/convert.h"
#include "server/services.h"

namespace synergos::server {
namespace {

v1::JointTopology ToProto(robot::Topology t) {
  return t == robot::Topology::kContinuous ? v1::CONTINUOUS : v1::BOUNDED;
}

v1::JointKind ToProto(robot::JointKind k) {
  switch (k) {
    case robot::JointKind::kFixed: return v1::FIXED;
    case robot::JointKind::kRevolute: return v1::REVOLUTE;
    case robot::JointKind::kContinuous: return v1::CONTINUOUS_REVOLUTE;
    case robot::JointKind::kPrismatic: return v1::PRISMATIC;
  }
  return v1::JOINT_KIND_UNSPECIFIED;
}

v1::ShapeKind ToProto(robot::ShapeType t) {
  switch (t) {
    case robot::ShapeType::kSphere: return v1::SHAPE_SPHERE;
    case robot::ShapeType::kBox: return v1::SHAPE_BOX;
    case robot::ShapeType::kCylinder: return v1::SHAPE_CYLINDER;
    case robot::ShapeType::kCapsule: return v1::SHAPE_CAPSULE;
    case robot::ShapeType::kMesh: return v1::SHAPE_MESH;
  }
  return v1::SHAPE_KIND_UNSPECIFIED;
}

void VariableToProto(const robot::Variable& v, v1::VariableInfo* out) {
  out->set_name(v.name);
  out->set_topology(ToProto(v.topology));
  out->set_lower(v.limits.lower);
  out->set_upper(v.limits.upper);
  out->set_max_velocity(v.limits.max_velocity);
  out->set_max_acceleration(v.limits.max_acceleration);
}

void GroupToProto(const robot::RobotModel& robot, const robot::Group& g, v1::GroupInfo* out) {
  out->set_name(g.name);
  for (std::size_t i = 0; i < g.variables.size(); ++i) {
    const robot::Variable& v = robot.variables()[static_cast<std::size_t>(g.variables[i])];
    out->add_joint_names(v.name);
    out->add_distance_weights(i < g.distance_weights.size() ? g.distance_weights[i] : 1.0);
    VariableToProto(v, out->add_variables());
  }
}

void NamedStateToProto(const robot::RobotModel& robot, const robot::NamedState& s, v1::NamedStateInfo* out) {
  out->set_name(s.name);
  out->set_group(s.group);
  const robot::Group& g = robot.FindGroup(s.group);
  JointStateToProto(robot, g.variables, s.values, out->mutable_values());
}

// The 2π copy of `value` nearest to `target` that stays inside [lower, upper] (joints are bounded,
// never wrapped beyond their limits).
double NearestCopy(double value, double target, double lower, double upper) {
  double best = value;
  double best_d = std::abs(value - target);
  for (int k = -3; k <= 3; ++k) {
    const double c = value + k * kTwoPi;
    if (c < lower - 1e-12 || c > upper + 1e-12) continue;
    const double d = std::abs(c - target);
    if (d < best_d) {
      best = c;
      best_d = d;
    }
  }
  return best;
}

// The UR5 arm inside `group`: the prefix ("left" or "right") of the one `<side>_arm` group whose
// coordinates the group contains.
std::string ArmSide(const robot::RobotModel& robot, const robot::Group& group) {
  std::vector<std::string> sides;
  for (const char* side : {"left", "right"}) {
    const robot::Group* arm = nullptr;
    for (const robot::Group& g : robot.groups()) {
      if (g.name == std::string(side) + "_arm") arm = &g;
    }
    if (arm == nullptr) continue;
    const bool contained = std::all_of(arm->variables.begin(), arm->variables.end(), [&](int v) {
      return std::find(group.variables.begin(), group.variables.end(), v) != group.variables.end();
    });
    if (contained) sides.push_back(side);
  }
  if (sides.size() != 1) {
    throw InvalidArgument("group", "expected a group with exactly one UR5 arm (left_arm, right_arm, "
                                   "left_hand_arm, right_hand_arm), got '" + group.name + "' with " +
                                       std::to_string(sides.size()));
  }
  return sides[0];
}

}  // namespace

const RobotEntry& ServerState::Robot(const std::string& name) const {
  const std::string& key = name.empty() ? default_robot : name;
  const auto it = robots.find(key);
  if (it == robots.end()) throw NotFound("robot: no robot '" + key + "' (the server has '" + default_robot + "')");
  return it->second;
}

grpc::ServerUnaryReactor* RobotService::GetRobot(grpc::CallbackServerContext* ctx, const v1::GetRobotRequest* req,
                                                 v1::GetRobotResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Robot.GetRobot", req, resp,
                    [this](Call&, const v1::GetRobotRequest& r, v1::GetRobotResponse& out) {
    const robot::RobotModel& robot = *state_.Robot(r.robot()).model;
    out.set_name(robot.name());
    out.set_description_sha256(robot.description_hash());
    for (const robot::Variable& v : robot.variables()) VariableToProto(v, out.add_variables());
    for (const robot::Joint& j : robot.joints()) {
      v1::JointInfo* ji = out.add_joints();
      ji->set_name(j.name);
      ji->set_kind(ToProto(j.kind));
      if (j.parent_link >= 0) ji->set_parent_link(robot.links()[static_cast<std::size_t>(j.parent_link)].name);
      if (j.child_link >= 0) ji->set_child_link(robot.links()[static_cast<std::size_t>(j.child_link)].name);
      PoseToProto(j.origin, ji->mutable_origin());
      VectorToProto(j.axis, ji->mutable_axis());
      ji->set_variable_index(j.variable);
    }
    for (const robot::Link& l : robot.links()) {
      v1::LinkInfo* li = out.add_links();
      li->set_name(l.name);
      if (l.parent_joint >= 0) li->set_parent_joint(robot.joints()[static_cast<std::size_t>(l.parent_joint)].name);
      for (const robot::Shape& s : l.collision) {
        v1::LinkShape* ls = li->add_collision();
        ls->set_kind(ToProto(s.type));
        VectorToProto(s.size, ls->mutable_size());
        PoseToProto(s.origin, ls->mutable_origin());
      }
    }
    for (const robot::Group& g : robot.groups()) GroupToProto(robot, g, out.add_groups());
    for (const robot::NamedState& s : robot.named_states()) NamedStateToProto(robot, s, out.add_named_states());
  });
}

grpc::ServerUnaryReactor* RobotService::GetGroup(grpc::CallbackServerContext* ctx, const v1::GetGroupRequest* req,
                                                 v1::GetGroupResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Robot.GetGroup", req, resp,
                    [this](Call&, const v1::GetGroupRequest& r, v1::GetGroupResponse& out) {
    const robot::RobotModel& robot = *state_.Robot(r.robot()).model;
    GroupToProto(robot, FindGroup(robot, r.group(), "group"), out.mutable_group());
  });
}

grpc::ServerUnaryReactor* RobotService::GetNamedState(grpc::CallbackServerContext* ctx,
                                                      const v1::GetNamedStateRequest* req,
                                                      v1::GetNamedStateResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Robot.GetNamedState", req, resp,
                    [this](Call&, const v1::GetNamedStateRequest& r, v1::GetNamedStateResponse& out) {
    const robot::RobotModel& robot = *state_.Robot(r.robot()).model;
    if (r.name().empty()) throw InvalidArgument("name", "expected a named state, got an empty string");
    const robot::NamedState* found = nullptr;
    for (const robot::NamedState& s : robot.named_states()) {
      if (s.name == r.name()) found = &s;
    }
    if (found == nullptr) throw NotFound("name: robot '" + robot.name() + "' has no named state '" + r.name() + "'");
    NamedStateToProto(robot, *found, out.mutable_state());
    Eigen::VectorXd full = robot.HomeState();
    robot.SetGroupValues(robot.FindGroup(found->group), found->values, full);
    FullStateToProto(robot, full, out.mutable_full_state());
  });
}

grpc::ServerUnaryReactor* RobotService::ComputeFk(grpc::CallbackServerContext* ctx, const v1::ComputeFkRequest* req,
                                                  v1::ComputeFkResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Robot.ComputeFk", req, resp,
                    [this](Call&, const v1::ComputeFkRequest& r, v1::ComputeFkResponse& out) {
    const robot::RobotModelPtr& model = state_.Robot(r.robot()).model;
    const robot::RobotModel& robot = *model;
    const Eigen::VectorXd state = FullStateFromProto(robot, r.state(), "state", robot.HomeState());
    const std::string reference = r.reference_link().empty() ? std::string("world") : r.reference_link();
    const int ref = FindLink(robot, reference, "reference_link");
    std::vector<int> links;
    for (int i = 0; i < r.links_size(); ++i) {
      links.push_back(FindLink(robot, r.links(i), "links[" + std::to_string(i) + "]"));
    }
    if (links.empty()) {
      for (std::size_t i = 0; i < robot.links().size(); ++i) links.push_back(static_cast<int>(i));
    }
    robot::Kinematics kin(model);
    const std::vector<Eigen::Isometry3d>& poses = kin.ComputeLinkPoses(state);
    const Eigen::Isometry3d ref_inv = poses[static_cast<std::size_t>(ref)].inverse();
    for (int l : links) {
      v1::LinkPose* lp = out.add_poses();
      lp->set_link(robot.links()[static_cast<std::size_t>(l)].name);
      PoseToProto(ref_inv * poses[static_cast<std::size_t>(l)], lp->mutable_pose());
    }
    out.set_reference_link(reference);
  });
}

grpc::ServerUnaryReactor* RobotService::ComputeIk(grpc::CallbackServerContext* ctx, const v1::ComputeIkRequest* req,
                                                  v1::ComputeIkResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Robot.ComputeIk", req, resp,
                    [this](Call&, const v1::ComputeIkRequest& r, v1::ComputeIkResponse& out) {
    const robot::RobotModelPtr& model = state_.Robot(r.robot()).model;
    const robot::RobotModel& robot = *model;
    const robot::Group& group = FindGroup(robot, r.group(), "group");
    const std::string side = ArmSide(robot, group);
    const robot::Group& arm = robot.FindGroup(side + "_arm");
    if (!r.has_target()) throw InvalidArgument("target", "expected the wanted pose of the tip link");
    const Eigen::Isometry3d target = PoseFromProto(r.target(), "target");
    const Eigen::VectorXd seed = GroupStateFromProto(robot, group, r.seed(), "seed", robot.HomeState());

    const int flange = FindLink(robot, side + "_flange", "tip_link");
    const int arm_base = FindLink(robot, side + "_arm_base_link", "group");
    const int tip = r.tip_link().empty() ? flange : FindLink(robot, r.tip_link(), "tip_link");
    if (!IsCarriedBy(robot, tip, flange)) {
      throw InvalidArgument("tip_link", "expected '" + side + "_flange' or a link it carries, got '" +
                                            robot.links()[static_cast<std::size_t>(tip)].name + "'");
    }
    robot::Kinematics kin(model);
    const std::vector<Eigen::Isometry3d>& poses = kin.ComputeLinkPoses(seed);
    Eigen::Isometry3d world_from_ref = Eigen::Isometry3d::Identity();
    if (!r.reference_link().empty()) {
      world_from_ref = poses[static_cast<std::size_t>(FindLink(robot, r.reference_link(), "reference_link"))];
    }
    const Eigen::Isometry3d flange_from_tip =
        poses[static_cast<std::size_t>(flange)].inverse() * poses[static_cast<std::size_t>(tip)];
    const Eigen::Isometry3d world_flange = world_from_ref * target * flange_from_tip.inverse();
    Eigen::Isometry3d local = poses[static_cast<std::size_t>(arm_base)].inverse() * world_flange;
    // Products of rigid transforms drift from orthonormal by ~1e-16; the IK checks orthonormality.
    local.linear() = Eigen::Quaterniond(local.linear()).normalized().toRotationMatrix();

    // The arm's joints in chain order (joints are sorted parents first; the arm is one chain).
    std::vector<int> arm_vars = arm.variables;
    std::sort(arm_vars.begin(), arm_vars.end(), [&](int a, int b) {
      return robot.variables()[static_cast<std::size_t>(a)].joint < robot.variables()[static_cast<std::size_t>(b)].joint;
    });
    ik::Ur5IkOptions options;
    ik::Vector6d seed6;
    for (int j = 0; j < 6; ++j) {
      const robot::Variable& v = robot.variables()[static_cast<std::size_t>(arm_vars[static_cast<std::size_t>(j)])];
      options.lower[j] = v.limits.lower;
      options.upper[j] = v.limits.upper;
      seed6[j] = seed[arm_vars[static_cast<std::size_t>(j)]];
    }
    options.seed = seed6;
    options.include_2pi_copies = r.include_2pi_copies();
    const ik::Ur5IkResult result = ik::SolveUr5Ik(local, options);
    out.set_num_base_solutions(result.num_base_solutions);
    switch (result.status) {
      case ik::Ur5IkStatus::kSolved: out.set_status(v1::IK_SOLVED); break;
      case ik::Ur5IkStatus::kUnreachable:
        out.set_status(v1::IK_UNREACHABLE);
        out.set_reason("target: no configuration of '" + side + "_arm' reaches the pose");
        break;
      case ik::Ur5IkStatus::kOutsideLimits:
        out.set_status(v1::IK_OUTSIDE_LIMITS);
        out.set_reason("target: reachable, but no solution lies within the joint limits");
        break;
    }
    struct Ranked {
      ik::Ur5IkSolution s;
      double d;
    };
    std::vector<Ranked> ranked;
    for (ik::Ur5IkSolution s : result.solutions) {
      if (!options.include_2pi_copies) {
        for (int j = 0; j < 6; ++j) s.q[j] = NearestCopy(s.q[j], seed6[j], options.lower[j], options.upper[j]);
      }
      ranked.push_back({s, (s.q - seed6).squaredNorm()});
    }
    std::stable_sort(ranked.begin(), ranked.end(), [](const Ranked& a, const Ranked& b) { return a.d < b.d; });
    for (const Ranked& rk : ranked) {
      Eigen::VectorXd full = seed;
      for (int j = 0; j < 6; ++j) full[arm_vars[static_cast<std::size_t>(j)]] = rk.s.q[j];
      v1::IkSolution* sol = out.add_solutions();
      JointStateToProto(robot, group.variables, robot.GetGroupValues(group, full), sol->mutable_values());
      sol->set_shoulder(rk.s.shoulder);
      sol->set_wrist(rk.s.wrist);
      sol->set_elbow(rk.s.elbow);
      sol->set_wrist_singular(rk.s.wrist_singular);
      sol->set_shoulder_singular(rk.s.shoulder_singular);
      sol->set_elbow_singular(rk.s.elbow_singular);
      sol->set_seed_distance(rk.d);
    }
  });
}

}  // namespace synergos::server
