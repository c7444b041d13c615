// Tests of the demonstration generator (core/demo/generator.h): determinism per seed, the
// Recording contract, constant segment lengths, minimum-jerk properties against closed forms and
// finite differences, the 216 approach start conditions, the 15 grasp types in 4 families, the
// mirror, and the "generated" labels.

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "core/common/error.h"
#include "core/demo/generator.h"
#include "core/demo/generator_motion.h"
#include "core/demo/human_model.h"
#include "core/tasks/grasp_taxonomy.h"
#include "core/tasks/task_file.h"

namespace synergos::demo {
namespace {

const std::string kTasks = std::string(SYNERGOS_TEST_ROBOTS_DIR) + "/madar/tasks";

tasks::Task Load(const std::string& name) { return tasks::LoadTask(kTasks + "/" + name + ".json"); }

GeneratorParams Small() {
  GeneratorParams p;
  p.repetitions = 2;
  return p;
}

bool Identical(const Recording& a, const Recording& b) {
  if (a.time != b.time || a.source != b.source || a.notes != b.notes) return false;
  for (Side s : {Side::kLeft, Side::kRight}) {
    const ArmTracks &x = a.arm(s), &y = b.arm(s);
    if (x.wrist.present != y.wrist.present) return false;
    for (std::size_t k = 0; k < x.wrist.values.size(); ++k) {
      if (x.wrist.values[k] != y.wrist.values[k] || x.elbow.values[k] != y.elbow.values[k] ||
          !x.wrist_orientation.values[k].coeffs().isApprox(y.wrist_orientation.values[k].coeffs(), 0.0)) {
        return false;
      }
    }
    if (x.hand.present != y.hand.present || (x.hand.present && x.hand.angles != y.hand.angles)) return false;
  }
  return true;
}

bool HasNote(const Recording& r, const std::string& part) {
  for (const std::string& n : r.notes) {
    if (n.find(part) != std::string::npos) return true;
  }
  return false;
}

void ExpectLabelled(const Recording& r, const std::string& task) {
  EXPECT_EQ(r.source.rfind("generated:" + task + ":" + r.subject + ":" + r.trial, 0), 0u) << r.source;
  EXPECT_EQ(r.task, task);
  EXPECT_TRUE(HasNote(r, "generated")) << r.source;
}

void ExpectSegmentLengths(const Recording& r, const Subject& s) {
  for (Side side : {Side::kLeft, Side::kRight}) {
    const ArmTracks& a = r.arm(side);
    if (!a.wrist.present) continue;
    for (std::size_t k = 0; k < r.frame_count(); ++k) {
      ASSERT_NEAR((a.elbow.values[k] - a.shoulder.values[k]).norm(), s.upper_arm, 1e-9) << r.source << " " << k;
      ASSERT_NEAR((a.wrist.values[k] - a.elbow.values[k]).norm(), s.forearm, 1e-9) << r.source << " " << k;
    }
    // Shoulders keep the subject's width.
    if (side == Side::kLeft && r.right.shoulder.present) {
      EXPECT_NEAR((r.left.shoulder.values[0] - r.right.shoulder.values[0]).norm(), s.shoulder_width, 1e-9);
    }
  }
}

// ---- the motion primitives against closed forms ----------------------------------------------------

TEST(MinJerk, ClosedFormProfile) {
  EXPECT_DOUBLE_EQ(MinJerk(0.0), 0.0);
  EXPECT_DOUBLE_EQ(MinJerk(0.5), 0.5);
  EXPECT_DOUBLE_EQ(MinJerk(1.0), 1.0);
  EXPECT_DOUBLE_EQ(MinJerk(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(MinJerk(2.0), 1.0);
  const MinJerkPath path({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, -3)}, {1.0, 3.0});
  // The midpoint of a straight minimum-jerk path is halfway, at half time.
  EXPECT_LT((path.Position(2.0) - Eigen::Vector3d(0.5, 1, -1.5)).norm(), 1e-12);
  for (double tau : {0.1, 0.3, 0.7, 0.9}) {
    EXPECT_LT((path.Position(1 + 2 * tau) - MinJerk(tau) * Eigen::Vector3d(1, 2, -3)).norm(), 1e-12);
  }
}

TEST(MinJerk, RestAtBothEndsAndSmoothThroughVias) {
  const std::vector<Eigen::Vector3d> pts = {{0, 0, 0}, {0.2, 0.1, 0.15}, {0.35, 0.0, 0.1}, {0.4, -0.1, 0}};
  const MinJerkPath path(pts, {0.0, 0.5, 0.9, 1.4});
  const double h = 1e-4;
  for (double t : {0.0, 1.4}) {
    const double s = t == 0.0 ? 1.0 : -1.0;  // difference into the interval
    const Eigen::Vector3d p0 = path.Position(t), p1 = path.Position(t + s * h), p2 = path.Position(t + 2 * s * h);
    EXPECT_LT(((p1 - p0) / h).norm(), 1e-6) << t;                       // velocity ~ 0 (O(h^2))
    EXPECT_LT(((p2 - 2 * p1 + p0) / (h * h)).norm(), 1e-2) << t;         // acceleration ~ 0 (O(h))
  }
  // Through the via points at their times, with continuous velocity and acceleration there.
  for (int i = 1; i <= 2; ++i) {
    const double t = i == 1 ? 0.5 : 0.9;
    EXPECT_LT((path.Position(t) - pts[i]).norm(), 1e-12);
    const Eigen::Vector3d vl = (path.Position(t) - path.Position(t - h)) / h;
    const Eigen::Vector3d vr = (path.Position(t + h) - path.Position(t)) / h;
    EXPECT_LT((vl - vr).norm(), 1e-2);
    EXPECT_GT(vl.norm(), 1e-2);  // does not stop at a via point
  }
}

TEST(MinJerk, OrientationSlerpWithMinimumJerkTiming) {
  const Eigen::Quaterniond a = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond b(Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitZ()));
  const std::vector<OrientationKey> keys = {{0.0, a}, {2.0, b}};
  for (double tau : {0.0, 0.25, 0.5, 0.8, 1.0}) {
    const Eigen::Quaterniond q = OrientationAt(keys, 2 * tau);
    EXPECT_NEAR(a.angularDistance(q), 1.2 * MinJerk(tau), 1e-9);
  }
}

TEST(HumanModel, ElbowIkKeepsLengthsAndIsLowAndOut) {
  for (const Subject& s : StandardSubjects()) {
    for (Side side : {Side::kLeft, Side::kRight}) {
      const Eigen::Vector3d sh = ShoulderPoint(s, side);
      const double out = side == Side::kLeft ? 1 : -1;
      const Eigen::Vector3d w = sh + Eigen::Vector3d(0.4, 0.0, -0.2) * (s.reach() / 0.6);
      const ArmSolution a = SolveElbow(s, side, sh, w, 0.3);
      EXPECT_FALSE(a.moved);
      EXPECT_NEAR((a.elbow - sh).norm(), s.upper_arm, 1e-12);
      EXPECT_NEAR((w - a.elbow).norm(), s.forearm, 1e-12);
      const Eigen::Vector3d mid = 0.5 * (sh + w);
      EXPECT_LT(a.elbow.z(), mid.z());           // low
      EXPECT_GT(out * (a.elbow.y() - mid.y()), 0.0);  // slightly out
      // Out of reach: moved onto the shell, lengths still exact.
      const ArmSolution far = SolveElbow(s, side, sh, sh + Eigen::Vector3d(2, 0, 0), 0.3);
      EXPECT_TRUE(far.moved);
      EXPECT_NEAR((far.wrist - far.elbow).norm(), s.forearm, 1e-12);
    }
  }
  EXPECT_THROW(FindSubject("P99X"), NotFound);
}

TEST(HumanModel, HandJointNamesMatchTheMapping) {
  // The order and names of core/mapping's HumanHandJointNames() (human_frame.h).
  const std::vector<std::string> expected = {
      "thumb_cmc_abduction", "thumb_cmc_opposition", "thumb_mcp_flexion",  "thumb_ip_flexion",
      "index_abduction",     "index_mcp_flexion",    "index_pip_flexion",  "index_dip_flexion",
      "middle_abduction",    "middle_mcp_flexion",   "middle_pip_flexion", "middle_dip_flexion",
      "ring_abduction",      "ring_mcp_flexion",     "ring_pip_flexion",   "ring_dip_flexion",
      "little_abduction",    "little_mcp_flexion",   "little_pip_flexion", "little_dip_flexion"};
  EXPECT_EQ(HumanHandJointNames(), expected);
}

// ---- task demonstrations -----------------------------------------------------------------------

TEST(Generator, SameSeedIdenticalDifferentSeedsDiffer) {
  const tasks::Task t = Load("assembly");
  const Subject& s = FindSubject("P50M");
  GeneratorParams p;
  const Recording a = GenerateTaskDemonstration(t, s, 3, p);
  const Recording b = GenerateTaskDemonstration(t, s, 3, p);
  EXPECT_TRUE(Identical(a, b));
  const Recording other_rep = GenerateTaskDemonstration(t, s, 4, p);
  EXPECT_FALSE(Identical(a, other_rep));
  p.seed = 2;
  const Recording c = GenerateTaskDemonstration(t, s, 3, p);
  EXPECT_FALSE(Identical(a, c));
  EXPECT_NE(a.left.wrist.values.back(), c.left.wrist.values.back());
  // A recording does not depend on which others are generated with it.
  const std::vector<Recording> all = GenerateTaskDemonstrations(t, GeneratorParams{});
  ASSERT_EQ(all.size(), 30u);  // 10 repetitions x 3 subjects
  EXPECT_TRUE(Identical(all[10 + 3], a));
}

TEST(Generator, EveryTaskValidatesWithSubjectLengths) {
  for (const char* name : {"assembly", "pouring", "box", "bottle", "bookshelf_grasp", "free_movement"}) {
    SCOPED_TRACE(name);
    const tasks::Task t = Load(name);
    const std::vector<Recording> recs = GenerateTaskDemonstrations(t, Small());
    ASSERT_EQ(recs.size(), 6u);
    std::set<std::string> sources;
    for (const Recording& r : recs) {
      EXPECT_NO_THROW(r.Validate());
      ExpectLabelled(r, name);
      ExpectSegmentLengths(r, FindSubject(r.subject));
      EXPECT_DOUBLE_EQ(r.rate_hz, 100.0);
      EXPECT_NEAR(r.time[1] - r.time[0], 0.01, 1e-15);
      EXPECT_GT(r.frame_count(), 200u);
      sources.insert(r.source);
    }
    EXPECT_EQ(sources.size(), recs.size());
  }
}

TEST(Generator, WristsStartAndEndAtRest) {
  const Subject& s = FindSubject("P05F");
  for (const char* name : {"assembly", "pouring", "box", "free_movement"}) {
    SCOPED_TRACE(name);
    const Recording r = GenerateTaskDemonstration(Load(name), s, 0, GeneratorParams{});
    const double dt = 1.0 / r.rate_hz;
    for (Side side : {Side::kLeft, Side::kRight}) {
      const auto& w = r.arm(side).wrist.values;
      const std::size_t n = w.size();
      for (std::size_t k : {std::size_t{0}, n - 3}) {
        const Eigen::Vector3d v = (w[k + 1] - w[k]) / dt;
        const Eigen::Vector3d a = (w[k + 2] - 2 * w[k + 1] + w[k]) / (dt * dt);
        EXPECT_LT(v.norm(), 1e-9);
        EXPECT_LT(a.norm(), 1e-6);
      }
      // The wrist moves somewhere in between.
      double max_speed = 0;
      for (std::size_t k = 0; k + 1 < n; ++k) max_speed = std::max(max_speed, (w[k + 1] - w[k]).norm() / dt);
      EXPECT_GT(max_speed, 0.05);  // Pouring's glass hand moves only a few centimetres
      EXPECT_LT(max_speed, 3.0);
    }
  }
}

TEST(Generator, AssemblyHandsCloseWithTheirGraspTypes) {
  const Recording r = GenerateTaskDemonstration(Load("assembly"), FindSubject("P50M"), 0, GeneratorParams{});
  ASSERT_TRUE(r.left.hand.present && r.right.hand.present);
  EXPECT_EQ(r.left.hand.joint_names, HumanHandJointNames());
  // At the end the left hand holds the can with a medium wrap: near its template.
  const Eigen::VectorXd end = r.left.hand.angles.bottomRows(1).transpose();
  EXPECT_LT((end - GraspPostureTemplate("medium_wrap")).cwiseAbs().maxCoeff(), 5 * 0.06);
}

// The Table 4.2 tasks (demonstration begin "start") are the task motion alone: the hands begin
// closed on their objects at the start set's grasps, away from the resting posture.
TEST(Generator, TableTasksBeginWithTheObjectsGrasped) {
  const Subject& s = FindSubject("P50M");
  const Recording r = GenerateTaskDemonstration(Load("assembly"), s, 0, GeneratorParams{});
  const Eigen::VectorXd first = r.left.hand.angles.topRows(1).transpose();
  EXPECT_LT((first - GraspPostureTemplate("medium_wrap")).cwiseAbs().maxCoeff(), 5 * 0.06);
  for (Side side : {Side::kLeft, Side::kRight}) {
    const Eigen::Vector3d rest = RestHandPose(s, side).translation();
    EXPECT_GT((r.arm(side).wrist.values.front() - rest).norm(), 0.2);
  }
  bool noted = false;
  for (const std::string& n : r.notes) noted = noted || n.find("begins with the objects grasped") != std::string::npos;
  EXPECT_TRUE(noted);
  // The bookshelf grasp still begins at rest.
  const Recording b = GenerateTaskDemonstration(Load("bookshelf_grasp"), s, 0, GeneratorParams{});
  EXPECT_LT((b.right.wrist.values.front() - RestHandPose(s, Side::kRight).translation()).norm(), 0.05);
}

// The task file's elbow swivel (demonstration.elbow_swivel_rad) turns the generated elbows out
// about the shoulder-wrist axis and changes nothing else: the same draws, the same wrist path.
TEST(Generator, ElbowSwivelOfTheTaskFileTurnsOnlyTheElbows) {
  const Subject& s = FindSubject("P50M");
  tasks::Task low = Load("assembly");
  low.demonstration.elbow_swivel_rad = 0.30;
  tasks::Task high = low;
  high.demonstration.elbow_swivel_rad = 1.10;
  EXPECT_EQ(tasks::Task().demonstration.elbow_swivel_rad, 0.30);  // the default
  const Recording a = GenerateTaskDemonstration(low, s, 0, GeneratorParams{});
  const Recording b = GenerateTaskDemonstration(high, s, 0, GeneratorParams{});
  for (Side side : {Side::kLeft, Side::kRight}) {
    const double out = side == Side::kLeft ? 1 : -1;
    ASSERT_EQ(a.arm(side).wrist.values.size(), b.arm(side).wrist.values.size());
    const std::size_t n = a.arm(side).wrist.values.size();
    double up = 0.0, outward = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_LT((a.arm(side).wrist.values[i] - b.arm(side).wrist.values[i]).norm(), 1e-12) << i;
      const Eigen::Vector3d ea = a.arm(side).elbow.values[i], eb = b.arm(side).elbow.values[i];
      EXPECT_NEAR((ea - a.arm(side).shoulder.values[i]).norm(), (eb - b.arm(side).shoulder.values[i]).norm(),
                  1e-9);
      EXPECT_GT((ea - eb).norm(), 0.02) << i;
      up += (eb.z() - ea.z()) / static_cast<double>(n);
      outward += out * (eb.y() - ea.y()) / static_cast<double>(n);
    }
    EXPECT_GT(up, 0.03) << "elbows raised";
    EXPECT_GT(outward, 0.03) << "elbows out";
  }
}

TEST(Generator, MirroredFreeMovement) {
  const tasks::Task t = Load("free_movement");
  const Recording r = GenerateTaskDemonstration(t, FindSubject("P95M"), 1, GeneratorParams{});
  const Recording m = MirrorRecording(r);
  EXPECT_NO_THROW(m.Validate());
  EXPECT_EQ(m.source, r.source + "-mirrored");
  EXPECT_EQ(m.trial, "1-mirrored");
  ExpectLabelled(m, "free_movement");
  ExpectSegmentLengths(m, FindSubject("P95M"));
  const Eigen::Matrix3d M = Eigen::Vector3d(1, -1, 1).asDiagonal();
  for (std::size_t k = 0; k < r.frame_count(); k += 37) {
    EXPECT_LT((m.left.wrist.values[k] - M * r.right.wrist.values[k]).norm(), 1e-12);
    EXPECT_LT((m.right.elbow.values[k] - M * r.left.elbow.values[k]).norm(), 1e-12);
    const Eigen::Matrix3d R = m.left.wrist_orientation.values[k].toRotationMatrix();
    EXPECT_NEAR(R.determinant(), 1.0, 1e-9);
  }
  const Recording back = MirrorRecording(m);
  for (std::size_t k = 0; k < r.frame_count(); k += 37) {
    EXPECT_LT((back.left.wrist.values[k] - r.left.wrist.values[k]).norm(), 1e-12);
    EXPECT_LT(back.left.wrist_orientation.values[k].angularDistance(r.left.wrist_orientation.values[k]), 1e-9);
  }
  // Rest posture: the left hand's thumb (hand -y for the left hand) points forward, like the right's (+y).
  EXPECT_GT((-RestHandPose(FindSubject("P50M"), Side::kLeft).linear().col(1)).x(), 0.99);
  EXPECT_GT(RestHandPose(FindSubject("P50M"), Side::kRight).linear().col(1).x(), 0.99);
}

// ---- the approach ------------------------------------------------------------------------------

TEST(Approach, TheSetHas216StartConditions) {
  const tasks::Task t = Load("approach");
  const auto conditions = ApproachStartConditions(t);
  ASSERT_EQ(conditions.size(), 216u);
  const std::vector<Recording> recs = GenerateApproachDemonstrations(t, GeneratorParams{});
  ASSERT_EQ(recs.size(), 216u);
  std::set<std::string> sources;
  std::set<double> rhos;
  const Subject& s = FindSubject("P50M");
  for (std::size_t c = 0; c < recs.size(); c += 1) {
    const Recording& r = recs[c];
    sources.insert(r.source);
    if (c % 9 != 0) continue;
    SCOPED_TRACE(r.source);
    EXPECT_NO_THROW(r.Validate());
    ExpectLabelled(r, "approach");
    ExpectSegmentLengths(r, s);
    ASSERT_TRUE(r.pelvis.present);
    // The walk starts rho from the table centre (world (0.8, 0)) and ends in front of the table.
    const Eigen::Isometry3d world_from_canonical = r.frame.canonical_from_source.inverse();
    const Eigen::Vector3d p0 = world_from_canonical * r.pelvis.positions.front();
    const Eigen::Vector3d p1 = world_from_canonical * r.pelvis.positions.back();
    const double rho = conditions[c].at("rho");
    rhos.insert(rho);
    EXPECT_NEAR(std::hypot(p0.x() - 0.8, p0.y()), rho, 1e-9);
    EXPECT_NEAR(p0.z(), s.hip_height, 1e-9);
    EXPECT_LT(std::hypot(p1.x() - 0.8, p1.y()), 0.85);
    // Start heading: facing the table turned by theta_t.
    const Eigen::Vector3d fwd = world_from_canonical.linear() * (r.pelvis.orientations.front() * Eigen::Vector3d::UnitX());
    const double facing = std::atan2(-p0.y(), 0.8 - p0.x());
    EXPECT_NEAR(std::remainder(std::atan2(fwd.y(), fwd.x()) - facing - conditions[c].at("theta_t"), 2 * M_PI), 0.0,
                1e-9);
    // The canonical origin is the shoulder midpoint at the end.
    EXPECT_LT((0.5 * (r.left.shoulder.values.back() + r.right.shoulder.values.back())).norm(), 1e-9);
  }
  EXPECT_EQ(sources.size(), 216u);
  EXPECT_EQ(rhos, (std::set<double>{2.0, 3.0}));
}

// ---- hand grasps -------------------------------------------------------------------------------

TEST(Grasps, FifteenTypesInFourFamilies) {
  const std::vector<Recording> recs = GenerateGraspDemonstrations(GeneratorParams{});
  ASSERT_EQ(recs.size(), 15u * 12u);  // the thesis's 180 demonstrations
  std::set<std::string> types;
  std::set<int> families;
  std::size_t samples = 0;
  for (const Recording& r : recs) {
    ASSERT_EQ(r.task.rfind("grasp_", 0), 0u);
    const tasks::GraspTypeInfo* info = tasks::FindGraspType(r.task.substr(6));
    ASSERT_NE(info, nullptr) << r.task;
    types.insert(info->name);
    families.insert(info->family);
    samples += r.frame_count();
    EXPECT_DOUBLE_EQ(r.rate_hz, 50.0);
    EXPECT_FALSE(r.left.wrist.present);
    ASSERT_TRUE(r.right.hand.present);
    EXPECT_EQ(r.right.hand.joint_names.size(), 20u);
    ExpectLabelled(r, r.task);
    EXPECT_TRUE(HasNote(r, "grasp family " + std::to_string(info->family)));
  }
  EXPECT_EQ(types.size(), 15u);
  EXPECT_EQ(families, (std::set<int>{1, 2, 3, 4}));
  EXPECT_GT(samples, 15000u);  // "more than 15,000 configuration samples"
  for (std::size_t i = 0; i < recs.size(); i += 17) {
    SCOPED_TRACE(recs[i].source);
    EXPECT_NO_THROW(recs[i].Validate());
    ExpectSegmentLengths(recs[i], FindSubject("P50M"));
  }
}

TEST(Grasps, PreGraspOpensThenTheTypeCloses) {
  const Subject& s = FindSubject("P50M");
  for (const tasks::GraspTypeInfo& g : tasks::GraspTypes()) {
    SCOPED_TRACE(g.name);
    const Recording r = GenerateGraspDemonstration(g.name, s, 0, GeneratorParams{});
    const Eigen::MatrixXd& q = r.right.hand.angles;
    // Mean finger flexion (MCP, PIP, DIP of the four fingers): down to the opening, then up.
    auto flexion = [&](Eigen::Index k) {
      double sum = 0;
      for (int f = 0; f < 4; ++f)
        for (int j = 1; j <= 3; ++j) sum += q(k, 4 + 4 * f + j);
      return sum / 12;
    };
    Eigen::Index open_k = 0;
    for (Eigen::Index k = 0; k < q.rows(); ++k) {
      if (flexion(k) < flexion(open_k)) open_k = k;
    }
    EXPECT_GT(open_k, 5);
    EXPECT_LT(open_k, q.rows() - 10);
    EXPECT_LT(flexion(open_k), flexion(0));
    EXPECT_GT(flexion(q.rows() - 1), flexion(open_k) + 0.2);
    const Eigen::VectorXd end = q.bottomRows(1).transpose();
    EXPECT_LT((end - GraspPostureTemplate(g.name)).cwiseAbs().maxCoeff(), 5 * 0.06);
  }
  EXPECT_THROW(GenerateGraspDemonstration("platform", s, 0, GeneratorParams{}), InvalidArgument);
}

TEST(Generator, BadParametersNameTheField) {
  GeneratorParams p;
  p.rate_hz = 0;
  try {
    GenerateTaskDemonstration(Load("assembly"), FindSubject("P50M"), 0, p);
    ADD_FAILURE() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("generator.rate_hz"), std::string::npos) << e.what();
  }
  Subject bad = FindSubject("P50M");
  bad.forearm = std::nan("");
  EXPECT_THROW(GenerateTaskDemonstration(Load("assembly"), bad, 0, GeneratorParams{}), InvalidArgument);
  EXPECT_THROW(GenerateTaskDemonstration(Load("approach"), FindSubject("P50M"), 0, GeneratorParams{}), InvalidArgument);
}

}  // namespace
}  // namespace synergos::demo
