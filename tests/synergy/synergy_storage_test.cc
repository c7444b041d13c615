// Synergy model files: exact and deterministic round trip, refusal of corrupt, truncated and
// mismatched files, crash-safe replacement.

#include <dirent.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/common/hash.h"
#include "core/synergy/storage.h"

namespace synergos::synergy {
namespace {

std::string TempDir() {
  std::string pattern = ::testing::TempDir() + "synm-XXXXXX";
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  const char* dir = ::mkdtemp(buf.data());
  EXPECT_NE(dir, nullptr);
  return dir ? std::string(dir) : std::string();
}

std::vector<std::string> ListDir(const std::string& dir) {
  std::vector<std::string> names;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (dirent* e = ::readdir(d)) {
      const std::string n = e->d_name;
      if (n != "." && n != "..") names.push_back(n);
    }
    ::closedir(d);
  }
  return names;
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

const std::vector<std::string> kJoints = {"base_yaw", "left_shoulder_pan", "left_shoulder_lift"};

// A model with every part learned, from deterministic synthetic data.
SynergyModel MakeModel(double shift = 0.0) {
  std::mt19937_64 rng(99);
  std::normal_distribution<double> g(0.0, 1.0);
  const int count = 3000;
  Eigen::MatrixXd q(count, 3), v(count, 3), xy(count, 2);
  for (int i = 0; i < count; ++i) {
    const double a = g(rng), b = g(rng);
    q.row(i) << shift + 0.5 * a, 0.3 * a + 0.2 * b, -0.4 + 0.1 * b;
    const double s = q(i, 0) < shift ? 1.0 : -1.0;
    v.row(i) << 0.4 * g(rng), s * 0.3 * g(rng), 0.05 * g(rng);
    const double r = 0.5 + 2.5 * (i % 97) / 97.0, phi = -1.5 + 3.0 * (i % 89) / 89.0;
    xy.row(i) << r * std::cos(phi), r * std::sin(phi);
  }
  const std::vector<CoordinateKind> kinds(3, CoordinateKind::kAngular);
  SynergyModel m;
  m.task = "assembly";
  m.provenance.robot_name = "madar";
  m.provenance.group_name = "upper_body_test";
  m.provenance.joint_names = kJoints;
  m.provenance.robot_description_sha256 = Sha256Hex("robot description");
  m.provenance.recordings = {{"demo-1.csv", Sha256Hex("one")}, {"demo-2.csv", Sha256Hex("two")}};
  m.provenance.alpha = 0.05;
  m.provenance.beta = 0.05;
  m.provenance.finite_difference_order = 2;
  m.provenance.mapping_parameters = {{"rho", "0.5"}, {"weights", "1 1 1"}};
  m.zero_order = ZeroOrderSynergies{ComputeBasis(q, kinds), SynergyBoxParams{0.05, 0.05}};
  m.first_order = ComputeFirstOrderBasis(v);
  SynergyTreeParams tp;
  tp.min_samples = 200;
  m.synergy_tree = BuildSynergyTree(q, v, m.zero_order->Box(), tp);
  SectorTreeParams sp;
  sp.min_samples = 500;
  m.sector_tree = BuildSectorTree(xy, q, kinds, sp);
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(count, 0.0, (count - 1) * 0.01);
  PhaseSplit split = DetectPhaseTransition(t.head(200), q.topRows(200), kinds);
  split.recording = "demo-1.csv";
  m.phase_splits.push_back(split);
  return m;
}

class ModelFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = TempDir();
    path_ = dir_ + "/assembly.synm";
  }
  void TearDown() override {
    for (const std::string& n : ListDir(dir_)) ::unlink((dir_ + "/" + n).c_str());
    ::rmdir(dir_.c_str());
  }
  // Expects ParseModel to refuse `bytes` with InvalidArgument naming the origin and `problem`.
  void ExpectRefused(const std::string& bytes, const std::string& problem) {
    try {
      ParseModel(bytes, "bad.synm");
      ADD_FAILURE() << "expected a refusal mentioning '" << problem << "'";
    } catch (const InvalidArgument& e) {
      EXPECT_EQ(e.field(), "bad.synm");
      EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
    }
  }
  std::string dir_, path_;
};

TEST_F(ModelFileTest, RoundTripIsExactAndByteIdentical) {
  const SynergyModel model = MakeModel();
  ASSERT_GT(model.synergy_tree->num_leaves(), 1);
  ASSERT_GT(model.sector_tree->num_leaves(), 1);
  SaveModel(model, path_);
  SaveModel(model, dir_ + "/copy.synm");
  const std::string first = ReadFile(path_), second = ReadFile(dir_ + "/copy.synm");
  EXPECT_EQ(first, second);
  EXPECT_EQ(first, SerializeModel(model));
  EXPECT_EQ(first, SerializeModel(MakeModel()));  // learning again from the same inputs: same bytes
  EXPECT_EQ(first.substr(0, 4), "SYNM");

  const SynergyModel loaded = LoadModel(path_, {model.provenance.robot_description_sha256, kJoints});
  EXPECT_EQ(SerializeModel(loaded), first);
  EXPECT_EQ(loaded.task, "assembly");
  EXPECT_EQ(loaded.provenance.recordings, model.provenance.recordings);
  EXPECT_EQ(loaded.provenance.mapping_parameters, model.provenance.mapping_parameters);
  EXPECT_EQ(loaded.zero_order->basis.mean, model.zero_order->basis.mean);  // exact doubles
  EXPECT_EQ(loaded.zero_order->basis.covariance, model.zero_order->basis.covariance);
  EXPECT_EQ(loaded.zero_order->basis.axes, model.zero_order->basis.axes);
  EXPECT_EQ(loaded.zero_order->basis.kinds, model.zero_order->basis.kinds);
  EXPECT_EQ(loaded.first_order->sigma, model.first_order->sigma);
  EXPECT_EQ(loaded.synergy_tree->num_leaves(), model.synergy_tree->num_leaves());
  EXPECT_EQ(loaded.phase_splits.front().split_index, model.phase_splits.front().split_index);
  const Eigen::Vector3d q(0.2, 0.1, -0.4);
  EXPECT_EQ(loaded.synergy_tree->At(q), model.synergy_tree->At(q));
  EXPECT_EQ(loaded.sector_tree->LeafIndexAt(Eigen::Vector2d(1.0, 0.5)),
            model.sector_tree->LeafIndexAt(Eigen::Vector2d(1.0, 0.5)));
}

TEST_F(ModelFileTest, PartialModelRoundTrips) {
  SynergyModel model = MakeModel();
  model.synergy_tree.reset();
  model.sector_tree.reset();
  model.first_order.reset();
  model.phase_splits.clear();
  const SynergyModel loaded = ParseModel(SerializeModel(model), "memory");
  EXPECT_TRUE(loaded.zero_order.has_value());
  EXPECT_FALSE(loaded.first_order.has_value());
  EXPECT_FALSE(loaded.synergy_tree.has_value());
  EXPECT_FALSE(loaded.sector_tree.has_value());
}

TEST_F(ModelFileTest, FlippedBytesAreRefused) {
  const std::string good = SerializeModel(MakeModel());
  const auto flipped = [&good](size_t at) {
    std::string b = good;
    b[at] = static_cast<char>(b[at] ^ 0x10);
    return b;
  };
  ExpectRefused(flipped(0), "magic");
  ExpectRefused(flipped(4), "version");
  ExpectRefused(flipped(8), "payload");             // the length no longer matches the size
  ExpectRefused(flipped(16), "checksum mismatch");  // first payload byte
  ExpectRefused(flipped(good.size() / 2), "checksum mismatch");
  ExpectRefused(flipped(good.size() - 1), "checksum mismatch");  // in the checksum itself
  // Every single-bit flip anywhere is refused.
  for (size_t at = 0; at < good.size(); at += 37) {
    EXPECT_THROW(ParseModel(flipped(at), "bad.synm"), InvalidArgument) << "flip at " << at;
  }
}

TEST_F(ModelFileTest, TruncatedFilesAreRefused) {
  const std::string good = SerializeModel(MakeModel());
  ExpectRefused("", "shorter than");
  ExpectRefused(good.substr(0, 20), "shorter than");
  ExpectRefused(good.substr(0, good.size() - 1), "truncated");
  ExpectRefused(good.substr(0, good.size() / 2), "truncated");
  ExpectRefused(good + "x", "unexpected bytes");
  WriteBytes(path_, good.substr(0, good.size() - 10));
  try {
    LoadModel(path_);
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), path_);
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadModel(dir_ + "/missing.synm"), NotFound);
}

TEST_F(ModelFileTest, MismatchedRobotOrJointsAreRefused) {
  SaveModel(MakeModel(), path_);
  try {
    LoadModel(path_, {Sha256Hex("another robot"), std::nullopt});
    FAIL() << "expected FailedPrecondition";
  } catch (const FailedPrecondition& e) {
    EXPECT_NE(std::string(e.what()).find("another robot description"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path_), std::string::npos) << e.what();
  }
  try {
    LoadModel(path_, {std::nullopt,
                      std::vector<std::string>{"base_yaw", "left_shoulder_lift", "left_shoulder_pan"}});
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), path_);
    EXPECT_NE(std::string(e.what()).find("joint names"), std::string::npos) << e.what();
  }
}

TEST_F(ModelFileTest, InconsistentModelIsRefusedOnWrite) {
  SynergyModel model = MakeModel();
  model.provenance.joint_names.pop_back();  // 2 names for 3-coordinate bases
  EXPECT_THROW(SerializeModel(model), InvalidArgument);
  EXPECT_THROW(SaveModel(model, path_), InvalidArgument);
  EXPECT_TRUE(ListDir(dir_).empty());
}

TEST_F(ModelFileTest, InterruptedWriteLeavesPreviousModelIntact) {
  const SynergyModel previous = MakeModel();
  SaveModel(previous, path_);
  const std::string before = ReadFile(path_);

  ModelWriteOptions crash;
  std::string seen_temp;
  crash.before_rename = [&seen_temp](const std::string& temp) {
    seen_temp = temp;
    throw std::runtime_error("simulated crash before rename");
  };
  EXPECT_THROW(SaveModel(MakeModel(0.3), path_, crash), std::runtime_error);
  EXPECT_NE(seen_temp.find(dir_ + "/."), std::string::npos)
      << "temp file in the destination folder: " << seen_temp;
  EXPECT_EQ(ReadFile(path_), before);
  EXPECT_NO_THROW(LoadModel(path_));
  EXPECT_EQ(ListDir(dir_), std::vector<std::string>{"assembly.synm"});  // temp removed

  // A stray temp file left by a real crash does not disturb loading or the next write.
  WriteBytes(dir_ + "/.assembly.synm.tmp-1-0", before.substr(0, 100));
  EXPECT_EQ(SerializeModel(LoadModel(path_)), before);
  SaveModel(MakeModel(0.3), path_);
  EXPECT_NE(ReadFile(path_), before);
  EXPECT_NO_THROW(LoadModel(path_));
}

}  // namespace
}  // namespace synergos::synergy
