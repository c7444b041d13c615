// synergos-bench fos: the first-order planners of thesis Section 4.4, smoke-sized.
//
// - Table 4.8-like: modified VF-RRT (adaptive λ, Eq 4.12) against OMPL's VFRRT on the four
//   unit-square fields of tests/planning/fos_examples.h (start (0.05, 0.05), goal (0.95, 0.95), ε 0.05).
//   As in the thesis, each run of the original draws its parameters at random (E*_ineff uniform in
//   [0, 1], λ_init log-uniform in [1e-3, 1e3], update period N uniform in [1, 1000]); a second row uses
//   OMPL's demo values (0.7, 1, 100).
// - Table 4.9-like: FOS-BKPIECE, FOS-KPIECE, modified VF-RRT and RRT* minimising U
//   (VFUpstreamCriterionOptimizationObjective, anytime: runs to the cap) on the four-region example.
// - Table 4.10-like: the same four planners on MADAR's arms, home -> ready in the empty scene, with
//   the synthetic line synergy tree (B_k by the 95 % rule), ε 0.3 rad.
// Per cell: success rate, mean planning time, iterations, U (Eq 4.13), length (2-D: Euclidean;
// arms: sum of joint motions, rad), valid motion rate; then ratios to the baselines (original
// VF-RRT / modified; each planner / FOS-BKPIECE time; U / RRT*'s U). One planner instance per run
// (no racing), each run its own seed.
// Usage: synergos-bench fos [ROBOTS_DIR [RUNS [SQUARE_CAP_S [ARMS_CAP_S]]]]
//        (defaults: $SYNERGOS_ROBOTS_DIR, else ./robots; 10 runs; 1 s; 5 s)

#include <ompl/base/objectives/VFUpstreamCriterionOptimizationObjective.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "core/collision/collision_world.h"
#include "core/planning/cancel.h"
#include "core/planning/first_order.h"
#include "core/planning/fos_kpiece.h"
#include "core/planning/group_checker.h"
#include "core/planning/ompl_bridge.h"
#include "core/planning/planner.h"
#include "core/planning/vf_rrt.h"
#include "core/robot/robot_model.h"
#include "core/scene/scene.h"
#include "core/synergy/vector_field.h"
#include "tests/bench/bench.h"
#include "tests/planning/fos_examples.h"

namespace synergos::bench {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace fx = planning::fos_examples;
using Clock = std::chrono::steady_clock;

struct Run {
  bool solved = false;
  double seconds = 0.0, iterations = 0.0, upstream = 0.0, length = 0.0, valid_rate = 0.0;
};

struct Cell {
  int runs = 0, solved = 0;
  double seconds = 0.0, iterations = 0.0, upstream = 0.0, length = 0.0, valid_rate = 0.0;
  void Add(const Run& r) {
    ++runs;
    seconds += r.seconds;  // failures count with their full time, as the thesis's averages
    if (!r.solved) return;
    ++solved;
    iterations += r.iterations;
    upstream += r.upstream;
    length += r.length;
    valid_rate += r.valid_rate;
  }
  double Mean(double sum) const { return solved > 0 ? sum / solved : 0.0; }
  void Print(const std::string& key) const {
    Metric(key + "_success_rate", runs > 0 ? static_cast<double>(solved) / runs : 0.0);
    Metric(key + "_mean_time_s", runs > 0 ? seconds / runs : 0.0, "s");
    if (iterations > 0) Metric(key + "_mean_iterations", Mean(iterations));  // OMPL's VFRRT has no counter
    Metric(key + "_mean_upstream", Mean(upstream));
    Metric(key + "_mean_length", Mean(length));
    Metric(key + "_mean_valid_motion_rate", Mean(valid_rate));
  }
};

double Ratio(double a, double b) {
  return b > 0 ? a / b : 0.0;
}

// Solves `pdef` with `planner` until exact or `cap` s (anytime planners: to the cap) and fills the
// run's figures; `field` measures U of the path in group values (`values`).
Run Solve(const ob::SpaceInformationPtr& si, const ob::ProblemDefinitionPtr& pdef, const ob::PlannerPtr& planner,
          double cap, const synergy::VectorField& field, bool joint_length) {
  planner->setProblemDefinition(pdef);
  planner->setup();
  planning::CancellationToken token;
  token.SetTimeout(cap);
  const auto t = Clock::now();
  const ob::PlannerStatus status = planner->solve(planning::TerminationCondition(token));
  Run r;
  r.seconds = std::chrono::duration<double>(Clock::now() - t).count();
  r.solved = status == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution();
  if (auto* vf = dynamic_cast<planning::VfRrt*>(planner.get())) r.iterations = static_cast<double>(vf->iterations());
  if (auto* fos = dynamic_cast<planning::FosKpiece*>(planner.get())) {
    r.iterations = static_cast<double>(fos->iterations());
  }
  if (auto* star = dynamic_cast<og::RRTstar*>(planner.get())) r.iterations = star->numIterations();
  const auto& mv = *si->getMotionValidator();
  const double checked = static_cast<double>(mv.getValidMotionCount() + mv.getInvalidMotionCount());
  r.valid_rate = checked > 0 ? mv.getValidMotionCount() / checked : 0.0;
  if (!r.solved) return r;
  const planning::StateValues values(si->getStateSpace().get());
  std::vector<Eigen::VectorXd> path;
  for (const ob::State* s : static_cast<og::PathGeometric&>(*pdef->getSolutionPath()).getStates()) {
    Eigen::VectorXd q(values.size());
    values.Get(s, q);
    path.push_back(q);
  }
  r.upstream = synergy::UpstreamCriterion(field, path);
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    r.length += joint_length ? (path[i + 1] - path[i]).lpNorm<1>() : (path[i + 1] - path[i]).norm();
  }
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

void Table48(int runs, double cap) {
  std::mt19937_64 param_rng(2024);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int which = 0; which < fx::kNumFields; ++which) {
    const auto field = std::make_shared<fx::UnitSquareField>(which);
    Cell modified, original_random, original_demo;
    for (int run = 0; run < runs; ++run) {
      const std::uint64_t seed = 1000 + static_cast<std::uint64_t>(run);
      {
        const auto u = fx::MakeUnitSquare(fx::FieldStart(), fx::FieldGoal(), seed);
        auto p = std::make_shared<planning::VfRrt>(u.si, field);
        p->setRange(kSquareStep);
        modified.Add(Solve(u.si, u.pdef, p, cap, *field, false));
      }
      {
        const double exploration = unit(param_rng);
        const double lambda = std::pow(10.0, -3.0 + 6.0 * unit(param_rng));
        const auto period = static_cast<unsigned int>(1 + std::floor(999.0 * unit(param_rng)));
        const auto u = fx::MakeUnitSquare(fx::FieldStart(), fx::FieldGoal(), seed);
        auto p = std::make_shared<planning::VfRrtOriginal>(u.si, field, exploration, lambda, period);
        p->setRange(kSquareStep);
        original_random.Add(Solve(u.si, u.pdef, p, cap, *field, false));
      }
      {
        const auto u = fx::MakeUnitSquare(fx::FieldStart(), fx::FieldGoal(), seed);
        auto p = std::make_shared<planning::VfRrtOriginal>(u.si, field);
        p->setRange(kSquareStep);
        original_demo.Add(Solve(u.si, u.pdef, p, cap, *field, false));
      }
    }
    const std::string key = std::string("t48_") + fx::FieldName(which);
    modified.Print(key + "_modified");
    original_random.Print(key + "_original_random_params");
    original_demo.Print(key + "_original_demo_params");
    Metric(key + "_straight_line_upstream", synergy::UpstreamCriterion(*field, {fx::FieldStart(), fx::FieldGoal()}));
    Metric(key + "_ratio_time_original_random_to_modified",
           Ratio(original_random.seconds / original_random.runs, modified.seconds / modified.runs));
    Metric(key + "_ratio_upstream_original_random_to_modified",
           Ratio(original_random.Mean(original_random.upstream), modified.Mean(modified.upstream)));
    Metric(key + "_ratio_time_original_demo_to_modified",
           Ratio(original_demo.seconds / original_demo.runs, modified.seconds / modified.runs));
    Metric(key + "_ratio_upstream_original_demo_to_modified",
           Ratio(original_demo.Mean(original_demo.upstream), modified.Mean(modified.upstream)));
  }
}

const char* const kTable410[] = {"fos_bkpiece", "fos_kpiece", "vf_rrt", "rrtstar_upstream"};

void PrintComparison(const std::string& prefix, std::map<std::string, Cell>& cells) {
  for (const char* id : kTable410) cells[id].Print(prefix + "_" + id);
  const Cell& bk = cells["fos_bkpiece"];
  const Cell& star = cells["rrtstar_upstream"];
  for (const char* id : kTable410) {
    const Cell& c = cells[id];
    Metric(prefix + "_ratio_time_" + id + "_to_fos_bkpiece", Ratio(c.seconds / c.runs, bk.seconds / bk.runs));
    Metric(prefix + "_ratio_upstream_" + id + "_to_rrtstar", Ratio(c.Mean(c.upstream), star.Mean(star.upstream)));
  }
}

void Table49(int runs, double cap) {
  const auto tree = fx::FourRegionTree();
  Metric("t49_tree_leaves", tree->num_leaves());
  std::map<std::string, Cell> cells;
  for (int run = 0; run < runs; ++run) {
    const std::uint64_t seed = 2000 + static_cast<std::uint64_t>(run);
    for (const char* id : kTable410) {
      const auto u = fx::MakeUnitSquare(fx::RegionStart(), fx::RegionGoal(), seed);
      const ob::PlannerPtr p = std::string(id) == "rrtstar_upstream"
                                   ? UpstreamRrtStar(u.si, u.pdef, tree, kSquareStep)
                                   : planning::MakeFirstOrderPlanner(id, u.si, tree, kSquareStep, 0);
      cells[id].Add(Solve(u.si, u.pdef, p, cap, *tree, false));
    }
  }
  PrintComparison("t49", cells);
  Metric("t49_straight_line_upstream", synergy::UpstreamCriterion(*tree, {fx::RegionStart(), fx::RegionGoal()}));
}

void Table410(const std::string& robots, int runs, double cap) {
  const auto model = robot::RobotModel::Load(robots + "/madar/madar.urdf", robots + "/madar/madar.groups.xml");
  const robot::Group& arms = model->FindGroup("arms");
  const Eigen::VectorXd home_full = model->HomeState();
  Eigen::VectorXd ready_full = home_full;
  const auto& rs = model->FindNamedState("ready");
  model->SetGroupValues(model->FindGroup(rs.group), rs.values, ready_full);
  const Eigen::VectorXd home = model->GetGroupValues(arms, home_full);
  const Eigen::VectorXd ready = model->GetGroupValues(arms, ready_full);
  const auto tree = fx::LineTree(home, ready);
  Metric("t410_tree_k", tree->box_dimension());
  Metric("t410_tree_leaves", tree->num_leaves());
  Metric("t410_straight_line_upstream", synergy::UpstreamCriterion(*tree, {home, ready}));
  const auto world = collision::CollisionWorld::Build(model, scene::Scene::Empty());
  const double range = 0.3;
  std::map<std::string, Cell> cells;
  for (int run = 0; run < runs; ++run) {
    const std::uint64_t seed = 3000 + static_cast<std::uint64_t>(run);
    for (const char* id : kTable410) {
      planning::GroupChecker checker(world, "arms", home_full, 0.02);
      auto space = std::make_shared<planning::GroupStateSpace>(*model, arms);
      planning::SeedSamplers(*space, seed);
      auto si = std::make_shared<ob::SpaceInformation>(space);
      si->setStateValidityChecker(std::make_shared<planning::GroupValidityChecker>(si, *space, checker));
      si->setMotionValidator(std::make_shared<planning::GroupMotionValidator>(si, *space, checker, nullptr));
      si->setup();
      ob::ScopedState<> start(space), goal(space);
      space->FromGroupValues(home, start.get());
      space->FromGroupValues(ready, goal.get());
      auto pdef = std::make_shared<ob::ProblemDefinition>(si);
      pdef->setStartAndGoalStates(start, goal);
      const ob::PlannerPtr p = std::string(id) == "rrtstar_upstream"
                                   ? UpstreamRrtStar(si, pdef, tree, range)
                                   : planning::MakeFirstOrderPlanner(id, si, tree, range, 0);
      cells[id].Add(Solve(si, pdef, p, cap, *tree, true));
    }
  }
  PrintComparison("t410", cells);
}

int RunFosBench(const std::vector<std::string>& args) {
  planning::InstallOmplLogHandler();
  std::string robots = "robots";
  if (const char* env = std::getenv("SYNERGOS_ROBOTS_DIR")) robots = env;
  if (!args.empty()) robots = args[0];
  const int runs = args.size() > 1 ? std::max(1, std::atoi(args[1].c_str())) : 10;
  const double square_cap = args.size() > 2 ? std::max(0.01, std::atof(args[2].c_str())) : 1.0;
  const double arms_cap = args.size() > 3 ? std::max(0.01, std::atof(args[3].c_str())) : 5.0;
  Metric("runs", runs);
  Metric("square_cap_s", square_cap, "s");
  Metric("arms_cap_s", arms_cap, "s");
  Table48(runs, square_cap);
  Table49(runs, square_cap);
  Table410(robots, std::max(1, runs / 2), arms_cap);
  return 0;
}

}  // namespace

SYNERGOS_BENCH_SUITE("fos", "first-order planners: VF-RRT, FOS-KPIECE, FOS-BKPIECE (Tables 4.8-4.10)", RunFosBench);

}  // namespace synergos::bench
