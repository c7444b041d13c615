// The model registry over a models directory shared by two servers (replicas): what one writes,
// replaces or deletes, the other sees at its next lookup (docs/server.md, "Scenes and models").

#include "server/model_registry.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "core/common/error.h"
#include "core/common/hash.h"

namespace synergos::server {
namespace {

namespace fs = std::filesystem;

robot::RobotModelPtr Madar() {
  static robot::RobotModelPtr model =
      robot::RobotModel::Load(std::string(SYNERGOS_TEST_ROBOTS_DIR) + "/madar/madar.urdf",
                              std::string(SYNERGOS_TEST_ROBOTS_DIR) + "/madar/madar.groups.xml");
  return model;
}

std::string Shipped(const std::string& name) {
  std::ifstream in(std::string(SYNERGOS_TEST_ROBOTS_DIR) + "/madar/models/" + name + ".synm",
                   std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Writes `bytes` as <dir>/<name>.synm the way a careful writer does: a temporary file, then rename.
void WriteAtomically(const std::string& dir, const std::string& name, const std::string& bytes) {
  const std::string temp = dir + "/." + name + ".tmp";
  std::ofstream(temp, std::ios::binary) << bytes;
  fs::rename(temp, dir + "/" + name + ".synm");
}

class SharedStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "synergos-store-XXXXXX").string();
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    ASSERT_NE(::mkdtemp(buf.data()), nullptr);
    dir_ = buf.data();
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string dir_;
};

TEST_F(SharedStoreTest, WritesOfOneRegistryAreSeenByTheOther) {
  ModelRegistry a(Madar(), "", dir_), b(Madar(), "", dir_);
  a.Reload();
  b.Reload();
  EXPECT_THROW(b.Find("shared"), NotFound);

  const std::string v1 = Shipped("approach"), v2 = Shipped("grasp_pregrasp");
  const auto [put, replaced] = a.Put("shared", v1, /*replace=*/false, /*persist=*/true);
  EXPECT_FALSE(replaced);
  EXPECT_EQ(b.Find("shared")->sha256, put->sha256);  // written by a, found by b
  ASSERT_EQ(b.List().size(), 1u);

  // Replaced through a: b uses the new content, with a new revision.
  const auto [put2, replaced2] = a.Put("shared", v2, /*replace=*/true, /*persist=*/true);
  EXPECT_TRUE(replaced2);
  const ModelEntryPtr seen = b.Find("shared");
  EXPECT_EQ(seen->sha256, put2->sha256);
  EXPECT_EQ(seen->revision, 2u);

  // Deleted through a: gone from b.
  EXPECT_TRUE(a.Delete("shared", /*delete_file=*/true));
  EXPECT_THROW(b.Find("shared"), NotFound);
  EXPECT_TRUE(b.List().empty());
}

TEST_F(SharedStoreTest, AFileReplacedLaterIsSeenAndAnUnchangedOneIsNotReread) {
  WriteAtomically(dir_, "m", Shipped("approach"));
  ModelRegistry b(Madar(), "", dir_);
  b.Reload();
  const std::string first = b.Find("m")->sha256;
  // Past the one-second window in which a folder time is not trusted.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  EXPECT_EQ(b.Find("m")->sha256, first);
  WriteAtomically(dir_, "m", Shipped("grasp_pregrasp"));
  EXPECT_EQ(b.Find("m")->sha256, Sha256Hex(Shipped("grasp_pregrasp")));
  EXPECT_NE(b.Find("m")->sha256, first);
}

TEST_F(SharedStoreTest, AMemoryOnlyUploadSurvivesAnotherServersWrite) {
  WriteAtomically(dir_, "m", Shipped("approach"));
  ModelRegistry a(Madar(), "", dir_), b(Madar(), "", dir_);
  a.Reload();
  b.Reload();
  const auto [upload, replaced] = b.Put("m", Shipped("grasp_pregrasp"), /*replace=*/true, /*persist=*/false);
  EXPECT_TRUE(replaced);
  a.Put("other", Shipped("lego_task1"), false, true);  // the folder changes, m.synm does not
  EXPECT_EQ(b.Find("other")->source, "models_dir");
  EXPECT_EQ(b.Find("m")->sha256, upload->sha256);  // b's upload stays
  EXPECT_EQ(b.Find("m")->source, "upload");
}

TEST_F(SharedStoreTest, ABrokenFileIsRefusedAndChangesNothing) {
  ModelRegistry b(Madar(), "", dir_);
  b.Reload();
  WriteAtomically(dir_, "broken", "not a model");
  EXPECT_THROW(b.Find("broken"), NotFound);
  WriteAtomically(dir_, "good", Shipped("approach"));
  EXPECT_EQ(b.Find("good")->sha256, Sha256Hex(Shipped("approach")));
}

}  // namespace
}  // namespace synergos::server
