#include "core/demo/generator.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <sstream>

#include "core/common/error.h"
#include "core/demo/generator_motion.h"
#include "core/tasks/grasp_taxonomy.h"
#include "core/tasks/random.h"
#include "core/tasks/sampling.h"

namespace synergos::demo {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr const char* kGeneratorVersion = "synergos demonstration generator v1";

using tasks::TaskRng;

std::uint64_t RecordingSeed(std::uint64_t seed, const std::string& task, const std::string& subject, int rep) {
  return tasks::MixSeed(tasks::MixSeed(seed, tasks::HashLabel(task)),
                        tasks::MixSeed(tasks::HashLabel(subject), static_cast<std::uint64_t>(rep)));
}

double WrapPi(double a) {
  double r = std::fmod(a + kPi, 2 * kPi);
  if (r < 0) r += 2 * kPi;
  return r - kPi;
}

double Yaw(const Eigen::Isometry3d& pose) { return std::atan2(pose.linear()(1, 0), pose.linear()(0, 0)); }

std::string Num(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

// One arm of a recording being built.
struct ArmPlan {
  explicit ArmPlan(const Eigen::Isometry3d& rest) : wrist(rest) {}
  bool present = true;
  WristTrajectory wrist;
  double swivel_base = 0.3;
  bool has_hand = false;
  std::vector<JointKey> hand_keys;
  std::string grasp;  // the grasp currently held ("" = none)
};

// `swivel_base`: the mean base swivel angle (rad); each arm of a recording draws it ± 0.08.
ArmPlan RestingArm(const Subject& subject, Side side, TaskRng& rng, double swivel_base = 0.30) {
  ArmPlan arm(RestHandPose(subject, side));
  arm.swivel_base = swivel_base + rng.Uniform(-0.08, 0.08);
  arm.hand_keys.push_back({0.0, RelaxedHandPosture()});
  return arm;
}

// canonical_from_body(t): where the subject's body (shoulder-midpoint frame) is in the
// recording's canonical frame; identity for the table tasks.
using BodyPath = std::function<Eigen::Isometry3d(double)>;

Recording SampleRecording(const Subject& subject, double rate_hz, double duration, ArmPlan& left, ArmPlan& right,
                          const BodyPath* body, const Subject* pelvis_subject) {
  Recording rec;
  const std::size_t n = static_cast<std::size_t>(std::floor(duration * rate_hz)) + 1;
  rec.rate_hz = rate_hz;
  rec.time.resize(n);
  rec.source_line.assign(n, 0);
  for (std::size_t k = 0; k < n; ++k) rec.time[k] = static_cast<double>(k) / rate_hz;
  std::size_t moved = 0;
  for (Side side : {Side::kLeft, Side::kRight}) {
    ArmPlan& plan = side == Side::kLeft ? left : right;
    if (!plan.present) continue;
    ArmTracks& arm = rec.arm(side);
    ResetPointTrack(arm.shoulder, n);
    ResetPointTrack(arm.elbow, n);
    ResetPointTrack(arm.wrist, n);
    ResetOrientationTrack(arm.wrist_orientation, n);
    if (plan.has_hand) {
      arm.hand.present = true;
      arm.hand.joint_names = HumanHandJointNames();
      arm.hand.angles.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(arm.hand.joint_names.size()));
      arm.hand.valid.assign(n, true);
    }
    const Eigen::Vector3d shoulder = ShoulderPoint(subject, side);
    for (std::size_t k = 0; k < n; ++k) {
      const double t = rec.time[k];
      const Eigen::Isometry3d w = plan.wrist.At(t);
      const ArmSolution sol =
          SolveElbow(subject, side, shoulder, w.translation(), HumanSwivel(plan.swivel_base, shoulder, w.translation()));
      moved += sol.moved ? 1 : 0;
      const Eigen::Isometry3d b = body ? (*body)(t) : Eigen::Isometry3d::Identity();
      arm.shoulder.values[k] = b * shoulder;
      arm.elbow.values[k] = b * sol.elbow;
      arm.wrist.values[k] = b * sol.wrist;
      arm.wrist_orientation.values[k] = Eigen::Quaterniond(b.linear() * w.linear()).normalized();
      arm.shoulder.valid[k] = arm.elbow.valid[k] = arm.wrist.valid[k] = arm.wrist_orientation.valid[k] = true;
      if (plan.has_hand) arm.hand.angles.row(static_cast<Eigen::Index>(k)) = JointsAt(plan.hand_keys, t).transpose();
    }
  }
  if (body && pelvis_subject) {
    rec.pelvis.present = true;
    rec.pelvis.positions.resize(n);
    rec.pelvis.orientations.resize(n);
    rec.pelvis.valid.assign(n, true);
    const Eigen::Vector3d down(0, 0, pelvis_subject->hip_height - pelvis_subject->shoulder_height);
    for (std::size_t k = 0; k < n; ++k) {
      const Eigen::Isometry3d b = (*body)(rec.time[k]);
      rec.pelvis.positions[k] = b * down;
      rec.pelvis.orientations[k] = Eigen::Quaterniond(b.linear()).normalized();
    }
  }
  if (moved > 0) {
    rec.notes.push_back(std::to_string(moved) +
                        " arm frames: the wrist lay outside the subject's reachable shell and was moved radially onto it");
  }
  return rec;
}

void Label(Recording& rec, const std::string& task, const Subject& subject, const std::string& rep,
           const std::string& sha256, std::uint64_t seed) {
  rec.task = task;
  rec.subject = subject.name;
  rec.trial = rep;
  rec.source = "generated:" + task + ":" + subject.name + ":" + rep;
  rec.source_sha256 = sha256;
  std::vector<std::string> notes = {
      std::string("generated demonstration (") + kGeneratorVersion + "), not a human recording",
      "generator seed " + std::to_string(seed),
      "subject " + subject.name + ": " + subject.description + "; shoulder width " + Num(subject.shoulder_width) +
          " m, upper arm " + Num(subject.upper_arm) + " m, forearm " + Num(subject.forearm) + " m, hand " +
          Num(subject.hand) + " m",
      "rate " + Num(rec.rate_hz) + " Hz (generator setting)"};
  rec.notes.insert(rec.notes.begin(), notes.begin(), notes.end());
}

std::string TaskFileName(const tasks::Task& task) {
  return std::filesystem::path(task.source).filename().string();
}

void CheckSubject(const Subject& subject) { ValidateSubject(subject); }

Recording GenerateBimanual(const tasks::Task& task, const Subject& subject, int rep, const GeneratorParams& params) {
  const std::uint64_t seed = RecordingSeed(params.seed, task.name, subject.name, rep);
  TaskRng rng(seed);
  const tasks::TaskPoses poses = tasks::SampleTaskPoses(task, rng);
  const Eigen::Isometry3d base_inv = poses.start.base_world.inverse();
  const double scale = RobotToHumanScale(subject);
  auto to_human = [&](const Eigen::Isometry3d& world) { return RobotBaseToHuman(subject, base_inv * world); };
  const double speed = rng.Uniform(0.9, 1.15);
  const double swivel = task.demonstration.elbow_swivel_rad;
  ArmPlan arms[2] = {RestingArm(subject, Side::kLeft, rng, swivel),
                     RestingArm(subject, Side::kRight, rng, swivel)};
  for (const tasks::Grasp& g : task.grasps) arms[g.hand == tasks::Hand::kLeft ? 0 : 1].has_hand = true;
  const bool from_start = task.demonstration.begin == "start";
  if (from_start) {
    // The thesis's Table 4.2 queries start with the objects grasped: each hand begins at its
    // start-set grasp, closed on the object, and the recording is the task motion alone.
    for (int h = 0; h < 2; ++h) {
      const tasks::HandTarget& target = poses.start.hand(h == 0 ? tasks::Hand::kLeft : tasks::Hand::kRight);
      if (!target.present) continue;
      ArmPlan held(to_human(target.hand_world));
      held.swivel_base = arms[h].swivel_base;
      held.has_hand = arms[h].has_hand;
      if (!target.grasp.empty()) {
        std::vector<JointKey> keys;
        AppendGraspKeys(keys, target.type, 0.0, 1.0, 0.5, rng, params.hand_noise);
        held.hand_keys = {{0.0, keys.back().q}};
      } else {
        held.hand_keys = arms[h].hand_keys;
      }
      held.grasp = target.grasp;
      arms[h] = held;
    }
  }
  double t = params.rest_s;
  for (const tasks::DemoPhase& phase : task.demonstration.phases) {
    const tasks::SetPoses& set = phase.to == "start" ? poses.start : poses.goal;
    const double duration = rng.Uniform(phase.duration_lo, phase.duration_hi) * speed;
    for (int h = 0; h < 2; ++h) {
      const double delay = rng.Uniform(0.0, 0.12);
      const double open_fraction = rng.Uniform(0.45, 0.65);
      const tasks::HandTarget& target = set.hand(h == 0 ? tasks::Hand::kLeft : tasks::Hand::kRight);
      if (!target.present) continue;
      ArmPlan& arm = arms[h];
      const Eigen::Isometry3d goal = to_human(target.hand_world);
      const Eigen::Quaterniond goal_q(goal.linear());
      const bool new_grasp = !target.grasp.empty() && target.grasp != arm.grasp;
      struct Via {
        double fraction;
        Eigen::Vector3d point;
        bool oriented;
      };
      std::vector<Via> vias;
      const Eigen::Vector3d from = arm.wrist.end_pose().translation();
      if (phase.lift_m > 0) {
        vias.push_back({0.45, 0.5 * (from + goal.translation()) + Eigen::Vector3d(0, 0, phase.lift_m * scale), false});
      }
      if (phase.pregrasp && new_grasp) {
        vias.push_back({0.7, to_human(target.pregrasp_hand_world).translation(), true});
      }
      if (phase.descend_m > 0) {
        vias.push_back({0.8, goal.translation() + Eigen::Vector3d(0, 0, phase.descend_m * scale), false});
      }
      std::sort(vias.begin(), vias.end(), [](const Via& a, const Via& b) { return a.fraction < b.fraction; });
      std::vector<Eigen::Vector3d> points;
      std::vector<double> fractions;
      std::vector<const Eigen::Quaterniond*> orientations;
      for (const Via& v : vias) {
        if (!fractions.empty() && v.fraction <= fractions.back() + 1e-9) continue;
        points.push_back(v.point);
        fractions.push_back(v.fraction);
        orientations.push_back(v.oriented ? &goal_q : nullptr);
      }
      arm.wrist.MoveTo(t + delay, t + duration, goal, points, fractions, orientations);
      if (new_grasp) {
        AppendGraspKeys(arm.hand_keys, target.type, t + delay, t + duration, open_fraction, rng, params.hand_noise);
      }
      arm.grasp = target.grasp;
    }
    t += duration + phase.hold_s;
  }
  Recording rec = SampleRecording(subject, params.rate_hz, t + params.rest_s, arms[0], arms[1], nullptr, nullptr);
  rec.frame.source_frame = "none: generated directly in the canonical frame";
  rec.frame.rule = "generated: the task's robot base frame placed in the canonical frame (RobotBaseToHuman: the robot "
                   "shoulder midpoint to the origin, distances scaled by " + Num(scale) + ")";
  Label(rec, task.name, subject, std::to_string(rep), task.file_sha256, seed);
  rec.notes.push_back("task file " + TaskFileName(task) + " (" + task.thesis + ")");
  rec.notes.push_back("objects placed at random in the task's areas; goal sampled from its goal constraint set");
  if (from_start) {
    rec.notes.push_back("begins with the objects grasped at the start set's hand poses (demonstration begin: start)");
  }
  for (int h = 0; h < 2; ++h) {
    if (!arms[h].has_hand) rec.notes.push_back(std::string("no ") + (h == 0 ? "left" : "right") + " hand joint angles");
  }
  return rec;
}

Recording GenerateFreeMovement(const tasks::Task& task, const Subject& subject, int rep, const GeneratorParams& params) {
  const std::uint64_t seed = RecordingSeed(params.seed, task.name, subject.name, rep);
  TaskRng rng(seed);
  const double speed = rng.Uniform(0.9, 1.15);
  ArmPlan arms[2] = {RestingArm(subject, Side::kLeft, rng), RestingArm(subject, Side::kRight, rng)};
  const tasks::DemonstrationSpec& d = task.demonstration;
  double t = params.rest_s;
  for (int i = 0; i <= d.targets; ++i) {
    const bool back_to_rest = i == d.targets;
    const tasks::TaskPoses p = tasks::SampleTaskPoses(task, rng);
    const double duration = rng.Uniform(d.duration_lo, d.duration_hi) * speed;
    for (int h = 0; h < 2; ++h) {
      const double delay = rng.Uniform(0.0, 0.1);
      const Side side = h == 0 ? Side::kLeft : Side::kRight;
      const tasks::HandTarget& target = p.goal.hand(h == 0 ? tasks::Hand::kLeft : tasks::Hand::kRight);
      if (!back_to_rest && !target.present) continue;
      const Eigen::Isometry3d goal = back_to_rest ? RestHandPose(subject, side)
                                                  : RobotBaseToHuman(subject, p.goal.base_world.inverse() * target.hand_world);
      arms[h].wrist.MoveTo(t + delay, t + duration, goal);
    }
    t += duration + rng.Uniform(0.05, 0.25);
  }
  Recording rec = SampleRecording(subject, params.rate_hz, t + params.rest_s, arms[0], arms[1], nullptr, nullptr);
  rec.frame.source_frame = "none: generated directly in the canonical frame";
  rec.frame.rule = "generated: random hand poses of the task's goal set (robot base frame) placed by RobotBaseToHuman";
  Label(rec, task.name, subject, std::to_string(rep), task.file_sha256, seed);
  rec.notes.push_back("task file " + TaskFileName(task) + " (" + task.thesis + "): " + std::to_string(d.targets) +
                      " random targets per arm, minimum-jerk between them, back to rest at the end");
  rec.notes.push_back("no hand joint angles");
  return rec;
}

// A cubic Hermite curve in the plane.
Eigen::Vector2d Hermite(const Eigen::Vector2d& p0, const Eigen::Vector2d& m0, const Eigen::Vector2d& p1,
                        const Eigen::Vector2d& m1, double s) {
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
}

}  // namespace

void ValidateGeneratorParams(const GeneratorParams& p) {
  auto fail = [](const std::string& field, const std::string& what) { throw InvalidArgument("generator." + field, what); };
  if (p.repetitions < 1) fail("repetitions", "expected >= 1, got " + std::to_string(p.repetitions));
  if (p.grasp_repetitions < 1) fail("grasp_repetitions", "expected >= 1, got " + std::to_string(p.grasp_repetitions));
  if (p.approach_repetitions < 1) fail("approach_repetitions", "expected >= 1, got " + std::to_string(p.approach_repetitions));
  for (const auto& [name, v] : {std::pair<const char*, double>{"rate_hz", p.rate_hz}, {"grasp_rate_hz", p.grasp_rate_hz}}) {
    if (!std::isfinite(v) || v < 10 || v > 1000) fail(name, "expected a rate in [10, 1000] Hz, got " + std::to_string(v));
  }
  if (!std::isfinite(p.rest_s) || p.rest_s < 0) fail("rest_s", "expected a non-negative time, got " + std::to_string(p.rest_s));
  if (p.subjects.empty()) fail("subjects", "expected at least one subject");
  for (const Subject& s : p.subjects) ValidateSubject(s);
}

Recording GenerateTaskDemonstration(const tasks::Task& task, const Subject& subject, int rep,
                                    const GeneratorParams& params) {
  ValidateGeneratorParams(params);
  CheckSubject(subject);
  const std::string& style = task.demonstration.style;
  if (task.kind != "sampled") {
    throw InvalidArgument(task.source + ": kind", "expected a sampled task to generate from, got " + task.kind);
  }
  if (style == "bimanual") return GenerateBimanual(task, subject, rep, params);
  if (style == "free_movement") return GenerateFreeMovement(task, subject, rep, params);
  throw InvalidArgument(task.source + ": demonstration.style",
                        "expected bimanual or free_movement (approach: GenerateApproachDemonstration), got " + style);
}

std::vector<Recording> GenerateTaskDemonstrations(const tasks::Task& task, const GeneratorParams& params) {
  if (task.demonstration.style == "approach") return GenerateApproachDemonstrations(task, params);
  std::vector<Recording> out;
  for (const Subject& s : params.subjects) {
    for (int r = 0; r < params.repetitions; ++r) out.push_back(GenerateTaskDemonstration(task, s, r, params));
  }
  return out;
}

Recording MirrorRecording(const Recording& in) {
  Recording out = in;
  const Eigen::Matrix3d M = Eigen::Vector3d(1, -1, 1).asDiagonal();
  auto mirror_arm = [&](const ArmTracks& src, ArmTracks& dst) {
    dst = src;
    for (PointTrack* t : {&dst.shoulder, &dst.elbow, &dst.wrist}) {
      for (std::size_t k = 0; k < t->values.size(); ++k) {
        if (t->valid[k]) t->values[k] = M * t->values[k];
      }
    }
    for (std::size_t k = 0; k < dst.wrist_orientation.values.size(); ++k) {
      if (!dst.wrist_orientation.valid[k]) continue;
      // Hand frames are not mirrored (docs/recordings.md): x distal and z dorsal reflect, y = z x x.
      const Eigen::Matrix3d R = dst.wrist_orientation.values[k].toRotationMatrix();
      dst.wrist_orientation.values[k] = Eigen::Quaterniond(M * R * M).normalized();
    }
  };
  mirror_arm(in.right, out.left);
  mirror_arm(in.left, out.right);
  if (out.pelvis.present) {
    for (std::size_t k = 0; k < out.pelvis.positions.size(); ++k) {
      if (!out.pelvis.valid[k]) continue;
      out.pelvis.positions[k] = M * out.pelvis.positions[k];
      out.pelvis.orientations[k] = Eigen::Quaterniond(M * out.pelvis.orientations[k].toRotationMatrix() * M).normalized();
    }
  }
  out.frame.canonical_from_source.linear() = M * in.frame.canonical_from_source.linear();
  out.frame.canonical_from_source.translation() = M * in.frame.canonical_from_source.translation();
  out.frame.rule = in.frame.rule + "; then reflected in the sagittal plane (y -> -y)";
  const std::string suffix = "-mirrored";
  out.trial = in.trial + suffix;
  out.source = in.source + suffix;
  out.notes.push_back("mirrored copy (generated): reflected in the sagittal plane, left and right swapped "
                      "(thesis Section 4.2.1)");
  return out;
}

std::vector<std::map<std::string, double>> ApproachStartConditions(const tasks::Task& approach) {
  return tasks::EnumerateDiscreteParameters(approach);
}

Recording GenerateApproachDemonstration(const tasks::Task& task, const Subject& subject, int condition, int rep,
                                        const GeneratorParams& params) {
  ValidateGeneratorParams(params);
  CheckSubject(subject);
  if (task.demonstration.style != "approach") {
    throw InvalidArgument(task.source + ": demonstration.style", "expected approach, got " + task.demonstration.style);
  }
  const auto conditions = ApproachStartConditions(task);
  if (condition < 0 || condition >= static_cast<int>(conditions.size())) {
    throw InvalidArgument("condition", "expected a start condition index in [0, " + std::to_string(conditions.size()) +
                                           "), got " + std::to_string(condition));
  }
  const int label = condition * params.approach_repetitions + rep;
  const std::uint64_t seed = RecordingSeed(params.seed, task.name, subject.name, label);
  TaskRng rng(seed);
  tasks::SampleOptions options;
  options.fixed = conditions[condition];
  const tasks::TaskPoses poses = tasks::SampleTaskPoses(task, rng, options);
  const tasks::DemonstrationSpec& d = task.demonstration;
  const double speed_factor = rng.Uniform(0.9, 1.15);
  ArmPlan arms[2] = {RestingArm(subject, Side::kLeft, rng), RestingArm(subject, Side::kRight, rng)};
  arms[0].has_hand = arms[1].has_hand = true;

  // The walk: pelvis from the start base to the goal base along a Hermite curve leaving along the
  // mean of the initial facing and the direction to the goal and arriving along the goal facing,
  // with minimum-jerk timing; the heading turns from start to goal with the same timing.
  const Eigen::Isometry3d S = poses.start.base_world, G = poses.goal.base_world;
  const Eigen::Vector2d p0 = S.translation().head<2>(), p1 = G.translation().head<2>();
  const double yaw0 = Yaw(S), yaw1 = yaw0 + WrapPi(Yaw(G) - yaw0);
  const double chord = (p1 - p0).norm();
  const Eigen::Vector2d facing0(std::cos(yaw0), std::sin(yaw0)), facing1(std::cos(yaw1), std::sin(yaw1));
  Eigen::Vector2d dir0 = facing0 + (p1 - p0) / std::max(chord, 1e-9);
  dir0 = dir0.norm() > 1e-6 ? Eigen::Vector2d(dir0.normalized()) : facing0;
  const Eigen::Vector2d m0 = 0.6 * chord * dir0, m1 = 0.6 * chord * facing1;
  double arc = 0;
  for (int i = 1; i <= 200; ++i) {
    arc += (Hermite(p0, m0, p1, m1, i / 200.0) - Hermite(p0, m0, p1, m1, (i - 1) / 200.0)).norm();
  }
  const double walk_speed = rng.Uniform(d.walk_speed_lo, d.walk_speed_hi);
  const double t_walk = params.rest_s;
  const double walk_time = std::max(arc / walk_speed, 1.0);
  const double h = subject.shoulder_height;
  auto pelvis_world = [&](double t) {
    const double s = MinJerk((t - t_walk) / walk_time);
    Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
    b.translation().head<2>() = Hermite(p0, m0, p1, m1, s);
    b.linear() = Eigen::AngleAxisd(yaw0 + (yaw1 - yaw0) * s, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return b;
  };
  Eigen::Isometry3d lift = Eigen::Isometry3d::Identity();
  lift.translation().z() = h;
  const Eigen::Isometry3d canonical_from_world = (pelvis_world(t_walk + walk_time) * lift).inverse();
  const BodyPath body = [&](double t) { return canonical_from_world * pelvis_world(t) * lift; };

  // The reach, in the body frame at the goal (the hands meet the cylinders when the walk ends).
  const double t_reach = t_walk + d.reach_start_fraction * walk_time;
  const double reach_time =
      std::max(rng.Uniform(d.reach_lo, d.reach_hi) * speed_factor, (1 - d.reach_start_fraction) * walk_time + 0.3);
  const Eigen::Isometry3d goal_inv = G.inverse();
  for (int k = 0; k < 2; ++k) {
    const double open_fraction = rng.Uniform(0.45, 0.65);
    const tasks::HandTarget& target = poses.goal.hand(k == 0 ? tasks::Hand::kLeft : tasks::Hand::kRight);
    if (!target.present) continue;
    const Eigen::Isometry3d goal = RobotBaseToHuman(subject, goal_inv * target.hand_world);
    const Eigen::Quaterniond goal_q(goal.linear());
    const Eigen::Vector3d pre = RobotBaseToHuman(subject, goal_inv * target.pregrasp_hand_world).translation();
    arms[k].wrist.MoveTo(t_reach, t_reach + reach_time, goal, {pre}, {0.7}, {&goal_q});
    AppendGraspKeys(arms[k].hand_keys, target.type, t_reach, t_reach + reach_time, open_fraction, rng, params.hand_noise);
  }
  const double end = std::max(t_walk + walk_time, t_reach + reach_time) + params.rest_s;
  Recording rec = SampleRecording(subject, params.rate_hz, end, arms[0], arms[1], &body, &subject);
  rec.frame.source_frame = "the task's world frame (scene " + task.scene + "), metres";
  rec.frame.canonical_from_source = canonical_from_world;
  rec.frame.rule = "generated: origin at the subject's shoulder midpoint at the final (goal) pose, axes of the final "
                   "body frame (facing the table); arm geometry placed by RobotBaseToHuman in the moving body frame";
  Label(rec, task.name, subject, std::to_string(label), task.file_sha256, seed);
  std::string cond = "start condition " + std::to_string(condition) + ":";
  for (const auto& [name, v] : conditions[condition]) cond += " " + name + "=" + Num(v);
  rec.notes.push_back(cond);
  rec.notes.push_back("task file " + TaskFileName(task) + " (" + task.thesis + ")");
  rec.notes.push_back("pelvis: hip-joint-centre height under the shoulder midpoint, heading of the body, in the "
                      "canonical frame; arms hang still while walking");
  return rec;
}

std::vector<Recording> GenerateApproachDemonstrations(const tasks::Task& task, const GeneratorParams& params) {
  std::vector<Recording> out;
  const std::size_t n = ApproachStartConditions(task).size();
  for (const std::string& name : params.approach_subjects) {
    const Subject& s = FindSubject(name);
    for (std::size_t c = 0; c < n; ++c) {
      for (int r = 0; r < params.approach_repetitions; ++r) {
        out.push_back(GenerateApproachDemonstration(task, s, static_cast<int>(c), r, params));
      }
    }
  }
  return out;
}

Recording GenerateGraspDemonstration(const std::string& grasp_type, const Subject& subject, int rep,
                                     const GeneratorParams& params) {
  ValidateGeneratorParams(params);
  CheckSubject(subject);
  const tasks::GraspTypeInfo* info = tasks::FindGraspType(grasp_type);
  if (info == nullptr) {
    throw InvalidArgument("grasp_type", "expected one of the 15 grasp types of thesis Fig 5.5, got '" + grasp_type + "'");
  }
  const std::string task = std::string("grasp_") + info->name;
  const std::uint64_t seed = RecordingSeed(params.seed, task, subject.name, rep);
  TaskRng rng(seed);
  const double speed = rng.Uniform(0.9, 1.15);
  ArmPlan left(RestHandPose(subject, Side::kLeft));
  left.present = false;
  ArmPlan right = RestingArm(subject, Side::kRight, rng);
  right.has_hand = true;
  // "Starting off from a comfortable position in front of the object" (Section 5.2.1): the wrist
  // starts low in front of the body, palm down, and reaches an object ahead and to the right.
  const Eigen::Vector3d shoulder = ShoulderPoint(subject, Side::kRight);
  const double L = subject.reach();
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  start.translation() = shoulder + L * Eigen::Vector3d(0.30, 0.05, -0.60);
  start.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  right.wrist = WristTrajectory(start);
  const Eigen::Vector3d object =
      shoulder + L * Eigen::Vector3d(0.62 + rng.Uniform(-0.05, 0.05), 0.05 + rng.Uniform(-0.05, 0.05),
                                     -0.40 + rng.Uniform(-0.05, 0.05));
  // Approach by family: power wraps from the side (palm facing the object, thumb up), lateral
  // grasps from the side and above, precision grasps from above with the fingers pointing down.
  Eigen::Matrix3d R;
  Eigen::Vector3d centre_in_hand;  // the grasped point in the hand frame
  switch (info->family) {
    case 3:
      R = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
      centre_in_hand = Eigen::Vector3d(0.6 * subject.palm, 0, -0.04);
      break;
    case 4:
      R = Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitX()).toRotationMatrix();
      centre_in_hand = Eigen::Vector3d(1.0 * subject.palm, 0, -0.02);
      break;
    default:
      R = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()).toRotationMatrix();
      centre_in_hand = Eigen::Vector3d(subject.palm + 0.03, 0, -0.03);
      break;
  }
  Eigen::Vector3d jitter(rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1));
  if (jitter.norm() > 1e-12) R = Eigen::AngleAxisd(jitter.norm(), jitter.normalized()).toRotationMatrix() * R;
  Eigen::Isometry3d goal = Eigen::Isometry3d::Identity();
  goal.linear() = R;
  goal.translation() = object - R * centre_in_hand;
  const Eigen::Vector3d pre = goal.translation() + R * Eigen::Vector3d(-0.03, 0, 0.05);
  const Eigen::Quaterniond goal_q(R);
  const double t0 = params.rest_s;
  const double duration = rng.Uniform(1.0, 1.4) * speed;
  right.wrist.MoveTo(t0, t0 + duration, goal, {pre}, {0.7}, {&goal_q});
  AppendGraspKeys(right.hand_keys, info->name, t0, t0 + duration, rng.Uniform(0.45, 0.6), rng, params.hand_noise);
  Recording rec =
      SampleRecording(subject, params.grasp_rate_hz, t0 + duration + 0.4 + params.rest_s, left, right, nullptr, nullptr);
  rec.frame.source_frame = "none: generated directly in the canonical frame";
  rec.frame.rule = "generated";
  Label(rec, task, subject, std::to_string(rep), "", seed);
  rec.notes.push_back(std::string("grasp type ") + info->display_name + " (Cutkosky " +
                      std::to_string(info->cutkosky_number) + "), grasp family " + std::to_string(info->family) +
                      " (thesis Fig 5.5)");
  rec.notes.push_back("right hand and arm only; the left arm is not generated");
  rec.notes.push_back("hand: relaxed, opening (pre-grasp phase), closing to the type's posture template with noise "
                      "(grasp phase)");
  return rec;
}

std::vector<Recording> GenerateGraspDemonstrations(const GeneratorParams& params) {
  std::vector<Recording> out;
  for (const std::string& name : params.grasp_subjects) {
    const Subject& s = FindSubject(name);
    for (const tasks::GraspTypeInfo& g : tasks::GraspTypes()) {
      for (int r = 0; r < params.grasp_repetitions; ++r) out.push_back(GenerateGraspDemonstration(g.name, s, r, params));
    }
  }
  return out;
}

}  // namespace synergos::demo
