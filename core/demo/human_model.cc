#include "core/demo/human_model.h"

#include <algorithm>
#include <cmath>

#include "core/common/error.h"

namespace synergos::demo {

namespace {

// Winter (2009), "Biomechanics and motor control of human movement", segment lengths as
// fractions of stature H: upper arm 0.186, forearm 0.146, hand 0.108, shoulder height 0.818,
// hip (greater trochanter) 0.530. The distance between the glenohumeral centres is taken as
// 0.20 H (the biacromial breadth, about 0.23-0.26 H, less the acromion-to-joint-centre offsets);
// palm = 0.55 of the hand length.
Subject FromStature(const std::string& name, const std::string& description, double h) {
  Subject s;
  s.name = name;
  s.description = description;
  s.stature = h;
  s.shoulder_width = 0.20 * h;
  s.upper_arm = 0.186 * h;
  s.forearm = 0.146 * h;
  s.hand = 0.108 * h;
  s.palm = 0.55 * s.hand;
  s.shoulder_height = 0.818 * h;
  s.hip_height = 0.530 * h;
  return s;
}

}  // namespace

const std::vector<Subject>& StandardSubjects() {
  static const std::vector<Subject> kSubjects = {
      FromStature("P05F", "5th-percentile adult female (stature 1.52 m)", 1.52),
      FromStature("P50M", "50th-percentile adult male (stature 1.755 m)", 1.755),
      FromStature("P95M", "95th-percentile adult male (stature 1.87 m)", 1.87),
  };
  return kSubjects;
}

const Subject& FindSubject(const std::string& name) {
  for (const Subject& s : StandardSubjects()) {
    if (s.name == name) return s;
  }
  throw NotFound("no standard subject '" + name + "' (expected P05F, P50M or P95M)");
}

void ValidateSubject(const Subject& s) {
  const std::pair<const char*, double> fields[] = {
      {"stature", s.stature},       {"shoulder_width", s.shoulder_width}, {"upper_arm", s.upper_arm},
      {"forearm", s.forearm},       {"hand", s.hand},                     {"palm", s.palm},
      {"shoulder_height", s.shoulder_height}, {"hip_height", s.hip_height}};
  for (const auto& [name, v] : fields) {
    if (!std::isfinite(v) || v <= 0) {
      throw InvalidArgument("subject '" + s.name + "'." + name,
                            "expected a positive length in metres, got " + std::to_string(v));
    }
  }
  if (s.name.empty()) throw InvalidArgument("subject.name", "expected a subject name");
}

Eigen::Vector3d ShoulderPoint(const Subject& subject, Side side) {
  return Eigen::Vector3d(0, (side == Side::kLeft ? 0.5 : -0.5) * subject.shoulder_width, 0);
}

double RobotToHumanScale(const Subject& subject) { return subject.reach() / kMadarArmReach; }

Eigen::Isometry3d RobotBaseToHuman(const Subject& subject, const Eigen::Isometry3d& pose_in_base) {
  Eigen::Isometry3d out = pose_in_base;
  out.translation() =
      RobotToHumanScale(subject) * (pose_in_base.translation() - Eigen::Vector3d(0, 0, kMadarShoulderHeight));
  return out;
}

Eigen::Isometry3d RestHandPose(const Subject& subject, Side side) {
  const double out = side == Side::kLeft ? 1.0 : -1.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  // Hand frame: x distal (down), z dorsal (outwards), y = z x x. Thumb forward for both hands.
  const Eigen::Vector3d x(0, 0, -1), z(0, out, 0);
  pose.linear().col(0) = x;
  pose.linear().col(1) = z.cross(x);
  pose.linear().col(2) = z;
  const Eigen::Vector3d dir = Eigen::Vector3d(0.15, 0.05 * out, -1.0).normalized();
  pose.translation() = ShoulderPoint(subject, side) + 0.95 * subject.reach() * dir;
  return pose;
}

ArmSolution SolveElbow(const Subject& subject, Side side, const Eigen::Vector3d& shoulder,
                       const Eigen::Vector3d& wrist, double swivel) {
  const double a = subject.upper_arm, b = subject.forearm;
  const double d_min = 1.02 * std::abs(a - b) + 0.02;
  const double d_max = 0.995 * (a + b);
  ArmSolution out;
  Eigen::Vector3d v = wrist - shoulder;
  double d = v.norm();
  Eigen::Vector3d n = d > 1e-9 ? Eigen::Vector3d(v / d) : Eigen::Vector3d(1, 0, 0);
  if (d < d_min || d > d_max) {
    d = std::clamp(d, d_min, d_max);
    out.moved = true;
  }
  out.wrist = shoulder + d * n;
  const double cos_alpha = std::clamp((a * a + d * d - b * b) / (2 * a * d), -1.0, 1.0);
  const double r = a * std::sqrt(1.0 - cos_alpha * cos_alpha);
  const Eigen::Vector3d centre = shoulder + a * cos_alpha * n;
  Eigen::Vector3d g = Eigen::Vector3d(-0.3, 0, -1).normalized();
  Eigen::Vector3d u = g - g.dot(n) * n;
  if (u.norm() < 1e-6) {
    // NOTE: the wrist lies straight down-and-back from the shoulder: the lowest point is not
    // defined, take "backwards" as the reference instead.
    g = Eigen::Vector3d(-1, 0, 0);
    u = g - g.dot(n) * n;
  }
  u.normalize();
  const Eigen::Vector3d w = n.cross(u);  // +y for a left arm reaching forward
  const double s = side == Side::kLeft ? swivel : -swivel;
  out.elbow = centre + r * (std::cos(s) * u + std::sin(s) * w);
  return out;
}

double HumanSwivel(double base, const Eigen::Vector3d& shoulder, const Eigen::Vector3d& wrist) {
  const Eigen::Vector3d v = wrist - shoulder;
  const double n = v.norm();
  if (n < 1e-9) return base;
  const double elevation = std::asin(std::clamp(v.z() / n, -1.0, 1.0));
  // A smooth max(0, elevation): softplus with a 0.05 rad knee.
  const double knee = 0.05;
  const double lifted = knee * std::log1p(std::exp(elevation / knee));
  return base + 0.5 * lifted;
}

const std::vector<std::string>& HumanHandJointNames() {
  static const std::vector<std::string> kNames = {
      "thumb_cmc_abduction", "thumb_cmc_opposition", "thumb_mcp_flexion",  "thumb_ip_flexion",
      "index_abduction",     "index_mcp_flexion",    "index_pip_flexion",  "index_dip_flexion",
      "middle_abduction",    "middle_mcp_flexion",   "middle_pip_flexion", "middle_dip_flexion",
      "ring_abduction",      "ring_mcp_flexion",     "ring_pip_flexion",   "ring_dip_flexion",
      "little_abduction",    "little_mcp_flexion",   "little_pip_flexion", "little_dip_flexion"};
  return kNames;
}

}  // namespace synergos::demo
