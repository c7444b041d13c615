#include "core/mapping/hand_mapper.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/check.h"
#include "core/common/error.h"
#include "core/mapping/minimise.h"

namespace synergos::mapping {
namespace {

// Human model segment lengths (m). The fingers use the Allegro's own phalanges, so that the
// fingertip mapping compares shape, not size (docs/mapping.md).
constexpr double kFingerKnuckle = 0.0164;  // finger base to the MCP (both joints of the model)
constexpr double kFingerSegments[3] = {0.054, 0.0384, 0.0267};
constexpr double kThumbSegments[2] = {0.0514, 0.0423};

const char* kFingerNames[3] = {"index", "middle", "ring"};

Eigen::Matrix3d Rot(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

}  // namespace

HandMapper::HandMapper(robot::RobotModelPtr robot, Side side, HandMappingParams params)
    : robot_(std::move(robot)), side_(side), params_(params), kinematics_(robot_) {
  if (params_.max_evaluations < 10 || params_.max_evaluations > 100000) {
    throw InvalidArgument("params.hand.max_evaluations",
                          "expected 10..100000, got " + std::to_string(params_.max_evaluations));
  }
  if (!(params_.xtol_rad > 0.0 && params_.xtol_rad <= 0.1)) {
    throw InvalidArgument("params.hand.xtol_rad", "expected (0, 0.1], got " + std::to_string(params_.xtol_rad));
  }
  const std::string s = SideName(side);
  group_ = &robot_->FindGroup(s + "_hand");
  if (group_->variables.size() != 16) {
    throw InvalidArgument(s + "_hand", "expected a 16-joint Allegro hand group, got " +
                                           std::to_string(group_->variables.size()) + " joints");
  }
  auto group_index = [&](const std::string& joint) {
    const int v = robot_->FindVariable(joint);
    const auto it = std::find(group_->variables.begin(), group_->variables.end(), v);
    if (it == group_->variables.end()) throw NotFound(joint + " is not in group " + s + "_hand");
    return static_cast<int>(it - group_->variables.begin());
  };
  const int human_flexions[3][3] = {{kIndexMcpFlexion, kIndexPipFlexion, kIndexDipFlexion},
                                    {kMiddleMcpFlexion, kMiddlePipFlexion, kMiddleDipFlexion},
                                    {kRingMcpFlexion, kRingPipFlexion, kRingDipFlexion}};
  for (int f = 0; f < 3; ++f) {
    for (int j = 0; j < 3; ++j) {
      joint_to_joint_.push_back(
          {group_index(s + "_" + kFingerNames[f] + "_" + std::to_string(j + 1) + "_joint"),
           human_flexions[f][j]});
    }
    fingertip_joints_[f] = group_index(s + "_" + kFingerNames[f] + "_0_joint");
  }
  joint_to_joint_.push_back({group_index(s + "_thumb_2_joint"), kThumbMcpFlexion});
  joint_to_joint_.push_back({group_index(s + "_thumb_3_joint"), kThumbIpFlexion});
  fingertip_joints_[3] = group_index(s + "_thumb_0_joint");
  fingertip_joints_[4] = group_index(s + "_thumb_1_joint");

  palm_link_ = robot_->FindLink(s + "_palm_link");
  tip_links_[0] = robot_->FindLink(s + "_thumb_tip_link");
  for (int f = 0; f < 3; ++f) tip_links_[f + 1] = robot_->FindLink(s + "_" + kFingerNames[f] + "_tip_link");

  lower_.resize(16);
  upper_.resize(16);
  for (int i = 0; i < 16; ++i) {
    const auto& lim = robot_->variables()[group_->variables[i]].limits;
    lower_[i] = lim.lower;
    upper_[i] = lim.upper;
  }
  open_ = Eigen::VectorXd::Zero(16);
  try {
    open_ = robot_->FindNamedState(s + "_hand_open").values;
  } catch (const NotFound&) {
    open_ = lower_.cwiseMax(Eigen::VectorXd::Zero(16)).cwiseMin(upper_);
  }
  state_ = robot_->HomeState();
  // Human model bases: the robot's finger and thumb base joints at zero.
  const Eigen::VectorXd zero_hand = Eigen::VectorXd::Zero(16).cwiseMax(lower_).cwiseMin(upper_);
  robot_->SetGroupValues(*group_, zero_hand, state_);
  for (int f = 0; f < 3; ++f) {
    const int link = robot_->FindLink(s + "_" + kFingerNames[f] + "_0_link");
    finger_base_[f] = kinematics_.RelativePose(state_, palm_link_, link).translation();
  }
  const int thumb_variable = group_->variables[fingertip_joints_[3]];
  const robot::Joint& thumb0 = robot_->joints()[robot_->variables()[thumb_variable].joint];
  thumb_base_ = thumb0.origin.translation();  // its parent is the palm
  // Metacarpal: the Allegro's thumb_0 joint to thumb_2 joint distance at the open hand (≈ 0.064 m).
  robot_->SetGroupValues(*group_, open_, state_);
  thumb_metacarpal_ = (kinematics_.RelativePose(state_, palm_link_, robot_->FindLink(s + "_thumb_2_link")).translation() -
                       thumb_base_).norm();
}

Fingertips HandMapper::HumanFingertips(const std::vector<double>& h) const {
  // Palm frame: x palmar (the Allegro grasp side), z distal, y towards the index on the right
  // hand. sigma = +1 (right) or −1 (left) is the radial (thumb side) sign along y.
  const double sigma = side_ == Side::kRight ? 1.0 : -1.0;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  Fingertips tips;
  const int abductions[3] = {kIndexAbduction, kMiddleAbduction, kRingAbduction};
  const int flexions[3][3] = {{kIndexMcpFlexion, kIndexPipFlexion, kIndexDipFlexion},
                              {kMiddleMcpFlexion, kMiddlePipFlexion, kMiddleDipFlexion},
                              {kRingMcpFlexion, kRingPipFlexion, kRingDipFlexion}};
  for (int f = 0; f < 3; ++f) {
    // MCP at the knuckle: abduction about the palm normal x (positive = radial), then flexion about
    // the lateral axis (positive = towards the palm, +x); PIP and DIP about the same axis.
    const Eigen::Matrix3d abd = Rot(x, -sigma * h[abductions[f]]);
    Eigen::Vector3d p = finger_base_[f] + kFingerKnuckle * z;
    double phi = 0.0;
    for (int j = 0; j < 3; ++j) {
      phi += h[flexions[f][j]];
      p += abd * Rot(y, phi) * (kFingerSegments[j] * z);
    }
    tips[f + 1] = p;
  }
  // Thumb: the CMC at the Allegro thumb base, the metacarpal at rest radial (sigma·y) in the palm
  // plane, like the Allegro thumb at its rest values. CMC palmar abduction swings it towards +x
  // about d0 × x; CMC opposition turns it about its own long axis (pronation); MCP and IP flex
  // about the palm normal carried along by those two rotations (at rest: towards the fingers, +z).
  const Eigen::Vector3d d0 = sigma * y;
  const Eigen::Matrix3d abd = Rot(d0.cross(x), h[kThumbCmcAbduction]);
  const Eigen::Vector3d d1 = abd * d0;
  const Eigen::Matrix3d r = Rot(d1, sigma * h[kThumbCmcOpposition]) * abd;
  const Eigen::Vector3d flex_axis = r * x;
  Eigen::Vector3d p = thumb_base_ + thumb_metacarpal_ * d1;
  double phi = 0.0;
  const int thumb_flexions[2] = {kThumbMcpFlexion, kThumbIpFlexion};
  for (int j = 0; j < 2; ++j) {
    phi += h[thumb_flexions[j]];
    p += Rot(flex_axis, sigma * phi) * (kThumbSegments[j] * d1);
  }
  tips[0] = p;
  return tips;
}

Fingertips HandMapper::RobotFingertips(const Eigen::VectorXd& hand) const {
  robot_->SetGroupValues(*group_, hand, state_);
  Fingertips tips;
  for (int f = 0; f < kMappedFingers; ++f) {
    tips[f] = kinematics_.RelativePose(state_, palm_link_, tip_links_[f]).translation();
  }
  return tips;
}

double HandMapper::FingertipCost(const Eigen::VectorXd& hand, const Fingertips& human) const {
  const Fingertips tips = RobotFingertips(hand);  // also writes `hand` into state_
  double c = 0.0;
  for (int f = 0; f < kMappedFingers; ++f) c += (tips[f] - human[f]).squaredNorm();
  if (checker_ != nullptr && checker_->InCollision(state_, *pairs_, collision::Margin::kNone)) {
    c += collision_penalty_;
  }
  return c;
}

void HandMapper::SetCollisionCheck(collision::CollisionChecker* checker, collision::PairSetPtr pairs,
                                   double penalty) {
  if (checker != nullptr && !pairs) throw InvalidArgument("pairs", "expected a pair set with the checker, got null");
  if (!(penalty > 0.0) || !std::isfinite(penalty)) {
    throw InvalidArgument("penalty", "expected a finite value > 0, got " + std::to_string(penalty));
  }
  checker_ = checker;
  pairs_ = std::move(pairs);
  collision_penalty_ = penalty;
}

HandMapping HandMapper::Map(const std::vector<double>& human, const Eigen::VectorXd& start,
                            const std::string& field, const Eigen::VectorXd* context) {
  if (static_cast<int>(human.size()) != kHumanHandJoints) {
    throw InvalidArgument(field, "expected " + std::to_string(kHumanHandJoints) +
                                     " human hand angles, got " + std::to_string(human.size()));
  }
  for (int i = 0; i < kHumanHandJoints; ++i) {
    RequireFinite(human[i], field + "." + HumanHandJointNames()[i]);
  }
  if (context != nullptr) {
    RequireSize(context->size(), robot_->num_variables(), field + ".context");
    RequireFinite(*context, field + ".context");
    state_ = *context;
  } else {
    state_ = robot_->HomeState();
  }
  HandMapping out;
  out.mapped = true;
  if (start.size() == 0) {
    out.q = open_;
  } else {
    RequireSize(start.size(), 16, field + ".start");
    RequireFinite(start, field + ".start");
    out.q = start.cwiseMax(lower_).cwiseMin(upper_);
  }
  // Rule 2 of Section 3.1.4: flexion/extension joint to joint, clamped to the Allegro limits.
  for (const JointToJoint& m : joint_to_joint_) {
    const double v = human[m.human_index];
    const double c = std::clamp(v, lower_[m.group_index], upper_[m.group_index]);
    if (c != v) out.clamped.emplace_back(HumanHandJointNames()[m.human_index]);
    out.q[m.group_index] = c;
  }
  // Rule 3: the remaining joints by fingertip positions (rule 1: the little finger is not used).
  const Fingertips target = HumanFingertips(human);
  auto tip_rms = [&](const Eigen::VectorXd& hand) {
    const Fingertips tips = RobotFingertips(hand);
    double c = 0.0;
    for (int f = 0; f < kMappedFingers; ++f) c += (tips[f] - target[f]).squaredNorm();
    return std::sqrt(c / kMappedFingers);
  };
  out.fingertip_error_start_m = tip_rms(out.q);
  out.fingertip_error_m = out.fingertip_error_start_m;
  if (!params_.fingertip_mapping) return out;

  std::vector<double> x(5), lb(5), ub(5), step(5);
  for (int k = 0; k < 5; ++k) {
    const int g = fingertip_joints_[k];
    x[k] = out.q[g];
    lb[k] = lower_[g];
    ub[k] = upper_[g];
    step[k] = std::min(0.2, 0.25 * (ub[k] - lb[k]));
  }
  Eigen::VectorXd hand = out.q;
  double best = 0.0;
  const std::vector<double> best_x = Minimise(
      x, lb, ub, step, params_.max_evaluations, params_.xtol_rad,
      [&](const double* v) {
        for (int k = 0; k < 5; ++k) hand[fingertip_joints_[k]] = v[k];
        return FingertipCost(hand, target);
      },
      best);
  for (int k = 0; k < 5; ++k) out.q[fingertip_joints_[k]] = best_x[k];
  out.fingertip_error_m = tip_rms(out.q);
  return out;
}

}  // namespace synergos::mapping
