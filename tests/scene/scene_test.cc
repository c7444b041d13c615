#include "core/scene/scene.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include "core/common/error.h"

namespace synergos::scene {
namespace {

const std::string kScenes = std::string(SYNERGOS_TEST_ROBOTS_DIR) + "/madar/scenes";

std::string TempDir() {
  const auto dir = std::filesystem::temp_directory_path() / ("synergos_scene_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir.string();
}

// Expects InvalidArgument whose text contains every fragment.
void ExpectInvalid(const std::string& json, std::initializer_list<std::string> fragments,
                   const std::string& base = ".") {
  try {
    Scene::FromString(json, "bad.json", base);
    FAIL() << "expected InvalidArgument for " << json;
  } catch (const InvalidArgument& e) {
    const std::string what = e.what();
    for (const auto& f : fragments) EXPECT_NE(what.find(f), std::string::npos) << "'" << f << "' not in: " << what;
  }
}

const char* kHeader = R"("format": "synergos-scene", "format_version": 1, "name": "t")";

TEST(Scene, ShippedScenesLoad) {
  for (const char* name : {"table", "bookshelf", "planar_two_link", "planar_four_regions", "empty"}) {
    SCOPED_TRACE(name);
    ScenePtr s = Scene::Load(kScenes + "/" + name + ".json");
    EXPECT_EQ(s->name(), name);
    EXPECT_EQ(s->version(), 1u);
  }
  ScenePtr table = Scene::Load(kScenes + "/table.json");
  EXPECT_NEAR(table->FramePose("table").translation().z(), 0.75, 1e-12);
  for (const char* o : {"table", "assembly_can", "assembly_holder", "bottle", "glass", "box", "cube"}) {
    EXPECT_NE(table->FindObject(o), nullptr) << o;
  }
  // Frames compose: the can sits in the `assembly` frame, which sits in the `table` frame.
  const auto can = table->FindObject("assembly_can");
  EXPECT_NEAR(can->pose.translation().x(), 0.80 - 0.20, 1e-12);
  EXPECT_NEAR(can->pose.translation().z(), 0.75 + 0.06, 1e-12);
  ScenePtr shelf = Scene::Load(kScenes + "/bookshelf.json");
  EXPECT_EQ(shelf->FindObject("bookshelf")->shapes.size(), 9u);
}

TEST(Scene, QuaternionsAreNormalised) {
  const std::string json = std::string("{") + kHeader + R"(, "objects": [
    {"name": "b", "type": "box", "size": [1, 1, 1], "orientation": [2, 0, 0, 2]}]})";
  ScenePtr s = Scene::FromString(json, "q.json", ".");
  const Eigen::Matrix3d r = s->objects()[0]->pose.linear();
  EXPECT_NEAR((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(r).angle(), M_PI / 2, 1e-12);
}

TEST(Scene, MalformedFilesNameFileObjectAndField) {
  ExpectInvalid("{ not json", {"bad.json", "not valid JSON"});
  ExpectInvalid(R"({"format": "other", "format_version": 1, "name": "t"})", {"bad.json", "format", "synergos-scene"});
  ExpectInvalid(std::string("{") + kHeader + R"(, "objects": [{"name": "cup", "type": "sphere", "radius": -1}]})",
                {"bad.json", "'cup'", "radius", "positive"});
  ExpectInvalid(std::string("{") + kHeader + R"(, "objects": [{"name": "cup", "type": "cylinder", "radius": 0.1}]})",
                {"'cup'", "length", "missing"});
  ExpectInvalid(std::string("{") + kHeader + R"(, "objects": [{"name": "cup", "type": "box", "size": [1, 1]}]})",
                {"'cup'", "size", "3 numbers"});
  ExpectInvalid(std::string("{") + kHeader + R"(, "objects": [{"name": "cup", "type": "cone", "radius": 1}]})",
                {"'cup'", "type", "cone"});
  ExpectInvalid(std::string("{") + kHeader + R"(, "objects": [{"name": "cup", "type": "box", "size": [1, 1, 1], "orientation": [0, 0, 0, 0]}]})",
                {"'cup'", "orientation", "non-zero quaternion"});
  ExpectInvalid(std::string("{") + kHeader + R"(, "objects": [{"name": "cup", "type": "box", "size": [1, 1, 1], "frame": "shelf"}]})",
                {"'cup'", "frame", "unknown frame 'shelf'"});
  ExpectInvalid(std::string("{") + kHeader + R"(, "objects": [{"name": "cup", "type": "box", "size": [1, 1, 1], "colour": "red"}]})",
                {"'cup'", "colour", "unknown field"});
  ExpectInvalid(std::string("{") + kHeader + R"(, "objects": [{"name": "a", "type": "sphere", "radius": 1},
                                                              {"name": "a", "type": "sphere", "radius": 1}]})",
                {"objects[1]", "duplicate object name 'a'"});
  ExpectInvalid(std::string("{") + kHeader + R"(, "objects": [{"name": "m", "type": "mesh", "file": "missing.stl"}]})",
                {"'m'", "file", "missing.stl"});
  ExpectInvalid(std::string("{") + kHeader + R"(, "objects": [{"name": "o", "type": "octree", "file": "missing.bt"}]})",
                {"'o'", "file", "missing.bt"});
  ExpectInvalid(std::string("{") + kHeader + R"(, "attached": [{"name": "cup", "type": "sphere", "radius": 0.1}]})",
                {"'cup'", "link", "non-empty string"});
}

TEST(Scene, MissingFileIsInvalidArgument) {
  EXPECT_THROW(Scene::Load("no/such/scene.json"), InvalidArgument);
}

TEST(Scene, MeshesAndOctreesLoadFromFiles) {
  const std::string dir = TempDir();
  {
    std::ofstream obj(dir + "/tetra.obj");
    obj << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  }
  {
    octomap::OcTree tree(0.05);
    tree.updateNode(octomap::point3d(0.5f, 0.5f, 0.5f), true);
    tree.updateInnerOccupancy();
    ASSERT_TRUE(tree.writeBinary(dir + "/blob.bt"));
  }
  const std::string json = std::string("{") + kHeader + R"(, "objects": [
      {"name": "tetra", "type": "mesh", "file": "tetra.obj", "scale": [0.1, 0.1, 0.1]},
      {"name": "blob", "type": "octree", "file": "blob.bt", "position": [1, 0, 0]}]})";
  ScenePtr s = Scene::FromString(json, "files.json", dir);
  const auto& mesh = s->FindObject("tetra")->shapes[0].geometry->mesh;
  ASSERT_NE(mesh, nullptr);
  EXPECT_EQ(mesh->triangles.size(), 4u);
  double max_coord = 0;
  for (const auto& v : mesh->vertices) max_coord = std::max(max_coord, v.maxCoeff());
  EXPECT_NEAR(max_coord, 0.1, 1e-6);
  const auto& octree = s->FindObject("blob")->shapes[0].geometry->octree;
  ASSERT_NE(octree, nullptr);
  EXPECT_EQ(octree->NumOccupied(), 1u);
  EXPECT_TRUE(octree->IsOccupied({0.5, 0.5, 0.5}));
  std::filesystem::remove_all(dir);
}

TEST(Scene, DiffsMakeNewVersionsSharingUnchangedObjects) {
  ScenePtr v1 = Scene::Load(kScenes + "/table.json");
  Eigen::Isometry3d moved = v1->FindObject("glass")->pose;
  moved.translation().y() += 0.1;
  ScenePtr v2 = v1->Apply({SceneChange::Move("glass", moved)});
  EXPECT_EQ(v2->version(), 2u);
  EXPECT_EQ(v1->version(), 1u);
  EXPECT_NEAR(v2->FindObject("glass")->pose.translation().y() -
                  v1->FindObject("glass")->pose.translation().y(), 0.1, 1e-12);
  EXPECT_EQ(v1->FindObject("bottle").get(), v2->FindObject("bottle").get());  // shared
  EXPECT_NE(v1->FindObject("glass").get(), v2->FindObject("glass").get());

  auto ball = std::make_shared<Object>();
  ball->name = "ball";
  ball->pose.translation() << 0.5, 0, 1;
  ball->shapes.push_back(ObjectShape{Geometry::Sphere(0.05), Eigen::Isometry3d::Identity()});
  ScenePtr v3 = v2->Apply({SceneChange::Add(ball), SceneChange::Remove("cube")});
  EXPECT_EQ(v3->version(), 3u);
  EXPECT_NE(v3->FindObject("ball"), nullptr);
  EXPECT_EQ(v3->FindObject("cube"), nullptr);
  EXPECT_NE(v2->FindObject("cube"), nullptr);

  ScenePtr v4 = v3->Apply({SceneChange::Attach("bottle", "right_palm_link", Eigen::Isometry3d::Identity(),
                                               {"right_index_3_link", "right_thumb_3_link"})});
  EXPECT_EQ(v4->FindObject("bottle"), nullptr);
  ASSERT_NE(v4->FindAttached("bottle"), nullptr);
  EXPECT_EQ(v4->FindAttached("bottle")->link, "right_palm_link");
  EXPECT_EQ(v4->FindAttached("bottle")->touch_links.size(), 2u);
  Eigen::Isometry3d put_down = Eigen::Isometry3d::Identity();
  put_down.translation() << 0.7, 0.2, 0.85;
  ScenePtr v5 = v4->Apply({SceneChange::Detach("bottle", put_down)});
  EXPECT_EQ(v5->FindAttached("bottle"), nullptr);
  EXPECT_NEAR(v5->FindObject("bottle")->pose.translation().x(), 0.7, 1e-12);
  EXPECT_EQ(v5->version(), 5u);
}

TEST(Scene, BadDiffsAreRejected) {
  ScenePtr s = Scene::Load(kScenes + "/table.json");
  Eigen::Isometry3d nan_pose = Eigen::Isometry3d::Identity();
  nan_pose.translation().x() = std::numeric_limits<double>::quiet_NaN();
  try {
    s->Apply({SceneChange::Move("glass", nan_pose)});
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("'glass'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("finite"), std::string::npos) << e.what();
  }
  EXPECT_THROW(s->Apply({SceneChange::Remove("unicorn")}), NotFound);
  auto dup = std::make_shared<Object>(*s->FindObject("glass"));
  EXPECT_THROW(s->Apply({SceneChange::Add(dup)}), InvalidArgument);
  EXPECT_THROW(s->FramePose("kitchen"), NotFound);
}

TEST(Scene, PointCloudInsertCreatesAndExtendsAnOctree) {
  ScenePtr s = Scene::Empty();
  // Points sit inside 2 cm voxels, away from voxel faces (OctoMap stores float coordinates).
  std::vector<Eigen::Vector3d> cloud = {{1.01, 0.01, 1.01}, {1.01, 0.11, 1.01}};
  ScenePtr s2 = s->Apply({SceneChange::InsertPointCloud("camera_map", cloud, {0, 0, 1.5}, 0.02)});
  const auto& tree = s2->FindObject("camera_map")->shapes[0].geometry->octree;
  EXPECT_TRUE(tree->IsOccupied({1.01, 0.01, 1.01}));
  EXPECT_FALSE(tree->IsOccupied({1.01, -0.29, 1.01}));
  ScenePtr s3 = s2->Apply({SceneChange::InsertPointCloud("camera_map", {{1.01, -0.29, 1.01}}, {0, 0, 1.5})});
  EXPECT_TRUE(s3->FindObject("camera_map")->shapes[0].geometry->octree->IsOccupied({1.01, -0.29, 1.01}));
  EXPECT_FALSE(tree->IsOccupied({1.01, -0.29, 1.01}));  // the old version is untouched
  std::vector<Eigen::Vector3d> bad = {{std::nan(""), 0, 0}};
  EXPECT_THROW(s3->Apply({SceneChange::InsertPointCloud("camera_map", bad, {0, 0, 0})}), InvalidArgument);
}

TEST(Octree, WithBoxClearedFreesTheVoxelsOfAWorldBox) {
  auto tree = std::make_shared<octomap::OcTree>(0.1);
  for (double x : {0.05, 0.15, 0.25, 0.35}) tree->updateNode(x, 0.05, 0.05, true);  // a row of 4 voxels
  for (double x : {1.05, 1.15}) {  // a 2 x 2 x 2 block of one octant: pruned into one 0.2 m leaf
    for (double y : {1.05, 1.15}) {
      for (double z : {1.05, 1.15}) tree->updateNode(x, y, z, true);
    }
  }
  tree->prune();
  bool pruned = false;
  for (auto it = tree->begin_leafs(); it != tree->end_leafs(); ++it) pruned = pruned || it.getSize() > 0.15;
  ASSERT_TRUE(pruned);
  const Octree octree(tree);
  ASSERT_EQ(octree.NumOccupied(), 5u);
  Eigen::Isometry3d world_from_octree = Eigen::Isometry3d::Identity();
  world_from_octree.translation() << 0, 0, 1;  // the octree frame 1 m up

  std::size_t cleared = 99;
  auto row = octree.WithBoxCleared(world_from_octree, {0.2, 0.0, 1.0}, {0.4, 0.1, 1.1}, &cleared);
  EXPECT_EQ(cleared, 2u);
  EXPECT_EQ(row->NumOccupied(), 3u);
  EXPECT_TRUE(row->IsOccupied({0.15, 0.05, 0.05}));
  EXPECT_FALSE(row->IsOccupied({0.25, 0.05, 0.05}));
  EXPECT_FALSE(row->IsOccupied({0.35, 0.05, 0.05}));
  EXPECT_TRUE(octree.IsOccupied({0.25, 0.05, 0.05}));  // the source is untouched
  EXPECT_EQ(octree.NumOccupied(), 5u);

  // Half of the pruned leaf: its finest voxels count one by one.
  auto half = octree.WithBoxCleared(world_from_octree, {1.0, 1.0, 2.0}, {1.1, 1.2, 2.2}, &cleared);
  EXPECT_EQ(cleared, 4u);
  EXPECT_FALSE(half->IsOccupied({1.05, 1.05, 1.05}));
  EXPECT_FALSE(half->IsOccupied({1.05, 1.15, 1.15}));
  EXPECT_TRUE(half->IsOccupied({1.15, 1.05, 1.05}));
  EXPECT_TRUE(half->IsOccupied({1.15, 1.15, 1.15}));
  EXPECT_EQ(half->NumOccupied(), 4u + 4u);

  // The same box in the octree's own frame misses everything (it lies 1 m lower in the world).
  auto none =
      octree.WithBoxCleared(Eigen::Isometry3d::Identity(), {0.2, 0.0, 1.0}, {0.4, 0.1, 1.1}, &cleared);
  EXPECT_EQ(cleared, 0u);
  EXPECT_EQ(none->NumOccupied(), 5u);
}

}  // namespace
}  // namespace synergos::scene
