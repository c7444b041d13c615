// Tests of core/demo: the readers against small fixtures with deliberate faults
// (tests/data/demo/), the cluster fit against closed forms, the CSV round trip, resampling, and a
// plausibility check on a subset of the shared recordings when they are present.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>
#include <string>

#include "core/common/error.h"
#include "core/demo/assembly_reader.h"
#include "core/demo/recording.h"
#include "core/demo/recording_csv.h"
#include "core/demo/resample.h"
#include "core/demo/rigid_fit.h"
#include "core/demo/vicon_reader.h"

namespace synergos::demo {
namespace {

const std::string kFixtures = std::string(SYNERGOS_TEST_DATA_DIR) + "/demo";

// Runs `f`, expects InvalidArgument, and returns its text.
template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected InvalidArgument";
  return "";
}

const Issue* FindIssue(const Recording& rec, int line, const std::string& what_part) {
  for (const Issue& i : rec.issues) {
    if (i.line == line && i.what.find(what_part) != std::string::npos) return &i;
  }
  return nullptr;
}

std::string AllIssues(const Recording& rec) {
  std::string out;
  for (const Issue& i : rec.issues) out += i.ToString() + "\n";
  return out;
}

bool HasNote(const Recording& rec, const std::string& part) {
  for (const std::string& n : rec.notes) {
    if (n.find(part) != std::string::npos) return true;
  }
  return false;
}

// ---- human_assembly ------------------------------------------------------------------------------

// The fixture's geometry (camera frame, metres): shoulders fixed at (+-0.16, -0.25, 0.85), elbows
// fixed, the left wrist at (0.12 + 0.01 k, 0.10, 0.62) and the right at (-0.12 - 0.01 k, 0.10, 0.63)
// in frame k. Faults: line 4 left wrist nan, line 6 has 17 values, line 9 left wrist 0.4 m off,
// line 11 repeats line 10, line 14 right elbow nan.
const char* kAssemblyFixture = "assembly/Task9/Human1/synthetic1.txt";

TEST(Assembly, FixtureFaultsAreReportedWithLinesAndRepaired) {
  const Recording rec = ReadAssembly(kFixtures, kAssemblyFixture);
  rec.Validate();
  ASSERT_EQ(rec.frame_count(), 14u);
  EXPECT_EQ(rec.task, "Task9");
  EXPECT_EQ(rec.subject, "Human1");
  EXPECT_EQ(rec.trial, "synthetic1");
  EXPECT_EQ(rec.source, kAssemblyFixture);
  EXPECT_EQ(rec.source_sha256.size(), 64u);
  EXPECT_DOUBLE_EQ(rec.rate_hz, 30.0);
  EXPECT_DOUBLE_EQ(rec.time[13], 13.0 / 30.0);
  EXPECT_TRUE(HasNote(rec, "no frame rate stated: assumed 30 Hz")) << rec.notes.front();
  EXPECT_TRUE(HasNote(rec, "no wrist orientation"));
  EXPECT_FALSE(rec.left.wrist_orientation.present);

  const std::string all = AllIssues(rec);
  const Issue* nan4 = FindIssue(rec, 4, "left arm: not finite");
  ASSERT_NE(nan4, nullptr) << all;
  EXPECT_EQ(nan4->action, IssueAction::kRepaired);
  EXPECT_EQ(nan4->ToString(), std::string(kAssemblyFixture) + ":4: left arm: not finite (repaired)");
  EXPECT_EQ(FindIssue(rec, 4, "right arm"), nullptr) << all;
  for (const char* arm : {"left arm: wrong column count", "right arm: wrong column count"}) {
    const Issue* i = FindIssue(rec, 6, arm);
    ASSERT_NE(i, nullptr) << all;
    EXPECT_NE(i->what.find("expected 18 values, got 17"), std::string::npos);
    EXPECT_EQ(i->action, IssueAction::kRepaired);
  }
  const Issue* jump = FindIssue(rec, 9, "left arm: jump");
  ASSERT_NE(jump, nullptr) << all;
  EXPECT_NE(jump->what.find("moves 0.400 m from line 8"), std::string::npos) << jump->what;
  EXPECT_EQ(jump->action, IssueAction::kRepaired);
  ASSERT_NE(FindIssue(rec, 11, "left arm: duplicate of the previous frame"), nullptr) << all;
  const Issue* end = FindIssue(rec, 14, "right arm: not finite");
  ASSERT_NE(end, nullptr) << all;
  EXPECT_EQ(end->action, IssueAction::kDropped);
  EXPECT_EQ(rec.issues.size(), 7u) << all;

  // Repairs are linear interpolation: on this linear motion they give back the true values.
  const Eigen::Isometry3d& tf = rec.frame.canonical_from_source;
  for (int k : {3, 5, 8, 10}) {
    ASSERT_TRUE(rec.left.wrist.valid[k]);
    const Eigen::Vector3d truth = tf * Eigen::Vector3d(0.12 + 0.01 * k, 0.10, 0.62);
    EXPECT_LT((rec.left.wrist.values[k] - truth).norm(), 1e-12) << "frame " << k;
  }
  EXPECT_FALSE(rec.right.elbow.valid[13]);
  EXPECT_TRUE(std::isnan(rec.right.wrist.values[13].x()));
  EXPECT_TRUE(rec.left.wrist.valid[13]);
}

TEST(Assembly, CanonicalFramePutsLeftShoulderAtPlusYAndWristsBelow) {
  const Recording rec = ReadAssembly(kFixtures, kAssemblyFixture);
  for (std::size_t k = 0; k < rec.frame_count(); ++k) {
    if (!rec.left.wrist.valid[k] || !rec.right.wrist.valid[k]) continue;
    EXPECT_NEAR((rec.left.shoulder.values[k] - Eigen::Vector3d(0, 0.16, 0)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((rec.right.shoulder.values[k] - Eigen::Vector3d(0, -0.16, 0)).norm(), 0.0, 1e-12);
    EXPECT_LT(rec.left.wrist.values[k].z(), rec.left.shoulder.values[k].z());
    EXPECT_LT(rec.right.wrist.values[k].z(), rec.right.shoulder.values[k].z());
    // Facing the camera: the wrists (nearer the camera than the shoulders) are in front.
    EXPECT_GT(rec.left.wrist.values[k].x(), 0.0);
    EXPECT_GT(rec.left.wrist.values[k].y(), 0.0);
    EXPECT_LT(rec.right.wrist.values[k].y(), 0.0);
  }
  const Eigen::Matrix3d r = rec.frame.canonical_from_source.linear();
  EXPECT_NEAR((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
}

TEST(Assembly, MalformedFilesNameFileAndLine) {
  EXPECT_NE(ErrorOf([] { ParseAssembly("", "a.txt"); }).find("a.txt:1: empty file"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseAssembly("\n\n", "a.txt"); }).find("a.txt:1"), std::string::npos);
  std::string good;
  for (int i = 0; i < 18; ++i) good += "0.5 ";
  const std::string bad_number = good + "\n" + "0.5 0.5 x " + good.substr(12) + "\n";
  EXPECT_NE(
      ErrorOf([&] { ParseAssembly(bad_number, "a.txt"); }).find("a.txt:2:3: expected a number, got 'x'"),
      std::string::npos);
  EXPECT_NE(
      ErrorOf([] { ParseAssembly("1 2 3\n4 5 6\n", "b.txt"); }).find("b.txt:1: expected 18 values, got 3"),
      std::string::npos);
}

// ---- rigid cluster fit ---------------------------------------------------------------------------

TEST(RigidFit, RecoversAKnownRigidMotionExactly) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix3Xd ref(3, 4);
    for (int i = 0; i < 12; ++i) ref(i % 3, i / 3) = 100.0 * u(rng);
    const Eigen::Quaterniond q = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    motion.linear() = q.toRotationMatrix();
    motion.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 500.0;
    const Eigen::Matrix3Xd cur = motion * ref;
    const RigidFit fit = FitRigid(ref, cur);
    ASSERT_TRUE(fit.ok);
    EXPECT_LT((fit.transform.matrix() - motion.matrix()).norm(), 1e-9);
    EXPECT_LT(fit.rms_residual, 1e-9);
    // Three of four markers are enough.
    const RigidFit three = FitRigid(ref.leftCols(3), cur.leftCols(3));
    ASSERT_TRUE(three.ok);
    EXPECT_LT((three.transform.matrix() - motion.matrix()).norm(), 1e-9);
    // A landmark carried by the cluster follows the motion.
    const Eigen::Vector3d landmark(10, 20, 30);
    EXPECT_LT((three.transform * landmark - motion * landmark).norm(), 1e-9);
  }
}

TEST(RigidFit, RejectsDegenerateInputAndReportsResidual) {
  Eigen::Matrix3Xd line(3, 3);
  line << 0, 1, 2, 0, 1, 2, 0, 1, 2;
  EXPECT_FALSE(FitRigid(line, line).ok);
  EXPECT_FALSE(FitRigid(line.leftCols(2), line.leftCols(2)).ok);
  Eigen::Matrix3Xd ref(3, 4), cur(3, 4);
  ref << 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1;
  cur = ref;
  cur(2, 3) += 0.4;  // one marker slid: no rigid motion fits exactly
  const RigidFit fit = FitRigid(ref, cur);
  ASSERT_TRUE(fit.ok);
  EXPECT_GT(fit.rms_residual, 0.05);
  EXPECT_NEAR(fit.transform.linear().determinant(), 1.0, 1e-12);
}

// ---- Vicon ---------------------------------------------------------------------------------------

// The fixture (lab frame, mm): GTH at (+-180, 0, 400), arms straight forward in the static trial
// (elbow centre y = 280, wrist centre y = 530, finger base y = 630, palm down). In movement frame
// k (1-based) every right-arm marker is rotated about the lab X axis through RGTH by -2(k-1) deg.
// Faults: frame 5 lacks RLAR3 (3 markers left: fine), frames 8-9 lack RLAR1-2, frames 14-16 lack
// RHAN1-2, frame 12 has only X of RFTP. Data lines are 5 + frame.
TEST(Vicon, StaticCalibrationGivesSegmentLengthsAndHandFrame) {
  const ViconCalibration cal = ReadViconCalibration(kFixtures, "vicon/TST001_static.csv");
  EXPECT_EQ(cal.subject, "TST001");
  ASSERT_EQ(cal.sides.size(), 2u);
  const ViconSideCalibration& right = cal.sides.at(Side::kRight);
  EXPECT_NEAR(right.upper_arm_m, 0.280, 1e-9);
  EXPECT_NEAR(right.forearm_m, 0.250, 1e-9);
  // Palm down, fingers forward: the hand frame's x is lab +Y, z lab +Z.
  EXPECT_LT((right.hand_rotation.col(0) - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  EXPECT_LT((right.hand_rotation.col(2) - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  const ViconSideCalibration& left = cal.sides.at(Side::kLeft);
  EXPECT_LT((left.hand_rotation.col(2) - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
}

TEST(Vicon, TrialRebuildsTheRecordedArmThroughTheClusters) {
  const ViconCalibration cal = ReadViconCalibration(kFixtures, "vicon/TST001_static.csv");
  const Recording rec = ReadViconTrial(kFixtures, "vicon/TST001DR1.csv", cal);
  rec.Validate();
  ASSERT_EQ(rec.frame_count(), 16u);
  EXPECT_DOUBLE_EQ(rec.rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(rec.time[15], 0.15);
  EXPECT_EQ(rec.source_line.front(), 6);
  EXPECT_EQ(rec.task, "drinking");
  EXPECT_EQ(rec.subject, "TST001");
  EXPECT_FALSE(rec.left.wrist.present);
  EXPECT_FALSE(rec.left.shoulder.present);
  EXPECT_TRUE(HasNote(rec, "only the right arm is filled"));
  ASSERT_TRUE(rec.right.wrist_orientation.present);

  const std::string all = AllIssues(rec);
  const Issue* lar = FindIssue(rec, 13, "right wrist: cluster RLAR has fewer than 3");
  ASSERT_NE(lar, nullptr) << all;
  EXPECT_EQ(lar->end_line, 14);
  EXPECT_EQ(lar->action, IssueAction::kRepaired);
  const Issue* han = FindIssue(rec, 19, "right wrist orientation: cluster RHAN");
  ASSERT_NE(han, nullptr) << all;
  EXPECT_EQ(han->end_line, 21);
  EXPECT_EQ(han->action, IssueAction::kDropped);
  ASSERT_NE(FindIssue(rec, 17, "marker RFTP: 1 of 3 coordinates"), nullptr) << all;
  EXPECT_EQ(rec.issues.size(), 3u) << all;

  for (std::size_t k = 0; k < rec.frame_count(); ++k) {
    const double th = -2.0 * static_cast<double>(k) * M_PI / 180.0;
    // Canonical: x = lab Y, y = -lab X, z = lab Z; origin at the shoulder midpoint (0, 0, 400 mm).
    EXPECT_LT((rec.right.shoulder.values[k] - Eigen::Vector3d(0, -0.18, 0)).norm(), 1e-8);
    const Eigen::Vector3d elbow(0.280 * std::cos(th), -0.18, 0.280 * std::sin(th));
    EXPECT_LT((rec.right.elbow.values[k] - elbow).norm(), 1e-8) << k;
    const Eigen::Vector3d wrist(0.530 * std::cos(th), -0.18, 0.530 * std::sin(th));
    ASSERT_TRUE(rec.right.wrist.valid[k]);
    // Frames 8-9 (k = 7, 8) are interpolated along the chord of the arc.
    EXPECT_LT((rec.right.wrist.values[k] - wrist).norm(), (k == 7 || k == 8) ? 1e-3 : 1e-8) << k;
    if (k >= 13) {
      EXPECT_FALSE(rec.right.wrist_orientation.valid[k]);
      continue;
    }
    ASSERT_TRUE(rec.right.wrist_orientation.valid[k]);
    const Eigen::Quaterniond expected(Eigen::AngleAxisd(-th, Eigen::Vector3d::UnitY()));
    // 1e-6 rad: the file holds 6 decimals of mm on a cluster about 30 mm across.
    EXPECT_LT(rec.right.wrist_orientation.values[k].angularDistance(expected), 1e-6) << k;
  }
}

TEST(Vicon, MalformedFilesNameFileAndLine) {
  const std::string head = "Trajectories\n100\n,,S:A,,\nFrame,Sub Frame,X,Y,Z\n,,mm,mm,mm\n";
  EXPECT_NE(ErrorOf([&] { ParseViconTrajectories("", "v.csv"); }).find("v.csv:1"), std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              ParseViconTrajectories("Devices\n100\n", "v.csv");
            }).find("v.csv:1:1: expected 'Trajectories'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ParseViconTrajectories("Trajectories\nfast\n", "v.csv"); }).find("v.csv:2:1"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              ParseViconTrajectories(head + "1,0,1,2\n", "v.csv");
            }).find("v.csv:6: expected 5 fields"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ParseViconTrajectories(head + "1,0,1,two,3\n", "v.csv"); }).find("v.csv:6:4"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf([&] { ParseViconTrajectories(head + "2,0,1,2,3\n1,0,1,2,3\n", "v.csv"); }).find("v.csv:7:1"),
      std::string::npos);
  EXPECT_NE(ErrorOf([&] { ParseViconTrajectories(head, "v.csv"); }).find("v.csv:6"), std::string::npos);
  const ViconTrajectories ok =
      ParseViconTrajectories("\xEF\xBB\xBF" + head + "1,0,1,2,3\n2,0,,,\n3,0,nan,1,1\n", "v.csv");
  EXPECT_EQ(ok.marker_names, std::vector<std::string>{"A"});
  EXPECT_TRUE(std::isnan(ok.markers[0](0, 1)));
  EXPECT_TRUE(std::isnan(ok.markers[0](1, 2)));
  ASSERT_EQ(ok.issues.size(), 1u);
  EXPECT_EQ(ok.issues[0].line, 8);
}

// ---- simple CSV ----------------------------------------------------------------------------------

Recording MakeFullRecording() {
  Recording rec;
  const std::size_t n = 5;
  rec.rate_hz = 50;
  rec.task = "pouring";
  rec.subject = "S1";
  rec.trial = "3";
  rec.source = "own/pouring_3.csv";
  rec.source_sha256 = std::string(64, 'a');
  rec.frame.source_frame = "glove and tracker, metres";
  rec.frame.rule = "identity";
  rec.frame.canonical_from_source.translation() = Eigen::Vector3d(0.1, -0.2, 1.0 / 3.0);
  rec.notes = {"generated", "hand from a glove"};
  rec.issues.push_back({"own/raw.txt", 7, 9, "left arm: jump (0.3 m)", IssueAction::kRepaired});
  for (std::size_t k = 0; k < n; ++k) {
    rec.time.push_back(0.02 * static_cast<double>(k) + 1.0 / 7.0);
    rec.source_line.push_back(static_cast<int>(k) + 2);
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (Side side : {Side::kLeft, Side::kRight}) {
    ArmTracks& arm = rec.arm(side);
    for (PointTrack* t : {&arm.shoulder, &arm.elbow, &arm.wrist}) {
      ResetPointTrack(*t, n);
      for (std::size_t k = 0; k < n; ++k) {
        t->values[k] = Eigen::Vector3d(u(rng), u(rng), u(rng)) / 3.0;
        t->valid[k] = true;
      }
    }
    ResetOrientationTrack(arm.wrist_orientation, n);
    arm.hand.present = true;
    arm.hand.joint_names = {"index_mcp", "thumb_cmc"};
    arm.hand.angles.resize(n, 2);
    arm.hand.valid.assign(n, true);
    for (std::size_t k = 0; k < n; ++k) {
      arm.wrist_orientation.values[k] = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
      arm.wrist_orientation.valid[k] = true;
      arm.hand.angles.row(k) << u(rng), u(rng);
    }
  }
  rec.left.wrist.valid[2] = false;
  rec.left.wrist.values[2] = NanVector();
  rec.right.wrist_orientation.valid[4] = false;
  rec.right.wrist_orientation.values[4] = NanQuaternion();
  rec.right.hand.valid[0] = false;
  rec.right.hand.angles.row(0).setConstant(std::nan(""));
  rec.pelvis.present = true;
  for (std::size_t k = 0; k < n; ++k) {
    rec.pelvis.positions.push_back(Eigen::Vector3d(u(rng), u(rng), 0.9));
    rec.pelvis.orientations.push_back(
        Eigen::Quaterniond(Eigen::AngleAxisd(u(rng), Eigen::Vector3d::UnitZ())));
    rec.pelvis.valid.push_back(true);
  }
  rec.Validate();
  return rec;
}

void ExpectSamePoints(const PointTrack& a, const PointTrack& b, const std::string& name) {
  ASSERT_EQ(a.present, b.present) << name;
  ASSERT_EQ(a.valid, b.valid) << name;
  for (std::size_t k = 0; k < a.values.size(); ++k) {
    if (a.valid[k]) {
      EXPECT_EQ(a.values[k], b.values[k]) << name << " frame " << k;
    }
  }
}

void ExpectSameRecording(const Recording& a, const Recording& b) {
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.rate_hz, b.rate_hz);
  EXPECT_EQ(a.source_line, b.source_line);
  EXPECT_EQ(a.task, b.task);
  EXPECT_EQ(a.subject, b.subject);
  EXPECT_EQ(a.trial, b.trial);
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.source_sha256, b.source_sha256);
  EXPECT_EQ(a.frame.source_frame, b.frame.source_frame);
  EXPECT_EQ(a.frame.canonical_frame, b.frame.canonical_frame);
  EXPECT_EQ(a.frame.rule, b.frame.rule);
  EXPECT_EQ(a.frame.source_units_to_metres, b.frame.source_units_to_metres);
  EXPECT_EQ(a.frame.canonical_from_source.matrix(), b.frame.canonical_from_source.matrix());
  EXPECT_EQ(a.notes, b.notes);
  ASSERT_EQ(a.issues.size(), b.issues.size());
  for (std::size_t i = 0; i < a.issues.size(); ++i) {
    EXPECT_EQ(a.issues[i].ToString(), b.issues[i].ToString());
  }
  for (Side side : {Side::kLeft, Side::kRight}) {
    const ArmTracks& x = a.arm(side);
    const ArmTracks& y = b.arm(side);
    ExpectSamePoints(x.shoulder, y.shoulder, "shoulder");
    ExpectSamePoints(x.elbow, y.elbow, "elbow");
    ExpectSamePoints(x.wrist, y.wrist, "wrist");
    ASSERT_EQ(x.wrist_orientation.present, y.wrist_orientation.present);
    ASSERT_EQ(x.wrist_orientation.valid, y.wrist_orientation.valid);
    for (std::size_t k = 0; k < x.wrist_orientation.values.size(); ++k) {
      if (x.wrist_orientation.valid[k]) {
        EXPECT_EQ(x.wrist_orientation.values[k].coeffs(), y.wrist_orientation.values[k].coeffs());
      }
    }
    ASSERT_EQ(x.hand.present, y.hand.present);
    EXPECT_EQ(x.hand.joint_names, y.hand.joint_names);
    ASSERT_EQ(x.hand.valid, y.hand.valid);
    for (std::size_t k = 0; k < x.hand.valid.size(); ++k) {
      if (x.hand.valid[k]) {
        EXPECT_EQ(x.hand.angles.row(k), y.hand.angles.row(k));
      }
    }
  }
  ASSERT_EQ(a.pelvis.present, b.pelvis.present);
  EXPECT_EQ(a.pelvis.valid, b.pelvis.valid);
  for (std::size_t k = 0; k < a.pelvis.valid.size(); ++k) {
    if (!a.pelvis.valid[k]) continue;
    EXPECT_EQ(a.pelvis.positions[k], b.pelvis.positions[k]);
    EXPECT_EQ(a.pelvis.orientations[k].coeffs(), b.pelvis.orientations[k].coeffs());
  }
}

TEST(RecordingCsv, RoundTripIsExact) {
  const Recording rec = MakeFullRecording();
  std::ostringstream out;
  WriteRecordingCsv(rec, out);
  const Recording back = ParseRecordingCsv(out.str(), "round.csv");
  ExpectSameRecording(rec, back);

  const Recording assembly = ReadAssembly(kFixtures, kAssemblyFixture);
  std::ostringstream out2;
  WriteRecordingCsv(assembly, out2);
  ExpectSameRecording(assembly, ParseRecordingCsv(out2.str(), "assembly.csv"));

  const std::string path = (std::filesystem::temp_directory_path() / "synergos_demo_round_trip.csv").string();
  WriteRecordingCsvFile(rec, path);
  ExpectSameRecording(rec, ReadRecordingCsv("", path));
  std::filesystem::remove(path);
}

TEST(RecordingCsv, MalformedFilesNameFileLineAndColumn) {
  auto error = [](const std::string& text) { return ErrorOf([&] { ParseRecordingCsv(text, "u.csv"); }); };
  EXPECT_NE(error("").find("u.csv:1: empty file"), std::string::npos);
  EXPECT_NE(error("# task: x\n").find("u.csv:1: expected a header row"), std::string::npos);
  EXPECT_NE(error("t,left_knee_x\n0,1\n").find("u.csv:1:2: unknown column 'left_knee_x'"), std::string::npos);
  EXPECT_NE(error("t,left_wrist_x,left_wrist_y\n0,1,2\n")
                .find("u.csv:1: column group "
                      "'left_wrist' lacks its "
                      "component 'z'"),
            std::string::npos);
  EXPECT_NE(error("left_wrist_x,left_wrist_y,left_wrist_z\n0,1,2\n")
                .find("u.csv:1: expected a "
                      "column 't'"),
            std::string::npos);
  EXPECT_NE(error("t,t\n").find("u.csv:1:2"), std::string::npos);
  const std::string h = "t,right_elbow_x,right_elbow_y,right_elbow_z\n";
  EXPECT_NE(error(h + "0,1,2,3\n0.1,1,2\n").find("u.csv:3: expected 4 fields"), std::string::npos);
  EXPECT_NE(error(h + "0,1,2,3\n0.1,1,abc,3\n").find("u.csv:3:3: column 'right_elbow_y'"), std::string::npos);
  EXPECT_NE(error(h + "0,1,2,3\n0,1,2,3\n").find("u.csv:3:1"), std::string::npos);
  EXPECT_NE(error(h).find("u.csv:2: expected at least one row"), std::string::npos);

  // NaN and incomplete cells are reported and dropped; empty groups are plain missing values.
  const Recording rec = ParseRecordingCsv(h + "0,1,2,3\n0.1,nan,2,3\n0.2,,,\n0.3,1,,3\n", "u.csv");
  ASSERT_EQ(rec.frame_count(), 4u);
  EXPECT_EQ(rec.right.elbow.valid, (std::vector<bool>{true, false, false, false}));
  EXPECT_FALSE(rec.left.elbow.present);
  ASSERT_EQ(rec.issues.size(), 2u) << AllIssues(rec);
  EXPECT_EQ(rec.issues[0].ToString(), "u.csv:3: right_elbow: not finite (dropped)");
  EXPECT_EQ(rec.issues[1].ToString(), "u.csv:5: right_elbow: incomplete (2 of 3 values) (dropped)");
}

TEST(RecordingCsv, DocumentedExampleParses) {
  const std::string text =
      "# synergos recording v1\n# task: pouring\n# subject: S1\n# rate_hz: 50\n# note: generated\n"
      "t,source_line,left_shoulder_x,left_shoulder_y,left_shoulder_z,left_wrist_x,left_wrist_y,"
      "left_wrist_z,left_wrist_qw,left_wrist_qx,left_wrist_qy,left_wrist_qz,left_hand_index_mcp\n"
      "0,2,0,0.16,0,0.3,0.2,-0.3,1,0,0,0,0.1\n"
      "0.02,3,0,0.16,0,0.31,0.2,-0.3,1,0,0,0,\n";
  const Recording rec = ParseRecordingCsv(text, "example.csv");
  EXPECT_EQ(rec.task, "pouring");
  EXPECT_EQ(rec.rate_hz, 50.0);
  EXPECT_EQ(rec.notes, std::vector<std::string>{"generated"});
  ASSERT_EQ(rec.frame_count(), 2u);
  EXPECT_TRUE(rec.left.wrist_orientation.present);
  EXPECT_FALSE(rec.left.elbow.present);
  EXPECT_EQ(rec.left.hand.joint_names, std::vector<std::string>{"index_mcp"});
  EXPECT_EQ(rec.left.hand.valid, (std::vector<bool>{true, false}));
  EXPECT_TRUE(rec.issues.empty());
}

// ---- resampling ----------------------------------------------------------------------------------

TEST(Resample, LinearPositionsSlerpQuaternionsAndMasks) {
  Recording rec;
  const std::size_t n = 4;
  rec.rate_hz = 10;
  for (std::size_t k = 0; k < n; ++k) {
    rec.time.push_back(0.1 * static_cast<double>(k));
    rec.source_line.push_back(static_cast<int>(k) + 1);
  }
  ResetPointTrack(rec.left.wrist, n);
  ResetOrientationTrack(rec.left.wrist_orientation, n);
  for (std::size_t k = 0; k < n; ++k) {
    rec.left.wrist.values[k] = Eigen::Vector3d(static_cast<double>(k), 0, 1);
    rec.left.wrist.valid[k] = k != 3;
    rec.left.wrist_orientation.values[k] =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.4 * static_cast<double>(k), Eigen::Vector3d::UnitZ()));
    rec.left.wrist_orientation.valid[k] = true;
  }
  rec.left.wrist.values[3] = NanVector();
  const Recording out = Resample(rec, 40.0);
  out.Validate();
  ASSERT_EQ(out.frame_count(), 13u);
  EXPECT_DOUBLE_EQ(out.rate_hz, 40.0);
  EXPECT_TRUE(HasNote(out, "resampled from 10 Hz to 40 Hz"));
  for (std::size_t k = 0; k < out.frame_count(); ++k) {
    const double t = out.time[k];
    EXPECT_NEAR(t, 0.025 * static_cast<double>(k), 1e-12);
    const bool valid = t < 0.2 + 1e-9;  // the last source frame of the wrist is invalid
    ASSERT_EQ(out.left.wrist.valid[k], valid) << k;
    if (valid) {
      EXPECT_NEAR(out.left.wrist.values[k].x(), 10.0 * t, 1e-12) << k;
    }
    const Eigen::Quaterniond expected(Eigen::AngleAxisd(4.0 * t, Eigen::Vector3d::UnitZ()));
    EXPECT_LT(out.left.wrist_orientation.values[k].angularDistance(expected), 1e-12) << k;
  }
  EXPECT_FALSE(out.right.wrist.present);
  EXPECT_THROW(Resample(rec, 0.0), InvalidArgument);
}

// ---- the shared recordings (run only where they exist) -------------------------------------------

const std::string kShared = SYNERGOS_SHARED_DATA_DIR;

double SegmentLength(const PointTrack& a, const PointTrack& b, int* count) {
  double sum = 0.0;
  *count = 0;
  for (std::size_t k = 0; k < a.values.size(); ++k) {
    if (!a.valid[k] || !b.valid[k]) continue;
    sum += (a.values[k] - b.values[k]).norm();
    ++*count;
  }
  return *count > 0 ? sum / *count : 0.0;
}

int CountValid(const std::vector<bool>& mask) {
  return static_cast<int>(std::count(mask.begin(), mask.end(), true));
}

TEST(SharedData, AssemblyTrialsArePlausible) {
  if (!std::filesystem::exists(kShared + "/human_assembly")) {
    GTEST_SKIP() << "shared data folder not present (" << kShared << "): skipping real-data test";
  }
  const std::string root = kShared + "/human_assembly";
  {
    const Recording rec = ReadAssembly(root, "Task1/Human1/trial1.txt");
    rec.Validate();
    EXPECT_EQ(rec.frame_count(), 925u);
    for (Side side : {Side::kLeft, Side::kRight}) {
      const ArmTracks& arm = rec.arm(side);
      int n = 0;
      const double upper = SegmentLength(arm.shoulder, arm.elbow, &n);
      const double fore = SegmentLength(arm.elbow, arm.wrist, &n);
      std::printf("Task1/Human1/trial1 %s: upper arm %.3f m, forearm %.3f m, %d valid of %zu\n",
                  SideName(side), upper, fore, n, rec.frame_count());
      EXPECT_GT(upper, 0.18);
      EXPECT_LT(upper, 0.40);
      EXPECT_GT(fore, 0.18);
      EXPECT_LT(fore, 0.40);
      EXPECT_GT(n, 900);
      EXPECT_GT(arm.shoulder.values[0].z(), arm.wrist.values[0].z());
    }
    EXPECT_GT(rec.left.shoulder.values[0].y(), 0.1);
    std::printf("Task1/Human1/trial1: %zu issues\n", rec.issues.size());
    for (const Issue& i : rec.issues) std::printf("  %s\n", i.ToString().c_str());
  }
  {
    const Recording rec = ReadAssembly(root, "Task3/Human2/trial2.txt");
    rec.Validate();
    EXPECT_EQ(rec.frame_count(), 1207u);
    EXPECT_EQ(CountValid(rec.right.wrist.valid), 0);
    const Issue* zero = FindIssue(rec, 1, "right arm: shoulder at (0,0,0)");
    ASSERT_NE(zero, nullptr) << AllIssues(rec);
    EXPECT_EQ(zero->action, IssueAction::kDropped);
    const Issue* nan = FindIssue(rec, 212, "right arm: not finite");
    ASSERT_NE(nan, nullptr) << AllIssues(rec);
    EXPECT_EQ(nan->end_line, 213);
    int n = 0;
    const double upper = SegmentLength(rec.left.shoulder, rec.left.elbow, &n);
    const double fore = SegmentLength(rec.left.elbow, rec.left.wrist, &n);
    std::printf(
        "Task3/Human2/trial2 left: upper arm %.3f m, forearm %.3f m, %d valid of %zu; "
        "right valid %d\n",
        upper, fore, n, rec.frame_count(), CountValid(rec.right.wrist.valid));
    EXPECT_GT(upper, 0.18);
    EXPECT_LT(upper, 0.40);
    EXPECT_GT(fore, 0.18);
    EXPECT_LT(fore, 0.40);
    EXPECT_GT(rec.left.shoulder.values[0].y(), 0.1);
    std::printf("Task3/Human2/trial2: %zu issues\n", rec.issues.size());
    for (const Issue& i : rec.issues) std::printf("  %s\n", i.ToString().c_str());
  }
}

TEST(SharedData, ViconSubjectIsPlausible) {
  const std::string root = kShared + "/ue_adl/raw";
  if (!std::filesystem::exists(root + "/ADL001/ADL001_static.csv")) {
    GTEST_SKIP() << "shared data folder not present (" << kShared << "): skipping real-data test";
  }
  const ViconCalibration cal = ReadViconCalibration(root, "ADL001/ADL001_static.csv");
  ASSERT_EQ(cal.sides.size(), 2u);
  for (const auto& [side, s] : cal.sides) {
    std::printf("ADL001 static %s: upper arm %.3f m, forearm %.3f m\n", SideName(side), s.upper_arm_m,
                s.forearm_m);
    EXPECT_GT(s.upper_arm_m, 0.2);
    EXPECT_LT(s.upper_arm_m, 0.4);
    EXPECT_GT(s.forearm_m, 0.2);
    EXPECT_LT(s.forearm_m, 0.4);
  }
  for (const char* trial : {"ADL001/ADL001DR1.csv", "ADL001/ADL001FL1.csv"}) {
    const Recording rec = ReadViconTrial(root, trial, cal);
    rec.Validate();
    EXPECT_DOUBLE_EQ(rec.rate_hz, 100.0);
    EXPECT_GE(rec.frame_count(), 262u);
    EXPECT_LE(rec.frame_count(), 1079u);
    const Side side = std::string(trial).find("DR1") != std::string::npos ? Side::kRight : Side::kLeft;
    const ArmTracks& arm = rec.arm(side);
    EXPECT_FALSE(rec.arm(side == Side::kLeft ? Side::kRight : Side::kLeft).wrist.present);
    int n = 0;
    const double upper = SegmentLength(arm.shoulder, arm.elbow, &n);
    const double fore = SegmentLength(arm.elbow, arm.wrist, &n);
    std::printf(
        "%s (%s): %zu frames at %g Hz, upper arm %.3f m, forearm %.3f m, %d valid, "
        "orientation valid %d, %zu issues; shoulder at (%.3f, %.3f, %.3f) m, wrist start "
        "(%.3f, %.3f, %.3f) m\n",
        trial, SideName(side), rec.frame_count(), rec.rate_hz, upper, fore, n,
        CountValid(arm.wrist_orientation.valid), rec.issues.size(), arm.shoulder.values[0].x(),
        arm.shoulder.values[0].y(), arm.shoulder.values[0].z(), arm.wrist.values[0].x(),
        arm.wrist.values[0].y(), arm.wrist.values[0].z());
    for (const Issue& i : rec.issues) std::printf("  %s\n", i.ToString().c_str());
    EXPECT_GT(upper, 0.2);
    EXPECT_LT(upper, 0.4);
    EXPECT_GT(fore, 0.2);
    EXPECT_LT(fore, 0.4);
    EXPECT_GT(n, static_cast<int>(rec.frame_count()) * 9 / 10);
    // The recorded shoulder is on its own side of the canonical origin, the resting hand below.
    EXPECT_GT(side == Side::kLeft ? arm.shoulder.values[0].y() : -arm.shoulder.values[0].y(), 0.1);
    EXPECT_LT(arm.wrist.values[0].z(), arm.shoulder.values[0].z());
  }
}

}  // namespace
}  // namespace synergos::demo
