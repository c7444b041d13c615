// synergos-recorded-task: fills the queries of a task built from real recordings (kind
// "from_recordings", docs/tasks.md). Each source recording is mapped exactly as synergos-learn maps
// the `lego` set (position-only, fixed base optimised over the recording, the robot alone), the
// mapped arm configurations are placed at the task's nominal robot base in the task's scene, and
// the first and the last usable frame that is collision-free there (planning margin) become the
// query's start and goal: the base pose and both flange poses in the world. Deterministic: the same
// recordings give the same file.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/collision/collision_world.h"
#include "core/common/error.h"
#include "core/demo/assembly_reader.h"
#include "core/learning/learner.h"
#include "core/planning/group_checker.h"
#include "core/robot/kinematics.h"
#include "core/robot/robot_model.h"
#include "core/scene/scene.h"
#include "core/tasks/task_file.h"
#include "tools/tool_args.h"

namespace fs = std::filesystem;
using nlohmann::ordered_json;
using namespace synergos;

namespace {

const char* kHelp = R"(synergos-recorded-task: fill the queries of a task from real recordings (docs/tasks.md)

usage: synergos-recorded-task [options]

  --data-dir DIR   shared human recordings; default $SYNERGOS_DATA_DIR, else ../shared/data
                   relative to the repository. Absent: exits 77 with a message, the file is unchanged.
  --robots-dir DIR robot descriptions (default $SYNERGOS_ROBOTS_DIR, else the repository's robots/)
  --task NAME      the task file robots/madar/tasks/NAME.json (default lego_assembly_recorded)
  --jobs N         mapping threads (default 2); results do not depend on it
  --source REL     map only this source of the task (repeatable); the written queries are theirs
  --out FILE       write the task there instead of over the task file
  --dry-run        report the frames, do not write the file
  --help           this text
)";

struct Options {
  std::string data_dir, robots_dir, task = "lego_assembly_recorded", out;
  std::vector<std::string> only;
  int jobs = 2;
  bool dry_run = false;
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
    } else if (a == "--task") {
      o.task = tools::NeedValue(i, argc, argv);
    } else if (a == "--jobs") {
      o.jobs = std::stoi(tools::NeedValue(i, argc, argv));
      if (o.jobs < 1) throw InvalidArgument("--jobs", "expected >= 1");
    } else if (a == "--source") {
      o.only.push_back(tools::NeedValue(i, argc, argv));
    } else if (a == "--out") {
      o.out = tools::NeedValue(i, argc, argv);
    } else if (a == "--dry-run") {
      o.dry_run = true;
    } else {
      throw InvalidArgument(a, "unknown option (see --help)");
    }
  }
  return o;
}

double Round(double v, double step) {
  const double r = std::round(v / step) * step;
  return r == 0.0 ? 0.0 : r;  // no "-0"
}

ordered_json PoseJson(const Eigen::Isometry3d& pose) {
  const Eigen::Vector3d p = pose.translation();
  Eigen::Quaterniond q(pose.linear());
  if (q.w() < 0) q.coeffs() *= -1.0;
  return {{"position", {Round(p.x(), 1e-6), Round(p.y(), 1e-6), Round(p.z(), 1e-6)}},
          {"orientation", {Round(q.w(), 1e-9), Round(q.x(), 1e-9), Round(q.y(), 1e-9), Round(q.z(), 1e-9)}}};
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options opt = Parse(argc, argv);
    const std::string madar = opt.robots_dir + "/madar";
    const std::string task_path = madar + "/tasks/" + opt.task + ".json";
    const tasks::Task task = tasks::LoadTask(task_path);
    if (task.kind != "from_recordings")
      throw InvalidArgument("--task", "expected a task of kind from_recordings");
    std::vector<std::string> chosen = task.recordings.sources;
    if (!opt.only.empty()) {
      for (const std::string& src : opt.only) {
        if (std::find(chosen.begin(), chosen.end(), src) == chosen.end()) {
          throw InvalidArgument("--source",
                                "expected one of the task's recordings.sources, got '" + src + "'");
        }
      }
      chosen = opt.only;
    }
    for (const std::string& src : chosen) {
      if (!fs::exists(opt.data_dir + "/" + src)) {
        std::printf("skipped: recording %s not found under %s (the shared data is absent); %s unchanged\n",
                    src.c_str(), opt.data_dir.c_str(), task_path.c_str());
        return 77;
      }
    }
    const robot::RobotModelPtr robot =
        robot::RobotModel::Load(madar + "/madar.urdf", madar + "/madar.groups.xml");
    const robot::Group& arms = robot->FindGroup("arms");

    // The mapping of synergos-learn's `lego` set (the lego_assembly_recorded model's samples).
    learning::MapSpec spec;
    spec.params.base_mode = mapping::BaseMode::kFixedOptimised;
    spec.jobs = opt.jobs;
    std::vector<learning::Source> sources;
    for (const std::string& src : chosen) {
      learning::Source s;
      s.recording = demo::ReadAssembly(opt.data_dir, src);
      s.name = src;
      s.sha256 = s.recording.source_sha256;
      sources.push_back(std::move(s));
    }
    std::printf("mapping %zu recordings ...\n", sources.size());
    std::fflush(stdout);
    const std::vector<learning::MappedRecording> mapped =
        learning::MapSources(collision::CollisionWorld::Build(robot, scene::Scene::Empty()), sources, spec);

    // The task's world: its scene, the robot at the task's nominal base.
    const collision::CollisionWorldPtr world =
        collision::CollisionWorld::Build(robot, scene::Scene::Load(task.scene_path));
    Eigen::VectorXd at_base = robot->HomeState();
    const robot::Group& base = robot->FindGroup("base");
    const Eigen::Vector3d ypr = task.nominal_base.linear().eulerAngles(2, 1, 0);
    robot->SetGroupValues(
        base,
        Eigen::Vector3d(task.nominal_base.translation().x(), task.nominal_base.translation().y(), ypr[0]),
        at_base);
    planning::GroupChecker checker(world, "arms", at_base, 0.02);
    robot::Kinematics kin(robot);
    const int flange[2] = {robot->FindLink("left_flange"), robot->FindLink("right_flange")};

    ordered_json queries = ordered_json::array();
    int total_usable = 0, total_valid = 0;
    for (const learning::MappedRecording& m : mapped) {
      int usable = 0, valid = 0, first_usable = -1, last_usable = -1, first = -1, last = -1;
      for (int i = 0; i < static_cast<int>(m.states.rows()); ++i) {
        if (!m.ok[i] || !m.tracked[0][i] || !m.tracked[1][i]) continue;
        ++usable;
        if (first_usable < 0) first_usable = i;
        last_usable = i;
        if (!checker.IsValid(robot->GetGroupValues(arms, Eigen::VectorXd(m.states.row(i).transpose()))))
          continue;
        ++valid;
        if (first < 0) first = i;
        last = i;
      }
      total_usable += usable;
      total_valid += valid;
      if (first < 0 || last <= first) {
        std::printf("  %-40s %5d usable frames, %5d collision-free: no query\n", m.name.c_str(), usable,
                    valid);
        continue;
      }
      std::printf(
          "  %-40s %5d usable frames, %5d collision-free; start frame %d (%.2f s after the first usable), "
          "goal frame %d (%.2f s before the last)\n",
          m.name.c_str(), usable, valid, first, m.time[first] - m.time[first_usable], last,
          m.time[last_usable] - m.time[last]);
      ordered_json q;
      q["source"] = m.name;
      for (const auto& [key, frame] : {std::pair<const char*, int>{"start", first}, {"goal", last}}) {
        Eigen::VectorXd state = at_base;
        robot->SetGroupValues(
            arms, robot->GetGroupValues(arms, Eigen::VectorXd(m.states.row(frame).transpose())), state);
        const std::vector<Eigen::Isometry3d>& poses = kin.ComputeLinkPoses(state);
        ordered_json set;
        set["base"] = PoseJson(task.nominal_base);
        set["left_flange"] = PoseJson(poses[static_cast<std::size_t>(flange[0])]);
        set["right_flange"] = PoseJson(poses[static_cast<std::size_t>(flange[1])]);
        q[key] = set;
      }
      queries.push_back(q);
    }
    std::printf("%zu queries from %zu recordings; %d of %d usable frames collision-free in scene %s\n",
                queries.size(), mapped.size(), total_valid, total_usable, task.scene.c_str());
    if (opt.dry_run) return 0;
    ordered_json doc;
    {
      std::ifstream in(task_path);
      in >> doc;
    }
    // One query per line, the rest of the file as it was laid out by dump(2).
    const std::string mark = "\"@queries@\"";
    doc["recordings"]["queries"] = "@queries@";
    std::string text = doc.dump(2);
    std::string list = "[";
    for (std::size_t i = 0; i < queries.size(); ++i)
      list += (i ? ",\n      " : "\n      ") + queries[i].dump();
    list += "\n    ]";
    text.replace(text.find(mark), mark.size(), list);
    const std::string out_path = opt.out.empty() ? task_path : opt.out;
    std::ofstream out(out_path);
    out << text << "\n";
    if (!out) throw FailedPrecondition("cannot write " + out_path);
    std::printf("wrote %s\n", out_path.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "synergos-recorded-task: %s\n", e.what());
    return 1;
  }
}
