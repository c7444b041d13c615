// synergos-bench thesis: the experiments of thesis chapters 4 and 5 (docs/experiments.md), each run
// with the synergy planners and the stock OMPL planners on the same scenes, the same checker, the
// same queries and the same racing. Per experiment an OMPL benchmark log (<out>/<name>.log, the
// format of ompl::tools::Benchmark that `ompl_benchmark_statistics` reads) and a section of the
// markdown report <out>/report.md with the thesis's figures beside ours.
//
// Usage: synergos-bench thesis [--robots DIR] [--out DIR] [--runs N] [--full] [--smoke]
//                              [--only NAME[,NAME...]] [--figures | --no-figures]
//        synergos-bench table4_2 | table4_2_recorded | table4_4 | table4_5 | table4_6 | table4_8
//                       | table4_9 | table4_10 | table5_1 | table5_3 [same flags]
//   default (quick): few runs per configuration, time limits min(thesis, 10 s), anytime planners
//   (RRT*, HD-RRT*) stopped at 2 s; --full: the thesis's 100 runs and time limits; --smoke: one or
//   two runs with short caps (the ctest check of the harness). Figures: <out>/<name>.fig.json beside
//   the logs, drawn as PNGs by tools/plot_thesis_figures.py after the run (not in smoke mode unless
//   --figures).

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/objectives/VFUpstreamCriterionOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/collision/collision_checker.h"
#include "core/collision/collision_world.h"
#include "core/common/error.h"
#include "core/demo/generator_grasp.h"
#include "core/mapping/hand_mapper.h"
#include "core/planning/first_order.h"
#include "core/planning/fos_kpiece.h"
#include "core/planning/group_checker.h"
#include "core/planning/hand_arm_planner.h"
#include "core/planning/hd_rrtstar.h"
#include "core/planning/ompl_bridge.h"
#include "core/planning/planner.h"
#include "core/planning/potential_field.h"
#include "core/planning/thread_pool.h"
#include "core/planning/vf_rrt.h"
#include "core/robot/kinematics.h"
#include "core/robot/robot_model.h"
#include "core/scene/scene.h"
#include "core/synergy/basis.h"
#include "core/synergy/box.h"
#include "core/synergy/human_likeness.h"
#include "core/synergy/likeness.h"
#include "core/synergy/storage.h"
#include "core/synergy/vector_field.h"
#include "core/tasks/grasp_taxonomy.h"
#include "core/tasks/random.h"
#include "core/tasks/sampling.h"
#include "core/tasks/task_file.h"
#include "server/goals.h"
#include "server/model_registry.h"
#include "server/model_selection.h"
#include "tests/bench/bench.h"
#include "tests/bench/experiment_log.h"
#include "tests/bench/likeness_fit.h"
#include "tests/bench/task_world.h"
#include "tests/planning/bookshelf_problem.h"
#include "tests/planning/fos_examples.h"
#include "tests/planning/planar_arm.h"

namespace synergos::bench {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace fx = planning::fos_examples;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string Num3(double v) {
  if (std::isnan(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// ---- figure data (tools/plot_thesis_figures.py draws the PNGs from <out>/<name>.fig.json) --------

// A minimal JSON writer for the figure data: numbers, strings, arrays of points and polylines.
class JsonOut {
 public:
  JsonOut& Key(const std::string& k) {
    Sep();
    s_ << '"' << k << "\":";
    fresh_ = true;
    return *this;
  }
  JsonOut& Str(const std::string& v) {
    Sep();
    s_ << '"';
    for (char c : v) s_ << (c == '"' || c == '\\' ? "\\" : "") << c;
    s_ << '"';
    return *this;
  }
  JsonOut& Number(double v) {
    Sep();
    if (std::isfinite(v)) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.6g", v);
      s_ << buf;
    } else {
      s_ << "null";
    }
    return *this;
  }
  JsonOut& Vector(const Eigen::VectorXd& v) {
    Open('[');
    for (Eigen::Index i = 0; i < v.size(); ++i) Number(v[i]);
    return Close(']');
  }
  JsonOut& Polyline(const std::vector<Eigen::VectorXd>& path) {
    Open('[');
    for (const Eigen::VectorXd& q : path) Vector(q);
    return Close(']');
  }
  JsonOut& Open(char c) {
    Sep();
    s_ << c;
    fresh_ = true;
    return *this;
  }
  JsonOut& Close(char c) {
    s_ << c;
    fresh_ = false;
    return *this;
  }
  void Save(const std::string& path) const {
    std::ofstream f(path);
    f << s_.str() << "\n";
  }

 private:
  void Sep() {
    if (!fresh_) s_ << ',';
    fresh_ = false;
  }
  std::ostringstream s_;
  bool fresh_ = true;
};

// What SolveDirect keeps of a run for the figures: the path and the planner's tree edges.
struct SolveCapture {
  bool tree = false;  // also collect the edges
  std::vector<Eigen::VectorXd> path;
  std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> edges;
};

// A 2-D field sampled on an n x n grid of the unit square (cell centres), as JSON arrays.
void FieldGrid(JsonOut& j, const synergy::VectorField& field, int n) {
  j.Key("grid").Open('{');
  Eigen::VectorXd axis(n);
  for (int i = 0; i < n; ++i) axis[i] = (i + 0.5) / n;
  j.Key("x").Vector(axis);
  j.Key("u").Open('[');
  for (int r = 0; r < n; ++r) {
    Eigen::VectorXd row(n);
    for (int c = 0; c < n; ++c) row[c] = field.At(Eigen::Vector2d(axis[c], axis[r]))[0];
    j.Vector(row);
  }
  j.Close(']').Key("v").Open('[');
  for (int r = 0; r < n; ++r) {
    Eigen::VectorXd row(n);
    for (int c = 0; c < n; ++c) row[c] = field.At(Eigen::Vector2d(axis[c], axis[r]))[1];
    j.Vector(row);
  }
  j.Close(']').Close('}');
}

// ---- options ------------------------------------------------------------------------------

enum class Mode { kQuick, kFull, kSmoke };

struct Options {
  std::string robots = "robots";
  std::string out = "thesis-results";
  Mode mode = Mode::kQuick;
  int runs = 0;  // 0: the mode's default
  std::set<std::string> only;
  bool figures = true;  // draw the PNGs after the run (off in smoke mode unless --figures)

  // Runs of an experiment whose quick default is `quick` (full: the thesis's 100, smoke: 1-2).
  int Runs(int quick, int smoke = 1) const {
    if (runs > 0) return runs;
    return mode == Mode::kFull ? 100 : mode == Mode::kSmoke ? smoke : quick;
  }
  // Time limit of a planner that stops at its first solution.
  double Limit(double thesis_s, double smoke_s = 1.0) const {
    return mode == Mode::kFull    ? thesis_s
           : mode == Mode::kSmoke ? std::min(thesis_s, smoke_s)
                                  : std::min(thesis_s, 10.0);
  }
  // Time limit of an anytime planner (runs to the limit).
  double AnytimeLimit(double thesis_s, double quick_s = 2.0) const {
    return mode == Mode::kFull    ? thesis_s
           : mode == Mode::kSmoke ? std::min(thesis_s, 0.3)
                                  : std::min(thesis_s, quick_s);
  }
  const char* ModeName() const {
    return mode == Mode::kFull ? "full" : mode == Mode::kSmoke ? "smoke" : "quick";
  }
};

// ---- shared MADAR context ---------------------------------------------------------------------

struct Madar {
  robot::RobotModelPtr model;
  Eigen::VectorXd home;  // full state
  Eigen::VectorXd home_arms, ready_arms;
  std::string robots;
  std::map<std::string, synergy::SynergyModel> models;

  const synergy::SynergyModel& Model(const std::string& name) {
    auto it = models.find(name);
    if (it == models.end()) {
      it = models.emplace(name, synergy::LoadModel(robots + "/madar/models/" + name + ".synm")).first;
    }
    return it->second;
  }
  std::shared_ptr<const synergy::SynergyBox> Box(const std::string& name) {
    const synergy::SynergyModel& m = Model(name);
    if (!m.zero_order) throw FailedPrecondition("model " + name + " has no zero-order synergies");
    return std::make_shared<const synergy::SynergyBox>(m.zero_order->Box());
  }
  std::shared_ptr<const synergy::SynergyTree> Tree(const std::string& name) {
    const synergy::SynergyModel& m = Model(name);
    if (!m.synergy_tree) throw FailedPrecondition("model " + name + " has no synergy tree");
    return std::make_shared<const synergy::SynergyTree>(*m.synergy_tree);
  }
};

Madar LoadMadar(const std::string& robots) {
  Madar m;
  m.robots = robots;
  m.model = robot::RobotModel::Load(robots + "/madar/madar.urdf", robots + "/madar/madar.groups.xml");
  const robot::Group& arms = m.model->FindGroup("arms");
  m.home = m.model->HomeState();
  Eigen::VectorXd ready = m.home;
  const auto& rs = m.model->FindNamedState("ready");
  m.model->SetGroupValues(m.model->FindGroup(rs.group), rs.values, ready);
  m.home_arms = m.model->GetGroupValues(arms, m.home);
  m.ready_arms = m.model->GetGroupValues(arms, ready);
  return m;
}

double JointMotion(const std::vector<Eigen::VectorXd>& path) {
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) sum += (path[i + 1] - path[i]).lpNorm<1>();
  return sum;
}

// H and U of a path against the reference field (the Free-movement synergy tree: the thesis's H
// reference of Table 4.7 and its general-purpose field f_F).
void PathQuality(const synergy::SynergyTree* reference, const std::vector<Eigen::VectorXd>& path,
                 RunRecord& r) {
  if (reference == nullptr || path.size() < 2 || JointMotion(path) <= 0) return;
  r[Prop::kHumanLikeness] = synergy::HumanLikeness(*reference, path);
  r[Prop::kUpstream] = synergy::UpstreamCriterion(*reference, path);
}

// A PlanningResult as one log row.
RunRecord Record(const planning::PlanningResult& res, double sampling_seconds,
                 const synergy::SynergyTree* reference) {
  RunRecord r;
  const bool solved = res.status == planning::PlanningStatus::kSolved;
  r[Prop::kTime] = sampling_seconds + res.total_seconds;
  r[Prop::kSolved] = solved ? 1 : 0;
  r[Prop::kStatus] = static_cast<double>(static_cast<int>(res.status));
  r[Prop::kSamplingTime] = sampling_seconds;
  r[Prop::kQueryTime] = res.query_seconds;
  r[Prop::kSearchTime] = res.search_seconds;
  r[Prop::kCollisionChecks] = static_cast<double>(res.collision_checks);
  r[Prop::kValidQueries] = res.num_valid_queries;
  if (!solved) return r;
  r[Prop::kIterations] = static_cast<double>(res.iterations);
  r[Prop::kTreeNodes] = static_cast<double>(res.tree_nodes);
  r[Prop::kLength] = res.metrics.joint_motion_rad;
  if (res.metrics.fraction_in_box >= 0) r[Prop::kFractionInBox] = res.metrics.fraction_in_box;
  if (res.valid_motion_rate >= 0) r[Prop::kValidMotionRate] = res.valid_motion_rate;
  if (res.cost >= 0) r[Prop::kCost] = res.cost;
  if (res.winning_instance >= 0) {
    const double first = res.instances[static_cast<std::size_t>(res.winning_instance)].first_solution_seconds;
    if (first >= 0) r[Prop::kFirstSolutionTime] = first;
  }
  PathQuality(reference, res.path, r);
  return r;
}

std::vector<std::pair<std::string, std::string>> RequestSettings(const planning::PlanningRequest& q,
                                                                 const std::string& model) {
  return {{"planner", q.planner},
          {"synergy_model", model},
          {"box_k", q.box ? std::to_string(q.box->dimension()) : std::string("none")},
          {"instances", std::to_string(q.params.instances)},
          {"num_sampled_queries", std::to_string(q.params.query.num_sampled_queries)},
          {"range", std::to_string(q.params.range)},
          {"motion_resolution_rad", std::to_string(q.params.motion_resolution_rad)},
          {"allowed_time", std::to_string(q.allowed_time)}};
}

// ---- Table 4.2: ZOS-RRTConnect on the thesis tasks ------------------------------------------

struct TaskConfig {
  std::string label;
  std::string model;  // "" = no synergies (RRTConnect in C, the query selection with the task's own box)
  ThesisFigures thesis;
};

// Thesis Table 4.2: averages of 100 runs (time in s, in-B_k and valid motions as fractions).
ThesisFigures T42(double time, double nodes, double length, double valid, double checks, double in_box) {
  return {{Prop::kSolved, 1.0},
          {Prop::kTime, time},
          {Prop::kTreeNodes, nodes},
          {Prop::kLength, length},
          {Prop::kValidMotionRate, valid},
          {Prop::kCollisionChecks, checks},
          {Prop::kFractionInBox, in_box}};
}

// The task of the real LEGO assembly recordings (docs/tasks.md) and its own model.
const char* const kRecordedTask = "lego_assembly_recorded";

std::vector<TaskConfig> Table42Configs(const std::string& task) {
  // Columns of Table 4.2: none, Assembly, Pouring, Box, Free-movement synergies; plus the LEGO
  // assembly recordings (the real assembly demonstrations) as synergies of every task.
  std::map<std::string, std::vector<ThesisFigures>> thesis = {
      {"assembly",
       {T42(8.293, 6.27, 3.761, 0.8034, 65.28, 0.0), T42(4.205, 4.02, 2.112, 1.0, 22.01, 0.8991),
        T42(6.209, 4.49, 2.343, 1.0, 35.02, 0.8983), T42(7.342, 5.04, 2.954, 1.0, 45.08, 0.9009),
        T42(6.654, 4.95, 2.691, 0.9777, 37.71, 0.9062)}},
      {"pouring",
       {T42(12.731, 8.50, 5.835, 0.8464, 161.76, 0.0), T42(8.466, 6.12, 4.012, 1.0, 61.43, 0.8949),
        T42(4.099, 4.00, 2.240, 1.0, 19.17, 0.8743), T42(6.525, 4.85, 2.608, 1.0, 37.21, 0.8553),
        T42(10.300, 6.93, 4.859, 1.0, 72.92, 0.9207)}},
      {"box",
       {T42(14.314, 11.70, 9.186, 0.8175, 212.76, 0.0), T42(9.388, 8.05, 5.868, 0.9580, 85.16, 0.9383),
        T42(8.323, 6.39, 4.773, 1.0, 64.61, 0.8111), T42(4.622, 4.04, 3.603, 1.0, 30.49, 0.9557),
        T42(10.336, 8.84, 6.624, 0.9878, 123.66, 0.9493)}},
  };
  const std::vector<ThesisFigures> none(5);
  const std::vector<ThesisFigures>& t = thesis.count(task) ? thesis[task] : none;
  std::vector<TaskConfig> c = {{"no synergies (RRTConnect in C)", "", t[0]},
                               {"no synergies, queries without B_k (RRTConnect in C)", "-", {}},
                               {"Assembly synergies", "assembly", t[1]},
                               {"Pouring synergies", "pouring", t[2]},
                               {"Box synergies", "box", t[3]},
                               {"Free-movement synergies", "free_movement", t[4]},
                               {"recorded LEGO assembly synergies", "lego_assembly_recorded", {}}};
  if (task == "bottle") {
    // Section 4.2.3: the non-demonstrated Bottle task, solved with the Assembly synergies.
    c = {c[0], c[1], c[2], c[5], c[6]};
  }
  if (task == kRecordedTask) c = {c[0], c[6], c[2], c[5]};  // Table42Recorded: none, own, Assembly, Free
  return c;
}

// Why queries are (not) found: per side, the IK-reachable candidates, those valid at the planning
// margin (with the most frequent contacts of the others) and, per model, those whose projection
// onto B_k and the segment to it are collision-free (conditions (a)-(b) of Section 4.2.2).
std::string CandidateDiagnostics(Madar& m, const TaskWorld& tw, const server::TaskSets& sets,
                                 const Eigen::VectorXd& start_state, const std::vector<std::string>& models) {
  const robot::Group& arms = m.model->FindGroup("arms");
  planning::GroupChecker gc(tw.world, "arms", start_state, 0.02);
  collision::CollisionChecker cc(tw.world);
  std::ostringstream out;
  out << "Candidates of the first run (N_c = 100 draws):";
  const std::vector<Eigen::VectorXd>* sides[2] = {&sets.start, &sets.goal};
  const int unreachable[2] = {sets.unreachable_start, sets.unreachable_goal};
  std::vector<Eigen::VectorXd> valid[2];
  for (int side = 0; side < 2; ++side) {
    std::map<std::string, int> pairs;
    for (const Eigen::VectorXd& q : *sides[side]) {
      if (gc.IsValid(q)) {
        valid[side].push_back(q);
        continue;
      }
      Eigen::VectorXd full = start_state;
      m.model->SetGroupValues(arms, q, full);
      for (const collision::Contact& c :
           cc.Contacts(full, *tw.world->AllPairs(), collision::Margin::kPlanning)) {
        ++pairs[c.body_a + "–" + c.body_b];
      }
    }
    std::vector<std::pair<int, std::string>> top;
    for (const auto& [k, n] : pairs) top.emplace_back(-n, k);
    std::sort(top.begin(), top.end());
    out << (side == 0 ? " start set: " : "; goal set: ") << sides[side]->size() << " reached by IK ("
        << unreachable[side] << " unreachable), " << valid[side].size() << " valid at the planning margin";
    if (!top.empty()) {
      out << " (the others touch: ";
      for (std::size_t i = 0; i < top.size() && i < 4; ++i)
        out << (i ? ", " : "") << top[i].second << " ×" << -top[i].first;
      out << ")";
    }
  }
  out << ". Valid candidates whose projection q' onto B_k and segment q -> q' are collision-free (start / "
         "goal):";
  for (std::size_t k = 0; k < models.size(); ++k) {
    const auto box = m.Box(models[k]);
    int ok[2] = {0, 0};
    for (int side = 0; side < 2; ++side) {
      for (const Eigen::VectorXd& q : valid[side]) {
        const Eigen::VectorXd p = box->Project(q);
        if (gc.IsValid(p) && gc.CheckMotion(q, p)) ++ok[side];
      }
    }
    out << (k ? ", " : " ") << models[k] << " " << ok[0] << " / " << ok[1];
  }
  out << ".";
  return out.str();
}

struct TargetFigures {
  std::string task;
  double median_s = kMissing, p90_s = kMissing, success = kMissing, within_1s = kMissing;
  double median_core_s = kMissing, median_sampling_s = kMissing;
  int runs = 0;
};

Experiment Table42Task(Madar& m, const Options& opt, planning::ThreadPool& pool, const std::string& task_name,
                       TargetFigures* target) {
  const Clock::time_point t0 = Clock::now();
  const TaskWorld tw = BuildTaskWorld(m.model, m.robots, task_name);
  const robot::Group& arms = m.model->FindGroup("arms");
  planning::MotionPlanner planner(tw.world, pool);
  const auto reference = m.Tree("free_movement");
  Experiment e;
  e.name = "table4_2_" + task_name;
  e.title = "Table 4.2 — " + task_name + " (ZOS-RRTConnect in B_k vs RRTConnect in C)";
  e.date = UtcNow();
  e.runs_per_planner = opt.Runs(5, 1);
  e.time_limit_s = opt.Limit(100.0, 2.0);
  e.seed = 4200;
  std::string attached;
  for (const std::string& a : tw.attached) attached += (attached.empty() ? "" : ", ") + a;
  e.setup =
      "Task `" + task_name + "` (" + tw.task.thesis + "), scene `" + tw.task.scene +
      "` without the task's objects; grasped objects attached to the flanges (" + attached +
      "), the hands allowed to touch them. Per run: N_c = 100 task draws (start and goal object poses) "
      "turned into arm configurations by closed-form IK, per draw the collision-free branch nearest to the own "
      "B_k's mean (the human-like branch; timed as `sampling`), the query procedure keeps n_c = 10, "
      "10 instances race on the 2-thread pool, the first success wins. Every configuration of a run gets the "
      "same draws and the same seed; \"no synergies\" is OMPL's RRTConnect in the full 12-D space, its "
      "queries selected with the task's own B_k (the same queries as ZOS), and once without a box (the first "
      "10 valid pairs). ε = 1 rad, motion resolution 0.02 rad. H and U against the Free-movement synergy "
      "tree.";
  e.columns = {Prop::kSamplingTime,    Prop::kQueryTime,     Prop::kSearchTime,    Prop::kValidQueries,
               Prop::kIterations,      Prop::kTreeNodes,     Prop::kLength,        Prop::kValidMotionRate,
               Prop::kCollisionChecks, Prop::kFractionInBox, Prop::kHumanLikeness, Prop::kUpstream};
  e.baseline = 0;
  const std::vector<TaskConfig> configs = Table42Configs(task_name);
  const std::string own = task_name == "bottle" ? "assembly" : task_name;
  const auto own_box = m.Box(own);
  e.planners.resize(configs.size());
  for (std::size_t c = 0; c < configs.size(); ++c) {
    PlannerRecord& p = e.planners[c];
    const bool none = configs[c].model.empty() || configs[c].model == "-";
    const auto box = none ? own_box : m.Box(configs[c].model);
    p.label = configs[c].label + (none ? "" : " (k = " + std::to_string(box->dimension()) + ")");
    p.name = none ? (configs[c].model.empty() ? "geometric_RRTConnect" : "geometric_RRTConnect_no_box")
                  : "geometric_ZOS-RRTConnect_" + configs[c].model;
    p.thesis = configs[c].thesis;
  }
  collision::CollisionChecker contact_checker(tw.world);
  planning::GroupChecker sampling_checker(tw.world, "arms", m.home, 0.02);
  for (int run = 0; run < e.runs_per_planner; ++run) {
    const std::uint64_t seed = e.seed + static_cast<std::uint64_t>(run);
    const Clock::time_point ts = Clock::now();
    // N_c draws; each draw's collision-free IK branches nearest to the own B_k's mean
    // (SampleTable42Sets).
    const server::TaskSets sets = SampleTable42Sets(m.model, tw, *own_box, 100, seed, sampling_checker, &pool);
    const double sampling = Since(ts);
    // The robot's state: home, or (when the grasped objects touch the body at home) the first start
    // configuration that is free at contact.
    Eigen::VectorXd start_state = m.home;
    if (contact_checker.InCollision(start_state, *tw.world->AllPairs(), collision::Margin::kNone)) {
      for (const Eigen::VectorXd& q : sets.start) {
        Eigen::VectorXd s = m.home;
        m.model->SetGroupValues(arms, q, s);
        if (!contact_checker.InCollision(s, *tw.world->AllPairs(), collision::Margin::kNone)) {
          start_state = s;
          break;
        }
      }
    }
    if (run == 0) {
      std::vector<std::string> names;
      for (const TaskConfig& c : configs) {
        if (!c.model.empty() && c.model != "-") names.push_back(c.model);
      }
      e.findings.push_back(CandidateDiagnostics(m, tw, sets, start_state, names));
    }
    for (std::size_t c = 0; c < configs.size(); ++c) {
      PlannerRecord& p = e.planners[c];
      const bool none = configs[c].model.empty() || configs[c].model == "-";
      planning::PlanningRequest q;
      q.group = "arms";
      q.start_state = start_state;
      q.start_set = planning::ConfigurationSet::List(sets.start);
      q.goal = planning::ConfigurationSet::List(sets.goal);
      q.planner = none ? planning::kRrtConnect : planning::kZosRrtConnect;
      q.box = configs[c].model == "-" ? nullptr : none ? own_box : m.Box(configs[c].model);
      q.allowed_time = e.time_limit_s;
      q.seed = seed;
      q.params.instances = 10;
      q.params.query.num_sampled_queries = 100;
      if (run == 0) p.settings = RequestSettings(q, none ? "none" : configs[c].model);
      if (sets.start.empty() || sets.goal.empty()) {
        RunRecord r;
        r[Prop::kTime] = sampling;
        r[Prop::kSolved] = 0;
        r[Prop::kStatus] = static_cast<double>(
            static_cast<int>(sets.start.empty() ? planning::PlanningStatus::kInvalidStart
                                                : planning::PlanningStatus::kInvalidGoal));
        r[Prop::kSamplingTime] = sampling;
        p.runs.push_back(r);
        continue;
      }
      const planning::PlanningResult res = planner.Plan(q);
      p.runs.push_back(Record(res, sampling, reference.get()));
      if (run == 0 && res.status != planning::PlanningStatus::kSolved && p.note.empty()) {
        p.note = std::string("first run: ") + planning::ToString(res.status) + " — " + res.message;
      }
    }
  }
  e.total_seconds = Since(t0);
  // Directions of the thesis: own synergies cut time and collision checks against none.
  const PlannerRecord* own_rec = nullptr;
  for (std::size_t c = 0; c < configs.size(); ++c) {
    if (configs[c].model == own) own_rec = &e.planners[c];
  }
  if (own_rec != nullptr) {
    const Summary t_none = Summarise(e.planners[0], Prop::kTime, false);
    const Summary t_own = Summarise(*own_rec, Prop::kTime, false);
    const Summary c_none = Summarise(e.planners[0], Prop::kCollisionChecks, false);
    const Summary c_own = Summarise(*own_rec, Prop::kCollisionChecks, false);
    std::ostringstream f;
    const double s_none = SuccessRate(e.planners[0]), s_own = SuccessRate(*own_rec);
    f << "Direction (thesis: own synergies need less time and fewer collision checks than none): ";
    if (!(s_none > 0) || !(s_own > 0)) {
      f << "not comparable — success " << Num3(100 * s_none) << " % (none) and " << Num3(100 * s_own)
        << " % (" << own << "); the times of failed runs are how long the query procedure took to give up.";
    } else {
      f << "median time " << Num3(t_none.median * 1e3) << " ms (none) vs " << Num3(t_own.median * 1e3)
        << " ms (" << own << ") — " << (t_own.median < t_none.median ? "held" : "NOT held")
        << "; median collision checks " << Num3(c_none.median) << " vs " << Num3(c_own.median) << " — "
        << (c_own.median < c_none.median ? "held" : "NOT held") << ".";
    }
    e.findings.push_back(f.str());
    if (target != nullptr) {
      target->task = task_name;
      target->runs = static_cast<int>(own_rec->runs.size());
      // Over the solved runs: a run that fails early (no valid query) is no planning time.
      const Summary solved_t = Summarise(*own_rec, Prop::kTime, true);
      target->median_s = solved_t.median;
      target->p90_s = solved_t.p90;
      target->success = SuccessRate(*own_rec);
      int fast = 0;
      for (const RunRecord& r : own_rec->runs)
        fast += r[Prop::kSolved] > 0.5 && r[Prop::kTime] <= 1.0 ? 1 : 0;
      target->within_1s = own_rec->runs.empty() ? kMissing : static_cast<double>(fast) / own_rec->runs.size();
      std::vector<double> core, samp;
      for (const RunRecord& r : own_rec->runs) {
        if (!(r[Prop::kSolved] > 0.5)) continue;
        core.push_back(r[Prop::kTime] - r[Prop::kSamplingTime]);
        samp.push_back(r[Prop::kSamplingTime]);
      }
      if (!core.empty()) {
        target->median_core_s = Quantile(core, 0.5);
        target->median_sampling_s = Quantile(samp, 0.5);
      }
    }
  }
  return e;
}

// ---- Table 4.2 on the real assembly recordings ------------------------------------------------

// Table 4.2 with the task of the real LEGO recordings (robots/madar/tasks/lego_assembly_recorded.json):
// the start and goal sets are the mapped first and last collision-free frames of each recording,
// spread as the file says; the same racing, checker, N_c / n_c and timing scope as the generated
// tasks (Table42Task), with no synergies, the recorded LEGO synergies (own), the generated Assembly
// synergies and the Free-movement synergies.
Experiment Table42Recorded(Madar& m, const Options& opt, planning::ThreadPool& pool) {
  const tasks::Task task = tasks::LoadTask(m.robots + "/madar/tasks/" + kRecordedTask + ".json");
  Experiment e = Table42Task(m, opt, pool, kRecordedTask, nullptr);
  e.name = "table4_2_recorded";
  e.title = "Table 4.2 — real LEGO assembly recordings (ZOS-RRTConnect in B_k vs RRTConnect in C)";
  std::ostringstream setup;
  setup
      << "Task `" << kRecordedTask << "` (docs/tasks.md, \"Tasks from real recordings\"), scene `"
      << task.scene << "` with the table only: " << task.recordings.queries.size() << " queries from "
      << task.recordings.sources.size()
      << " shared human_assembly recordings (2 subjects × 5 LEGO tasks × 2 trials), each the mapped first "
         "and last frame (position-only mapping, as the `lego_assembly_recorded` model) that is collision-free "
         "at the task's robot base; per draw one query, each flange perturbed by ±"
      << task.recordings.position_spread_m << " m per coordinate and ±"
      << task.recordings.orientation_spread_rad
      << " rad per rotation-vector component. No objects are held (the recordings have none). Per run: N_c = "
         "100 draws turned into arm configurations by closed-form IK, per draw the collision-free branch "
         "nearest to the own B_k's mean (timed as `sampling`), the query procedure keeps n_c = 10, 10 "
         "instances race on the 2-thread pool, the first success wins; every configuration gets the same "
         "draws and seed. \"no synergies\" is OMPL's RRTConnect in the full 12-D space with the queries "
         "selected with the own B_k. ε = 1 rad, motion resolution 0.02 rad. H and U against the "
         "Free-movement synergy tree. The thesis has no such table (its Table 4.2 uses its own "
         "demonstrations of Assembly, Pouring and Box).";
  e.setup = setup.str();
  return e;
}

// ---- Table 4.5: HD-RRT* on the planar 2-link arm (Fig 4.8) -----------------------------------

Experiment Table45(const Options& opt) {
  const Clock::time_point t0 = Clock::now();
  const planning::planar::PlanarArm arm;
  const auto demos = arm.Demonstrations();
  planning::PotentialField measure(arm.goal, demos, {},
                                   std::make_shared<planning::planar::PlanarArmDistances>(arm));
  const planning::MotionCostWeights w =
      planning::WeightsFromStraightMotion(measure.MotionCost(arm.start, arm.goal));
  Experiment e;
  e.name = "table4_5";
  e.title = "Table 4.5 — HD-RRT* on the planar 2-link arm with three demonstrations (Fig 4.8)";
  e.date = UtcNow();
  e.runs_per_planner = opt.Runs(5, 1);
  e.time_limit_s = opt.AnytimeLimit(10.0, 1.0);
  e.seed = 500;
  e.setup =
      "The planar arm of tests/planning/planar_arm.h (links 1.0 m and 0.8 m, three discs, start (0, 0), goal "
      "(1.4, 0), three demonstrations round the obstacle band; our geometry, the thesis gives none). One "
      "planner instance per run, anytime to the time limit, ε = 0.3 rad. Cost: Eq 4.9 with weights from the "
      "straight start-goal motion (which costs 3), measured by the same field for both planners.";
  e.columns = {Prop::kFirstSolutionTime, Prop::kLength,     Prop::kCost,           Prop::kUnitCost,
               Prop::kDemoDistance,      Prop::kIterations, Prop::kValidMotionRate};
  e.baseline = 1;
  e.planners.resize(2);
  e.planners[0].name = "geometric_HD-RRTstar";
  e.planners[0].label = "HD-RRT*";
  e.planners[0].thesis = {{Prop::kSolved, 1.0},
                          {Prop::kFirstSolutionTime, 0.26},
                          {Prop::kLength, 10.825},
                          {Prop::kCost, 1.195},
                          {Prop::kUnitCost, 0.111}};
  e.planners[0].note =
      "the thesis's costs (1.1-1.2) use a normalisation it does not state; compare ours to the "
      "straight motion's 3 (docs/planning.md)";
  e.planners[1].name = "geometric_RRTstar";
  e.planners[1].label = "RRT* (path length)";
  double best_cost[2] = {kMissing, kMissing};
  std::vector<Eigen::VectorXd> best_path[2];
  for (int p = 0; p < 2; ++p) {
    const bool hd = p == 0;
    e.planners[static_cast<std::size_t>(p)].settings = {
        {"range", "0.3"}, {"objective", hd ? "HD motion cost (Eq 4.9)" : "path length"}};
    for (int run = 0; run < e.runs_per_planner; ++run) {
      const std::uint64_t seed = e.seed + static_cast<std::uint64_t>(run);
      auto si = planning::planar::MakeSpaceInformation(arm);
      planning::SeedSamplers(*si->getStateSpace(), seed);
      si->setup();
      auto pdef = std::make_shared<ob::ProblemDefinition>(si);
      planning::RealVectorValuesMap map(2);
      ob::ScopedState<> start(si->getStateSpace()), goal(si->getStateSpace());
      map.FromGroupValues(arm.start, start.get());
      map.FromGroupValues(arm.goal, goal.get());
      pdef->setStartAndGoalStates(start, goal);
      ob::PlannerPtr planner;
      if (hd) {
        auto field = std::make_shared<planning::PotentialField>(
            arm.goal, demos, planning::PotentialFieldParams{},
            std::make_shared<planning::planar::PlanarArmDistances>(arm));
        pdef->setOptimizationObjective(std::make_shared<planning::HdMotionCostObjective>(si, map, field));
        auto h = std::make_shared<planning::HdRrtStar>(si);
        h->setRange(0.3);
        h->setSeed(static_cast<unsigned int>(seed));
        planner = h;
      } else {
        pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
        auto r = std::make_shared<og::RRTstar>(si);
        r->setRange(0.3);
        planner = r;
      }
      const Clock::time_point ts = Clock::now();
      double first = -1.0;
      pdef->setIntermediateSolutionCallback(
          [&](const ob::Planner*, const std::vector<const ob::State*>&, ob::Cost) {
            if (first < 0) first = Since(ts);
          });
      planner->setProblemDefinition(pdef);
      planner->setup();
      planning::CancellationToken token;
      token.SetTimeout(e.time_limit_s);
      std::int64_t evaluations = 0;
      const ob::PlannerStatus status = planner->solve(planning::TerminationCondition(token, 0, &evaluations));
      RunRecord r;
      r[Prop::kTime] = Since(ts);
      const bool solved = status == ob::PlannerStatus::EXACT_SOLUTION;
      r[Prop::kSolved] = solved ? 1 : 0;
      r[Prop::kStatus] = static_cast<double>(
          static_cast<int>(solved ? planning::PlanningStatus::kSolved : planning::PlanningStatus::kTimeout));
      const auto& mv = *si->getMotionValidator();
      const double checked = static_cast<double>(mv.getValidMotionCount() + mv.getInvalidMotionCount());
      if (checked > 0) r[Prop::kValidMotionRate] = mv.getValidMotionCount() / checked;
      r[Prop::kIterations] =
          hd ? static_cast<double>(static_cast<planning::HdRrtStar&>(*planner).iterations())
             : static_cast<double>(std::max<std::int64_t>(0, evaluations - 1));
      if (solved) {
        std::vector<Eigen::VectorXd> path;
        for (const ob::State* s : static_cast<og::PathGeometric&>(*pdef->getSolutionPath()).getStates()) {
          const double* x = s->as<ob::RealVectorStateSpace::StateType>()->values;
          path.push_back(Eigen::Vector2d(x[0], x[1]));
        }
        r[Prop::kFirstSolutionTime] = first;
        r[Prop::kLength] = JointMotion(path);
        r[Prop::kCost] = planning::WeightedCost(measure.PathCost(path), w);
        r[Prop::kUnitCost] = r[Prop::kLength] > 0 ? r[Prop::kCost] / r[Prop::kLength] : kMissing;
        r[Prop::kDemoDistance] = planning::MeanDistanceToDemonstrations(path, demos);
        if (!(r[Prop::kCost] >= best_cost[p])) {  // Fig 4.8: the lowest-cost solution of each planner
          best_cost[p] = r[Prop::kCost];
          best_path[p] = path;
        }
      }
      e.planners[static_cast<std::size_t>(p)].runs.push_back(r);
    }
  }
  const Summary d_hd = Summarise(e.planners[0], Prop::kDemoDistance, true);
  const Summary d_star = Summarise(e.planners[1], Prop::kDemoDistance, true);
  e.findings.push_back(
      "Direction (thesis: HD-RRT* follows the demonstrations): mean distance to the demonstrations " +
      Num3(d_hd.mean) + " rad (HD-RRT*) vs " + Num3(d_star.mean) + " rad (RRT*) — " +
      (d_hd.mean < d_star.mean ? "held" : "NOT held") + ".");
  {  // Fig 4.8
    JsonOut j;
    j.Open('{').Key("figure").Str("4.8").Key("l1").Number(arm.l1).Key("l2").Number(arm.l2);
    j.Key("discs").Open('[');
    for (const auto& d : arm.discs) j.Vector(Eigen::Vector3d(d.centre.x(), d.centre.y(), d.radius));
    j.Close(']').Key("start").Vector(arm.start).Key("goal").Vector(arm.goal);
    j.Key("demonstrations").Open('[');
    for (const auto& d : demos) j.Polyline(d);
    j.Close(']').Key("paths").Open('{');
    j.Key("HD-RRT*").Polyline(best_path[0]).Key("RRT* (length)").Polyline(best_path[1]);
    j.Close('}')
        .Key("costs")
        .Open('{')
        .Key("HD-RRT*")
        .Number(best_cost[0])
        .Key("RRT* (length)")
        .Number(best_cost[1]);
    j.Close('}').Close('}').Save(opt.out + "/" + e.name + ".fig.json");
  }
  e.total_seconds = Since(t0);
  return e;
}

// ---- Tables 4.6 and 4.7: HD-RRT* on MADAR's arms in C and in B_k, with H ----------------------

Experiment Table46(Madar& m, const Options& opt, planning::ThreadPool& pool) {
  const Clock::time_point t0 = Clock::now();
  const robot::Group& arms = m.model->FindGroup("arms");
  (void)arms;
  // As the hd bench: a k = 2 box of samples around the line home -> ready, three demonstrations
  // bowing off it along d1.
  std::mt19937_64 drng(42);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Eigen::VectorXd d1(12), d2(12);
  for (int i = 0; i < 12; ++i) {
    d1[i] = normal(drng);
    d2[i] = normal(drng);
  }
  d1.normalize();
  d2 -= d2.dot(d1) * d1;
  d2.normalize();
  Eigen::MatrixXd samples(400, 12);
  for (int s = 0; s < 400; ++s) {
    const double t = uniform(drng);
    Eigen::VectorXd q =
        m.home_arms + t * (m.ready_arms - m.home_arms) + 0.5 * normal(drng) * d1 + 0.3 * normal(drng) * d2;
    for (int i = 0; i < 12; ++i) q[i] += 0.01 * normal(drng);
    samples.row(s) = q.transpose();
  }
  const auto box = std::make_shared<synergy::SynergyBox>(
      synergy::ComputeBasis(samples,
                            std::vector<synergy::CoordinateKind>(12, synergy::CoordinateKind::kAngular)),
      synergy::SynergyBoxParams{});
  std::vector<std::vector<Eigen::VectorXd>> demos;
  for (double a : {0.3, 0.45, 0.6}) {
    std::vector<Eigen::VectorXd> p;
    for (int k = 0; k <= 10; ++k) {
      const double t = k / 10.0;
      p.push_back(m.home_arms + t * (m.ready_arms - m.home_arms) + a * std::sin(M_PI * t) * d1);
    }
    demos.push_back(p);
  }
  const auto world = collision::CollisionWorld::Build(m.model, scene::Scene::Empty());
  planning::PotentialField measure(m.ready_arms, demos, {},
                                   std::make_shared<planning::CollisionArmDistances>(world, "arms", m.home));
  const planning::MotionCostWeights w =
      planning::WeightsFromStraightMotion(measure.MotionCost(m.home_arms, m.ready_arms));
  planning::MotionPlanner planner(world, pool);
  const auto reference = m.Tree("free_movement");
  Experiment e;
  e.name = "table4_6";
  e.title = "Tables 4.6 and 4.7 — HD-RRT* on MADAR's arms in C and in B_k, with H";
  e.date = UtcNow();
  e.runs_per_planner = opt.Runs(3, 1);
  const double c_limit = opt.AnytimeLimit(100.0, 3.0), bk_limit = opt.AnytimeLimit(10.0, 1.0);
  e.time_limit_s = c_limit;
  e.seed = 900;
  e.setup =
      "MADAR's arms home -> ready in the empty scene. The thesis plans the Assembly task with five recorded "
      "demonstrations; no demonstration paths in C are stored with our models, so this runs the synthetic "
      "problem of the hd bench: a k = 2 B_k of samples around the straight line and three demonstrations "
      "bowing off it. Two instances race (anytime: the lowest cost at the time limit wins); ε = 0.5 rad. "
      "Cases (c), (d) of Table 4.7 — the standard planner in C and B_k — are RRTConnect and ZOS-RRTConnect "
      "(first solution). Costs measured by one field over the whole path; H against the Free-movement tree.";
  e.columns = {Prop::kFirstSolutionTime, Prop::kLength,          Prop::kCost,
               Prop::kUnitCost,          Prop::kValidMotionRate, Prop::kHumanLikeness,
               Prop::kDemoDistance,      Prop::kIterations,      Prop::kTreeNodes};
  e.baseline = 2;
  struct Case {
    const char* name;
    const char* label;
    const char* id;
    bool in_box;
    double limit;
    ThesisFigures thesis;
  };
  const std::vector<Case> cases = {
      {"geometric_HD-RRTstar_C",
       "(a) HD-RRT* in C (12-D)",
       planning::kHdRrtStar,
       false,
       c_limit,
       {{Prop::kSolved, 1.0},
        {Prop::kTime, 100.0},
        {Prop::kFirstSolutionTime, 1.35},
        {Prop::kLength, 5.513},
        {Prop::kCost, 1.095},
        {Prop::kUnitCost, 0.199},
        {Prop::kValidMotionRate, 0.7349},
        {Prop::kHumanLikeness, 0.594}}},
      {"geometric_HD-RRTstar_Bk",
       "(b) HD-RRT* in B_k (k = 2)",
       planning::kHdRrtStar,
       true,
       bk_limit,
       {{Prop::kSolved, 1.0},
        {Prop::kTime, 10.0},
        {Prop::kFirstSolutionTime, 0.33},
        {Prop::kLength, 5.141},
        {Prop::kCost, 1.186},
        {Prop::kUnitCost, 0.231},
        {Prop::kValidMotionRate, 0.9456},
        {Prop::kHumanLikeness, 0.573}}},
      {"geometric_RRTstar_C", "RRT* (path length) in C", planning::kRrtStar, false, c_limit, {}},
      {"geometric_RRTConnect_C",
       "(c) RRTConnect in C",
       planning::kRrtConnect,
       false,
       c_limit,
       {{Prop::kSolved, 1.0}, {Prop::kTime, 32.39}, {Prop::kLength, 6.647}, {Prop::kHumanLikeness, 0.433}}},
      {"geometric_ZOS-RRTConnect_Bk",
       "(d) ZOS-RRTConnect in B_k",
       planning::kZosRrtConnect,
       false,
       bk_limit,
       {{Prop::kSolved, 1.0}, {Prop::kTime, 8.38}, {Prop::kLength, 5.965}, {Prop::kHumanLikeness, 0.428}}},
  };
  for (const Case& c : cases) {
    PlannerRecord p;
    p.name = c.name;
    p.label = c.label;
    p.thesis = c.thesis;
    for (int run = 0; run < e.runs_per_planner; ++run) {
      planning::PlanningRequest q;
      q.group = "arms";
      q.start_state = m.home;
      q.goal = planning::ConfigurationSet::Single(m.ready_arms);
      q.planner = c.id;
      q.box = box;
      q.allowed_time = c.limit;
      q.seed = e.seed + static_cast<std::uint64_t>(run);
      q.params.instances = 2;
      q.params.range = 0.5;
      q.hd.demonstrations = demos;
      q.hd.in_box = c.in_box;
      if (run == 0) p.settings = RequestSettings(q, "synthetic line box");
      const planning::PlanningResult res = planner.Plan(q);
      RunRecord r = Record(res, 0.0, reference.get());
      r[Prop::kSamplingTime] = kMissing;
      if (res.status == planning::PlanningStatus::kSolved) {
        r[Prop::kCost] = planning::WeightedCost(measure.PathCost(res.path), w);
        r[Prop::kUnitCost] = r[Prop::kLength] > 0 ? r[Prop::kCost] / r[Prop::kLength] : kMissing;
        r[Prop::kDemoDistance] = planning::MeanDistanceToDemonstrations(res.path, demos);
      }
      p.runs.push_back(r);
    }
    e.planners.push_back(std::move(p));
  }
  const Summary h_c = Summarise(e.planners[0], Prop::kHumanLikeness, true);
  const Summary h_rrt = Summarise(e.planners[3], Prop::kHumanLikeness, true);
  const Summary f_c = Summarise(e.planners[0], Prop::kFirstSolutionTime, true);
  const Summary f_b = Summarise(e.planners[1], Prop::kFirstSolutionTime, true);
  e.findings.push_back(
      "Direction (thesis Table 4.6: B_k finds the first solution sooner): " + Num3(f_c.mean) + " s (C) vs " +
      Num3(f_b.mean) + " s (B_k) — " + (f_b.mean < f_c.mean ? "held" : "NOT held") + ".");
  e.findings.push_back("Direction (thesis Table 4.7: HD-RRT* paths have a higher H than RRTConnect's): H " +
                       Num3(h_c.mean) + " vs " + Num3(h_rrt.mean) + " — " +
                       (h_c.mean > h_rrt.mean ? "held" : "NOT held") +
                       ". The synthetic demonstrations are not human motions, so H measures little here.");
  e.total_seconds = Since(t0);
  return e;
}

// ---- Tables 4.8 and 4.9: the first-order planners on the unit square --------------------------

// Solves `pdef` until exact or `cap` s (anytime planners: to the cap); U against `field`.
RunRecord SolveDirect(const ob::SpaceInformationPtr& si, const ob::ProblemDefinitionPtr& pdef,
                      const ob::PlannerPtr& planner, double cap, const synergy::VectorField& field,
                      bool joint_length, SolveCapture* capture = nullptr) {
  planner->setProblemDefinition(pdef);
  planner->setup();
  planning::CancellationToken token;
  token.SetTimeout(cap);
  const Clock::time_point t = Clock::now();
  std::int64_t evaluations = 0;
  const ob::PlannerStatus status = planner->solve(planning::TerminationCondition(token, 0, &evaluations));
  RunRecord r;
  r[Prop::kTime] = Since(t);
  const bool solved = status == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution();
  r[Prop::kSolved] = solved ? 1 : 0;
  r[Prop::kStatus] = static_cast<double>(
      static_cast<int>(solved ? planning::PlanningStatus::kSolved : planning::PlanningStatus::kTimeout));
  if (auto* vf = dynamic_cast<planning::VfRrt*>(planner.get())) {
    r[Prop::kIterations] = static_cast<double>(vf->iterations());
  } else if (auto* fos = dynamic_cast<planning::FosKpiece*>(planner.get())) {
    r[Prop::kIterations] = static_cast<double>(fos->iterations());
  } else if (auto* star = dynamic_cast<og::RRTstar*>(planner.get())) {
    r[Prop::kIterations] = star->numIterations();
  } else {
    r[Prop::kIterations] = static_cast<double>(std::max<std::int64_t>(0, evaluations - 1));
  }
  const auto& mv = *si->getMotionValidator();
  const double checked = static_cast<double>(mv.getValidMotionCount() + mv.getInvalidMotionCount());
  if (checked > 0) r[Prop::kValidMotionRate] = mv.getValidMotionCount() / checked;
  if (!solved) return r;
  const planning::StateValues values(si->getStateSpace().get());
  std::vector<Eigen::VectorXd> path;
  for (const ob::State* s : static_cast<og::PathGeometric&>(*pdef->getSolutionPath()).getStates()) {
    Eigen::VectorXd q(values.size());
    values.Get(s, q);
    path.push_back(q);
  }
  r[Prop::kUpstream] = synergy::UpstreamCriterion(field, path);
  if (capture != nullptr) {
    capture->path = path;
    if (capture->tree) {
      ob::PlannerData data(si);
      planner->getPlannerData(data);
      for (unsigned int v = 0; v < data.numVertices(); ++v) {
        std::vector<unsigned int> out;
        data.getEdges(v, out);
        Eigen::VectorXd a(values.size()), b(values.size());
        values.Get(data.getVertex(v).getState(), a);
        for (unsigned int w : out) {
          values.Get(data.getVertex(w).getState(), b);
          capture->edges.emplace_back(a, b);
        }
      }
    }
  }
  double length = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    length += joint_length ? (path[i + 1] - path[i]).lpNorm<1>() : (path[i + 1] - path[i]).norm();
  }
  r[Prop::kLength] = length;
  return r;
}

ob::PlannerPtr UpstreamRrtStar(const ob::SpaceInformationPtr& si, const ob::ProblemDefinitionPtr& pdef,
                               std::shared_ptr<const synergy::VectorField> field, double range) {
  pdef->setOptimizationObjective(std::make_shared<ob::VFUpstreamCriterionOptimizationObjective>(
      si, planning::StateField(std::move(field), si->getStateSpace().get())));
  auto p = std::make_shared<og::RRTstar>(si);
  p->setRange(range);
  return p;
}

constexpr double kSquareStep = 0.05;

ThesisFigures T48(double success, double time, double iterations, double upstream, double length) {
  return {{Prop::kSolved, success},
          {Prop::kTime, time},
          {Prop::kIterations, iterations},
          {Prop::kUpstream, upstream},
          {Prop::kLength, length}};
}

std::vector<Experiment> Table48(const Options& opt) {
  // Thesis Table 4.8 (fields a-d; its fields are drawn only as stream plots, ours are
  // tests/planning/fos_examples.h's: vortex, two jets, shear, gyre).
  const ThesisFigures modified[4] = {T48(1.0, 0.2665, 1266, 0.421, 1.753),
                                     T48(1.0, 0.1863, 672, 0.146, 1.870), T48(1.0, 0.1641, 541, 0.675, 1.495),
                                     T48(1.0, 0.2169, 894, 1.053, 1.556)};
  const ThesisFigures original[4] = {
      T48(0.901, 0.6222, 3135, 0.529, 1.679), T48(0.965, 0.4629, 2540, 0.469, 1.614),
      T48(0.931, 0.4000, 1956, 1.140, 1.403), T48(0.920, 0.5363, 2764, 1.087, 1.566)};
  std::vector<Experiment> out;
  std::mt19937_64 param_rng(2024);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int which = 0; which < fx::kNumFields; ++which) {
    const Clock::time_point t0 = Clock::now();
    const auto field = std::make_shared<fx::UnitSquareField>(which);
    Experiment e;
    e.name = std::string("table4_8_") + static_cast<char>('a' + which);
    e.title = std::string("Table 4.8 ") + static_cast<char>('a' + which) +
              ") — modified vs original VF-RRT, field '" + fx::FieldName(which) + "'";
    e.date = UtcNow();
    e.runs_per_planner = opt.Runs(10, 2);
    e.time_limit_s = opt.Limit(5.0, 0.5);
    e.seed = 1000;
    e.setup =
        "A point robot in the obstacle-free unit square, start (0.05, 0.05), goal (0.95, 0.95), ε = 0.05 m. "
        "Modified VF-RRT (adaptive λ, Eq 4.12) against OMPL's VFRRT, once with its parameters drawn at "
        "random "
        "per run as the thesis did (E*_ineff in [0, 1], λ_init log-uniform in [1e-3, 1e3], N in [1, 1000]) "
        "and "
        "once with OMPL's demo values (0.7, 1, 100). One instance per run.";
    e.columns = {Prop::kIterations, Prop::kUpstream, Prop::kLength, Prop::kValidMotionRate};
    e.baseline = 1;
    e.planners.resize(3);
    e.planners[0] = {
        "geometric_VF-RRT_modified", "modified VF-RRT", {{"range", "0.05"}}, {}, modified[which], ""};
    e.planners[1] = {"geometric_VFRRT_random_params",
                     "original VF-RRT (random parameters)",
                     {{"range", "0.05"}},
                     {},
                     original[which],
                     ""};
    e.planners[2] = {
        "geometric_VFRRT_demo_params",
        "original VF-RRT (OMPL demo parameters)",
        {{"range", "0.05"}, {"exploration", "0.7"}, {"initial_lambda", "1"}, {"update_period", "100"}},
        {},
        {},
        ""};
    // Fig 4.13: the path of least U of each planner over the runs.
    std::vector<Eigen::VectorXd> min_path[3];
    double min_u[3] = {kMissing, kMissing, kMissing};
    auto keep = [&](int planner, const RunRecord& r, const SolveCapture& c) {
      if (r[Prop::kSolved] > 0.5 && !(r[Prop::kUpstream] >= min_u[planner])) {
        min_u[planner] = r[Prop::kUpstream];
        min_path[planner] = c.path;
      }
    };
    for (int run = 0; run < e.runs_per_planner; ++run) {
      const std::uint64_t seed = e.seed + static_cast<std::uint64_t>(run);
      {
        const auto u = fx::MakeUnitSquare(fx::FieldStart(), fx::FieldGoal(), seed);
        auto p = std::make_shared<planning::VfRrt>(u.si, field);
        p->setRange(kSquareStep);
        SolveCapture c;
        e.planners[0].runs.push_back(SolveDirect(u.si, u.pdef, p, e.time_limit_s, *field, false, &c));
        keep(0, e.planners[0].runs.back(), c);
      }
      {
        const double exploration = unit(param_rng);
        const double lambda = std::pow(10.0, -3.0 + 6.0 * unit(param_rng));
        const auto period = static_cast<unsigned int>(1 + std::floor(999.0 * unit(param_rng)));
        const auto u = fx::MakeUnitSquare(fx::FieldStart(), fx::FieldGoal(), seed);
        auto p = std::make_shared<planning::VfRrtOriginal>(u.si, field, exploration, lambda, period);
        p->setRange(kSquareStep);
        SolveCapture c;
        e.planners[1].runs.push_back(SolveDirect(u.si, u.pdef, p, e.time_limit_s, *field, false, &c));
        keep(1, e.planners[1].runs.back(), c);
      }
      {
        const auto u = fx::MakeUnitSquare(fx::FieldStart(), fx::FieldGoal(), seed);
        auto p = std::make_shared<planning::VfRrtOriginal>(u.si, field);
        p->setRange(kSquareStep);
        SolveCapture c;
        e.planners[2].runs.push_back(SolveDirect(u.si, u.pdef, p, e.time_limit_s, *field, false, &c));
        keep(2, e.planners[2].runs.back(), c);
      }
    }
    {
      JsonOut j;
      j.Open('{').Key("figure").Str("4.13").Key("field").Str(fx::FieldName(which));
      j.Key("start").Vector(fx::FieldStart()).Key("goal").Vector(fx::FieldGoal());
      FieldGrid(j, *field, 41);
      j.Key("paths").Open('[');
      for (int k = 0; k < 3; ++k) {
        j.Open('{').Key("label").Str(e.planners[static_cast<std::size_t>(k)].label).Key("U").Number(min_u[k]);
        j.Key("path").Polyline(min_path[k]).Close('}');
      }
      j.Close(']').Close('}').Save(opt.out + "/" + e.name + ".fig.json");
    }
    const double sm = SuccessRate(e.planners[0]), so = SuccessRate(e.planners[1]);
    const Summary tm = Summarise(e.planners[0], Prop::kTime, false),
                  to = Summarise(e.planners[1], Prop::kTime, false);
    const Summary um = Summarise(e.planners[0], Prop::kUpstream, true),
                  uo = Summarise(e.planners[1], Prop::kUpstream, true);
    e.findings.push_back(
        "Direction (thesis: the modified VF-RRT beats the original in success, time and U): success " +
        Num3(sm) + " vs " + Num3(so) + ", mean time " + Num3(tm.mean * 1e3) + " vs " + Num3(to.mean * 1e3) +
        " ms, U " + Num3(um.mean) + " vs " + Num3(uo.mean) + " — " +
        (sm >= so && tm.mean < to.mean && um.mean < uo.mean ? "held" : "NOT held") + ".");
    e.total_seconds = Since(t0);
    out.push_back(std::move(e));
  }
  return out;
}

const char* const kFosIds[] = {"fos_bkpiece", "fos_kpiece", "vf_rrt", "rrtstar_upstream"};
const char* const kFosLabels[] = {"(a) FOS-BKPIECE", "(b) FOS-KPIECE", "(c) VF-RRT (modified)",
                                  "(d) RRT* minimising U"};
const char* const kFosNames[] = {"geometric_FOS-BKPIECE", "geometric_FOS-KPIECE", "geometric_VF-RRT_modified",
                                 "geometric_RRTstar_upstream"};

void FosFindings(Experiment& e) {
  const Summary bk = Summarise(e.planners[0], Prop::kTime, false);
  bool fastest = true;
  const std::size_t n = std::min<std::size_t>(4, e.planners.size());  // the thesis's four planners
  for (std::size_t i = 1; i < n; ++i) {
    if (Summarise(e.planners[i], Prop::kTime, false).mean <= bk.mean) fastest = false;
  }
  std::string times;
  for (std::size_t i = 0; i < n; ++i) {
    const PlannerRecord& p = e.planners[i];
    times += (times.empty() ? "" : ", ") + p.label + " " + Num3(Summarise(p, Prop::kTime, false).mean * 1e3) +
             " ms";
  }
  e.findings.push_back(std::string("Direction (thesis: FOS-BKPIECE is the fastest): mean times ") + times +
                       " — " + (fastest ? "held" : "NOT held") + ".");
}

Experiment Table49(const Options& opt) {
  const Clock::time_point t0 = Clock::now();
  const auto tree = fx::FourRegionTree();
  Experiment e;
  e.name = "table4_9";
  e.title = "Table 4.9 — the four-region example (Fig 4.15)";
  e.date = UtcNow();
  e.runs_per_planner = opt.Runs(10, 2);
  e.time_limit_s = opt.Limit(5.0, 0.5);
  const double anytime = opt.AnytimeLimit(5.0, 1.0);
  e.seed = 2000;
  e.setup =
      "A point robot in the unit square from (0.05, 0.95) to (0.95, 0.95); a synergy tree of 4000 synthetic "
      "samples whose velocities point down / right / up / nowhere in four regions. ε = 0.05 m. One instance "
      "per run; RRT* minimises U (OMPL's VFUpstreamCriterionOptimizationObjective) and runs to its limit (" +
      Num3(anytime) + " s here).";
  e.columns = {Prop::kIterations, Prop::kUpstream, Prop::kLength, Prop::kValidMotionRate};
  e.baseline = 0;
  const ThesisFigures thesis[4] = {T48(1.0, 0.125, 452, 0.513, 3.831), T48(1.0, 0.298, 775, 0.494, 3.880),
                                   T48(1.0, 0.406, 812, 0.491, 3.914), T48(1.0, 5.0, 992, 0.505, 3.517)};
  for (int i = 0; i < 4; ++i) {
    e.planners.push_back({kFosNames[i], kFosLabels[i], {{"range", "0.05"}}, {}, thesis[i], ""});
  }
  e.planners[2].label = "(c) VF-RRT (modified; the thesis: original, tuned)";
  SolveCapture first_run[4];
  for (int run = 0; run < e.runs_per_planner; ++run) {
    const std::uint64_t seed = e.seed + static_cast<std::uint64_t>(run);
    for (int i = 0; i < 4; ++i) {
      const auto u = fx::MakeUnitSquare(fx::RegionStart(), fx::RegionGoal(), seed);
      const bool star = i == 3;
      const ob::PlannerPtr p = star ? UpstreamRrtStar(u.si, u.pdef, tree, kSquareStep)
                                    : planning::MakeFirstOrderPlanner(kFosIds[i], u.si, tree, kSquareStep, 0);
      SolveCapture c;
      c.tree = run == 0;  // Fig 4.15: the trees and paths of the first run
      e.planners[static_cast<std::size_t>(i)].runs.push_back(
          SolveDirect(u.si, u.pdef, p, star ? anytime : e.time_limit_s, *tree, false, &c));
      if (run == 0) first_run[i] = std::move(c);
    }
  }
  {
    JsonOut j;
    j.Open('{')
        .Key("figure")
        .Str("4.15")
        .Key("start")
        .Vector(fx::RegionStart())
        .Key("goal")
        .Vector(fx::RegionGoal());
    FieldGrid(j, *tree, 15);
    j.Key("planners").Open('[');
    for (int i = 0; i < 4; ++i) {
      j.Open('{').Key("label").Str(e.planners[static_cast<std::size_t>(i)].label);
      j.Key("path").Polyline(first_run[i].path).Key("edges").Open('[');
      for (const auto& [a, b] : first_run[i].edges)
        j.Open('[').Number(a[0]).Number(a[1]).Number(b[0]).Number(b[1]).Close(']');
      j.Close(']').Close('}');
    }
    j.Close(']').Close('}').Save(opt.out + "/" + e.name + ".fig.json");
  }
  FosFindings(e);
  e.total_seconds = Since(t0);
  return e;
}

// ---- Table 4.10: the first-order planners on MADAR's arms, thesis tasks ------------------------

Experiment Table410Case(Madar& m, const Options& opt, planning::ThreadPool& pool, int which) {
  const Clock::time_point t0 = Clock::now();
  const std::string task_name = which == 3 ? "bottle" : "assembly";
  const std::string field_name = which == 1 ? "assembly" : "free_movement";
  const TaskWorld tw = BuildTaskWorld(m.model, m.robots, task_name);
  const robot::Group& arms = m.model->FindGroup("arms");
  const auto tree = m.Tree(field_name);
  const auto tree_box = m.Box(field_name);
  // The IK branches of the task sets follow the followed field's demonstrations (docs/experiments.md):
  // f_A's B_k lies on the elbow-up branch, so case 1 takes per draw the collision-free branch nearest
  // to its mean (the Table 4.2 rule); the Free-movement demonstrations hold the arms on the
  // elbow-down branch of home, so cases 2 and 3 take the branch nearest to home (colliding draws are
  // left to the query procedure). Measured and not kept for f_F: the collision-free branch nearest to
  // f_F's B_k mean (k = 9; no field planner solved a run in 10 s, RRTConnect 0 / 3 and 2 / 3), f_A's
  // branch and the collision-free branch nearest to home (FOS-BKPIECE 0 solved runs).
  const bool own_field = which == 1;
  const std::string branch_rule =
      own_field ? "collision-free IK branch nearest to the assembly model's B_k mean (the Table 4.2 rule: "
                  "f_A's elbow-up branch)"
                : "IK branch nearest to home (the elbow-down branch of the Free-movement demonstrations, "
                  "f_F's; colliding draws are left to the query procedure)";
  const auto h_reference = m.Tree("free_movement");
  planning::MotionPlanner planner(tw.world, pool);
  Experiment e;
  e.name = "table4_10_" + std::to_string(which);
  e.title = "Table 4.10 " + std::to_string(which) + ") — " + task_name + " following f_" +
            (which == 1 ? std::string("A") : std::string("F")) + " (the " + field_name + " synergy tree)";
  e.date = UtcNow();
  e.runs_per_planner = opt.Runs(3, 1);
  e.time_limit_s = opt.Limit(100.0, 2.0);
  const double anytime = opt.AnytimeLimit(100.0, 3.0);
  e.seed = 3000;
  e.setup =
      "Task `" + task_name +
      "` in its world (as Table 4.2: task objects removed, grasped ones attached), arms "
      "(12-D), planning in C following the vector field of the " +
      field_name + " synergy tree (" + std::to_string(tree->num_leaves()) +
      " cells, B_k of k = " + std::to_string(tree->box_dimension()) +
      "). Start and goal sets (N_c = 100 draws of the task): per draw the " + branch_rule +
      "; the plans start in the task's start set. "
      "FOS-BKPIECE, FOS-KPIECE and VF-RRT go through the planning job as Table 4.2 (N_c = 100 task draws, "
      "the first n_c = 10 valid queries (no box: with one, condition (b) rejects every query, see Table "
      "4.2), 10 racing instances, first success wins), ε = 0.3 rad. "
      "RRT* minimising U (VFUpstreamCriterionOptimizationObjective) is one OMPL instance on FOS-BKPIECE's "
      "winning query with the same checker, run to its limit (" +
      Num3(anytime) +
      " s here). U against the "
      "followed field; H against the Free-movement tree.";
  e.columns = {Prop::kIterations,      Prop::kUpstream,        Prop::kLength,
               Prop::kValidMotionRate, Prop::kCollisionChecks, Prop::kHumanLikeness};
  e.baseline = 0;
  // Thesis Table 4.10 (time in s; its solution length is labelled m but measured as joint motion).
  const double t410[3][4][6] = {{{0.489, 154, 3.234, 3.862, 0.9169},
                                 {0.665, 115, 3.197, 4.135, 0.9325},
                                 {3.688, 290, 3.174, 4.090, 0.7209},
                                 {100, 14036, 3.042, 3.818, 0.5529}},
                                {{0.367, 88, 5.047, 4.279, 0.9064},
                                 {0.886, 216, 4.954, 4.404, 0.9230},
                                 {2.970, 232, 4.746, 4.368, 0.7445},
                                 {100, 14423, 4.462, 4.509, 0.5477}},
                                {{0.406, 94, 4.912, 4.244, 0.8560},
                                 {0.829, 224, 4.735, 4.378, 0.9433},
                                 {2.158, 206, 4.707, 4.105, 0.7971},
                                 {100, 13737, 4.690, 4.795, 0.5455}}};
  for (int i = 0; i < 4; ++i) {
    const double* t = t410[which - 1][i];
    e.planners.push_back({kFosNames[i],
                          kFosLabels[i],
                          {},
                          {},
                          {{Prop::kSolved, 1.0},
                           {Prop::kTime, t[0]},
                           {Prop::kIterations, t[1]},
                           {Prop::kUpstream, t[2]},
                           {Prop::kLength, t[3]},
                           {Prop::kValidMotionRate, t[4]}},
                          ""});
  }
  e.planners[2].note =
      "ours is the modified VF-RRT (adaptive λ); the thesis's (c) is the original VF-RRT, tuned";
  // Not in the thesis's table: whether the problem is solvable without a field, same racing.
  e.planners.push_back({"geometric_RRTConnect", "RRTConnect (reference, no field)", {}, {}, {}, ""});
  collision::CollisionChecker contact_checker(tw.world);
  planning::GroupChecker sampling_checker(tw.world, "arms", m.home, 0.02);
  for (int run = 0; run < e.runs_per_planner; ++run) {
    const std::uint64_t seed = e.seed + static_cast<std::uint64_t>(run);
    const Clock::time_point ts = Clock::now();
    // N_c draws of the task's start and goal sets (the thesis: the task of Section 4.1, objects on the
    // table -> pre-assembly); per draw the IK branch of the followed field (above).
    const server::TaskSets sets = own_field
                                      ? SampleTable42Sets(m.model, tw, *tree_box, 100, seed, sampling_checker)
                                      : server::SampleTaskSets(m.model, arms, tw.task, m.home, 100, seed);
    const double sampling = Since(ts);
    Eigen::VectorXd start_state = m.home;
    if (contact_checker.InCollision(start_state, *tw.world->AllPairs(), collision::Margin::kNone)) {
      for (const Eigen::VectorXd& q : sets.start) {
        Eigen::VectorXd s = m.home;
        m.model->SetGroupValues(arms, q, s);
        if (!contact_checker.InCollision(s, *tw.world->AllPairs(), collision::Margin::kNone)) {
          start_state = s;
          break;
        }
      }
    }
    // The thesis starts from the task's start set (the objects grasped on the table, Fig 4.1); where
    // none of its configurations is valid at the planning margin the robot starts at home.
    planning::GroupChecker start_check(tw.world, "arms", start_state, 0.02);
    bool home_start = true;
    for (const Eigen::VectorXd& q : sets.start) {
      if (start_check.IsValid(q)) {
        home_start = false;
        break;
      }
    }
    if (home_start) start_state = m.home;
    if (run == 0 && home_start) {
      e.findings.push_back(
          "No configuration of the task's start set is valid at the planning margin: the plans "
          "start at home.");
    }
    if (run == 0) {
      e.findings.push_back("Task sets of the first run: " + std::to_string(sets.start.size()) +
                           " start and " + std::to_string(sets.goal.size()) + " goal configurations of " +
                           std::to_string(sets.draws) + " draws (" + branch_rule + "), sampled in " +
                           Num3(sampling * 1e3) + " ms.");
    }
    std::vector<Eigen::VectorXd> winner_path;
    for (int i = 0; i < 5; ++i) {
      PlannerRecord& p = e.planners[static_cast<std::size_t>(i)];
      if (i < 3 || i == 4) {
        planning::PlanningRequest q;
        q.group = "arms";
        q.start_state = start_state;
        if (!home_start) q.start_set = planning::ConfigurationSet::List(sets.start);
        q.goal = planning::ConfigurationSet::List(sets.goal);
        q.planner = i == 4 ? planning::kRrtConnect : kFosIds[i];
        q.synergy_tree = tree;
        q.allowed_time = e.time_limit_s;
        q.seed = seed;
        q.params.instances = 10;
        q.params.range = 0.3;
        if (run == 0) p.settings = RequestSettings(q, field_name);
        if (sets.goal.empty()) {
          RunRecord r;
          r[Prop::kTime] = sampling;
          r[Prop::kSolved] = 0;
          r[Prop::kStatus] = static_cast<double>(static_cast<int>(planning::PlanningStatus::kInvalidGoal));
          p.runs.push_back(r);
          continue;
        }
        const planning::PlanningResult res = planner.Plan(q);
        RunRecord r = Record(res, sampling, tree.get());
        if (res.status == planning::PlanningStatus::kSolved && res.path.size() >= 2) {
          r[Prop::kHumanLikeness] = synergy::HumanLikeness(*h_reference, res.path);
          if (i == 0) winner_path = res.path;
        } else if (run == 0 && p.note.empty()) {
          p.note = std::string("first run: ") + planning::ToString(res.status) + " — " + res.message;
        }
        p.runs.push_back(r);
        continue;
      }
      // RRT* minimising U on FOS-BKPIECE's query.
      if (run == 0) p.settings = {{"range", "0.3"}, {"objective", "VFUpstreamCriterion"}, {"instances", "1"}};
      if (winner_path.size() < 2) {
        RunRecord r;
        r[Prop::kSolved] = 0;
        r[Prop::kStatus] = static_cast<double>(static_cast<int>(planning::PlanningStatus::kNoValidQuery));
        r[Prop::kTime] = 0;
        p.runs.push_back(r);
        if (p.note.empty()) p.note = "runs where FOS-BKPIECE found no query are counted as failures";
        continue;
      }
      planning::GroupChecker checker(tw.world, "arms", start_state, 0.02);
      auto space = std::make_shared<planning::GroupStateSpace>(*m.model, arms);
      planning::SeedSamplers(*space, seed);
      auto si = std::make_shared<ob::SpaceInformation>(space);
      si->setStateValidityChecker(std::make_shared<planning::GroupValidityChecker>(si, *space, checker));
      si->setMotionValidator(std::make_shared<planning::GroupMotionValidator>(si, *space, checker, nullptr));
      si->setup();
      ob::ScopedState<> start(space), goal(space);
      space->FromGroupValues(winner_path.front(), start.get());
      space->FromGroupValues(winner_path.back(), goal.get());
      auto pdef = std::make_shared<ob::ProblemDefinition>(si);
      pdef->setStartAndGoalStates(start, goal);
      const ob::PlannerPtr star = UpstreamRrtStar(si, pdef, tree, 0.3);
      RunRecord r = SolveDirect(si, pdef, star, anytime, *tree, true);
      r[Prop::kCollisionChecks] = static_cast<double>(checker.collision_checks());
      if (r[Prop::kSolved] > 0.5) {
        std::vector<Eigen::VectorXd> path;
        for (const ob::State* s : static_cast<og::PathGeometric&>(*pdef->getSolutionPath()).getStates()) {
          Eigen::VectorXd v(12);
          space->ToGroupValues(s, v);
          path.push_back(v);
        }
        if (path.size() >= 2 && JointMotion(path) > 0)
          r[Prop::kHumanLikeness] = synergy::HumanLikeness(*h_reference, path);
      }
      p.runs.push_back(r);
    }
  }
  FosFindings(e);
  e.total_seconds = Since(t0);
  return e;
}

// ---- Table 5.1: the approach planner against RRT-Connect ---------------------------------------

constexpr const char* kMobileGroup = "mobile_upper_body";

Experiment Table51(const Options& opt, planning::ThreadPool& pool) {
  const Clock::time_point t0 = Clock::now();
  // The approach planner plans base x, y and the upper body in one group: `mobile_upper_body` of
  // MADAR's groups file (base + arms; whole_body adds the hands).
  const std::string dir = opt.robots + "/madar";
  const robot::RobotModelPtr model = robot::RobotModel::Load(dir + "/madar.urdf", dir + "/madar.groups.xml");
  const robot::Group& group = model->FindGroup(kMobileGroup);
  const synergy::SynergyModel approach = synergy::LoadModel(dir + "/models/approach.synm");
  if (!approach.sector_tree) throw FailedPrecondition("approach.synm has no sector tree");
  const auto sectors = std::make_shared<const synergy::SectorTree>(*approach.sector_tree);
  const tasks::Task task = tasks::LoadTask(dir + "/tasks/approach.json");
  const scene::ScenePtr table = scene::Scene::Load(task.scene_path);
  const Eigen::Isometry3d table_frame = table->FramePose("table");
  const int vx = model->FindVariable("base_x_joint"), vy = model->FindVariable("base_y_joint"),
            vyaw = model->FindVariable("base_yaw_joint");
  auto set_base = [&](Eigen::VectorXd& s, const Eigen::Isometry3d& base) {
    s[vx] = base.translation().x();
    s[vy] = base.translation().y();
    s[vyaw] = std::atan2(base.linear()(1, 0), base.linear()(0, 0));
  };
  Experiment e;
  e.name = "table5_1";
  e.title = "Table 5.1 — the approach planner (a) against RRT-Connect (b)";
  e.date = UtcNow();
  e.runs_per_planner = opt.Runs(3, 1);
  e.time_limit_s = opt.Limit(30.0, 2.0);
  e.seed = 5100;
  e.setup =
      "Task `approach`: per run one draw of the 216-point start grid (ρ, φ, θ_t, ψ, cylinder heights), the "
      "robot standing there with its arms at home; the goal: the base in front of the table (the goal set's "
      "ranges) with both flanges at the pre-grasp poses of the two cylinders (closed-form IK), the cylinders "
      "placed in the scene. Group `mobile_upper_body` (base x, y, yaw + arms, 15 coordinates, of the groups "
      "file). The approach planner follows the sector tree of approach.synm (" +
      std::to_string(sectors->num_leaves()) +
      " sectors), table frame (0.8, 0, 0); RRTConnect plans in "
      "the same group with the same checker. 2 racing instances, ε = 1 rad, base step 0.3 m. Length: "
      "Σ |Δq| over base metres and joint radians (the thesis weighs wheel angles).";
  e.columns = {Prop::kIterations, Prop::kTreeNodes, Prop::kCollisionChecks, Prop::kValidMotionRate,
               Prop::kLength};
  e.baseline = 1;
  e.planners.push_back({"geometric_Approach",
                        "(a) approach planner (sector tree)",
                        {},
                        {},
                        {{Prop::kSolved, 1.0},
                         {Prop::kTime, 2.923},
                         {Prop::kIterations, 290},
                         {Prop::kCollisionChecks, 2156},
                         {Prop::kValidMotionRate, 0.7409},
                         {Prop::kLength, 4.378}},
                        ""});
  e.planners.push_back({"geometric_RRTConnect",
                        "(b) RRTConnect",
                        {},
                        {},
                        {{Prop::kSolved, 1.0},
                         {Prop::kTime, 11.378},
                         {Prop::kIterations, 1940},
                         {Prop::kCollisionChecks, 6532},
                         {Prop::kValidMotionRate, 0.6332},
                         {Prop::kLength, 4.731}},
                        ""});
  tasks::TaskRng rng(e.seed);
  for (int run = 0; run < e.runs_per_planner; ++run) {
    const tasks::TaskPoses poses = tasks::SampleTaskPoses(task, rng);
    std::vector<scene::SceneChange> changes;
    for (const tasks::TaskObject& o : task.objects) {
      const auto it = poses.goal.objects.find(o.name);
      if (it == poses.goal.objects.end() || o.in_scene) continue;
      auto obj = std::make_shared<scene::Object>();
      obj->name = o.name;
      obj->pose = it->second;
      scene::ObjectShape shape;
      shape.geometry = scene::Geometry::Cylinder(o.shape.radius, o.shape.length);
      obj->shapes.push_back(shape);
      changes.push_back(scene::SceneChange::Add(obj));
    }
    const auto world = collision::CollisionWorld::Build(model, table->Apply(changes));
    Eigen::VectorXd start = model->HomeState();
    set_base(start, poses.start.base_world);
    Eigen::VectorXd goal_state = model->HomeState();
    set_base(goal_state, poses.goal.base_world);
    std::vector<server::FlangeTarget> targets;
    for (tasks::Hand hand : {tasks::Hand::kLeft, tasks::Hand::kRight}) {
      const tasks::HandTarget& t = poses.goal.hand(hand);
      if (t.present) targets.push_back({tasks::HandName(hand), t.pregrasp_flange_world});
    }
    std::string reason;
    const std::vector<Eigen::VectorXd> solved =
        server::SolveFlangeTargets(model, targets, goal_state, 1, &reason);
    planning::MotionPlanner planner(world, pool);
    for (int c = 0; c < 2; ++c) {
      PlannerRecord& p = e.planners[static_cast<std::size_t>(c)];
      planning::PlanningRequest q;
      q.group = kMobileGroup;
      q.start_state = start;
      q.planner = c == 0 ? planning::kApproach : planning::kRrtConnect;
      q.approach.sector_tree = sectors;
      q.approach.table_pose =
          Eigen::Vector3d(table_frame.translation().x(), table_frame.translation().y(),
                          std::atan2(table_frame.linear()(1, 0), table_frame.linear()(0, 0)));
      q.allowed_time = e.time_limit_s;
      q.seed = e.seed + static_cast<std::uint64_t>(run);
      q.params.instances = 2;
      if (run == 0) p.settings = RequestSettings(q, c == 0 ? "approach" : "none");
      if (solved.empty()) {
        RunRecord r;
        r[Prop::kTime] = 0;
        r[Prop::kSolved] = 0;
        r[Prop::kStatus] = static_cast<double>(static_cast<int>(planning::PlanningStatus::kInvalidGoal));
        p.runs.push_back(r);
        if (p.note.empty())
          p.note = "draws whose pre-grasp poses IK cannot reach count as failures (" + reason + ")";
        continue;
      }
      q.goal = planning::ConfigurationSet::Single(model->GetGroupValues(group, solved.front()));
      RunRecord r;
      try {
        const planning::PlanningResult res = planner.Plan(q);
        r = Record(res, 0.0, nullptr);
        r[Prop::kSamplingTime] = kMissing;
        if (res.status != planning::PlanningStatus::kSolved && p.note.empty()) {
          p.note = std::string("first failure: ") + planning::ToString(res.status) + " — " + res.message;
        }
      } catch (const std::exception& ex) {
        r[Prop::kTime] = 0;
        r[Prop::kSolved] = 0;
        r[Prop::kStatus] = static_cast<double>(static_cast<int>(planning::PlanningStatus::kInvalidStart));
        if (p.note.empty()) p.note = std::string("rejected: ") + ex.what();
      }
      p.runs.push_back(r);
    }
  }
  const Summary ta = Summarise(e.planners[0], Prop::kTime, false),
                tb = Summarise(e.planners[1], Prop::kTime, false);
  e.findings.push_back(
      "Direction (thesis: the approach planner is faster than RRT-Connect, 2.9 s vs 11.4 s): median " +
      Num3(ta.median * 1e3) + " ms vs " + Num3(tb.median * 1e3) + " ms — " +
      (ta.median < tb.median ? "held" : "NOT held") + ".");
  e.total_seconds = Since(t0);
  return e;
}

// ---- Table 5.3: the hand-arm multi-goal planner on the bookshelf (Section 5.2.4) ---------------

namespace bookshelf = planning::bookshelf;

constexpr double kBookshelfPlanningMargin = bookshelf::kPlanningMargin;

// Fractions of hand postures free at `margin` (the right arm at the start, 1000 draws each):
// uniform within the hand's limits, and from the pre-grasp B_k (clamped to the limits).
std::pair<double, double> FreeHandFractions(const robot::RobotModelPtr& model, const scene::ScenePtr& scene,
                                            double margin, const Eigen::VectorXd& start,
                                            const std::string& group_name, const std::vector<int>& hand_idx,
                                            const synergy::SynergyBox& box) {
  collision::CollisionParams p;
  p.planning_margin = margin;
  p.validation_margin = std::min(p.validation_margin, margin);
  const auto world = collision::CollisionWorld::Build(model, scene, p);
  planning::GroupChecker gc(world, group_name, start, 0.02);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::VectorXd q0 = model->GetGroupValues(model->FindGroup(group_name), start);
  int uniform = 0, boxed = 0;
  for (int k = 0; k < 1000; ++k) {
    Eigen::VectorXd a = q0, b = q0;
    const Eigen::VectorXd h = box.Sample(rng);
    for (std::size_t i = 0; i < hand_idx.size(); ++i) {
      const int j = hand_idx[i];
      a[j] = gc.lower()[j] + u(rng) * (gc.upper()[j] - gc.lower()[j]);
      b[j] = std::clamp(h[static_cast<Eigen::Index>(i)], gc.lower()[j], gc.upper()[j]);
    }
    uniform += gc.IsValid(a) ? 1 : 0;
    boxed += gc.IsValid(b) ? 1 : 0;
  }
  return {uniform / 1000.0, boxed / 1000.0};
}

// Fig 5.9: `count` states evenly spaced by joint motion along `path` (group values over `state`),
// as the world positions of the robot's link origins (`links`: indices into the model's links).
void WriteSnapshots(JsonOut& j, const robot::RobotModelPtr& model, const robot::Group& group,
                    const Eigen::VectorXd& state, const std::vector<Eigen::VectorXd>& path,
                    const std::vector<int>& links, int count) {
  robot::Kinematics kin(model);
  std::vector<double> at = {0.0};  // cumulative Σ|Δq| at each waypoint
  for (std::size_t k = 1; k < path.size(); ++k)
    at.push_back(at.back() + (path[k] - path[k - 1]).cwiseAbs().sum());
  j.Key("snapshots").Open('[');
  Eigen::VectorXd full = state;
  for (int i = 0; i < count; ++i) {
    const double s = count > 1 ? at.back() * i / (count - 1) : 0.0;
    std::size_t k = 0;
    while (k + 2 < path.size() && at[k + 1] < s) ++k;
    const double span = k + 1 < path.size() ? at[k + 1] - at[k] : 0.0;
    const double t = span > 0 ? std::clamp((s - at[k]) / span, 0.0, 1.0) : 0.0;
    const Eigen::VectorXd q =
        k + 1 < path.size() ? Eigen::VectorXd(path[k] + t * (path[k + 1] - path[k])) : path[k];
    model->SetGroupValues(group, q, full);
    const std::vector<Eigen::Isometry3d>& poses = kin.ComputeLinkPoses(full);
    j.Open('[');
    for (int l : links) j.Vector(poses[static_cast<std::size_t>(l)].translation());
    j.Close(']');
  }
  j.Close(']');
}

// Fig 5.9: the scene's shapes (boxes, cylinders) in the world frame.
void WriteSceneShapes(JsonOut& j, const scene::Scene& scene) {
  j.Key("scene").Open('[');
  for (const scene::ObjectPtr& o : scene.objects()) {
    for (const scene::ObjectShape& sh : o->shapes) {
      const scene::Geometry& g = *sh.geometry;
      if (g.type != scene::GeometryType::kBox && g.type != scene::GeometryType::kCylinder) continue;
      const Eigen::Isometry3d pose = o->pose * sh.pose;
      j.Open('{').Key("object").Str(o->name).Key("type").Str(scene::GeometryTypeName(g.type));
      j.Key("position").Vector(pose.translation());
      j.Key("rotation").Open('[');  // rows
      for (int r = 0; r < 3; ++r) j.Vector(pose.linear().row(r).transpose());
      j.Close(']');
      if (g.type == scene::GeometryType::kBox) {
        j.Key("size").Vector(g.size);
      } else {
        j.Key("radius").Number(g.radius).Key("length").Number(g.length);
      }
      j.Close('}');
    }
  }
  j.Close(']');
}

Experiment Table53(Madar& m, const Options& opt, planning::ThreadPool& pool) {
  const Clock::time_point t0 = Clock::now();
  const std::string group_name = "right_hand_arm";
  const tasks::Task task = tasks::LoadTask(m.robots + "/madar/tasks/bookshelf_grasp.json");
  // The planning margin of this experiment: 5 mm, not the default 1 cm (bookshelf::kPlanningMargin,
  // docs/experiments.md); every returned path is validated at the 2 mm validation margin below.
  collision::CollisionParams cparams;
  cparams.planning_margin = kBookshelfPlanningMargin;
  const scene::ScenePtr shelf_scene = scene::Scene::Load(task.scene_path);
  const auto world = collision::CollisionWorld::Build(m.model, shelf_scene, cparams);
  const robot::Group& group = m.model->FindGroup(group_name);
  const std::vector<int> hand_idx = bookshelf::IndicesIn(*m.model, group_name, "right_hand");
  const auto pregrasp = m.Box("grasp_pregrasp");
  std::vector<std::shared_ptr<const synergy::SynergyBox>> families;
  std::string ks;
  for (int f = 1; f <= tasks::kGraspFamilyCount; ++f) {
    families.push_back(m.Box("grasp_family" + std::to_string(f)));
    ks += (f > 1 ? ", " : "") + std::to_string(families.back()->dimension());
  }
  std::vector<const synergy::SynergyBasis*> hand_parts = {&m.Model("grasp_pregrasp").zero_order->basis};
  for (int f = 1; f <= tasks::kGraspFamilyCount; ++f)
    hand_parts.push_back(&m.Model("grasp_family" + std::to_string(f)).zero_order->basis);
  const bookshelf::ConstantFirstOrderField h_reference(bookshelf::PooledHandBasis(hand_parts));
  const bookshelf::GraspPostures postures = bookshelf::MapGraspPostures(m.model, task, m.home);
  planning::MotionPlanner planner(world, pool);

  Experiment e;
  e.name = "table5_3";
  e.title = "Table 5.3 — the hand-arm multi-goal planner on the bookshelf (Section 5.2.4, Fig 5.9)";
  e.date = UtcNow();
  e.runs_per_planner = opt.Runs(5, 1);
  e.time_limit_s = opt.Limit(100.0, 2.0);
  e.seed = 5300;
  e.setup =
      "Task `bookshelf_grasp`: MADAR at home in front of the bookshelf, the base drawn per run within the "
      "task's ranges (x 0.10-0.20 m, y ±0.05 m, yaw ±0.1 rad: \"lightly modifying at random the pose of the "
      "robot base\"), the right hand to grasp the cylinder on the third shelf with one of the task's 8 "
      "grasps "
      "(4 families). Group `right_hand_arm` (UR5 + Allegro, 22 coordinates). Goals (Alg 14 lines 3-6): per "
      "grasp the flange pose from the task's grasp frame, closed-form IK (the nearest of the up to 8 "
      "solutions whose hand is free), the hand on its closing motion from the open pre-grasp hand to the "
      "grasp type's posture (the generator's template through the models' hand mapping), kept up to the "
      "last 5 % step before anything comes within the planning margin (the cylinder included: the "
      "free-space motion ends at contact; the closing under contact is the hand controller's), and the "
      "hand backed off along the grasp's approach direction by the least of 0-40 mm (5 mm steps) that "
      "frees the open hand. Planning margin 5 mm, not the default 1 cm (see the findings); every returned "
      "path validated at the 2 mm validation margin. "
      "Boxes: pre-grasp B_k of grasp_pregrasp (k = " +
      std::to_string(pregrasp->dimension()) + "), family B_k of grasp_family1..4 (k = " + ks +
      "); (c) associates each family with another family's box (a random derangement per run). (a) is "
      "OMPL's RRTConnect through the query procedure (the goal list: each instance races one start-goal "
      "pair); (a') the hand-arm planner without boxes (multi-goal, the less greedy connection). Every "
      "configuration: the same world and checker, 10 instances on the 2-thread pool, first success wins, "
      "ε = 1 rad, motion resolution 0.02 rad. Length Σ|Δq| over the 22 coordinates (rad, unweighted); H "
      "(Eq 3.34) of the hand coordinates against the pooled postural synergies of the five grasp models as a "
      "zero-mean velocity basis (the thesis's reference, recordings of free finger movements, does not exist "
      "here).";
  e.columns = {Prop::kQueryTime, Prop::kSearchTime,      Prop::kIterations,
               Prop::kTreeNodes, Prop::kCollisionChecks, Prop::kValidMotionRate,
               Prop::kLength,    Prop::kHumanLikeness,   Prop::kValidQueries};
  e.baseline = 0;
  auto thesis = [](double success, double time, double iterations, double checks, double valid, double length,
                   double h) -> ThesisFigures {
    return {{Prop::kSolved, success},        {Prop::kTime, time},
            {Prop::kIterations, iterations}, {Prop::kCollisionChecks, checks},
            {Prop::kValidMotionRate, valid}, {Prop::kLength, length},
            {Prop::kHumanLikeness, h}};
  };
  e.planners.push_back({"geometric_RRTConnect",
                        "(a) RRTConnect, no synergies",
                        {},
                        {},
                        thesis(0.97, 51.80, 1834, 32231, 0.683, 14.18, 0.736),
                        ""});
  e.planners.push_back({"geometric_HandArm_proper",
                        "(b) hand-arm planner, proper grasp synergies",
                        {},
                        {},
                        thesis(1.0, 6.21, 274, 10649, 0.800, 7.79, 0.831),
                        ""});
  e.planners.push_back({"geometric_HandArm_mismatched",
                        "(c) hand-arm planner, mismatched grasp synergies",
                        {},
                        {},
                        thesis(1.0, 11.79, 484, 13667, 0.753, 8.35, 0.819),
                        ""});
  e.planners.push_back({"geometric_HandArm_no_boxes",
                        "(a') hand-arm planner without synergies (not in the thesis)",
                        {},
                        {},
                        {},
                        ""});
  collision::CollisionChecker validator(world);
  int validated = 0, invalid_paths = 0;
  tasks::TaskRng rng(e.seed);
  std::mt19937_64 perm_rng(e.seed);
  std::vector<double> closure;
  int goals_total = 0;
  // Fig 5.9: the first run in which (a) and (b) both returned a valid path.
  int fig_run = -1;
  Eigen::VectorXd fig_start;
  std::vector<Eigen::VectorXd> fig_paths[2];
  double fig_h[2] = {kMissing, kMissing};
  for (int run = 0; run < e.runs_per_planner; ++run) {
    const std::uint64_t seed = e.seed + static_cast<std::uint64_t>(run);
    const Clock::time_point ts = Clock::now();
    const tasks::TaskPoses poses = tasks::SampleTaskPoses(task, rng);
    const bookshelf::BookshelfRun b =
        bookshelf::BookshelfGoals(m.model, world, task, poses, postures, group_name);
    const double sampling = Since(ts);
    goals_total += static_cast<int>(b.goals.configurations.size());
    closure.insert(closure.end(), b.closure.begin(), b.closure.end());
    if (run == 0) {
      std::ostringstream f;
      f << "Goals of the first run: " << b.goals.configurations.size() << " of " << task.grasps.size()
        << " grasps valid (";
      for (std::size_t i = 0; i < b.names.size(); ++i)
        f << (i ? ", " : "") << b.names[i] << " closed " << Num3(100 * b.closure[i]) << " %, backed off "
          << Num3(1e3 * b.backoff[i]) << " mm";
      f << ")";
      for (const std::string& r : b.goals.rejected) f << "; rejected " << r << " at the grasp";
      f << ". Goal construction (IK, closing motion) took " << Num3(sampling * 1e3)
        << " ms, counted as sampling.";
      e.findings.push_back(f.str());
      std::ostringstream free;
      free << "Free hand postures (right arm at the start, 1000 draws; uniform within the limits / from the "
              "pre-grasp B_k): ";
      for (double margin : {0.01, kBookshelfPlanningMargin, 0.002}) {
        const auto [fu, fb] =
            FreeHandFractions(m.model, shelf_scene, margin, b.start, group_name, hand_idx, *pregrasp);
        free << (margin == 0.01 ? "" : "; ") << Num3(margin * 1e3) << " mm margin " << Num3(100 * fu)
             << " % / " << Num3(100 * fb) << " %";
      }
      free << ". At the default 1 cm the finger-finger pairs reject most postures and no planner solved the "
              "task within 10 s (docs/experiments.md); this experiment plans at " +
                  Num3(kBookshelfPlanningMargin * 1e3) + " mm.";
      e.findings.push_back(free.str());
    }
    std::vector<Eigen::VectorXd> run_paths[2];  // Fig 5.9: this run's valid paths of (a) and (b)
    double run_h[2] = {kMissing, kMissing};
    std::vector<int> derangement = {1, 2, 3, 4};
    do {
      std::shuffle(derangement.begin(), derangement.end(), perm_rng);
    } while (derangement[0] == 1 || derangement[1] == 2 || derangement[2] == 3 || derangement[3] == 4);
    for (std::size_t c = 0; c < e.planners.size(); ++c) {
      PlannerRecord& p = e.planners[c];
      planning::PlanningRequest q;
      q.group = group_name;
      q.start_state = b.start;
      q.goal = planning::ConfigurationSet::List(b.goals.configurations);
      q.planner = c == 0 ? planning::kRrtConnect : planning::kHandArm;
      q.allowed_time = e.time_limit_s;
      q.seed = seed;
      q.params.instances = 10;
      q.params.range = 1.0;
      q.params.query.num_sampled_queries = 100;
      q.hand_arm.hand_group = "right_hand";
      q.hand_arm.goal_families = b.goals.families;
      if (c == 1 || c == 2) {
        q.hand_arm.pregrasp_box = pregrasp;
        for (int f = 1; f <= tasks::kGraspFamilyCount; ++f) {
          const int use = c == 2 ? derangement[static_cast<std::size_t>(f - 1)] : f;
          q.hand_arm.family_boxes.push_back(families[static_cast<std::size_t>(use - 1)]);
        }
      }
      if (run == 0) {
        p.settings = RequestSettings(q, c == 1   ? "grasp_pregrasp + grasp_family1..4"
                                        : c == 2 ? "grasp_pregrasp + grasp_family1..4, deranged"
                                                 : "none");
      }
      if (b.goals.configurations.empty()) {
        RunRecord r;
        r[Prop::kTime] = sampling;
        r[Prop::kSolved] = 0;
        r[Prop::kStatus] = static_cast<double>(static_cast<int>(planning::PlanningStatus::kInvalidGoal));
        r[Prop::kSamplingTime] = sampling;
        p.runs.push_back(r);
        continue;
      }
      const planning::PlanningResult res = planner.Plan(q);
      RunRecord r = Record(res, sampling, nullptr);
      bool valid_path = res.status == planning::PlanningStatus::kSolved && res.path.size() >= 2;
      if (valid_path) {  // the path at the validation margin, all pairs, every 0.01 rad
        collision::MotionParams mp;
        mp.max_step_rad = 0.01;
        mp.check_start = true;
        Eigen::VectorXd from = b.start, to = b.start;
        for (std::size_t k = 0; k + 1 < res.path.size() && valid_path; ++k) {
          m.model->SetGroupValues(group, res.path[k], from);
          m.model->SetGroupValues(group, res.path[k + 1], to);
          valid_path =
              validator.CheckMotion(from, to, *world->AllPairs(), collision::Margin::kValidation, mp).valid;
        }
        ++validated;
        if (!valid_path) {
          ++invalid_paths;
          r[Prop::kSolved] = 0;
          r[Prop::kStatus] = static_cast<double>(static_cast<int>(planning::PlanningStatus::kNotSolved));
        }
      }
      if (valid_path) {
        std::vector<Eigen::VectorXd> hand_path;
        for (const Eigen::VectorXd& x : res.path) {
          Eigen::VectorXd hq(static_cast<Eigen::Index>(hand_idx.size()));
          for (std::size_t h = 0; h < hand_idx.size(); ++h) hq[static_cast<Eigen::Index>(h)] = x[hand_idx[h]];
          hand_path.push_back(hq);
        }
        if (JointMotion(hand_path) > 0)
          r[Prop::kHumanLikeness] = synergy::HumanLikeness(h_reference, hand_path);
        if (c < 2) {
          run_paths[c] = res.path;
          run_h[c] = r[Prop::kHumanLikeness];
        }
      } else if (p.note.empty()) {
        p.note = "first failure (run " + std::to_string(run) + "): " + planning::ToString(res.status) +
                 " — " + res.message;
      }
      p.runs.push_back(r);
    }
    if (fig_run < 0 && !run_paths[0].empty() && !run_paths[1].empty()) {
      fig_run = run;
      fig_start = b.start;
      for (int c = 0; c < 2; ++c) {
        fig_paths[c] = run_paths[c];
        fig_h[c] = run_h[c];
      }
    }
  }
  e.findings.push_back("Validation: " + std::to_string(validated) +
                       " returned paths checked at the 2 mm validation "
                       "margin (all pairs, every 0.01 rad), " +
                       std::to_string(invalid_paths) + " failed (counted as unsolved).");
  if (!closure.empty()) {
    e.findings.push_back("Over all runs: " + Num3(static_cast<double>(goals_total) / e.runs_per_planner) +
                         " valid grasp goals per run, the hands closed " +
                         Num3(100 * Quantile(closure, 0.5)) +
                         " % of the way (median) before the planning margin.");
  }
  const Summary ta = Summarise(e.planners[0], Prop::kTime, false),
                tb = Summarise(e.planners[1], Prop::kTime, false),
                tc = Summarise(e.planners[2], Prop::kTime, false);
  const Summary ca = Summarise(e.planners[0], Prop::kCollisionChecks, true),
                cb = Summarise(e.planners[1], Prop::kCollisionChecks, true);
  const Summary ha = Summarise(e.planners[0], Prop::kHumanLikeness, true),
                hb = Summarise(e.planners[1], Prop::kHumanLikeness, true);
  const double sa = SuccessRate(e.planners[0]), sb = SuccessRate(e.planners[1]),
               sc = SuccessRate(e.planners[2]);
  auto verdict = [](bool held) { return held ? std::string("held") : std::string("NOT held"); };
  e.findings.push_back("Direction (thesis: proper synergies faster than none, 6.2 s vs 51.8 s): success " +
                       Num3(100 * sb) + " % vs " + Num3(100 * sa) + " %, median " + Num3(tb.median * 1e3) +
                       " ms vs " + Num3(ta.median * 1e3) + " ms — " +
                       verdict(sb >= sa && tb.median < ta.median) + "; mean collision checks " +
                       Num3(cb.mean) + " vs " + Num3(ca.mean) + " — " + verdict(cb.mean < ca.mean) + ".");
  e.findings.push_back("Direction (thesis: mismatched synergies between proper and none, 11.8 s): median " +
                       Num3(tc.median * 1e3) + " ms, success " + Num3(100 * sc) + " % — " +
                       verdict(tc.median >= tb.median && tc.median < ta.median) + ".");
  e.findings.push_back("Direction (thesis: synergies give a higher H, 83.1 % vs 73.6 %): H " + Num3(hb.mean) +
                       " vs " + Num3(ha.mean) + " — " + verdict(hb.mean > ha.mean) + ".");
  {  // the figure of Table 5.3: ours beside the thesis's, per configuration
    JsonOut j;
    j.Open('{').Key("figure").Str("table5_3").Key("planners").Open('[');
    const Prop props[] = {Prop::kSolved,          Prop::kTime,   Prop::kCollisionChecks,
                          Prop::kValidMotionRate, Prop::kLength, Prop::kHumanLikeness};
    for (const PlannerRecord& p : e.planners) {
      j.Open('{').Key("label").Str(p.label).Key("ours").Open('{');
      for (Prop prop : props) {
        const double v = prop == Prop::kSolved ? SuccessRate(p)
                         : prop == Prop::kTime ? Summarise(p, prop, false).median
                                               : Summarise(p, prop, true).mean;
        j.Key(Info(prop).name).Number(v);
      }
      j.Close('}').Key("thesis").Open('{');
      for (Prop prop : props) {
        const auto it = p.thesis.find(prop);
        j.Key(Info(prop).name).Number(it == p.thesis.end() ? kMissing : it->second);
      }
      j.Close('}').Close('}');
    }
    j.Close(']');
    if (fig_run >= 0) {  // Fig 5.9: snapshots of that run's paths of (a) and (b), the shelf, the cylinder
      std::vector<int> links;  // the robot's links from the base on (not the world and the base slides)
      for (std::size_t l = 0; l < m.model->links().size(); ++l) {
        const std::string& n = m.model->links()[l].name;
        if (n != "world" && n != "base_x_link" && n != "base_y_link") links.push_back(static_cast<int>(l));
      }
      j.Key("fig5_9").Open('{').Key("run").Number(fig_run).Key("links").Open('[');
      for (int l : links) {
        const robot::Link& link = m.model->links()[static_cast<std::size_t>(l)];
        const int parent = link.parent_joint < 0
                               ? -1
                               : m.model->joints()[static_cast<std::size_t>(link.parent_joint)].parent_link;
        const auto at = std::find(links.begin(), links.end(), parent);
        j.Open('{').Key("name").Str(link.name);
        j.Key("parent").Number(at == links.end() ? -1.0 : static_cast<double>(at - links.begin())).Close('}');
      }
      j.Close(']').Key("planners").Open('[');
      for (int c = 0; c < 2; ++c) {
        j.Open('{').Key("label").Str(e.planners[static_cast<std::size_t>(c)].label);
        j.Key("human_likeness").Number(fig_h[c]).Key("length").Number(JointMotion(fig_paths[c]));
        WriteSnapshots(j, m.model, group, fig_start, fig_paths[c], links, 6);
        j.Close('}');
      }
      j.Close(']');
      WriteSceneShapes(j, *shelf_scene);
      j.Close('}');
    }
    j.Close('}').Save(opt.out + "/" + e.name + ".fig.json");
  }
  e.total_seconds = Since(t0);
  return e;
}

// ---- Table 4.4: virtual synergies of one plan (Section 4.2.3, procedure (a)-(d)) -------------

// The demonstrated synergy sets of Tables 4.3 and 4.4, in the thesis's column order.
const char* const kDemonstrated[] = {"assembly", "pouring", "box", "free_movement"};
constexpr int kNumDemonstrated = 4;

// Thesis Table 4.4: L(Ŝ_V, S_A) of each task's virtual basis and Assembly, Pouring, Box,
// Free-movement.
std::array<double, kNumDemonstrated> ThesisTable44(const std::string& task) {
  if (task == "assembly") return {0.2416, 0.1916, 0.1021, 0.4966};
  if (task == "pouring") return {0.2079, 0.3448, 0.0645, 0.4739};
  if (task == "box") return {0.0999, 0.1005, 0.2146, 0.5132};
  return {0.4020, 0.1082, 0.1254, 0.6559};  // bottle
}

// L as the report shows it: four decimals, or e^(log L) below 1e-4 (as docs/models.md).
std::string LikenessText(double log_l) {
  if (!std::isfinite(log_l)) return "–";
  char buf[32];
  if (log_l > std::log(1e-4)) {
    std::snprintf(buf, sizeof buf, "%.4f", std::exp(log_l));
  } else {
    std::snprintf(buf, sizeof buf, "e^%.0f", log_l);
  }
  return buf;
}

// The robot state of a task run: home, or (when the grasped objects touch the body at home) the
// first start configuration that is free at contact (as Table42Task).
Eigen::VectorXd TaskStartState(Madar& m, const TaskWorld& tw, const server::TaskSets& sets,
                               collision::CollisionChecker& contact_checker) {
  const robot::Group& arms = m.model->FindGroup("arms");
  Eigen::VectorXd start_state = m.home;
  if (!contact_checker.InCollision(start_state, *tw.world->AllPairs(), collision::Margin::kNone))
    return start_state;
  for (const Eigen::VectorXd& q : sets.start) {
    Eigen::VectorXd s = m.home;
    m.model->SetGroupValues(arms, q, s);
    if (!contact_checker.InCollision(s, *tw.world->AllPairs(), collision::Margin::kNone)) return s;
  }
  return start_state;
}

// What the runs of one task (and one IK-branch reference of its sampling) gave.
struct VirtualCase {
  std::string task, expected, sampling;  // sampling: the model whose B_k mean picks the IK branches
  int runs = 0, planned = 0, held = 0, free_first = 0;
  std::vector<std::array<double, kNumDemonstrated>> log_l;  // per solved (a): log L(Ŝ_V, S_A)
  std::vector<int> samples;                                 // per solved (a): samples of the PCA
  std::map<std::string, int> chosen;                        // (c) without Free-movement
};

struct Table44Result {
  Experiment e;
  std::vector<VirtualCase> cases;
  std::string markdown;  // the likeness tables, after the experiment's section
};

// Table 4.4 (end of Section 4.2.3): per task and run, (a) one plan with the Free-movement synergies
// (the Table 4.2 task world, N_c draws, query procedure and race), (b) a PCA of the plan's samples
// — the solution path sampled every 0.02 rad (DensifyPath), the configurations a constant-speed
// execution of the plan passes — giving the virtual basis Ŝ_V (server::SampleBasis), (c) L(Ŝ_V, S_A)
// for the demonstrated bases and the most alike one (server::RankModels, as Synergies.SelectForTask
// and Plan's model "auto"), Free-movement disregarded, (d) the task planned again with it.
Table44Result Table44(Madar& m, const Options& opt, planning::ThreadPool& pool) {
  const Clock::time_point t0 = Clock::now();
  const robot::Group& arms = m.model->FindGroup("arms");
  server::ModelRegistry registry(m.model, m.robots + "/madar/models", m.robots + "/madar/models");
  registry.Reload();
  const std::vector<std::string> candidates(kDemonstrated, kDemonstrated + kNumDemonstrated);
  std::vector<bool> continuous;
  for (int v : arms.variables) {
    continuous.push_back(m.model->variables()[static_cast<std::size_t>(v)].topology ==
                         robot::Topology::kContinuous);
  }
  const auto free_box = m.Box("free_movement");
  const auto reference = m.Tree("free_movement");
  Table44Result out;
  Experiment& e = out.e;
  e.name = "table4_4";
  e.title =
      "Table 4.4 — virtual synergies of one Free-movement plan and the most alike demonstrated synergies";
  e.date = UtcNow();
  e.runs_per_planner = opt.Runs(5, 1);
  e.time_limit_s = opt.Limit(100.0, 2.0);
  e.seed = 4200;  // the draws of Table 4.2's runs
  e.setup =
      "Procedure (a)-(d) of Section 4.2.3 per task and run. (a) ZOS-RRTConnect with the Free-movement "
      "synergies (k = " +
      std::to_string(free_box->dimension()) +
      ") exactly as Table 4.2: the task's world, N_c = 100 draws turned into arm configurations by "
      "closed-form "
      "IK (per draw the collision-free branch nearest to the mean of the B_k named in the configuration, "
      "timed "
      "as `sampling`), n_c = 10, 10 instances racing on the 2-thread pool, ε = 1 rad, motion resolution 0.02 "
      "rad. (b) The samples of the plan are its solution path (q_start, q'_start, the path in B_k, q'_goal, "
      "q_goal) sampled every 0.02 rad (the largest joint step), i.e. the configurations of a constant-speed "
      "execution of the plan recorded at a fixed rate, as the demonstrations are recorded; their PCA is the "
      "virtual basis Ŝ_V (`server::SampleBasis`). The tree states were not used: they are samples of the "
      "Free-movement B_k itself and would mostly return it. (c) L(Ŝ_V, S_A) (Eq 3.14-3.17) for the shipped "
      "Assembly, Pouring, Box and Free-movement models, ranked by `server::RankModels` (the code of "
      "Synergies.SelectForTask and Plan's model \"auto\"); the most alike one with Free-movement disregarded "
      "is S_A. (d) The same draws planned again with S_A's synergies. IK branches: \"own B_k\" rows pick "
      "them as Table 4.2 does (the task's own model; Bottle: Assembly), which an unseen task could not do "
      "and which pulls the samples toward the own basis; \"Free-movement B_k\" rows pick the branch nearest "
      "to the Free-movement B_k's mean, the only synergies an unseen task has. Rows (d) only run after a "
      "solved (a).";
  e.columns = {Prop::kSamplingTime, Prop::kQueryTime,       Prop::kSearchTime,   Prop::kValidQueries,
               Prop::kLength,       Prop::kCollisionChecks, Prop::kFractionInBox};
  e.baseline = -1;
  const std::vector<std::string> tasks =
      opt.mode == Mode::kSmoke ? std::vector<std::string>{"pouring"}
                               : std::vector<std::string>{"assembly", "pouring", "box", "bottle"};
  std::vector<std::string> samplings = {"own"};
  if (opt.mode != Mode::kSmoke) samplings.push_back("free_movement");
  for (const std::string& sampling : samplings) {
    for (const std::string& task : tasks) {
      const std::string own = task == "bottle" ? "assembly" : task;
      const std::string branch_model = sampling == "own" ? own : "free_movement";
      const std::string tag = task + (sampling == "own" ? "" : "_free_branches");
      const std::string where = sampling == "own" ? "own B_k branches" : "Free-movement B_k branches";
      VirtualCase vc;
      vc.task = task;
      vc.expected = own;
      vc.sampling = branch_model;
      const std::size_t first = e.planners.size();
      e.planners.resize(first + 2);
      PlannerRecord& pa = e.planners[first];
      PlannerRecord& pd = e.planners[first + 1];
      pa.name = "geometric_ZOS-RRTConnect_free_movement_" + tag;
      pa.label = task + ", " + where +
                 ": (a) Free-movement synergies (k = " + std::to_string(free_box->dimension()) + ")";
      pd.name = "geometric_ZOS-RRTConnect_most_alike_" + tag;
      pd.label = task + ", " + where + ": (d) the most alike demonstrated synergies";
      const TaskWorld tw = BuildTaskWorld(m.model, m.robots, task);
      planning::MotionPlanner planner(tw.world, pool);
      collision::CollisionChecker contact_checker(tw.world);
      planning::GroupChecker sampling_checker(tw.world, "arms", m.home, 0.02);
      const auto branch_box = m.Box(branch_model);
      for (int run = 0; run < e.runs_per_planner; ++run) {
        const std::uint64_t seed = e.seed + static_cast<std::uint64_t>(run);
        ++vc.runs;
        const Clock::time_point ts = Clock::now();
        const server::TaskSets sets =
            SampleTable42Sets(m.model, tw, *branch_box, 100, seed, sampling_checker);
        const double sampling_s = Since(ts);
        const Eigen::VectorXd start_state = TaskStartState(m, tw, sets, contact_checker);
        auto plan = [&](const std::shared_ptr<const synergy::SynergyBox>& box, PlannerRecord& p,
                        const std::string& model) {
          planning::PlanningRequest q;
          q.group = "arms";
          q.start_state = start_state;
          q.start_set = planning::ConfigurationSet::List(sets.start);
          q.goal = planning::ConfigurationSet::List(sets.goal);
          q.planner = planning::kZosRrtConnect;
          q.box = box;
          q.allowed_time = e.time_limit_s;
          q.seed = seed;
          q.params.instances = 10;
          q.params.query.num_sampled_queries = 100;
          if (p.settings.empty()) p.settings = RequestSettings(q, model);
          if (sets.start.empty() || sets.goal.empty()) {
            planning::PlanningResult res;
            res.status = sets.start.empty() ? planning::PlanningStatus::kInvalidStart
                                            : planning::PlanningStatus::kInvalidGoal;
            res.message = "no reachable, collision-free task configuration";
            return res;
          }
          return planner.Plan(q);
        };
        const planning::PlanningResult first_plan = plan(free_box, pa, "free_movement");
        pa.runs.push_back(Record(first_plan, sampling_s, reference.get()));
        if (first_plan.status != planning::PlanningStatus::kSolved) {
          if (pa.note.empty()) {
            pa.note = std::string("first unsolved run: ") + planning::ToString(first_plan.status) + " — " +
                      first_plan.message;
          }
          continue;
        }
        ++vc.planned;
        const std::vector<Eigen::VectorXd> samples = DensifyPath(first_plan.path, 0.02, continuous);
        const synergy::SynergyBasis virtual_basis = server::SampleBasis(*m.model, arms, samples, "samples");
        const std::vector<server::RankedModel> ranked = server::RankModels(
            registry, *m.model, arms, virtual_basis, samples, "", candidates, "candidates");
        std::array<double, kNumDemonstrated> log_l;
        log_l.fill(kMissing);
        for (const server::RankedModel& r : ranked) {
          for (int i = 0; i < kNumDemonstrated; ++i) {
            if (r.entry->name == kDemonstrated[i]) log_l[static_cast<std::size_t>(i)] = r.log_likeness;
          }
        }
        vc.log_l.push_back(log_l);
        vc.samples.push_back(static_cast<int>(samples.size()));
        std::string chosen;
        for (const server::RankedModel& r : ranked) {
          if (r.entry->name != "free_movement") {
            chosen = r.entry->name;
            break;
          }
        }
        ++vc.chosen[chosen];
        vc.held += chosen == own ? 1 : 0;
        vc.free_first += ranked.front().entry->name == "free_movement" ? 1 : 0;
        const planning::PlanningResult second = plan(m.Box(chosen), pd, "most alike: " + chosen);
        pd.runs.push_back(Record(second, sampling_s, reference.get()));
        if (second.status != planning::PlanningStatus::kSolved && pd.note.empty()) {
          pd.note = "first unsolved run (" + chosen + "): " + planning::ToString(second.status) + " — " +
                    second.message;
        }
      }
      std::ostringstream chosen_text;
      for (const auto& [name, n] : vc.chosen)
        chosen_text << (chosen_text.tellp() > 0 ? ", " : "") << name << " ×" << n;
      if (!vc.chosen.empty())
        pd.note = "S_A chosen: " + chosen_text.str() + (pd.note.empty() ? "" : "; " + pd.note);
      out.cases.push_back(std::move(vc));
    }
  }
  e.total_seconds = Since(t0);

  // The likeness tables (Table 4.4 beside ours) and the direction of the thesis.
  std::ostringstream md;
  md << "### Table 4.4: L(Ŝ_V, S_A), the virtual basis of one Free-movement plan against the demonstrated "
        "bases\n\n";
  md << "Ours: the median over the runs whose plan (a) was solved (L below 1e-4 as e^(log L)); thesis: "
        "Table 4.4. \"most alike\": the demonstrated basis of largest L with Free-movement disregarded, per "
        "run; the thesis's direction is that it is the task's own (Bottle: Assembly).\n\n";
  md << "| virtual basis | IK branches | plans (a) / runs | PCA samples (median) | Assembly | Pouring | Box "
        "| "
        "Free-movement | most alike (Free disregarded) | direction held |\n";
  md << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  int planned_all = 0, held_all = 0;
  for (const VirtualCase& vc : out.cases) {
    md << "| virtual " << vc.task << " | "
       << (vc.sampling == "free_movement" ? "Free-movement B_k" : "own B_k") << " | " << vc.planned << " / "
       << vc.runs << " | ";
    if (vc.samples.empty()) {
      md << "– | – | – | – | – | no plan (a) solved | – |\n";
    } else {
      std::vector<double> ns(vc.samples.begin(), vc.samples.end());
      md << Num3(Quantile(ns, 0.5)) << " |";
      for (int i = 0; i < kNumDemonstrated; ++i) {
        std::vector<double> col;
        for (const auto& row : vc.log_l) col.push_back(row[static_cast<std::size_t>(i)]);
        md << " " << LikenessText(Quantile(col, 0.5)) << " |";
      }
      std::ostringstream chosen;
      for (const auto& [name, n] : vc.chosen) chosen << (chosen.tellp() > 0 ? ", " : "") << name << " ×" << n;
      md << " " << chosen.str() << " | " << vc.held << " of " << vc.planned << " (" << vc.expected << ") |\n";
    }
    if (vc.sampling != "free_movement") {
      const std::array<double, kNumDemonstrated> t = ThesisTable44(vc.task);
      md << "| | thesis | 1 plan | – | " << Num3(t[0]) << " | " << Num3(t[1]) << " | " << Num3(t[2]) << " | "
         << Num3(t[3]) << " | " << (vc.task == "bottle" ? "assembly" : vc.task) << " | held |\n";
    }
    planned_all += vc.planned;
    held_all += vc.held;
  }
  md << "\n";
  std::ostringstream f;
  f << "Direction (thesis: each virtual basis is most alike its own task's basis, Free-movement disregarded; "
       "Bottle: Assembly): held in "
    << held_all << " of " << planned_all << " runs with a plan (a).";
  for (const VirtualCase& vc : out.cases) {
    if (vc.planned == 0) {
      f << " " << vc.task << " (" << (vc.sampling == "free_movement" ? "Free-movement" : "own")
        << " B_k branches): no plan (a) in " << vc.runs << " runs, so no virtual basis.";
    }
  }
  e.findings.push_back(f.str());
  int free_first = 0;
  for (const VirtualCase& vc : out.cases) free_first += vc.free_first;
  e.findings.push_back(
      "Free-movement itself (the basis the plans were made with) is the most alike of all four in " +
      std::to_string(free_first) + " of " + std::to_string(planned_all) +
      " runs (thesis: in every row of Table 4.4).");
  out.markdown = md.str();
  return out;
}

// ---- Fig 4.5: normalised time against likeness and k (Eq 4.3) --------------------------------

// The thesis's k of Assembly, Pouring, Box, Free-movement (Table 4.2) and its Table 4.3.
constexpr double kThesisK[kNumDemonstrated] = {2, 2, 3, 7};
constexpr double kThesisTable43[kNumDemonstrated][kNumDemonstrated] = {{1, 0.1081, 0.0114, 0.6104},
                                                                       {0.1081, 1, 0.0035, 0.5699},
                                                                       {0.0114, 0.0035, 1, 0.6829},
                                                                       {0.6104, 0.5699, 0.6829, 1}};

struct Fig45Point {
  std::string task, synergies;
  double likeness = kMissing, k = kMissing, time = kMissing, success = kMissing, t_hat = kMissing;
};

void PlaneJson(JsonOut& j, const std::vector<Fig45Point>& pts, const PlaneFit& fit) {
  j.Key("points").Open('[');
  for (const Fig45Point& p : pts) {
    j.Open('{');
    j.Key("task").Str(p.task).Key("synergies").Str(p.synergies).Key("likeness").Number(p.likeness);
    j.Key("k").Number(p.k).Key("time").Number(p.time).Key("success").Number(p.success).Key("t_hat").Number(
        p.t_hat);
    j.Close('}');
  }
  j.Close(']');
  j.Key("plane").Open('{').Key("determined").Number(fit.determined ? 1 : 0).Key("points").Number(fit.points);
  j.Key("k0")
      .Number(fit.k0)
      .Key("k_likeness")
      .Number(fit.k_likeness)
      .Key("k_dimension")
      .Number(fit.k_dimension);
  j.Key("rms_residual").Number(fit.rms_residual).Close('}');
}

PlaneFit FitPoints(const std::vector<Fig45Point>& pts) {
  std::vector<double> l, k, t;
  for (const Fig45Point& p : pts) {
    l.push_back(p.likeness);
    k.push_back(p.k);
    t.push_back(p.t_hat);
  }
  return FitTimePlane(l, k, t);
}

std::string PlaneText(const PlaneFit& f) {
  if (!f.determined) {
    return "not determined (" + std::to_string(f.points) +
           " points with a time; the plane needs 3 whose (1, L, k) are independent)";
  }
  std::ostringstream s;
  s << "κ0 = " << Num3(f.k0) << ", κ_L = " << Num3(f.k_likeness) << ", κ_k = " << Num3(f.k_dimension) << " ("
    << f.points << " points, rms residual " << Num3(f.rms_residual)
    << (f.points == 3 ? ": exact, 3 points" : "") << "); κ_L < 0 " << (f.k_likeness < 0 ? "held" : "NOT held")
    << ", κ_k > 0 " << (f.k_dimension > 0 ? "held" : "NOT held");
  return s.str();
}

// Fig 4.5 from the Table 4.2 experiments of this invocation (`done`: emitted experiments by name):
// the mean time over the solved runs of each task (Assembly, Pouring, Box) with each synergy set
// and without synergies, t̂ of Eq 4.3, L from the Table 4.3 likeness of the shipped models, k of
// each model, the plane fit; the same from the thesis's Tables 4.2 and 4.3. Writes
// <out>/fig4_5.fig.json and returns the report section.
std::string Fig45(Madar& m, const std::map<std::string, Experiment>& done, const std::string& out_dir) {
  std::ostringstream md;
  md << "## Fig 4.5 — normalised planning time t̂ against the likeness L and k (Eq 4.3, Tables 4.2 and "
        "4.3)\n\n";
  // Table 4.3 of the shipped models.
  double log_l[kNumDemonstrated][kNumDemonstrated];
  int k[kNumDemonstrated];
  for (int a = 0; a < kNumDemonstrated; ++a) {
    k[a] = m.Box(kDemonstrated[a])->dimension();
    for (int b = 0; b < kNumDemonstrated; ++b) {
      log_l[a][b] = a == b ? 0.0
                           : synergy::LogTaskLikeness(m.Model(kDemonstrated[a]).zero_order->basis,
                                                      m.Model(kDemonstrated[b]).zero_order->basis);
    }
  }
  md << "Ours: the Table 4.2 experiments of this invocation (`table4_2_<task>`), the mean planning time over "
        "the solved runs of each cell; t̂ = (t − t_min) / (t_max − t_min) over the task's cells with a time "
        "(no synergies included, as the thesis's t_max); cells without a solved run (0 %) have no time and "
        "are left out of t_min, t_max and the fit; a cell's success rate is shown beside it. L from the "
        "likeness of the shipped models' zero-order bases (Table 4.3, below), k = the model's box dimension. "
        "Thesis: its Table 4.2 times, Table 4.3 and k = 2, 2, 3, 7. The plane t̂ = κ0 + κ_L L + κ_k k is "
        "fitted by least squares to the points of the synergy sets (the no-synergy cells only "
        "normalise).\n\n";
  md << "Table 4.3 of the shipped models (L, as docs/models.md): ";
  for (int a = 0; a < kNumDemonstrated; ++a) {
    for (int b = a + 1; b < kNumDemonstrated; ++b) {
      md << kDemonstrated[a] << "–" << kDemonstrated[b] << " " << LikenessText(log_l[a][b])
         << (a == kNumDemonstrated - 2 ? "" : ", ");
    }
  }
  md << "; k = ";
  for (int a = 0; a < kNumDemonstrated; ++a) md << (a ? ", " : "") << kDemonstrated[a] << " " << k[a];
  md << ".\n\n";
  std::vector<Fig45Point> ours, thesis;
  std::map<std::string, double> thesis_none;  // t̂ of the thesis's no-synergy cells (Assembly, Pouring, Box)
  std::vector<std::string> missing, extremes;
  for (int a = 0; a < 3; ++a) {
    const std::string task = kDemonstrated[a];
    // Thesis: Table 4.2's columns none, Assembly, Pouring, Box, Free-movement.
    const std::vector<TaskConfig> configs = Table42Configs(task);
    std::vector<double> tt = {configs[0].thesis.at(Prop::kTime)};
    for (int s = 0; s < kNumDemonstrated; ++s) {
      for (const TaskConfig& c : configs) {
        if (c.model == kDemonstrated[s]) tt.push_back(c.thesis.at(Prop::kTime));
      }
    }
    const std::vector<double> th = NormalisedTimes(tt);
    for (int s = 0; s < kNumDemonstrated; ++s) {
      Fig45Point p;
      p.task = task;
      p.synergies = kDemonstrated[s];
      p.likeness = kThesisTable43[a][s];
      p.k = kThesisK[s];
      p.time = tt[static_cast<std::size_t>(1 + s)];
      p.success = 1.0;
      p.t_hat = th[static_cast<std::size_t>(1 + s)];
      thesis.push_back(p);
    }
    thesis_none[task] = th[0];
    const auto it = done.find("table4_2_" + task);
    if (it == done.end()) {
      missing.push_back(task);
      continue;
    }
    auto find = [&](const std::string& name) -> const PlannerRecord* {
      for (const PlannerRecord& p : it->second.planners) {
        if (p.name == name) return &p;
      }
      return nullptr;
    };
    std::vector<const PlannerRecord*> recs = {find("geometric_RRTConnect")};
    for (int s = 0; s < kNumDemonstrated; ++s)
      recs.push_back(find(std::string("geometric_ZOS-RRTConnect_") + kDemonstrated[s]));
    std::vector<double> times, success;
    for (const PlannerRecord* r : recs) {
      times.push_back(r == nullptr ? kMissing : Summarise(*r, Prop::kTime, true).mean);
      success.push_back(r == nullptr ? kMissing : SuccessRate(*r));
    }
    const std::vector<double> t_hat = NormalisedTimes(times);
    int lo = -1, hi = -1;
    for (int i = 0; i < static_cast<int>(times.size()); ++i) {
      if (!std::isfinite(times[static_cast<std::size_t>(i)])) continue;
      if (lo < 0 || times[static_cast<std::size_t>(i)] < times[static_cast<std::size_t>(lo)]) lo = i;
      if (hi < 0 || times[static_cast<std::size_t>(i)] > times[static_cast<std::size_t>(hi)]) hi = i;
    }
    auto cell = [&](int i) { return i == 0 ? std::string("none") : std::string(kDemonstrated[i - 1]); };
    if (lo >= 0 && hi != lo) {
      extremes.push_back(task + ": t_min " + cell(lo) + ", t_max " + cell(hi));
    } else {
      extremes.push_back(task + ": fewer than two cells with a time, t̂ undefined");
    }
    for (int s = 0; s < kNumDemonstrated; ++s) {
      Fig45Point p;
      p.task = task;
      p.synergies = kDemonstrated[s];
      p.likeness = std::exp(log_l[a][s]);
      p.k = k[s];
      p.time = times[static_cast<std::size_t>(1 + s)];
      p.success = success[static_cast<std::size_t>(1 + s)];
      p.t_hat = t_hat[static_cast<std::size_t>(1 + s)];
      ours.push_back(p);
    }
    Fig45Point none;
    none.task = task;
    none.synergies = "none";
    none.time = times[0];
    none.success = success[0];
    none.t_hat = t_hat[0];
    ours.push_back(none);  // not a point of the fit (no L)
  }
  if (!missing.empty()) {
    md << "No Table 4.2 records in this invocation for:";
    for (const std::string& t : missing) md << " " << t;
    md << " (run `--only table4_2,table4_4`).\n\n";
  }
  md << "| task | synergies | k | L | success | mean time (solved runs) | t̂ ours | k thesis | L thesis | t̂ "
        "thesis |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const Fig45Point& p : ours) {
    const Fig45Point* t = nullptr;
    for (const Fig45Point& q : thesis) {
      if (q.task == p.task && q.synergies == p.synergies) t = &q;
    }
    md << "| " << p.task << " | " << p.synergies << " | " << Num3(p.k) << " | "
       << (std::isnan(p.likeness) ? std::string("–") : LikenessText(std::log(p.likeness))) << " | "
       << Num3(100 * p.success) << " % | "
       << (std::isfinite(p.time) ? Num3(p.time * 1e3) + " ms" : std::string("– (no solved run: left out)"))
       << " | " << Num3(p.t_hat) << " | " << (t ? Num3(t->k) : "12 (C)") << " | "
       << (t ? Num3(t->likeness) : "–") << " | " << (t ? Num3(t->t_hat) : Num3(thesis_none[p.task]))
       << " |\n";
  }
  std::vector<Fig45Point> fit_points;
  for (const Fig45Point& p : ours) {
    if (p.synergies != "none") fit_points.push_back(p);
  }
  const PlaneFit fit_ours = FitPoints(fit_points);
  const PlaneFit fit_thesis = FitPoints(thesis);
  md << "\n- Plane, ours: " << PlaneText(fit_ours) << ".\n";
  md << "- Plane, the thesis's data (the same fit on Tables 4.2 and 4.3): " << PlaneText(fit_thesis)
     << ". The thesis reports κ_L < 0 and κ_k > 0 without the values.\n";
  md << "- Extremes of Eq 4.3 (thesis: t_min with the own synergies, t_max without synergies):";
  for (std::size_t i = 0; i < extremes.size(); ++i) md << (i ? "; " : " ") << extremes[i];
  md << ".\n\nFigure data `fig4_5.fig.json`, drawn as `fig4_5_likeness_time.png` by "
        "tools/plot_thesis_figures.py.\n\n";
  Metric("fig4_5_points", fit_ours.points);
  if (fit_ours.determined) {
    Metric("fig4_5_k_likeness", fit_ours.k_likeness);
    Metric("fig4_5_k_dimension", fit_ours.k_dimension);
  }
  JsonOut j;
  j.Open('{');
  j.Key("ours").Open('{');
  PlaneJson(j, fit_points, fit_ours);
  j.Close('}');
  j.Key("thesis").Open('{');
  PlaneJson(j, thesis, fit_thesis);
  j.Close('}');
  j.Close('}');
  j.Save(out_dir + "/fig4_5.fig.json");
  return md.str();
}

// ---- driver -----------------------------------------------------------------------------------

struct Suite {
  Options opt;
  std::ofstream report;
  std::vector<TargetFigures> targets;
  std::vector<std::string> written;
  std::vector<std::string> skipped;
  std::map<std::string, Experiment> emitted;  // by name: Fig 4.5 reads the Table 4.2 runs
  int errors = 0;

  void Emit(const Experiment& e) {
    const std::string path = opt.out + "/" + e.name + ".log";
    std::ofstream log(path);
    WriteOmplLog(e, log);
    log.close();
    WriteMarkdown(e, report);
    report.flush();
    written.push_back(path);
    emitted[e.name] = e;
    Metric(e.name + "_seconds", e.total_seconds, "s");
    for (const PlannerRecord& p : e.planners) {
      const Summary t = Summarise(p, Prop::kTime, false);
      std::printf("  %-60s success %5.1f %%  median %.4g ms\n", p.label.c_str(), 100 * SuccessRate(p),
                  t.median * 1e3);
    }
    std::fflush(stdout);
  }
  bool Wanted(const std::string& name) const { return opt.only.empty() || opt.only.count(name) > 0; }
  void Run(const std::string& name, const std::function<void()>& fn) {
    if (!Wanted(name)) return;
    std::printf("== %s\n", name.c_str());
    std::fflush(stdout);
    try {
      fn();
    } catch (const std::exception& ex) {
      ++errors;
      skipped.push_back(name + ": " + ex.what());
      std::fprintf(stderr, "%s failed: %s\n", name.c_str(), ex.what());
    }
  }
};

void WriteTargets(Suite& s) {
  if (s.targets.empty()) return;
  std::ostream& out = s.report;
  out << "## Target: Table 4.2 tasks with their own synergies, median planning time <= 5 ms, 100 % success "
         "within 1 s\n\n";
  out << "Planning time as the caller waits (task-set sampling with IK + query procedure + race), 10 racing "
         "instances on the 2-thread pool, over the solved runs (a run without a valid query is no planning "
         "time). "
         "The thesis needed 4-14 s.\n\n";
  out << "| task | runs | success | within 1 s | median | p90 | median without sampling | median sampling | "
         "median / 5 ms |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const TargetFigures& t : s.targets) {
    out << "| " << t.task << " | " << t.runs << " | " << Num3(100 * t.success) << " % | "
        << Num3(100 * t.within_1s) << " % | " << Num3(t.median_s * 1e3) << " ms | " << Num3(t.p90_s * 1e3)
        << " ms | " << Num3(t.median_core_s * 1e3) << " ms | " << Num3(t.median_sampling_s * 1e3) << " ms | "
        << (std::isnan(t.median_s) ? std::string("not measurable: no run solved")
                                   : Num3(t.median_s / 5e-3) + "×")
        << " |\n";
    Metric("target_" + t.task + "_median_ms", t.median_s * 1e3, "ms");
    Metric("target_" + t.task + "_ratio_to_5ms", t.median_s / 5e-3);
    Metric("target_" + t.task + "_success_within_1s", t.within_1s);
  }
  out << "\n";
}

// The PNGs of the figures (tools/plot_thesis_figures.py, Debian's python3-matplotlib) from the
// <name>.fig.json files beside the logs. Never fails the run: a missing Python or matplotlib is
// reported and the data stays for a later `python3 tools/plot_thesis_figures.py OUT`.
void DrawFigures(const std::string& out) {
  const std::string python = "/usr/bin/python3";
  const std::string script = std::string(SYNERGOS_BENCH_TOOLS_DIR) + "/plot_thesis_figures.py";
  if (!std::filesystem::exists(python) || !std::filesystem::exists(script)) {
    std::printf("figures not drawn: %s or %s is missing (the data is in %s/*.fig.json)\n", python.c_str(),
                script.c_str(), out.c_str());
    return;
  }
  const std::string command = python + " '" + script + "' '" + out + "'";
  const int status = std::system(command.c_str());
  if (status != 0) {
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::printf("figures not drawn (%s exited with %d); the data is in %s/*.fig.json\n", script.c_str(), code,
                out.c_str());
  }
  std::fflush(stdout);
}

int RunThesis(const std::vector<std::string>& args, const std::set<std::string>& preset) {
  Suite s;
  Options& opt = s.opt;
  if (const char* env = std::getenv("SYNERGOS_ROBOTS_DIR")) opt.robots = env;
  bool figures_set = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw std::runtime_error(a + " needs a value");
      return args[++i];
    };
    if (a == "--robots") {
      opt.robots = value();
    } else if (a == "--out") {
      opt.out = value();
    } else if (a == "--runs") {
      opt.runs = std::max(1, std::atoi(value().c_str()));
    } else if (a == "--full") {
      opt.mode = Mode::kFull;
    } else if (a == "--smoke") {
      opt.mode = Mode::kSmoke;
      if (!figures_set) opt.figures = false;
    } else if (a == "--figures") {
      opt.figures = true;
      figures_set = true;
    } else if (a == "--no-figures") {
      opt.figures = false;
      figures_set = true;
    } else if (a == "--only") {
      std::stringstream list(value());
      std::string item;
      while (std::getline(list, item, ',')) {
        if (!item.empty()) opt.only.insert(item);
      }
    } else {
      std::fprintf(
          stderr,
          "usage: synergos-bench thesis [--robots DIR] [--out DIR] [--runs N] [--full] [--smoke] "
          "[--figures | "
          "--no-figures] "
          "[--only "
          "table4_2,table4_2_recorded,table4_4,table4_5,table4_6,table4_8,table4_9,table4_10,table5_1,table5_3]\n");
      return 2;
    }
  }
  if (!preset.empty()) opt.only = preset;
  std::filesystem::create_directories(opt.out);
  planning::InstallOmplLogHandler();
  s.report.open(opt.out + "/report.md");
  const Clock::time_point t0 = Clock::now();
  s.report << "# Thesis experiments\n\n";
  s.report << "Generated by `synergos-bench thesis` (" << opt.ModeName() << " mode) on " << HostName() << " ("
           << CpuInfo() << "), started " << UtcNow() << ".\n\n";
  planning::ThreadPool pool;
  Metric("pool_threads", static_cast<double>(pool.size()));
  std::unique_ptr<Madar> madar;
  auto need_madar = [&]() -> Madar& {
    if (!madar) madar = std::make_unique<Madar>(LoadMadar(opt.robots));
    return *madar;
  };
  s.Run("table4_2", [&] {
    const std::vector<std::string> task_list =
        opt.mode == Mode::kSmoke ? std::vector<std::string>{"assembly"}
                                 : std::vector<std::string>{"assembly", "pouring", "box", "bottle"};
    for (const std::string& t : task_list) {
      TargetFigures target;
      s.Emit(Table42Task(need_madar(), opt, pool, t, t == "bottle" ? nullptr : &target));
      if (t != "bottle") s.targets.push_back(target);
    }
    WriteTargets(s);
  });
  s.Run("table4_4", [&] {
    const Table44Result t = Table44(need_madar(), opt, pool);
    s.Emit(t.e);
    s.report << t.markdown << Fig45(need_madar(), s.emitted, opt.out);
    s.report.flush();
  });
  s.Run("table4_2_recorded", [&] { s.Emit(Table42Recorded(need_madar(), opt, pool)); });
  s.Run("table4_5", [&] { s.Emit(Table45(opt)); });
  s.Run("table4_6", [&] { s.Emit(Table46(need_madar(), opt, pool)); });
  s.Run("table4_8", [&] {
    for (const Experiment& e : Table48(opt)) s.Emit(e);
  });
  s.Run("table4_9", [&] { s.Emit(Table49(opt)); });
  s.Run("table4_10", [&] {
    for (int which = 1; which <= 3; ++which) s.Emit(Table410Case(need_madar(), opt, pool, which));
  });
  s.Run("table5_1", [&] { s.Emit(Table51(opt, pool)); });
  s.Run("table5_3", [&] { s.Emit(Table53(need_madar(), opt, pool)); });
  if (!s.skipped.empty()) s.report << "## Not run\n\n";
  for (const std::string& sk : s.skipped) s.report << "- failed: " << sk << "\n";
  s.report << "\nTotal: " << Num3(Since(t0)) << " s.\n";
  s.report.close();
  Metric("thesis_total_seconds", Since(t0), "s");
  if (opt.figures) DrawFigures(opt.out);
  std::printf("report: %s/report.md\n", opt.out.c_str());
  for (const std::string& w : s.written) std::printf("log: %s\n", w.c_str());
  return s.errors == 0 ? 0 : 1;
}

int RunAll(const std::vector<std::string>& args) {
  return RunThesis(args, {});
}
int RunT42(const std::vector<std::string>& args) {
  return RunThesis(args, {"table4_2"});
}
int RunT42Recorded(const std::vector<std::string>& args) {
  return RunThesis(args, {"table4_2_recorded"});
}
int RunT44(const std::vector<std::string>& args) {
  return RunThesis(args, {"table4_4"});
}
int RunT45(const std::vector<std::string>& args) {
  return RunThesis(args, {"table4_5"});
}
int RunT46(const std::vector<std::string>& args) {
  return RunThesis(args, {"table4_6"});
}
int RunT48(const std::vector<std::string>& args) {
  return RunThesis(args, {"table4_8"});
}
int RunT49(const std::vector<std::string>& args) {
  return RunThesis(args, {"table4_9"});
}
int RunT410(const std::vector<std::string>& args) {
  return RunThesis(args, {"table4_10"});
}
int RunT51(const std::vector<std::string>& args) {
  return RunThesis(args, {"table5_1"});
}
int RunT53(const std::vector<std::string>& args) {
  return RunThesis(args, {"table5_3"});
}

}  // namespace

SYNERGOS_BENCH_SUITE("thesis",
                     "every runnable thesis experiment: OMPL logs + markdown report (--full, --smoke)",
                     RunAll);
SYNERGOS_BENCH_SUITE("table4_2", "thesis Table 4.2: ZOS-RRTConnect on Assembly, Pouring, Box (+ Bottle)",
                     RunT42);
SYNERGOS_BENCH_SUITE(
    "table4_2_recorded",
    "thesis Table 4.2 on the real LEGO assembly recordings (no, own, Assembly, Free-movement "
    "synergies)",
    RunT42Recorded);
SYNERGOS_BENCH_SUITE(
    "table4_4", "thesis Table 4.4 and Fig 4.5: virtual synergies of a Free-movement plan; t̂ against L and k",
    RunT44);
SYNERGOS_BENCH_SUITE("table4_5", "thesis Table 4.5: HD-RRT* on the planar arm", RunT45);
SYNERGOS_BENCH_SUITE("table4_6", "thesis Tables 4.6-4.7: HD-RRT* on MADAR in C and B_k, with H", RunT46);
SYNERGOS_BENCH_SUITE("table4_8", "thesis Table 4.8: modified vs original VF-RRT on four fields", RunT48);
SYNERGOS_BENCH_SUITE("table4_9", "thesis Table 4.9: FOS planners on the four-region example", RunT49);
SYNERGOS_BENCH_SUITE("table4_10", "thesis Table 4.10: FOS planners on MADAR's arms (Assembly, Bottle)",
                     RunT410);
SYNERGOS_BENCH_SUITE("table5_1", "thesis Table 5.1: approach planner vs RRTConnect (base + arms)", RunT51);
SYNERGOS_BENCH_SUITE("table5_3",
                     "thesis Table 5.3: hand-arm planner with proper, mismatched and no synergies", RunT53);

}  // namespace synergos::bench
