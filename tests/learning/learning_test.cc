// Tests of core/learning: the Recording -> HumanFrame adapter, the learning pipeline and its
// provenance, byte-identical output, the shipped default models, and a small real-data subset.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "core/collision/collision_world.h"
#include "core/common/error.h"
#include "core/common/hash.h"
#include "core/demo/assembly_reader.h"
#include "core/demo/generator.h"
#include "core/learning/adapter.h"
#include "core/learning/learner.h"
#include "core/mapping/human_frame.h"
#include "core/robot/robot_model.h"
#include "core/scene/scene.h"
#include "core/synergy/storage.h"
#include "core/tasks/task_file.h"

namespace fs = std::filesystem;
using namespace synergos;

namespace {

const std::string kRobots = SYNERGOS_TEST_ROBOTS_DIR;
const std::string kShared = SYNERGOS_SHARED_DATA_DIR;

robot::RobotModelPtr Madar() {
  static const robot::RobotModelPtr robot =
      robot::RobotModel::Load(kRobots + "/madar/madar.urdf", kRobots + "/madar/madar.groups.xml");
  return robot;
}

collision::CollisionWorldPtr EmptyWorld() {
  static const collision::CollisionWorldPtr world = collision::CollisionWorld::Build(Madar(), scene::Scene::Empty());
  return world;
}

std::vector<std::string> GroupJointNames(const std::string& group) {
  std::vector<std::string> names;
  for (int v : Madar()->FindGroup(group).variables) names.push_back(Madar()->variables()[static_cast<std::size_t>(v)].name);
  return names;
}

bool IsHex64(const std::string& s) {
  if (s.size() != 64) return false;
  for (char c : s) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

// A 5-frame recording: left arm with orientation (frame 1 orientation invalid, frame 3 elbow
// invalid), right arm without orientation, a left hand track with its joints in reverse order.
demo::Recording SmallRecording() {
  demo::Recording rec;
  const std::size_t n = 5;
  rec.rate_hz = 10;
  rec.task = "test";
  rec.source = "test.csv";
  for (std::size_t k = 0; k < n; ++k) {
    rec.time.push_back(0.1 * static_cast<double>(k));
    rec.source_line.push_back(static_cast<int>(k) + 2);
  }
  for (demo::Side side : {demo::Side::kLeft, demo::Side::kRight}) {
    demo::ArmTracks& arm = rec.arm(side);
    const double y = side == demo::Side::kLeft ? 0.17 : -0.17;
    demo::ResetPointTrack(arm.shoulder, n);
    demo::ResetPointTrack(arm.elbow, n);
    demo::ResetPointTrack(arm.wrist, n);
    for (std::size_t k = 0; k < n; ++k) {
      const double t = 0.01 * static_cast<double>(k);
      arm.shoulder.values[k] = Eigen::Vector3d(0, y, 0);
      arm.elbow.values[k] = Eigen::Vector3d(0.05, y, -0.28);
      arm.wrist.values[k] = Eigen::Vector3d(0.30 + t, y, -0.30);
      arm.shoulder.valid[k] = arm.elbow.valid[k] = arm.wrist.valid[k] = true;
    }
  }
  rec.left.elbow.values[3] = demo::NanVector();
  rec.left.elbow.valid[3] = false;
  demo::ResetOrientationTrack(rec.left.wrist_orientation, n);
  for (std::size_t k = 0; k < n; ++k) {
    rec.left.wrist_orientation.values[k] = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * k, Eigen::Vector3d::UnitZ()));
    rec.left.wrist_orientation.valid[k] = true;
  }
  rec.left.wrist_orientation.values[1] = demo::NanQuaternion();
  rec.left.wrist_orientation.valid[1] = false;
  demo::JointTrack& hand = rec.left.hand;
  hand.present = true;
  const auto& names = mapping::HumanHandJointNames();
  for (int j = mapping::kHumanHandJoints - 1; j >= 0; --j) hand.joint_names.push_back(names[static_cast<std::size_t>(j)]);
  hand.angles.resize(static_cast<Eigen::Index>(n), mapping::kHumanHandJoints);
  for (std::size_t k = 0; k < n; ++k) {
    for (int c = 0; c < mapping::kHumanHandJoints; ++c) {
      // column c holds joint (19 - c); its value encodes the joint index and the frame
      hand.angles(static_cast<Eigen::Index>(k), c) = 0.01 * (mapping::kHumanHandJoints - 1 - c) + 0.001 * static_cast<double>(k);
    }
  }
  hand.valid.assign(n, true);
  hand.angles.row(4).setConstant(std::numeric_limits<double>::quiet_NaN());
  hand.valid[4] = false;
  rec.Validate();
  return rec;
}

}  // namespace

TEST(Adapter, CarriesMasksOrientationAndHands) {
  const demo::Recording rec = SmallRecording();
  std::vector<int> index;
  learning::AdapterSummary summary;
  const std::vector<mapping::HumanFrame> frames = learning::ToHumanFrames(rec, {}, &index, &summary);
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_EQ(index, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(summary.arm_valid[0], 4);
  EXPECT_EQ(summary.arm_valid[1], 5);
  EXPECT_TRUE(summary.orientation_present[0]);
  EXPECT_FALSE(summary.orientation_present[1]);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const mapping::HumanFrame& f = frames[k];
    EXPECT_DOUBLE_EQ(f.time, rec.time[k]);
    EXPECT_EQ(f.left_valid, k != 3) << k;  // the invalid elbow makes the whole arm untracked
    EXPECT_TRUE(f.right_valid);
    EXPECT_FALSE(f.right.wrist_orientation.has_value()) << "no orientation in the source: position-only";
    EXPECT_EQ(f.left.wrist_orientation.has_value(), k != 1 && k != 3) << k;
    if (f.left.wrist_orientation) {
      EXPECT_LT(f.left.wrist_orientation->angularDistance(rec.left.wrist_orientation.values[k]), 1e-15);
    }
    EXPECT_EQ(f.left_hand.has_value(), k != 4) << k;
    EXPECT_FALSE(f.right_hand.has_value());
    if (f.left_hand) {
      ASSERT_EQ(f.left_hand->size(), static_cast<std::size_t>(mapping::kHumanHandJoints));
      for (int j = 0; j < mapping::kHumanHandJoints; ++j) {
        EXPECT_NEAR((*f.left_hand)[static_cast<std::size_t>(j)], 0.01 * j + 0.001 * static_cast<double>(k), 1e-15);
      }
    }
    if (f.left_valid) mapping::ValidateHumanFrame(f, "frame");
  }
  EXPECT_TRUE(frames[0].left.wrist.isApprox(rec.left.wrist.values[0]));

  learning::AdapterOptions options;
  options.stride = 2;
  options.use_orientation = false;
  const auto strided = learning::ToHumanFrames(rec, options, &index);
  ASSERT_EQ(strided.size(), 3u);
  EXPECT_EQ(index, (std::vector<int>{0, 2, 4}));
  for (const auto& f : strided) EXPECT_FALSE(f.left.wrist_orientation.has_value());
  options.stride = 0;
  EXPECT_THROW(learning::ToHumanFrames(rec, options), InvalidArgument);

  demo::Recording missing = rec;
  missing.left.hand.joint_names[0] = "sixth_finger";
  EXPECT_THROW(learning::ToHumanFrames(missing), InvalidArgument);
  demo::Recording broken = rec;
  broken.left.wrist.values[2] = demo::NanVector();  // NaN at a valid frame: Validate refuses it
  EXPECT_THROW(learning::ToHumanFrames(broken), InvalidArgument);
}

namespace {

// Two generated free-movement demonstrations (a recording and its mirror), every 5th frame.
std::vector<learning::Source> SmallGeneratedSet() {
  const tasks::Task task = tasks::LoadTask(kRobots + "/madar/tasks/free_movement.json");
  demo::GeneratorParams gen;
  gen.repetitions = 1;
  gen.subjects = {demo::FindSubject("P50M")};
  std::vector<learning::Source> sources;
  for (demo::Recording& rec : demo::GenerateTaskDemonstrations(task, gen)) {
    for (demo::Recording r : {rec, demo::MirrorRecording(rec)}) {
      learning::Source s;
      s.name = r.source;
      s.sha256 = learning::RecordingContentSha256(r);
      s.recording = std::move(r);
      sources.push_back(std::move(s));
    }
  }
  return sources;
}

learning::MapSpec SmallMapSpec(int jobs) {
  learning::MapSpec spec;
  spec.params.base_mode = mapping::BaseMode::kFixedGiven;
  spec.params.relax_collisions = true;
  spec.adapter.stride = 5;
  spec.jobs = jobs;
  return spec;
}

learning::ModelSpec SmallModelSpec(const learning::MapSpec& map) {
  learning::ModelSpec m;
  m.name = "free_small";
  m.task = "free_movement";
  m.group = "arms";
  m.first_order = true;
  m.synergy_tree = true;
  m.tree_params.min_samples = 40;
  m.notes = {"generated", "test subset"};
  m.mapping_parameters = learning::MappingParametersText(map);
  return m;
}

}  // namespace

TEST(Learning, SmallGeneratedSetHasFullProvenance) {
  const std::vector<learning::Source> sources = SmallGeneratedSet();
  ASSERT_EQ(sources.size(), 2u);
  const learning::MapSpec map = SmallMapSpec(1);
  const auto mapped = learning::MapSources(EmptyWorld(), sources, map);
  const learning::LearnedModel lm = learning::LearnModel(*Madar(), mapped, SmallModelSpec(map));
  const synergy::ModelProvenance& pv = lm.model.provenance;
  EXPECT_EQ(pv.robot_description_sha256, Madar()->description_hash());
  EXPECT_EQ(pv.robot_name, Madar()->name());
  EXPECT_EQ(pv.group_name, "arms");
  EXPECT_EQ(pv.joint_names, GroupJointNames("arms"));
  ASSERT_EQ(pv.recordings.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(pv.recordings[i].name, sources[i].name);
    EXPECT_EQ(pv.recordings[i].sha256, sources[i].sha256);
    EXPECT_TRUE(IsHex64(pv.recordings[i].sha256));
    EXPECT_NE(pv.recordings[i].name.find("generated:free_movement:P50M"), std::string::npos);
  }
  EXPECT_NE(pv.recordings[1].name.find("mirrored"), std::string::npos);
  EXPECT_DOUBLE_EQ(pv.alpha, 0.05);
  EXPECT_DOUBLE_EQ(pv.beta, 0.05);
  EXPECT_EQ(pv.finite_difference_order, 2);
  for (const char* key : {"base_mode", "rho", "point_weights", "jump_threshold_rad", "adapter_stride", "calibration",
                          "note.01", "note.02", "origin"}) {
    EXPECT_TRUE(pv.mapping_parameters.count(key)) << key;
  }
  EXPECT_EQ(pv.mapping_parameters.at("base_mode"), mapping::ToString(mapping::BaseMode::kFixedGiven));
  EXPECT_EQ(pv.mapping_parameters.at("note.01"), "generated");
  EXPECT_EQ(pv.mapping_parameters.at("origin"), "generated");
  ASSERT_TRUE(lm.model.zero_order);
  EXPECT_EQ(lm.model.zero_order->basis.dimension(), 12);
  EXPECT_TRUE(lm.model.first_order);
  ASSERT_TRUE(lm.model.synergy_tree);
  EXPECT_GE(lm.model.synergy_tree->num_leaves(), 1);
  const learning::ModelStats& st = lm.stats;
  EXPECT_EQ(st.recordings, 2);
  EXPECT_GT(st.frames_used, 50);
  EXPECT_LE(st.frames_used, st.frames_total);
  EXPECT_GE(st.k, 1);
  EXPECT_LE(st.k, 12);
  // Generated targets with orientation are tracked exactly, except in the frames relaxed to avoid
  // a collision (the rest posture puts the hands inside MADAR's round base), where the wrist moves
  // to the nearest collision-free position.
  EXPECT_GT(st.collision_relaxed, 0);
  for (const learning::MappedRecording& rec : mapped) {
    int off = 0;
    for (std::size_t k = 0; k < rec.ok.size(); ++k) off += rec.ok[k] && rec.position_error[k] > 1e-6 ? 1 : 0;
    EXPECT_LE(off, rec.relaxed) << rec.name;
  }
  EXPECT_LT(st.position_error_max, 0.3);
  // The relaxed frames are mapped but, by default, not samples; the provenance counts them.
  ASSERT_TRUE(pv.mapping_parameters.count("collision_relaxed_frames"));
  learning::ModelSpec with_relaxed = SmallModelSpec(map);
  with_relaxed.use_collision_relaxed = true;
  const learning::LearnedModel all = learning::LearnModel(*Madar(), mapped, with_relaxed);
  const int left_out = std::stoi(pv.mapping_parameters.at("collision_relaxed_frames"));
  EXPECT_GT(left_out, 0);
  EXPECT_EQ(all.stats.frames_used, st.frames_used + left_out);
  EXPECT_FALSE(all.model.provenance.mapping_parameters.count("collision_relaxed_frames"));
  EXPECT_FALSE(std::isnan(st.orientation_error_mean));
  EXPECT_GT(st.dissimilarity_mean, 0.0);

  // The file round trip checks the robot hash and the joint names.
  const std::string bytes = synergy::SerializeModel(lm.model);
  synergy::ModelExpectations expected;
  expected.robot_description_sha256 = Madar()->description_hash();
  expected.joint_names = GroupJointNames("arms");
  const synergy::SynergyModel back = synergy::ParseModel(bytes, "memory", expected);
  EXPECT_EQ(back.provenance.recordings, pv.recordings);
  expected.robot_description_sha256 = std::string(64, '0');
  EXPECT_THROW(synergy::ParseModel(bytes, "memory", expected), FailedPrecondition);
}

TEST(Learning, SameInputsGiveByteIdenticalFiles) {
  const std::vector<learning::Source> sources = SmallGeneratedSet();
  const fs::path dir = fs::temp_directory_path() / ("synergos_learning_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::string files[2];
  for (int run = 0; run < 2; ++run) {
    const learning::MapSpec map = SmallMapSpec(run + 1);  // 1 and 2 threads: no influence
    const auto mapped = learning::MapSources(EmptyWorld(), sources, map);
    const learning::LearnedModel lm = learning::LearnModel(*Madar(), mapped, SmallModelSpec(map));
    const std::string path = (dir / ("run" + std::to_string(run) + ".synm")).string();
    synergy::SaveModel(lm.model, path);
    files[run] = ReadFile(path);
  }
  fs::remove_all(dir);
  ASSERT_GT(files[0].size(), 48u);
  EXPECT_EQ(Sha256Hex(files[0]), Sha256Hex(files[1]));
  EXPECT_TRUE(files[0] == files[1]);
}

TEST(ShippedModels, LoadWithTheShippedRobotAndMatchTheManifest) {
  const std::string folder = kRobots + "/madar/models";
  ASSERT_TRUE(fs::exists(folder + "/models.json")) << "no manifest in " << folder;
  const nlohmann::json manifest = nlohmann::json::parse(ReadFile(folder + "/models.json"));
  EXPECT_EQ(manifest.at("robot_description_sha256").get<std::string>(), Madar()->description_hash());
  const auto& models = manifest.at("models");
  ASSERT_GE(models.size(), 10u);
  std::size_t total = 0;
  int files = 0;
  for (const auto& e : models) {
    const std::string name = e.at("name").get<std::string>();
    const std::string group = e.at("group").get<std::string>();
    const std::string path = folder + "/" + e.at("file").get<std::string>();
    SCOPED_TRACE(name);
    const std::string bytes = ReadFile(path);
    total += bytes.size();
    EXPECT_EQ(Sha256Hex(bytes), e.at("sha256").get<std::string>());
    EXPECT_EQ(bytes.size(), e.at("bytes").get<std::size_t>());
    synergy::ModelExpectations expected;
    expected.robot_description_sha256 = Madar()->description_hash();
    expected.joint_names = GroupJointNames(group);
    const synergy::SynergyModel model = synergy::LoadModel(path, expected);
    EXPECT_EQ(model.provenance.group_name, group);
    EXPECT_EQ(model.task, e.at("task").get<std::string>());
    EXPECT_TRUE(model.zero_order.has_value());
    EXPECT_FALSE(model.provenance.recordings.empty());
    for (const auto& r : model.provenance.recordings) EXPECT_TRUE(IsHex64(r.sha256)) << r.name;
    EXPECT_TRUE(model.provenance.mapping_parameters.count("origin"));
    ++files;
  }
  // Every model file in the folder is in the manifest.
  int on_disk = 0;
  for (const auto& entry : fs::directory_iterator(folder)) on_disk += entry.path().extension() == ".synm";
  EXPECT_EQ(on_disk, files);
  EXPECT_LT(total, 5u * 1024u * 1024u) << "shipped models should stay a few MB";
}

TEST(SharedData, TwoAssemblyTrialsLearnPositionOnly) {
  const std::string root = kShared + "/human_assembly";
  if (!fs::exists(root + "/Task1/Human1/trial1.txt")) {
    GTEST_SKIP() << "shared data folder not present (" << kShared << "): skipping the real-data learning test";
  }
  std::vector<learning::Source> sources;
  for (const char* rel : {"Task1/Human1/trial1.txt", "Task1/Human1/trial2.txt"}) {
    learning::Source s;
    s.recording = demo::ReadAssembly(root, rel);
    s.name = std::string("human_assembly/") + rel;
    s.sha256 = s.recording.source_sha256;
    EXPECT_EQ(s.sha256, Sha256Hex(ReadFile(root + "/" + rel)));
    sources.push_back(std::move(s));
  }
  learning::MapSpec map;
  map.params.base_mode = mapping::BaseMode::kFixedOptimised;
  map.params.base_search_frames = 10;
  map.params.relax_collisions = true;
  map.adapter.stride = 4;
  map.jobs = 2;
  const auto mapped = learning::MapSources(EmptyWorld(), sources, map);
  learning::ModelSpec spec;
  spec.name = "lego_small";
  spec.task = "lego_assembly_recorded";
  spec.group = "arms";
  spec.origin = "recorded";
  spec.notes = {"no wrist orientation: position-only tracking, rho = 1", "no frame rate stated: 30 Hz assumed"};
  spec.mapping_parameters = learning::MappingParametersText(map);
  const learning::LearnedModel lm = learning::LearnModel(*Madar(), mapped, spec);
  const learning::ModelStats& st = lm.stats;
  std::printf("2 assembly trials: %d of %d frames used, %d position-only, A mean %.4f max %.4f m^2, k %d\n",
              st.frames_used, st.frames_total, st.position_only, st.dissimilarity_mean, st.dissimilarity_max, st.k);
  // Frames are relaxed where MADAR's wrists would hit its body (hands resting low); tracked jumps.
  EXPECT_GT(st.frames_used, st.frames_total / 3);
  EXPECT_EQ(st.position_only, st.frames_total);  // no frame has a wrist orientation
  EXPECT_TRUE(std::isnan(st.orientation_error_mean));
  // Exact tracking except in the relaxed frames (hands resting low: inside MADAR's round base).
  for (const learning::MappedRecording& rec : mapped) {
    int off = 0;
    for (std::size_t k = 0; k < rec.ok.size(); ++k) off += rec.ok[k] && rec.position_error[k] > 1e-6 ? 1 : 0;
    EXPECT_LE(off, rec.relaxed) << rec.name;
  }
  EXPECT_LT(st.position_error_mean, 0.05);
  const synergy::ModelProvenance& pv = lm.model.provenance;
  ASSERT_EQ(pv.recordings.size(), 2u);
  EXPECT_EQ(pv.recordings[0].name, "human_assembly/Task1/Human1/trial1.txt");
  EXPECT_EQ(pv.recordings[0].sha256, sources[0].sha256);
  EXPECT_EQ(pv.mapping_parameters.at("note.01"), "no wrist orientation: position-only tracking, rho = 1");
  EXPECT_EQ(pv.mapping_parameters.at("base_mode"), mapping::ToString(mapping::BaseMode::kFixedOptimised));
  bool rate_note = false;
  for (const std::string& n : mapped[0].notes) rate_note |= n.find("30 Hz") != std::string::npos;
  EXPECT_TRUE(rate_note) << "the reader's note on the assumed rate reaches the mapped recording";
}
