// synergos-learn: learns the default synergy models of MADAR (docs/models.md) from the shared human
// recordings and from generated demonstrations, writes them with a manifest (models.json) and,
// optionally, a JSON report that tools/plot_models.py turns into the figures of docs/models.md.
// Deterministic: the same inputs give byte-identical model files.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/collision/collision_world.h"
#include "core/common/error.h"
#include "core/common/hash.h"
#include "core/demo/assembly_reader.h"
#include "core/demo/generator.h"
#include "core/demo/vicon_reader.h"
#include "core/learning/learner.h"
#include "core/robot/robot_model.h"
#include "core/scene/scene.h"
#include "core/synergy/embedding.h"
#include "core/synergy/likeness.h"
#include "core/synergy/storage.h"
#include "core/tasks/grasp_taxonomy.h"
#include "core/tasks/task_file.h"
#include "tools/tool_args.h"

namespace fs = std::filesystem;
using nlohmann::ordered_json;
using namespace synergos;

namespace {

const char* kHelp = R"(synergos-learn: learn the default synergy models of MADAR (docs/models.md)

usage: synergos-learn [options]

  --data-dir DIR   shared human recordings (human_assembly/, ue_adl/); default $SYNERGOS_DATA_DIR,
                   else ../shared/data relative to the repository. When absent, the models from
                   real recordings are skipped (with a message) and the generated ones are learned.
  --robots-dir DIR robot descriptions (default $SYNERGOS_ROBOTS_DIR, else the repository's robots/)
  --out DIR        where the model files and models.json go (default robots/madar/models)
  --only NAME      learn only this model or model set (repeatable; see --list)
  --report FILE    also write the JSON report read by tools/plot_models.py
  --quick          a small subset of every set (a few recordings), for tests and smoke runs
  --jobs N         mapping threads (default 2); results do not depend on it
  --list           print the model sets and their models, then exit
  --help           this text

Model sets (each maps its demonstrations once and learns its models from them):
  lego       real: human_assembly, 20 trials, group arms (12-D), position-only (no wrist orientation)
  adl        real: ue_adl Vicon, 3 subjects x 4 tasks x 2 sides x 5 reps, group left_arm / right_arm
  assembly, pouring, box   generated thesis tasks, group arms, with first-order synergy trees
  free_movement            generated, mirrored in the sagittal plane, group arms, synergy tree
  approach                 generated walk-and-grasp, group upper_body, sector tree
  grasp                    generated reach-to-grasp, group right_hand: pre-grasp and families 1-4
)";

struct Options {
  std::string data_dir, robots_dir, out, report;
  std::set<std::string> only;
  bool quick = false;
  bool list = false;
  int jobs = 2;
};

Options Parse(int argc, char** argv) {
  Options o;
  o.data_dir = tools::DirFromEnv("SYNERGOS_DATA_DIR", SYNERGOS_DEFAULT_DATA_DIR);
  o.robots_dir = tools::DirFromEnv("SYNERGOS_ROBOTS_DIR", SYNERGOS_DEFAULT_ROBOTS_DIR);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kHelp, stdout);
      std::exit(0);
    } else if (a == "--data-dir") {
      o.data_dir = tools::NeedValue(i, argc, argv);
    } else if (a == "--robots-dir") {
      o.robots_dir = tools::NeedValue(i, argc, argv);
    } else if (a == "--out") {
      o.out = tools::NeedValue(i, argc, argv);
    } else if (a == "--only") {
      o.only.insert(tools::NeedValue(i, argc, argv));
    } else if (a == "--report") {
      o.report = tools::NeedValue(i, argc, argv);
    } else if (a == "--quick") {
      o.quick = true;
    } else if (a == "--list") {
      o.list = true;
    } else if (a == "--jobs") {
      o.jobs = std::stoi(tools::NeedValue(i, argc, argv));
      if (o.jobs < 1) throw InvalidArgument("--jobs", "expected >= 1");
    } else {
      throw InvalidArgument(a, "unknown option (see --help)");
    }
  }
  if (o.out.empty()) o.out = o.robots_dir + "/madar/models";
  return o;
}

// One set: the demonstrations, how they are mapped, and the models learned from the mapping.
struct ModelSet {
  std::string name;
  bool real = false;
  std::string source_summary;
  learning::MapSpec map;
  std::vector<learning::ModelSpec> models;
  std::vector<learning::Source> sources;  // filled by the loader
  std::vector<std::string> source_notes;  // for the report
};


std::string TaskFileNote(const std::string& robots_dir, const std::string& file) {
  const std::string text = ReadFile(robots_dir + "/madar/tasks/" + file);
  return "task file madar/tasks/" + file + " (SHA-256 " + Sha256Hex(text) + ")";
}

learning::Source Generated(demo::Recording rec) {
  learning::Source s;
  s.name = rec.source;
  s.sha256 = learning::RecordingContentSha256(rec);
  s.recording = std::move(rec);
  return s;
}

const char* kGeneratedNote =
    "generated demonstrations (synergos demonstration generator v1, seed 1), not human recordings: "
    "the synergies describe the generator (docs/generated-demonstrations.md)";

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options opt = Parse(argc, argv);
    const std::string madar = opt.robots_dir + "/madar";
    const robot::RobotModelPtr robot = robot::RobotModel::Load(madar + "/madar.urdf", madar + "/madar.groups.xml");
    const bool have_assembly = fs::exists(opt.data_dir + "/human_assembly/Task1/Human1/trial1.txt");
    const bool have_adl = fs::exists(opt.data_dir + "/ue_adl/raw/ADL001/ADL001_static.csv");

    demo::GeneratorParams gen;
    if (opt.quick) {
      gen.repetitions = 1;
      gen.subjects = {demo::FindSubject("P50M")};
      gen.grasp_repetitions = 1;
    }

    std::vector<ModelSet> sets;
    const scene::ScenePtr table_scene = scene::Scene::Load(madar + "/scenes/table.json");

    // ---- real: the LEGO assembly recordings (bimanual) -------------------------------------
    {
      ModelSet set;
      set.name = "lego";
      set.real = true;
      set.source_summary =
          "real: human_assembly (intelligent-control-lab/Human_Assembly_Data, RealSense D415 + OpenPose), "
          "2 subjects x 5 LEGO tasks x 2 trials";
      set.map.params.base_mode = mapping::BaseMode::kFixedOptimised;
      set.map.jobs = opt.jobs;
      const std::vector<std::string> notes = {
          "real human recordings: human_assembly (MIT licence), positions of shoulders, elbows and wrists",
          "no wrist orientation: position-only tracking, rho = 1 (flange tilt chosen to minimise A)",
          "no frame rate stated: 30 Hz assumed",
          "fixed base optimised over each recording (kFixedOptimised)",
          "frames where either arm is invalid are not used (Task3/Human2/trial2 has no right arm)",
      };
      learning::ModelSpec pooled;
      pooled.name = "lego_assembly_recorded";
      pooled.task = "lego_assembly_recorded";
      pooled.group = "arms";
      pooled.origin = "recorded";
      pooled.first_order = true;
      pooled.notes = notes;
      pooled.mapping_parameters = learning::MappingParametersText(set.map);
      set.models.push_back(pooled);
      for (int t = 1; t <= 5; ++t) {
        learning::ModelSpec m = pooled;
        m.name = "lego_task" + std::to_string(t);
        m.task = m.name;
        m.labels = {"Task" + std::to_string(t)};
        m.notes.push_back("only the recordings of LEGO Task" + std::to_string(t));
        set.models.push_back(m);
        if (opt.quick) break;
      }
      sets.push_back(set);
    }
    // ---- real: the daily-living Vicon recordings (single arm) ------------------------------
    const std::vector<std::pair<char, std::string>> adl_tasks = {
        {'D', "drinking"}, {'F', "forward_reach"}, {'A', "reach_across"}, {'C', "comb_hair"}};
    {
      ModelSet set;
      set.name = "adl";
      set.real = true;
      set.source_summary =
          "real: ue_adl (MiaH-kin/UE_ADLdatabase, Vicon at 100 Hz), subjects ADL001-ADL003, 5 repetitions per "
          "task and side";
      set.map.params.base_mode = mapping::BaseMode::kFixedOptimised;
      set.map.jobs = opt.jobs;
      for (const auto& [letter, task] : adl_tasks) {
        for (const char* side : {"left", "right"}) {
          learning::ModelSpec m;
          m.name = "adl_" + task + "_" + side;
          m.task = "adl_" + task;
          m.group = std::string(side) + "_arm";
          m.origin = "recorded";
          m.first_order = true;
          m.labels = {task + "_" + side};
          m.notes = {
              "real human recordings: ue_adl raw Vicon trajectories (MIT licence), the " + std::string(side) +
                  " arm",
              "wrist orientation from the Vicon hand cluster (HAN1-4) through the static trial: pose tracking, "
              "rho = 0.9",
              "joint centres rebuilt from each subject's static calibration trial (listed among the recordings)",
              "frame rate stated by the source: 100 Hz",
              "single arm: the other robot arm holds the ready state",
              "fixed base optimised over each recording (kFixedOptimised)",
          };
          m.mapping_parameters = learning::MappingParametersText(set.map);
          set.models.push_back(m);
        }
        if (opt.quick) break;
      }
      sets.push_back(set);
    }
    // ---- generated: thesis table tasks -------------------------------------------------------
    for (const std::string task : {"assembly", "pouring", "box"}) {
      ModelSet set;
      set.name = task;
      set.source_summary = "generated: " + task + ".json, " + std::to_string(gen.repetitions) + " repetitions x " +
                           std::to_string(gen.subjects.size()) + " subjects, 100 Hz";
      set.map.params.base_mode = mapping::BaseMode::kFixedGiven;
      // The generator placed the robot's task poses at the subject's scale reach / kMadarArmReach
      // (docs/generated-demonstrations.md): the same robot arm length makes the mapping's scale
      // rule its inverse, so the mapped hands reach the task's flange poses.
      set.map.params.robot_arm_length_m = demo::kMadarArmReach;
      set.map.jobs = opt.jobs;
      learning::ModelSpec m;
      m.name = task;
      m.task = task;
      m.group = "arms";
      m.first_order = true;
      m.synergy_tree = true;
      if (opt.quick) m.tree_params.min_samples = 50;
      m.notes = {kGeneratedNote, TaskFileNote(opt.robots_dir, task + ".json"),
                 "wrist orientation generated: pose tracking, rho = 0.9; base fixed at the task's nominal base",
                 "mapped against the robot alone (self-collision): the task's objects are not at the sampled "
                 "poses in the scene file, and held objects touch the hand",
                 "task motion from grasp to goal (the task file's demonstration begin: start)",
                 "robot arm length of the scale rule: the generator's 0.81725 m (UR5 |a2| + |a3|)"};
      m.mapping_parameters = learning::MappingParametersText(set.map);
      set.models.push_back(m);
      sets.push_back(set);
    }
    // ---- generated: free movement, mirrored ----------------------------------------------------
    {
      ModelSet set;
      set.name = "free_movement";
      set.source_summary = "generated: free_movement.json, " + std::to_string(gen.repetitions) + " repetitions x " +
                           std::to_string(gen.subjects.size()) + " subjects, each with its sagittal mirror";
      set.map.params.base_mode = mapping::BaseMode::kFixedGiven;
      set.map.adapter.stride = 2;
      set.map.jobs = opt.jobs;
      learning::ModelSpec m;
      m.name = "free_movement";
      m.task = "free_movement";
      m.group = "arms";
      m.first_order = true;
      m.synergy_tree = true;
      if (opt.quick) m.tree_params.min_samples = 50;
      m.notes = {kGeneratedNote, TaskFileNote(opt.robots_dir, "free_movement.json"),
                 "mirrored in the sagittal plane (thesis Section 4.2.1): every recording and its mirror image",
                 "every 2nd frame (50 Hz) mapped and used",
                 "wrist orientation generated: pose tracking, rho = 0.9"};
      m.mapping_parameters = learning::MappingParametersText(set.map);
      set.models.push_back(m);
      sets.push_back(set);
    }
    // ---- generated: approach (sector tree) ---------------------------------------------------
    const Eigen::Isometry3d table_world = table_scene->FramePose("table");
    {
      ModelSet set;
      set.name = "approach";
      set.source_summary = "generated: approach.json, 216 start conditions x 1 subject (P50M), 100 Hz";
      set.map.params.base_mode = mapping::BaseMode::kMobile;
      // The walking frames' hanging arms collide with MADAR's base on every branch: relaxed, so
      // that the mapped motion (and the base) stays continuous; they are not samples.
      set.map.params.relax_collisions = true;
      set.map.adapter.stride = 2;
      set.map.human_in_world_from_recording = true;
      set.map.calibrate_at_final_pose = true;
      set.map.jobs = opt.jobs;
      learning::ModelSpec m;
      m.name = "approach";
      m.task = "approach";
      m.group = "upper_body";
      m.sector_tree = true;
      m.table_pose = Eigen::Vector3d(table_world.translation().x(), table_world.translation().y(),
                                     std::atan2(table_world.linear()(1, 0), table_world.linear()(0, 0)));
      if (opt.quick) m.sector_params.min_samples = 100;
      m.notes = {kGeneratedNote, TaskFileNote(opt.robots_dir, "approach.json"),
                 "mobile base mapped per frame (kMobile); size calibration at the final pelvis pose",
                 "mapped against the robot alone (self-collision); the cylinders are not scene objects",
                 "every 2nd frame (50 Hz) mapped and used",
                 "sector tree over the base position in the table frame (Algorithm 11), leaves: upper_body"};
      m.mapping_parameters = learning::MappingParametersText(set.map);
      set.models.push_back(m);
      sets.push_back(set);
    }
    // ---- generated: grasps (pre-grasp and per-family grasp synergies) ------------------------
    {
      ModelSet set;
      set.name = "grasp";
      set.source_summary = "generated: 15 grasp types x " + std::to_string(gen.grasp_repetitions) +
                           " repetitions x 1 subject (P50M), 50 Hz";
      set.map.params.base_mode = mapping::BaseMode::kFixedGiven;
      set.map.jobs = opt.jobs;
      const std::vector<std::string> notes = {
          kGeneratedNote,
          "hand postures from the generator's templates (assumption, docs/generated-demonstrations.md), "
          "right hand and arm",
          "phase split per demonstration by the least likeness of the hand configurations (Section 5.2.2)"};
      learning::ModelSpec pre;
      pre.name = "grasp_pregrasp";
      pre.task = "grasp_pregrasp";
      pre.group = "right_hand";
      pre.phase = learning::PhasePart::kPreGrasp;
      pre.notes = notes;
      pre.notes.push_back("pre-grasp phases of all 15 grasp types");
      pre.mapping_parameters = learning::MappingParametersText(set.map);
      set.models.push_back(pre);
      for (int family = 1; family <= 4; ++family) {
        learning::ModelSpec m = pre;
        m.name = "grasp_family" + std::to_string(family);
        m.task = m.name;
        m.phase = learning::PhasePart::kGrasp;
        m.notes = notes;
        std::string types;
        for (const tasks::GraspTypeInfo& info : tasks::GraspTypes()) {
          if (info.family != family) continue;
          m.labels.push_back(info.name);
          types += (types.empty() ? "" : ", ") + std::string(info.name);
        }
        m.notes.push_back("grasp phases of family " + std::to_string(family) + ": " + types);
        set.models.push_back(m);
      }
      sets.push_back(set);
    }

    if (opt.list) {
      for (const ModelSet& s : sets) {
        std::printf("%s:", s.name.c_str());
        for (const auto& m : s.models) std::printf(" %s", m.name.c_str());
        std::printf("\n");
      }
      return 0;
    }
    auto selected = [&](const std::string& model, const std::string& set) {
      return opt.only.empty() || opt.only.count(model) || opt.only.count(set);
    };
    {
      std::set<std::string> known;
      for (const ModelSet& s : sets) {
        known.insert(s.name);
        for (const auto& m : s.models) known.insert(m.name);
      }
      for (const std::string& name : opt.only) {
        if (!known.count(name)) throw InvalidArgument("--only", "unknown model or set '" + name + "' (see --list)");
      }
    }

    fs::create_directories(opt.out);
    ordered_json report;
    report["format"] = "synergos-learn-report";
    report["format_version"] = 1;
    report["robot"] = robot->name();
    report["robot_description_sha256"] = robot->description_hash();
    report["quick"] = opt.quick;
    report["models"] = ordered_json::array();
    report["skipped"] = ordered_json::array();
    std::vector<std::pair<std::string, synergy::SynergyModel>> learned_models;
    std::vector<std::string> learned_groups;

    for (ModelSet& set : sets) {
      std::vector<learning::ModelSpec> chosen;
      for (const auto& m : set.models) {
        if (selected(m.name, set.name)) chosen.push_back(m);
      }
      if (chosen.empty()) continue;
      // Load the demonstrations.
      if (set.name == "lego") {
        if (!have_assembly) {
          std::printf("skipping set 'lego': no shared data at %s/human_assembly (real recordings absent)\n",
                      opt.data_dir.c_str());
          for (const auto& m : chosen) report["skipped"].push_back({{"name", m.name}, {"reason", "shared data absent"}});
          continue;
        }
        const std::string root = opt.data_dir + "/human_assembly";
        for (int t = 1; t <= 5; ++t) {
          for (int h = 1; h <= 2; ++h) {
            for (int r = 1; r <= 2; ++r) {
              if (opt.quick && !(t == 1 && h == 1)) continue;
              const std::string rel = "Task" + std::to_string(t) + "/Human" + std::to_string(h) + "/trial" +
                                      std::to_string(r) + ".txt";
              learning::Source s;
              s.recording = demo::ReadAssembly(root, rel);
              s.name = "human_assembly/" + rel;
              s.sha256 = s.recording.source_sha256;
              s.label = "Task" + std::to_string(t);
              set.sources.push_back(std::move(s));
            }
          }
        }
      } else if (set.name == "adl") {
        if (!have_adl) {
          std::printf("skipping set 'adl': no shared data at %s/ue_adl/raw (real recordings absent)\n",
                      opt.data_dir.c_str());
          for (const auto& m : chosen) report["skipped"].push_back({{"name", m.name}, {"reason", "shared data absent"}});
          continue;
        }
        const std::string root = opt.data_dir + "/ue_adl/raw";
        std::set<std::string> wanted;
        for (const auto& m : chosen) wanted.insert(m.labels.front());
        for (int subject = 1; subject <= (opt.quick ? 1 : 3); ++subject) {
          char id[16];
          std::snprintf(id, sizeof id, "ADL%03d", subject);
          const std::string static_rel = std::string(id) + "/" + id + "_static.csv";
          const demo::ViconCalibration cal = demo::ReadViconCalibration(root, static_rel);
          const synergy::RecordingRef static_ref{"ue_adl/raw/" + static_rel, Sha256Hex(ReadFile(root + "/" + static_rel))};
          for (const auto& [letter, task] : adl_tasks) {
            for (const char side : {'L', 'R'}) {
              const std::string label = task + (side == 'L' ? "_left" : "_right");
              if (!wanted.count(label)) continue;
              for (int rep = 1; rep <= (opt.quick ? 1 : 5); ++rep) {
                const std::string rel = std::string(id) + "/" + id + letter + side + std::to_string(rep) + ".csv";
                learning::Source s;
                s.recording = demo::ReadViconTrial(root, rel, cal);
                s.name = "ue_adl/raw/" + rel;
                s.sha256 = s.recording.source_sha256;
                s.label = label;
                s.extra_refs = {static_ref};
                set.sources.push_back(std::move(s));
              }
            }
          }
        }
      } else if (set.name == "free_movement") {
        const tasks::Task task = tasks::LoadTask(madar + "/tasks/free_movement.json");
        for (demo::Recording& rec : demo::GenerateTaskDemonstrations(task, gen)) {
          demo::Recording mirrored = demo::MirrorRecording(rec);
          set.sources.push_back(Generated(std::move(rec)));
          set.sources.push_back(Generated(std::move(mirrored)));
        }
      } else if (set.name == "approach") {
        const tasks::Task task = tasks::LoadTask(madar + "/tasks/approach.json");
        const auto conditions = demo::ApproachStartConditions(task);
        const demo::Subject& subject = demo::FindSubject("P50M");
        for (int c = 0; c < static_cast<int>(conditions.size()); ++c) {
          if (opt.quick && c % 36 != 0) continue;
          set.sources.push_back(Generated(demo::GenerateApproachDemonstration(task, subject, c, 0, gen)));
        }
      } else if (set.name == "grasp") {
        for (demo::Recording& rec : demo::GenerateGraspDemonstrations(gen)) {
          learning::Source s = Generated(std::move(rec));
          s.label = s.recording.task.substr(std::string("grasp_").size());
          set.sources.push_back(std::move(s));
        }
      } else {
        const tasks::Task task = tasks::LoadTask(madar + "/tasks/" + set.name + ".json");
        for (demo::Recording& rec : demo::GenerateTaskDemonstrations(task, gen)) {
          set.sources.push_back(Generated(std::move(rec)));
        }
      }
      std::printf("set '%s': mapping %zu recordings ...\n", set.name.c_str(), set.sources.size());
      std::fflush(stdout);
      const collision::CollisionWorldPtr world =
          collision::CollisionWorld::Build(robot, set.map.params.scene ? set.map.params.scene : scene::Scene::Empty());
      const std::vector<learning::MappedRecording> mapped = learning::MapSources(world, set.sources, set.map);
      set.sources.clear();
      for (const learning::MappedRecording& m : mapped) {
        if (!m.first_failure.empty() && (&m == &mapped.front() || opt.quick)) {
          std::printf("  %s: %d failed frames; first: %s\n", m.name.c_str(), m.failed, m.first_failure.c_str());
        }
      }
      for (const learning::ModelSpec& spec : chosen) {
        const learning::LearnedModel lm = learning::LearnModel(*robot, mapped, spec);
        const std::string file = spec.name + ".synm";
        const std::string bytes = synergy::SerializeModel(lm.model);
        synergy::SaveModel(lm.model, opt.out + "/" + file);
        const learning::ModelStats& st = lm.stats;
        std::printf("  %-24s %-11s frames %6d/%6d  E mean %.3g max %.3g  A mean %.4f max %.4f m^2  k %d  %zu bytes\n",
                    spec.name.c_str(), spec.group.c_str(), st.frames_used, st.frames_total, st.tracking_error_mean,
                    st.tracking_error_max, st.dissimilarity_mean, st.dissimilarity_max, st.k, bytes.size());
        std::fflush(stdout);
        ordered_json j;
        j["name"] = spec.name;
        j["task"] = spec.task;
        j["group"] = spec.group;
        j["origin"] = spec.origin;
        j["set"] = set.name;
        j["source_summary"] = set.source_summary;
        j["file"] = file;
        j["bytes"] = bytes.size();
        j["sha256"] = Sha256Hex(bytes);
        j["recordings"] = st.recordings;
        j["provenance_recordings"] = lm.model.provenance.recordings.size();
        j["frames_total"] = st.frames_total;
        j["frames_used"] = st.frames_used;
        j["failed"] = st.failed;
        j["failures"] = st.failures;
        j["relaxed"] = st.relaxed;
        j["relaxed_collision"] = st.collision_relaxed;
        j["jumps"] = st.jumps;
        j["position_only"] = st.position_only;
        auto num = [](double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); };
        j["E_mean"] = num(st.tracking_error_mean);
        j["E_max"] = num(st.tracking_error_max);
        j["A_mean"] = num(st.dissimilarity_mean);
        j["A_max"] = num(st.dissimilarity_max);
        j["position_error_mean_m"] = num(st.position_error_mean);
        j["position_error_max_m"] = num(st.position_error_max);
        j["orientation_error_mean_rad"] = num(st.orientation_error_mean);
        j["orientation_error_max_rad"] = num(st.orientation_error_max);
        j["variances"] = st.variances;
        j["total_variance"] = st.total_variance;
        j["k"] = st.k;
        j["lambda"] = st.lambda;
        j["angle_shifts"] = st.angle_shifts;
        j["segments"] = st.segments;
        j["velocity_samples"] = st.velocity_samples;
        j["tree_leaves"] = st.tree_leaves;
        j["tree_depth"] = st.tree_depth;
        j["sector_leaves"] = st.sector_leaves;
        j["sector_depth"] = st.sector_depth;
        j["phase_splits"] = st.phase_splits;
        j["transition_mean_s"] = st.transition_mean_s;
        j["transition_likeness_mean"] = st.transition_likeness_mean;
        j["joint_names"] = lm.model.provenance.joint_names;
        j["notes"] = spec.notes;
        report["models"].push_back(j);
        learned_models.emplace_back(spec.name, lm.model);
        learned_groups.push_back(spec.group);
      }
    }

    // Task likeness between the models of each arm group (Table 4.3) and the embedding (Fig 4.4).
    report["likeness"] = ordered_json::array();
    for (const std::string group : {"arms", "left_arm", "right_arm"}) {
      std::vector<int> idx;
      for (std::size_t i = 0; i < learned_models.size(); ++i) {
        if (learned_groups[i] == group && learned_models[i].second.zero_order) idx.push_back(static_cast<int>(i));
      }
      if (idx.size() < 2) continue;
      const int m = static_cast<int>(idx.size());
      Eigen::MatrixXd L(m, m), D(m, m), logL(m, m);
      for (int a = 0; a < m; ++a) {
        for (int b = 0; b < m; ++b) {
          const auto& A = learned_models[static_cast<std::size_t>(idx[static_cast<std::size_t>(a)])].second.zero_order->basis;
          const auto& B = learned_models[static_cast<std::size_t>(idx[static_cast<std::size_t>(b)])].second.zero_order->basis;
          L(a, b) = a == b ? 1.0 : synergy::TaskLikeness(A, B);
          logL(a, b) = a == b ? 0.0 : synergy::LogTaskLikeness(A, B);
        }
      }
      L = 0.5 * (L + L.transpose()).eval();
      D = Eigen::MatrixXd::Ones(m, m) - L;
      D.diagonal().setZero();
      ordered_json j;
      j["group"] = group;
      std::vector<std::string> names;
      for (int i : idx) names.push_back(learned_models[static_cast<std::size_t>(i)].first);
      j["models"] = names;
      ordered_json lj = ordered_json::array(), llj = ordered_json::array();
      for (int a = 0; a < m; ++a) {
        std::vector<double> row(static_cast<std::size_t>(m)), lrow(static_cast<std::size_t>(m));
        for (int b = 0; b < m; ++b) {
          row[static_cast<std::size_t>(b)] = L(a, b);
          lrow[static_cast<std::size_t>(b)] = logL(a, b);
        }
        lj.push_back(row);
        llj.push_back(lrow);
      }
      j["likeness"] = lj;
      j["log_likeness"] = llj;
      bool positive = true;
      for (int a = 0; a < m; ++a) {
        for (int b = 0; b < m; ++b) {
          if (a != b && !(D(a, b) > 0)) positive = false;
        }
      }
      if (m >= 3 && positive) {
        const synergy::Embedding e = synergy::EmbedProximities(D);
        ordered_json pts = ordered_json::array();
        for (int a = 0; a < m; ++a) pts.push_back({e.points(a, 0), e.points(a, 1)});
        j["embedding"] = pts;
        j["embedding_residual"] = e.residual;
        j["embedding_initial_residual"] = e.initial_residual;
      }
      report["likeness"].push_back(j);
    }

    // Manifest: every model file in the output folder that this run or an earlier one wrote.
    {
      ordered_json manifest;
      const std::string manifest_path = opt.out + "/models.json";
      std::map<std::string, ordered_json> entries;
      if (fs::exists(manifest_path)) {
        const ordered_json old = ordered_json::parse(ReadFile(manifest_path));
        for (const auto& e : old.at("models")) entries[e.at("name").get<std::string>()] = e;
      }
      for (const auto& j : report["models"]) {
        ordered_json e;
        e["name"] = j["name"];
        e["task"] = j["task"];
        e["group"] = j["group"];
        e["file"] = j["file"];
        e["sha256"] = j["sha256"];
        e["bytes"] = j["bytes"];
        e["origin"] = j["origin"];
        e["source"] = j["source_summary"];
        e["recordings"] = j["provenance_recordings"];
        e["frames_used"] = j["frames_used"];
        e["k"] = j["k"];
        entries[j["name"].get<std::string>()] = e;
      }
      manifest["format"] = "synergos-models";
      manifest["format_version"] = 1;
      manifest["robot"] = robot->name();
      manifest["robot_description_sha256"] = robot->description_hash();
      manifest["generator"] = "synergos-learn (docs/models.md)";
      manifest["models"] = ordered_json::array();
      for (auto& [name, e] : entries) manifest["models"].push_back(e);
      const std::string tmp = manifest_path + ".tmp";
      {
        std::ofstream out(tmp, std::ios::binary);
        out << manifest.dump(2) << "\n";
        if (!out) throw std::runtime_error("cannot write " + tmp);
      }
      fs::rename(tmp, manifest_path);
    }
    if (!opt.report.empty()) {
      std::ofstream out(opt.report, std::ios::binary);
      out << report.dump(1) << "\n";
      if (!out) throw std::runtime_error("cannot write " + opt.report);
    }
    std::printf("%zu models written to %s\n", learned_models.size(), opt.out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "synergos-learn: %s\n", e.what());
    return 1;
  }
}
