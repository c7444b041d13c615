#include "core/mapping/mapper.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

#include "core/collision/collision_checker.h"
#include "core/common/angles.h"
#include "core/common/check.h"
#include "core/common/error.h"
#include "core/ik/ur5.h"
#include "core/mapping/arm_points.h"
#include "core/mapping/hand_mapper.h"
#include "core/mapping/minimise.h"
#include "core/robot/kinematics.h"

namespace synergos::mapping {

const char* ToString(BaseMode mode) {
  switch (mode) {
    case BaseMode::kFixedGiven: return "fixed_given";
    case BaseMode::kFixedOptimised: return "fixed_optimised";
    case BaseMode::kMobile: return "mobile";
  }
  return "unknown";
}

const char* ToString(FailureReason reason) {
  switch (reason) {
    case FailureReason::kNone: return "none";
    case FailureReason::kUnreachable: return "unreachable";
    case FailureReason::kInCollision: return "in_collision";
    case FailureReason::kJointLimit: return "joint_limit";
  }
  return "unknown";
}

namespace {

using ik::Vector6d;
using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr int kSides = 2;
const Side kBothSides[kSides] = {Side::kLeft, Side::kRight};

std::string Num(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

void RequireRigid(const Matrix3d& r, const std::string& field) {
  RequireFinite(r, field);
  const double err = (r.transpose() * r - Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (err > 1e-6 || r.determinant() < 0.0) {
    throw InvalidArgument(field, "expected an orthonormal rotation with det +1, got max|RᵀR − I| = " +
                                     Num(err) + ", det " + Num(r.determinant()));
  }
}

void RequireRange(double v, double lo, double hi, const std::string& field, const std::string& range) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    throw InvalidArgument(field, "expected " + range + ", got " + Num(v));
  }
}

void RequirePositive(double v, const std::string& field) {
  if (!std::isfinite(v) || v <= 0.0) throw InvalidArgument(field, "expected a finite value > 0, got " + Num(v));
}

void ValidateParams(const MappingParams& p) {
  RequireFinite(p.base_pose, "params.base_pose");
  RequireFinite(p.human_in_world.matrix(), "params.human_in_world");
  RequireRigid(p.human_in_world.linear(), "params.human_in_world");
  if (!std::isfinite(p.robot_arm_length_m) || p.robot_arm_length_m < 0.0) {
    throw InvalidArgument("params.robot_arm_length_m", "expected >= 0 (0: from the ready state), got " +
                                                           Num(p.robot_arm_length_m));
  }
  if (!(p.rho > 0.0 && p.rho <= 1.0)) throw InvalidArgument("params.rho", "expected (0, 1], got " + Num(p.rho));
  double sum = 0.0;
  for (int j = 0; j < kArmPoints; ++j) {
    if (!std::isfinite(p.point_weights[j]) || p.point_weights[j] < 0.0) {
      throw InvalidArgument("params.point_weights[" + std::to_string(j) + "]",
                            "expected a finite weight >= 0, got " + Num(p.point_weights[j]));
    }
    sum += p.point_weights[j];
  }
  if (sum <= 0.0) throw InvalidArgument("params.point_weights", "expected at least one weight > 0, got all 0");
  RequireRigid(p.flange_in_hand, "params.flange_in_hand");
  RequirePositive(p.jump_threshold_rad, "params.jump_threshold_rad");
  RequirePositive(p.base_jump_threshold_m, "params.base_jump_threshold_m");
  RequireRange(p.base_step_m, 1e-9, 5.0, "params.base_step_m", "(0, 5]");
  RequireRange(p.base_step_rad, 1e-9, kPi, "params.base_step_rad", "(0, pi]");
  RequirePositive(p.base_search_m, "params.base_search_m");
  RequirePositive(p.base_search_rad, "params.base_search_rad");
  if (p.base_search_frames < 1) {
    throw InvalidArgument("params.base_search_frames", "expected >= 1, got " + std::to_string(p.base_search_frames));
  }
  if (p.max_evaluations < 10 || p.max_evaluations > 100000) {
    throw InvalidArgument("params.max_evaluations", "expected 10..100000, got " + std::to_string(p.max_evaluations));
  }
  RequireRange(p.xtol, 1e-12, 0.1, "params.xtol", "(0, 0.1]");
  RequirePositive(p.penalty_unreachable, "params.penalty_unreachable");
  RequirePositive(p.penalty_collision, "params.penalty_collision");
  RequirePositive(p.penalty_jump, "params.penalty_jump");
}

void ValidateCalibration(const HumanCalibration& c, const std::string& field) {
  for (int i = 0; i < kSides; ++i) {
    RequirePositive(c.scale[i], field + ".scale[" + std::to_string(i) + "]");
    RequireFinite(c.shoulder_offset[i], field + ".shoulder_offset[" + std::to_string(i) + "]");
  }
}

/// The 2π copy of `v` inside [lo, hi] nearest `ref` (joints are bounded, never wrapped past limits).
double NearestCopy(double v, double ref, double lo, double hi) {
  const double k = std::round((ref - v) / kTwoPi);
  double best = v, best_d = std::numeric_limits<double>::infinity();
  for (double dk = -1.0; dk <= 1.0; dk += 1.0) {
    const double c = v + (k + dk) * kTwoPi;
    if (c < lo - 1e-12 || c > hi + 1e-12) continue;
    const double d = std::abs(c - ref);
    if (d < best_d) {
      best_d = d;
      best = std::clamp(c, lo, hi);
    }
  }
  return best;
}

/// The continuous base yaw in [−π, π), unchanged (bit for bit) when already inside.
double WrapYaw(double yaw) { return yaw >= -kPi && yaw < kPi ? yaw : WrapToPi(yaw); }

// The collision relaxation (docs/mapping.md, "Collision-free"): the flange is moved from the
// wrist target along the 26 directions of a cube's faces, edges and corners (world frame, fixed
// order), at distances 1, 2, 4, ... cm up to 64 cm; the first distance with a collision-free
// direction brackets the boundary, which bisection finds to 2 mm on every such direction.
constexpr double kOffsetFirstM = 0.01;
constexpr double kOffsetMaxM = 0.64;
constexpr double kOffsetToleranceM = 0.002;

const std::vector<Vector3d>& OffsetDirections() {
  static const std::vector<Vector3d> directions = [] {
    std::vector<Vector3d> d;
    for (int x = -1; x <= 1; ++x) {
      for (int y = -1; y <= 1; ++y) {
        for (int z = -1; z <= 1; ++z) {
          if (x != 0 || y != 0 || z != 0) d.push_back(Vector3d(x, y, z).normalized());
        }
      }
    }
    return d;
  }();
  return directions;
}

/// A rotation that tilts the flange z axis: about the axis (u, v, 0) of the reference frame.
Matrix3d Tilt(const Matrix3d& reference, double u, double v) {
  const double angle = std::hypot(u, v);
  if (angle < 1e-15) return reference;
  return reference * Eigen::AngleAxisd(angle, Vector3d(u / angle, v / angle, 0.0)).toRotationMatrix();
}

}  // namespace

struct Mapper::Impl {
  // ---- fixed after construction ----
  MappingParams params;
  robot::RobotModelPtr robot;
  collision::CollisionWorldPtr world;
  std::unique_ptr<collision::CollisionChecker> checker;
  // Collision rule (docs/mapping.md): the pairs the arms move (everything but the hands' inner
  // pairs) at params.margin; the hands' own pairs at contact, because the Allegro's palm and
  // proximal phalanges are built 0.7 mm apart.
  collision::PairSetPtr arm_pairs;
  std::array<collision::PairSetPtr, kSides> hand_pairs;
  // The pairs one arm moves (GroupPairs("{side}_arm"): its links and hand against everything else),
  // for the collision relaxation of one arm with the other held.
  std::array<collision::PairSetPtr, kSides> side_pairs;
  std::array<std::unique_ptr<HandMapper>, kSides> hands;
  int base_x = -1, base_y = -1, base_yaw = -1;
  struct Arm {
    const robot::Group* group = nullptr;
    Isometry3d base_from_arm_base = Isometry3d::Identity();  // base_link -> DH frame 0
    ik::Ur5IkOptions ik;
    Vector6d seed = Vector6d::Zero();
  };
  std::array<Arm, kSides> arms;
  const robot::Group* hand_groups[kSides] = {nullptr, nullptr};
  Eigen::VectorXd seed_state;  // full state: named seed with the open hands
  double robot_arm_length = 0.0;
  double reach = 0.0;
  Vector3d base_lower, base_upper;

  // ---- mutable ----
  HumanCalibration calibration;
  Vector3d fixed_base = Vector3d::Zero();
  struct Previous {
    bool has = false;
    Vector3d base = Vector3d::Zero();  // yaw unwrapped
    std::array<bool, kSides> has_arm{{false, false}};
    std::array<Vector6d, kSides> q;
    std::array<Matrix3d, kSides> flange_rotation;
    std::array<Eigen::VectorXd, kSides> hand;
    // kMobile: where the next frame's base search starts (yaw unwrapped): the last frame's base,
    // mapped or not, so that a run of failed frames does not leave the base behind the walker.
    // Per arm: the flange offset of the last mapped frame when it was relaxed to avoid a
    // collision (the warm start of the next relaxation).
    std::array<bool, kSides> offset_valid{{false, false}};
    std::array<Vector3d, kSides> offset{{Vector3d::Zero(), Vector3d::Zero()}};
    bool has_base_start = false;
    Vector3d base_start = Vector3d::Zero();
  } prev;

  // ---- per-frame working data ----
  struct Target {
    bool valid = false;
    bool has_orientation = false;
    Isometry3d flange = Isometry3d::Identity();  // world; rotation = reference when position-only
    ArmPoints human;
  };
  struct Candidate {
    Vector6d q = Vector6d::Zero();
    double a = 0.0;
    double step = 0.0;
    bool jump = false;
    double cost = 0.0;  // a + jump penalty
  };
  std::vector<ik::Ur5IkSolution> scratch;

  Isometry3d WorldFromArmBase(int side, const Vector3d& b) const {
    Isometry3d t = Isometry3d::Identity();
    t.translation() = Vector3d(b[0], b[1], 0.0);
    t.linear() = Eigen::AngleAxisd(b[2], Vector3d::UnitZ()).toRotationMatrix();
    return t * arms[side].base_from_arm_base;
  }

  Vector3d ShoulderPoint(int side, const Vector3d& b) const {
    return WorldFromArmBase(side, b) * Vector3d(0.0, 0.0, arms[side].ik.parameters.d1);
  }

  void Init() {
    ValidateParams(params);
    const robot::RobotModel& m = *robot;
    const robot::Group& base = m.FindGroup("base");
    if (base.variables.size() != 3) {
      throw InvalidArgument("robot", "expected a `base` group of 3 joints (x, y, yaw), got " +
                                         std::to_string(base.variables.size()));
    }
    base_x = base.variables[0];
    base_y = base.variables[1];
    base_yaw = base.variables[2];
    base_lower = Vector3d(m.variables()[base_x].limits.lower, m.variables()[base_y].limits.lower, -1e9);
    base_upper = Vector3d(m.variables()[base_x].limits.upper, m.variables()[base_y].limits.upper, 1e9);
    seed_state = m.HomeState();
    const robot::NamedState& named = m.FindNamedState(params.seed_state);
    seed_state = m.HomeState();
    m.SetGroupValues(m.FindGroup(named.group), named.values, seed_state);
    seed_state[base_x] = seed_state[base_y] = seed_state[base_yaw] = 0.0;
    robot::Kinematics kin(robot);
    for (int i = 0; i < kSides; ++i) {
      const std::string s = SideName(kBothSides[i]);
      Arm& arm = arms[i];
      arm.group = &m.FindGroup(s + "_arm");
      if (arm.group->variables.size() != 6) {
        throw InvalidArgument("robot", "expected group " + s + "_arm of 6 UR5 joints, got " +
                                           std::to_string(arm.group->variables.size()));
      }
      for (int j = 0; j < 6; ++j) {
        const auto& lim = m.variables()[arm.group->variables[j]].limits;
        arm.ik.lower[j] = lim.lower;
        arm.ik.upper[j] = lim.upper;
      }
      arm.seed = m.GetGroupValues(*arm.group, seed_state);
      hand_groups[i] = &m.FindGroup(s + "_hand");
      try {
        m.SetGroupValues(*hand_groups[i], m.FindNamedState(s + "_hand_open").values, seed_state);
      } catch (const NotFound&) {
        // The seed state's own hand values stay.
      }
      const int arm_base_link = m.FindLink(s + "_arm_base_link");
      const int flange_link = m.FindLink(s + "_flange");
      Eigen::VectorXd zero_base = seed_state;
      arm.base_from_arm_base = kin.LinkPose(zero_base, arm_base_link);
      // The DH chain used here must be the robot's: check the base joints and the flange.
      Eigen::VectorXd probe = seed_state;
      const Vector3d b(0.31, -0.27, 0.83);
      probe[base_x] = b[0];
      probe[base_y] = b[1];
      probe[base_yaw] = b[2];
      const Isometry3d urdf_flange = kin.LinkPose(probe, flange_link);
      ArmPoints pts;
      Isometry3d dh_flange;
      ComputeRobotArmPoints(WorldFromArmBase(i, b), arm.seed, arm.ik.parameters, pts, dh_flange);
      const double err = (urdf_flange.matrix() - dh_flange.matrix()).cwiseAbs().maxCoeff();
      if (!(err < 1e-9)) {
        throw InvalidArgument("robot", "expected base joints x, y, yaw and a UR5 DH chain from " + s +
                                           "_arm_base_link to " + s + "_flange; the flange differs by " + Num(err));
      }
      hands[i] = std::make_unique<HandMapper>(robot, kBothSides[i], params.hand);
    }
    // Robot arm length of the scale rule: shoulder-elbow + elbow-flange at the seed (`ready`).
    ArmPoints pts;
    Isometry3d flange;
    ComputeRobotArmPoints(Isometry3d::Identity(), arms[0].seed, arms[0].ik.parameters, pts, flange);
    robot_arm_length = params.robot_arm_length_m > 0.0
                           ? params.robot_arm_length_m
                           : (pts[kElbowPoint] - pts[kShoulderPoint]).norm() + (pts[kWristPoint] - pts[kElbowPoint]).norm();
    const ik::Ur5Parameters& u = arms[0].ik.parameters;
    reach = std::abs(u.a2) + std::abs(u.a3) + std::abs(u.d5) + std::abs(u.d6);
    if (params.calibration) {
      ValidateCalibration(*params.calibration, "params.calibration");
      calibration = *params.calibration;
    }
    CheckBase(params.base_pose, "params.base_pose");
    fixed_base = params.base_pose;
    checker = std::make_unique<collision::CollisionChecker>(world);
    arm_pairs = world->GroupPairs("arms");
    for (int i = 0; i < kSides; ++i) {
      hand_pairs[i] = world->GroupPairs(std::string(SideName(kBothSides[i])) + "_hand");
      side_pairs[i] = world->GroupPairs(std::string(SideName(kBothSides[i])) + "_arm");
      hands[i]->SetCollisionCheck(checker.get(), hand_pairs[i]);
    }
  }

  bool ArmsCollide(const Eigen::VectorXd& state) { return checker->InCollision(state, *arm_pairs, params.margin); }

  /// Names of up to four colliding pairs (the arms' pairs at the margin, the hands' at contact).
  std::string ContactNames(const Eigen::VectorXd& state) {
    std::vector<collision::Contact> contacts = checker->Contacts(state, *arm_pairs, params.margin);
    for (int i = 0; i < kSides; ++i) {
      const auto more = checker->Contacts(state, *hand_pairs[i], collision::Margin::kNone);
      contacts.insert(contacts.end(), more.begin(), more.end());
    }
    std::string names;
    for (std::size_t k = 0; k < contacts.size() && k < 4; ++k) {
      names += (k ? ", " : "") + contacts[k].body_a + "–" + contacts[k].body_b;
    }
    return names;
  }

  void CheckBase(const Vector3d& b, const std::string& field) const {
    RequireFinite(b, field);
    for (int k = 0; k < 2; ++k) {
      if (b[k] < base_lower[k] || b[k] > base_upper[k]) {
        throw InvalidArgument(field, std::string("expected ") + (k == 0 ? "x" : "y") + " inside [" +
                                         Num(base_lower[k]) + ", " + Num(base_upper[k]) + "] m, got " + Num(b[k]));
      }
    }
  }

  // ---- targets (Section 3.1.4 with the size rule of docs/mapping.md) ----
  Target MakeTarget(const HumanFrame& f, int side, const Matrix3d* reference) const {
    Target t;
    const Side s = kBothSides[side];
    if (!f.arm_valid(s)) return t;
    t.valid = true;
    const HumanArmFrame& h = f.arm(s);
    const Isometry3d& wh = params.human_in_world;
    const Vector3d sw = wh * h.shoulder, ew = wh * h.elbow, ww = wh * h.wrist;
    const double k = calibration.scale[side];
    const Vector3d st = calibration.shoulder_offset[side] + sw;
    const Vector3d et = st + k * (ew - sw);
    const Vector3d wt = st + k * (ww - sw);
    ComputeHumanArmPoints(st, et, wt, HumanPointFractions(arms[side].ik.parameters), t.human);
    t.flange.translation() = wt;
    if (h.wrist_orientation) {
      t.has_orientation = true;
      t.flange.linear() = wh.linear() * h.wrist_orientation->toRotationMatrix() * params.flange_in_hand;
    } else if (reference != nullptr) {
      t.flange.linear() = *reference;
    } else {
      t.flange.linear() = HeuristicRotation(side, et, wt);
    }
    return t;
  }

  /// Starting flange rotation of a position-only arm: fingers along the forearm, palm (flange x)
  /// as close to downwards as possible (towards the body if the forearm is vertical).
  static Matrix3d HeuristicRotation(int side, const Vector3d& elbow, const Vector3d& wrist) {
    Vector3d z = wrist - elbow;
    if (z.norm() < 1e-9) z = Vector3d::UnitX();
    z.normalize();
    Vector3d x = -Vector3d::UnitZ();
    x -= x.dot(z) * z;
    if (x.norm() < 0.1) {
      x = Vector3d(0.0, side == 0 ? -1.0 : 1.0, 0.0);
      x -= x.dot(z) * z;
    }
    x.normalize();
    Matrix3d r;
    r.col(0) = x;
    r.col(1) = z.cross(x);
    r.col(2) = z;
    return r;
  }

  // ---- one arm: closed-form IK, 2π copies, A of each branch ----
  ik::Ur5IkStatus SolveArm(int side, const Isometry3d& world_from_arm_base, const Isometry3d& target,
                           const ArmPoints& human, const Vector6d* previous,
                           std::vector<Candidate>& out) {
    out.clear();
    Arm& arm = arms[side];
    Isometry3d local = world_from_arm_base.inverse() * target;
    // Products of rigid transforms drift from orthonormal by ~1e-16; re-orthonormalise cheaply.
    local.linear() = Eigen::Quaterniond(local.linear()).normalized().toRotationMatrix();
    const Vector6d& ref = previous ? *previous : arm.seed;
    arm.ik.seed = ref;
    const ik::Ur5IkResult r = ik::SolveUr5Ik(local, arm.ik);
    ArmPoints pts;
    Isometry3d flange;
    for (const ik::Ur5IkSolution& s : r.solutions) {
      Candidate c;
      for (int j = 0; j < 6; ++j) c.q[j] = NearestCopy(s.q[j], ref[j], arm.ik.lower[j], arm.ik.upper[j]);
      ComputeRobotArmPoints(world_from_arm_base, c.q, arm.ik.parameters, pts, flange);
      c.a = AnthropomorphicDissimilarity(pts, human, params.point_weights);
      if (previous) {
        c.step = (c.q - *previous).cwiseAbs().maxCoeff();
        c.jump = c.step > params.jump_threshold_rad;
      }
      c.cost = c.a + (c.jump ? params.penalty_jump : 0.0);
      out.push_back(c);
    }
    std::sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) { return a.cost < b.cost; });
    return r.status;
  }

  double UnreachablePenalty(int side, const Isometry3d& world_from_arm_base, const Isometry3d& target) const {
    const Vector3d shoulder = world_from_arm_base * Vector3d(0.0, 0.0, arms[side].ik.parameters.d1);
    const double beyond = std::max(0.0, (target.translation() - shoulder).norm() - reach);
    return params.penalty_unreachable * (1.0 + beyond);
  }

  Eigen::VectorXd StateOf(const Vector3d& b, const std::array<Vector6d, kSides>& q,
                          const std::array<Eigen::VectorXd, kSides>& hand) const {
    Eigen::VectorXd state = seed_state;
    state[base_x] = b[0];
    state[base_y] = b[1];
    state[base_yaw] = WrapYaw(b[2]);
    for (int i = 0; i < kSides; ++i) {
      robot->SetGroupValues(*arms[i].group, q[i], state);
      robot->SetGroupValues(*hand_groups[i], hand[i], state);
    }
    return state;
  }

  Vector6d HeldArm(int side) const { return prev.has_arm[side] ? prev.q[side] : arms[side].seed; }

  /// Objective of the per-frame search (Eq 3.11 with penalties): Σ over tracked arms of the best
  /// branch's A_i (+ jump penalty), or the unreachable penalty; + the collision penalty when the
  /// best combination collides.
  double Evaluate(const Vector3d& b, const std::array<Target, kSides>& targets,
                  const std::array<Eigen::VectorXd, kSides>& hand, bool use_previous,
                  std::array<std::vector<Candidate>, kSides>& cands) {
    double cost = 0.0;
    bool all = true;
    std::array<Vector6d, kSides> q;
    for (int i = 0; i < kSides; ++i) {
      if (!targets[i].valid) {
        q[i] = HeldArm(i);
        continue;
      }
      const Isometry3d wab = WorldFromArmBase(i, b);
      const Vector6d* previous = use_previous && prev.has_arm[i] ? &prev.q[i] : nullptr;
      SolveArm(i, wab, targets[i].flange, targets[i].human, previous, cands[i]);
      if (cands[i].empty()) {
        cost += UnreachablePenalty(i, wab, targets[i].flange);
        all = false;
      } else {
        cost += cands[i][0].cost;
        q[i] = cands[i][0].q;
      }
    }
    if (all && ArmsCollide(StateOf(b, q, hand))) {
      cost += params.penalty_collision;
    }
    return cost;
  }

  /// Least-E configuration (Eq 3.9) for an unreachable target, then the A-best IK branch of the
  /// pose it reaches (the relaxed target): E is minimal, A is minimised among the minimisers.
  std::vector<Candidate> Relax(int side, const Isometry3d& wab, const Target& target, bool use_previous) {
    const Arm& arm = arms[side];
    const double rho = target.has_orientation ? params.rho : 1.0;
    const Vector3d p = target.flange.translation();
    const Matrix3d r = target.flange.linear();
    ArmPoints pts;
    Isometry3d flange;
    auto e_of = [&](const double* v) {
      Vector6d q;
      for (int j = 0; j < 6; ++j) q[j] = v[j];
      ComputeRobotArmPoints(wab, q, arm.ik.parameters, pts, flange);
      return TrackingError(p, r, flange.translation(), flange.linear(), rho);
    };
    std::vector<double> lb(6), ub(6), step(6, 0.3);
    for (int j = 0; j < 6; ++j) {
      lb[j] = arm.ik.lower[j];
      ub[j] = arm.ik.upper[j];
    }
    const Vector6d* previous = use_previous && prev.has_arm[side] ? &prev.q[side] : nullptr;
    std::vector<Vector6d> starts = {previous ? *previous : arm.seed};
    if (previous) starts.push_back(arm.seed);
    double best = std::numeric_limits<double>::infinity();
    Vector6d best_q = starts[0];
    for (const Vector6d& s : starts) {
      double value = 0.0;
      const std::vector<double> x = Minimise(std::vector<double>(s.data(), s.data() + 6), lb, ub, step,
                                             2 * params.max_evaluations, params.xtol * 1e-3, e_of, value);
      if (value < best) {
        best = value;
        for (int j = 0; j < 6; ++j) best_q[j] = x[j];
      }
    }
    ComputeRobotArmPoints(wab, best_q, arm.ik.parameters, pts, flange);
    std::vector<Candidate> out;
    SolveArm(side, wab, flange, target.human, previous, out);
    if (out.empty()) {
      Candidate c;
      c.q = best_q;
      c.a = AnthropomorphicDissimilarity(pts, target.human, params.point_weights);
      if (previous) {
        c.step = (c.q - *previous).cwiseAbs().maxCoeff();
        c.jump = c.step > params.jump_threshold_rad;
      }
      c.cost = c.a + (c.jump ? params.penalty_jump : 0.0);
      out.push_back(c);
    }
    return out;
  }

  /// Eq 3.11 when every branch combination at the wrist targets collides: the collision-free
  /// configuration of least E, then least A, for the arm `side` with the other arm held at q
  /// (docs/mapping.md, "Collision-free"). The flange is moved from `centre` (the pose the arm
  /// reaches: the target, or the relaxed target) by an offset, orientation kept, so E grows with
  /// the offset only (E = ρ‖offset‖², ‖offset‖² when position-only). At each offset the arm's IK
  /// branches are tried in order of cost; the pairs the arm moves are checked at the margin.
  /// Search: the previous frame's offset direction (when it was relaxed too) and the 26 cube
  /// directions at 1, 2, 4, ... cm up to kOffsetMaxM; bisection to kOffsetToleranceM on every
  /// direction free at the first free distance; a pattern search on the directions around the
  /// nearest. Only branches that do not jump (step <= jump_threshold_rad from the previous frame)
  /// count, unless none is found that way. Sets q[side], `found` and `offset`; false (q
  /// unchanged) when no offset up to kOffsetMaxM frees the arm.
  bool AvoidCollision(int side, const Vector3d& b, const Target& target, const Isometry3d& centre,
                      const std::array<Eigen::VectorXd, kSides>& hand, std::array<Vector6d, kSides>& q,
                      Candidate& found, Vector3d& offset) {
    const Isometry3d wab = WorldFromArmBase(side, b);
    const Vector6d* previous = prev.has_arm[side] ? &prev.q[side] : nullptr;
    std::array<Vector6d, kSides> trial = q;
    std::vector<Candidate> branches;
    bool allow_jump = false;
    auto free_at = [&](const Vector3d& o, Candidate& c) {
      Isometry3d t = centre;
      t.translation() += o;
      SolveArm(side, wab, t, target.human, previous, branches);
      for (const Candidate& k : branches) {
        if (k.jump && !allow_jump) continue;
        trial[side] = k.q;
        if (!checker->InCollision(StateOf(b, trial, hand), *side_pairs[side], params.margin)) {
          c = k;
          return true;
        }
      }
      return false;
    };
    // The boundary along `dir` inside (l, h], h free (c its branch): bisection.
    auto boundary = [&](const Vector3d& dir, double l, double h, Candidate& c) {
      while (h - l > kOffsetToleranceM) {
        const double m = 0.5 * (l + h);
        Candidate cm;
        if (free_at(m * dir, cm)) {
          h = m;
          c = cm;
        } else {
          l = m;
        }
      }
      return h;
    };
    std::vector<Vector3d> directions;
    if (prev.offset_valid[side]) directions.push_back(prev.offset[side].normalized());
    for (const Vector3d& d : OffsetDirections()) directions.push_back(d);
    for (int pass = 0; pass < 2; ++pass) {
      allow_jump = pass == 1;
      if (allow_jump && previous == nullptr) break;  // without a previous frame nothing jumps
      std::vector<std::pair<int, Candidate>> feasible;
      double lo = 0.0, hi = kOffsetFirstM;
      for (; hi <= kOffsetMaxM * (1.0 + 1e-9); lo = hi, hi *= 2.0) {
        for (int d = 0; d < static_cast<int>(directions.size()); ++d) {
          Candidate c;
          if (free_at(hi * directions[d], c)) feasible.emplace_back(d, c);
        }
        if (!feasible.empty()) break;
      }
      if (feasible.empty()) continue;
      double best = std::numeric_limits<double>::infinity();
      Vector3d dir = directions[0];
      for (auto& [d, c] : feasible) {
        const double h = boundary(directions[d], lo, hi, c);
        if (h < best || (h == best && c.cost < found.cost)) {
          best = h;
          found = c;
          dir = directions[d];
        }
      }
      // Pattern search: tilt the direction by 0.2, 0.1, 0.05 rad towards ±u, ±v while it helps.
      for (double angle = 0.2; angle > 0.04; angle *= 0.5) {
        for (bool improved = true; improved;) {
          improved = false;
          const Vector3d u = dir.unitOrthogonal(), v = dir.cross(u);
          for (const Vector3d& t : {u, Vector3d(-u), v, Vector3d(-v)}) {
            const Vector3d nd = (dir + std::tan(angle) * t).normalized();
            Candidate c;
            if (!free_at(best * nd, c)) continue;
            const double h = boundary(nd, 0.0, best, c);
            if (h < best) {
              best = h;
              found = c;
              dir = nd;
              improved = true;
              break;
            }
          }
        }
      }
      q[side] = found.q;
      offset = best * dir;
      return true;
    }
    return false;
  }

  // ---- one frame ----
  FrameMapping Map(const HumanFrame& raw) {
    const HumanFrame f = NormalisedHumanFrame(raw);
    FrameMapping out;
    out.time = f.time;

    // Hands first: they do not depend on the arms, and the arms' collision checks need them.
    std::array<Eigen::VectorXd, kSides> hand;
    // The hands are checked with the previous frame's arms and base (the seed at first).
    std::array<Vector6d, kSides> held{{HeldArm(0), HeldArm(1)}};
    std::array<Eigen::VectorXd, kSides> held_hands;
    for (int i = 0; i < kSides; ++i) {
      held_hands[i] = prev.has ? prev.hand[i] : robot->GetGroupValues(*hand_groups[i], seed_state);
    }
    const Eigen::VectorXd context = StateOf(prev.has ? prev.base : fixed_base, held, held_hands);
    for (int i = 0; i < kSides; ++i) {
      const Side s = kBothSides[i];
      const Eigen::VectorXd start = prev.has ? prev.hand[i] : robot->GetGroupValues(*hand_groups[i], seed_state);
      if (f.hand(s)) {
        HandMapping hm = hands[i]->Map(*f.hand(s), start, std::string("frame.") + SideName(s) + "_hand", &context);
        hand[i] = hm.q;
        (i == 0 ? out.left_hand : out.right_hand) = std::move(hm);
      } else {
        hand[i] = start;
        (i == 0 ? out.left_hand : out.right_hand).q = start;
      }
    }

    // Targets; position-only arms start from the previous flange rotation (or the heuristic).
    std::array<Target, kSides> targets;
    for (int i = 0; i < kSides; ++i) {
      const Matrix3d* ref = prev.has_arm[i] ? &prev.flange_rotation[i] : nullptr;
      targets[i] = MakeTarget(f, i, ref);
    }
    const bool mobile = params.base_mode == BaseMode::kMobile;
    Vector3d base = mobile ? (prev.has_base_start ? prev.base_start : params.base_pose) : fixed_base;

    // Variables: base (mobile), flange tilt (u, v) of each position-only arm.
    std::vector<double> x0, lb, ub, step;
    if (mobile) {
      for (int k = 0; k < 3; ++k) {
        const double r = k < 2 ? params.base_step_m : params.base_step_rad;
        x0.push_back(base[k]);
        lb.push_back(std::max(base_lower[k], base[k] - r));
        ub.push_back(std::min(base_upper[k], base[k] + r));
        step.push_back(k < 2 ? 0.05 : 0.1);
      }
    }
    std::array<int, kSides> tilt{{-1, -1}};
    std::array<Matrix3d, kSides> reference;
    for (int i = 0; i < kSides; ++i) {
      reference[i] = targets[i].flange.linear();
      if (targets[i].valid && !targets[i].has_orientation) {
        tilt[i] = static_cast<int>(x0.size());
        for (int k = 0; k < 2; ++k) {
          x0.push_back(0.0);
          lb.push_back(-1.2);
          ub.push_back(1.2);
          step.push_back(0.2);
        }
      }
    }
    std::array<std::vector<Candidate>, kSides> cands;
    auto apply = [&](const double* v, Vector3d& b, std::array<Target, kSides>& t) {
      if (mobile) b = Vector3d(v[0], v[1], v[2]);
      for (int i = 0; i < kSides; ++i) {
        if (tilt[i] >= 0) t[i].flange.linear() = Tilt(reference[i], v[tilt[i]], v[tilt[i] + 1]);
      }
    };
    if (!x0.empty()) {
      std::array<Target, kSides> trial = targets;
      Vector3d trial_base = base;
      auto objective = [&](const double* v) {
        apply(v, trial_base, trial);
        return Evaluate(trial_base, trial, hand, true, cands);
      };
      double value = 0.0;
      const std::vector<double> best = Minimise(x0, lb, ub, step, params.max_evaluations, params.xtol, objective, value);
      apply(best.data(), base, targets);
    }

    // Final configuration: candidates per arm (relaxed if out of reach), then the first
    // collision-free combination in order of cost.
    std::array<ArmMapping*, kSides> arm_out{{&out.left, &out.right}};
    std::string reasons;
    for (int i = 0; i < kSides; ++i) {
      ArmMapping& a = *arm_out[i];
      a.tracked = targets[i].valid;
      if (!a.tracked) {
        Candidate held;
        held.q = HeldArm(i);
        cands[i] = {held};
        continue;
      }
      a.position_only = !targets[i].has_orientation;
      a.flange_target = targets[i].flange;
      const Isometry3d wab = WorldFromArmBase(i, base);
      const Vector6d* previous = prev.has_arm[i] ? &prev.q[i] : nullptr;
      const ik::Ur5IkStatus status = SolveArm(i, wab, targets[i].flange, targets[i].human, previous, cands[i]);
      if (!cands[i].empty()) continue;
      const std::string s = SideName(kBothSides[i]);
      if (status == ik::Ur5IkStatus::kOutsideLimits) {
        a.failure = FailureReason::kJointLimit;
        reasons += s + " arm: the wrist target is reachable only outside the joint limits; ";
      } else if (!params.allow_relaxation) {
        a.failure = FailureReason::kUnreachable;
        reasons += s + " arm: wrist target out of reach (" +
                   Num((targets[i].flange.translation() - ShoulderPoint(i, base)).norm()) +
                   " m from the shoulder); ";
      } else {
        cands[i] = Relax(i, wab, targets[i], true);
        a.relaxed = true;
      }
    }
    out.base = Vector3d(base[0], base[1], WrapYaw(base[2]));
    for (int i = 0; i < kSides; ++i) {
      if (arm_out[i]->failure != FailureReason::kNone) {
        Candidate held;
        held.q = HeldArm(i);
        cands[i] = {held};
      }
    }
    // Collision: try branch combinations by total cost (at most 8 × 8).
    std::vector<std::pair<int, int>> combos;
    for (int l = 0; l < static_cast<int>(cands[0].size()); ++l) {
      for (int r = 0; r < static_cast<int>(cands[1].size()); ++r) combos.emplace_back(l, r);
    }
    std::sort(combos.begin(), combos.end(), [&](const auto& a, const auto& b) {
      return cands[0][a.first].cost + cands[1][a.second].cost < cands[0][b.first].cost + cands[1][b.second].cost;
    });
    int chosen = -1;
    std::array<Vector6d, kSides> q;
    for (int c = 0; c < static_cast<int>(combos.size()); ++c) {
      q = {cands[0][combos[c].first].q, cands[1][combos[c].second].q};
      if (!ArmsCollide(StateOf(base, q, hand))) {
        chosen = c;
        break;
      }
    }
    const int pick = chosen >= 0 ? chosen : 0;
    std::array<Candidate, kSides> picked{{cands[0][combos[pick].first], cands[1][combos[pick].second]}};
    q = {picked[0].q, picked[1].q};
    out.state = StateOf(base, q, hand);
    // Every combination collides: relax the colliding tracked arms to the nearest collision-free
    // configuration (Eq 3.11 over C_free: E > 0 is the least E there), one arm at a time with the
    // other held; the frame fails only when that does not free the arms.
    std::array<bool, kSides> avoided{{false, false}};
    std::array<Vector3d, kSides> offsets{{Vector3d::Zero(), Vector3d::Zero()}};
    std::string avoided_contacts;
    if (chosen < 0 && params.allow_relaxation && params.relax_collisions) {
      std::array<Vector6d, kSides> qa = q;
      std::array<Candidate, kSides> ca = picked;
      bool freed = true;
      for (int i = 0; i < kSides && freed; ++i) {
        if (!checker->InCollision(StateOf(base, qa, hand), *side_pairs[i], params.margin)) continue;
        if (!targets[i].valid || arm_out[i]->failure != FailureReason::kNone) {
          freed = false;
          break;
        }
        ArmPoints pts;
        Isometry3d centre;
        ComputeRobotArmPoints(WorldFromArmBase(i, base), qa[i], arms[i].ik.parameters, pts, centre);
        avoided[i] = freed = AvoidCollision(i, base, targets[i], centre, hand, qa, ca[i], offsets[i]);
      }
      if (freed && !ArmsCollide(StateOf(base, qa, hand))) {
        avoided_contacts = ContactNames(out.state);
        chosen = 0;
        picked = ca;
        q = qa;
        out.state = StateOf(base, q, hand);
      } else {
        avoided = {false, false};
      }
    }
    if (chosen < 0) {
      reasons += "every inverse-kinematics branch combination collides (best: " + ContactNames(out.state) + "); ";
      out.failure = FailureReason::kInCollision;
    }
    for (int i = 0; i < kSides; ++i) {
      if (!checker->InCollision(out.state, *hand_pairs[i], collision::Margin::kNone)) continue;
      reasons += std::string(SideName(kBothSides[i])) + " hand in self-collision (" + ContactNames(out.state) + "); ";
      out.failure = FailureReason::kInCollision;
    }

    // Per-arm figures (Eq 3.9, 3.10) of the chosen configuration.
    std::array<bool, kSides> reach_relaxed{{false, false}};
    for (int i = 0; i < kSides; ++i) {
      ArmMapping& a = *arm_out[i];
      reach_relaxed[i] = a.relaxed;
      a.q = picked[i].q;
      if (avoided[i]) a.relaxed = a.collision_relaxed = true;
      if (prev.has_arm[i]) {
        a.max_joint_step = (a.q - prev.q[i]).cwiseAbs().maxCoeff();
        a.jump = a.max_joint_step > params.jump_threshold_rad;
      }
      if (!a.tracked) continue;
      ArmPoints pts;
      Isometry3d flange;
      ComputeRobotArmPoints(WorldFromArmBase(i, base), a.q, arms[i].ik.parameters, pts, flange);
      a.dissimilarity = AnthropomorphicDissimilarity(pts, targets[i].human, params.point_weights);
      a.position_error_m = (flange.translation() - targets[i].flange.translation()).norm();
      if (a.position_only) {
        a.orientation_error_rad = std::numeric_limits<double>::quiet_NaN();
        a.tracking_error = a.position_error_m * a.position_error_m;  // ρ = 1
        a.flange_target.linear() = flange.linear();
      } else {
        a.orientation_error_rad = RotationAngle(flange.linear(), targets[i].flange.linear());
        a.tracking_error = TrackingError(targets[i].flange.translation(), targets[i].flange.linear(),
                                         flange.translation(), flange.linear(), params.rho);
      }
      if (out.failure == FailureReason::kNone && a.failure != FailureReason::kNone) out.failure = a.failure;
    }
    if (prev.has) {
      const Vector3d d = out.base - Vector3d(prev.base[0], prev.base[1], WrapToPi(prev.base[2]));
      out.base_jump = std::hypot(d[0], d[1]) > params.base_jump_threshold_m ||
                      std::abs(WrapToPi(d[2])) > params.jump_threshold_rad;
    }
    out.jump = out.base_jump || out.left.jump || out.right.jump;
    out.ok = out.failure == FailureReason::kNone;
    if (!out.ok) out.message = reasons.substr(0, reasons.size() >= 2 ? reasons.size() - 2 : 0);

    // Provenance.
    std::string pv = std::string("base ") + ToString(params.base_mode);
    for (int i = 0; i < kSides; ++i) {
      const ArmMapping& a = *arm_out[i];
      pv += std::string("; ") + SideName(kBothSides[i]) + ": ";
      if (!a.tracked) {
        pv += "not tracked (held)";
        continue;
      }
      pv += a.position_only ? "position-only (rho = 1, flange tilt minimises A)" : "pose (rho = " + Num(params.rho) + ")";
      if (reach_relaxed[i]) pv += ", relaxed target (out of reach, E = " + Num(a.tracking_error) + ")";
      if (a.collision_relaxed) {
        pv += ", relaxed target (every configuration at the target collides: " + avoided_contacts +
              "; nearest collision-free flange position " + Num(a.position_error_m) +
              " m away, E = " + Num(a.tracking_error) + ")";
      }
      if (a.jump) pv += ", jump " + Num(a.max_joint_step) + " rad";
    }
    if (out.base_jump) pv += "; base jump";
    out.provenance = pv;

    if (out.ok) {
      prev.has = true;
      prev.base = mobile ? base : fixed_base;
      for (int i = 0; i < kSides; ++i) {
        prev.hand[i] = hand[i];
        if (!arm_out[i]->tracked) continue;
        prev.has_arm[i] = true;
        prev.q[i] = arm_out[i]->q;
        prev.offset_valid[i] = avoided[i];
        prev.offset[i] = offsets[i];
        ArmPoints pts;
        Isometry3d flange;
        ComputeRobotArmPoints(WorldFromArmBase(i, base), prev.q[i], arms[i].ik.parameters, pts, flange);
        prev.flange_rotation[i] = flange.linear();
      }
    }
    if (mobile) {
      prev.has_base_start = true;
      prev.base_start = base;
    }
    return out;
  }
};

Mapper::Mapper(robot::RobotModelPtr robot, MappingParams params) : impl_(std::make_unique<Impl>()) {
  if (!robot) throw InvalidArgument("robot", "expected a robot model, got null");
  ValidateParams(params);
  impl_->params = std::move(params);
  impl_->robot = robot;
  impl_->world = collision::CollisionWorld::Build(
      robot, impl_->params.scene ? impl_->params.scene : scene::Scene::Empty());
  impl_->Init();
}

Mapper::Mapper(collision::CollisionWorldPtr world, MappingParams params) : impl_(std::make_unique<Impl>()) {
  if (!world) throw InvalidArgument("world", "expected a collision world, got null");
  impl_->params = std::move(params);
  impl_->robot = world->robot_ptr();
  impl_->world = std::move(world);
  impl_->Init();
}

Mapper::~Mapper() = default;

const MappingParams& Mapper::params() const { return impl_->params; }
const robot::RobotModel& Mapper::robot() const { return *impl_->robot; }
const collision::CollisionWorldPtr& Mapper::world() const { return impl_->world; }
double Mapper::robot_arm_length() const { return impl_->robot_arm_length; }
const HumanCalibration& Mapper::calibration() const { return impl_->calibration; }
const Eigen::Vector3d& Mapper::fixed_base() const { return impl_->fixed_base; }

void Mapper::SetCalibration(const HumanCalibration& calibration) {
  ValidateCalibration(calibration, "calibration");
  impl_->calibration = calibration;
}

void Mapper::SetFixedBase(const Eigen::Vector3d& base) {
  impl_->CheckBase(base, "base");
  impl_->fixed_base = base;
}

void Mapper::Reset() { impl_->prev = Impl::Previous(); }

HumanCalibration Mapper::Calibrate(const std::vector<HumanFrame>& frames) const {
  HumanCalibration c;
  const Isometry3d& wh = impl_->params.human_in_world;
  for (int i = 0; i < kSides; ++i) {
    std::vector<double> lengths;
    Vector3d sum = Vector3d::Zero();
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const Side s = kBothSides[i];
      if (!frames[k].arm_valid(s)) continue;
      const HumanArmFrame& h = frames[k].arm(s);
      const std::string field = "frames[" + std::to_string(k) + "]." + SideName(s);
      RequireFinite(h.shoulder, field + ".shoulder");
      RequireFinite(h.elbow, field + ".elbow");
      RequireFinite(h.wrist, field + ".wrist");
      lengths.push_back((h.elbow - h.shoulder).norm() + (h.wrist - h.elbow).norm());
      sum += wh * h.shoulder;
    }
    if (lengths.empty()) continue;
    std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
    const double human = lengths[lengths.size() / 2];
    c.scale[i] = human > 1e-6 ? impl_->robot_arm_length / human : 1.0;
    c.shoulder_offset[i] = impl_->ShoulderPoint(i, impl_->params.base_pose) - sum / static_cast<double>(lengths.size());
  }
  return c;
}

Eigen::Vector3d Mapper::OptimiseFixedBase(const std::vector<HumanFrame>& frames) {
  Impl& m = *impl_;
  std::vector<std::array<Impl::Target, kSides>> targets;
  std::vector<std::size_t> usable;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    ValidateHumanFrame(frames[k], "frames[" + std::to_string(k) + "]");
    if (frames[k].left_valid || frames[k].right_valid) usable.push_back(k);
  }
  const std::size_t n = std::min<std::size_t>(usable.size(), static_cast<std::size_t>(m.params.base_search_frames));
  std::array<Eigen::VectorXd, kSides> hand;
  for (int i = 0; i < kSides; ++i) hand[i] = m.robot->GetGroupValues(*m.hand_groups[i], m.seed_state);
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t k = usable[n == 1 ? 0 : j * (usable.size() - 1) / (n - 1)];
    const HumanFrame f = NormalisedHumanFrame(frames[k]);
    targets.push_back({m.MakeTarget(f, 0, nullptr), m.MakeTarget(f, 1, nullptr)});
  }
  if (targets.empty()) return m.fixed_base;
  const Vector3d b0 = m.params.base_pose;
  std::vector<double> x0(b0.data(), b0.data() + 3), lb(3), ub(3), step = {0.1, 0.1, 0.1};
  for (int k = 0; k < 3; ++k) {
    const double r = k < 2 ? m.params.base_search_m : m.params.base_search_rad;
    lb[k] = std::max(m.base_lower[k], b0[k] - r);
    ub[k] = std::min(m.base_upper[k], b0[k] + r);
  }
  std::array<std::vector<Impl::Candidate>, kSides> cands;
  auto objective = [&](const double* v) {
    const Vector3d b(v[0], v[1], v[2]);
    double sum = 0.0;
    for (const auto& t : targets) sum += m.Evaluate(b, t, hand, false, cands);
    return sum / static_cast<double>(targets.size());
  };
  double value = 0.0;
  const std::vector<double> best = Minimise(x0, lb, ub, step, 4 * m.params.max_evaluations, m.params.xtol, objective, value);
  m.fixed_base = Vector3d(best[0], best[1], best[2]);
  return m.fixed_base;
}

FrameMapping Mapper::MapFrame(const HumanFrame& frame) {
  ValidateHumanFrame(frame, "frame");
  return impl_->Map(frame);
}

MappingResult Mapper::MapRecording(const std::vector<HumanFrame>& frames) {
  for (std::size_t k = 0; k < frames.size(); ++k) ValidateHumanFrame(frames[k], "frames[" + std::to_string(k) + "]");
  MappingResult result;
  Impl& m = *impl_;
  m.calibration = m.params.calibration ? *m.params.calibration : Calibrate(frames);
  result.calibration = m.calibration;
  result.base_mode = m.params.base_mode;
  Reset();
  if (m.params.base_mode == BaseMode::kFixedOptimised) OptimiseFixedBase(frames);
  result.fixed_base = m.fixed_base;
  result.frames.reserve(frames.size());
  for (const HumanFrame& f : frames) {
    result.frames.push_back(m.Map(f));
    const FrameMapping& r = result.frames.back();
    result.failed += r.ok ? 0 : 1;
    result.jumps += r.jump ? 1 : 0;
    result.relaxed += (r.left.relaxed || r.right.relaxed) ? 1 : 0;
    result.collision_relaxed += (r.left.collision_relaxed || r.right.collision_relaxed) ? 1 : 0;
    result.position_only += (r.left.position_only || r.right.position_only) ? 1 : 0;
  }
  result.notes.push_back(std::string("base mode ") + ToString(m.params.base_mode) + ", base (" +
                         Num(m.fixed_base[0]) + ", " + Num(m.fixed_base[1]) + ", " + Num(m.fixed_base[2]) + ")");
  result.notes.push_back("scale left " + Num(m.calibration.scale[0]) + ", right " + Num(m.calibration.scale[1]) +
                         " (robot arm length " + Num(m.robot_arm_length) + " m)");
  result.notes.push_back("rho " + Num(m.params.rho) + ", jump threshold " + Num(m.params.jump_threshold_rad) + " rad");
  if (result.position_only > 0) {
    result.notes.push_back(std::to_string(result.position_only) +
                           " frames without a wrist orientation: position-only (rho = 1), flange tilt minimising A");
  }
  if (result.relaxed > 0) {
    result.notes.push_back(std::to_string(result.relaxed) +
                           " frames with a relaxed target (out of reach, or in collision at the target)");
  }
  if (result.collision_relaxed > 0) {
    result.notes.push_back(std::to_string(result.collision_relaxed) +
                           " frames relaxed to avoid a collision (nearest collision-free flange position)");
  }
  if (result.jumps > 0) result.notes.push_back(std::to_string(result.jumps) + " frames flagged as jumps");
  if (result.failed > 0) result.notes.push_back(std::to_string(result.failed) + " frames failed");
  return result;
}

}  // namespace synergos::mapping
