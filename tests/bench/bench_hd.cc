// synergos-bench hd: HD-RRT* (thesis Section 4.3) against OMPL's RRT* on
//  - the planar 2-link arm of Fig 4.8 with three demonstrations (Table 4.5-like): time to the first
//    solution, final length L (Σ |Δq_j|, rad), total cost c_P (Eq 4.9, weights from the straight
//    start-goal motion), unit cost c_P / L, mean distance to the nearest demonstration;
//  - MADAR's arms home -> ready in the empty scene (Table 4.6-like), HD-RRT* in C and in B_k (k = 2
//    B_k of synthetic samples around the line, three synthetic demonstrations bowing off it) and
//    RRT* in C, raced by MotionPlanner (2 instances, anytime: the lowest cost at the cap wins).
// Costs of every path are measured by the same field over the whole path q_start -> q_goal.
// Smoke caps by default; the thesis's full mode is 100 runs of 10 s (planar), 100 s (C), 10 s (B_k).
// Usage: synergos-bench hd [ROBOTS_DIR [RUNS [PLANAR_S [C_S [BK_S]]]]]
//        (defaults: $SYNERGOS_ROBOTS_DIR, else ./robots; 5 runs; 1 s; 3 s; 1 s)

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "core/collision/collision_world.h"
#include "core/planning/hd_rrtstar.h"
#include "core/planning/ompl_bridge.h"
#include "core/planning/planner.h"
#include "core/planning/potential_field.h"
#include "core/planning/thread_pool.h"
#include "core/robot/robot_model.h"
#include "core/scene/scene.h"
#include "core/synergy/basis.h"
#include "core/synergy/box.h"
#include "tests/bench/bench.h"
#include "tests/planning/planar_arm.h"

namespace synergos::bench {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

double JointMotion(const std::vector<Eigen::VectorXd>& path) {
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) sum += (path[i + 1] - path[i]).lpNorm<1>();
  return sum;
}

struct Row {
  int runs = 0, solved = 0;
  double first = 0, length = 0, cost = 0, unit = 0, distance = 0, time = 0;
  int first_count = 0;
  void Add(double first_s, double len, double c, double dist, double t) {
    ++solved;
    if (first_s >= 0) {
      first += first_s;
      ++first_count;
    }
    length += len;
    cost += c;
    unit += len > 0 ? c / len : 0;
    distance += dist;
    time += t;
  }
  double Mean(double v) const { return solved ? v / solved : 0.0; }
  void Print(const std::string& key) const {
    Metric(key + "_success_rate", runs ? static_cast<double>(solved) / runs : 0.0);
    Metric(key + "_mean_time_first_solution_s", first_count ? first / first_count : -1.0, "s");
    Metric(key + "_mean_planning_time_s", Mean(time), "s");
    Metric(key + "_mean_length_rad", Mean(length), "rad");
    Metric(key + "_mean_cost", Mean(cost));
    Metric(key + "_mean_unit_cost", Mean(unit));
    Metric(key + "_mean_distance_to_demos_rad", Mean(distance), "rad");
  }
};

void Ratio(const std::string& name, double a, double b) {
  Metric(name, b != 0 ? a / b : 0.0);
}

// ---- Table 4.5: the planar arm -----------------------------------------------------------

void PlanarTable(int runs, double seconds) {
  const planning::planar::PlanarArm arm;
  const auto demos = arm.Demonstrations();
  planning::PotentialField measure(arm.goal, demos, {}, std::make_shared<planning::planar::PlanarArmDistances>(arm));
  const planning::MotionCostWeights w = planning::WeightsFromStraightMotion(measure.MotionCost(arm.start, arm.goal));
  Row rows[2];
  for (int p = 0; p < 2; ++p) {
    const bool hd = p == 0;
    for (int run = 0; run < runs; ++run) {
      const std::uint64_t seed = 500 + static_cast<std::uint64_t>(run);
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
            arm.goal, demos, planning::PotentialFieldParams{}, std::make_shared<planning::planar::PlanarArmDistances>(arm));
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
      const Clock::time_point t0 = Clock::now();
      double first = -1.0;
      pdef->setIntermediateSolutionCallback([&](const ob::Planner*, const std::vector<const ob::State*>&, ob::Cost) {
        if (first < 0) first = std::chrono::duration<double>(Clock::now() - t0).count();
      });
      planner->setProblemDefinition(pdef);
      planner->setup();
      planning::CancellationToken token;
      token.SetTimeout(seconds);
      ++rows[p].runs;
      const ob::PlannerStatus status = planner->solve(planning::TerminationCondition(token));
      const double took = std::chrono::duration<double>(Clock::now() - t0).count();
      if (status != ob::PlannerStatus::EXACT_SOLUTION) continue;
      std::vector<Eigen::VectorXd> path;
      for (const ob::State* s : static_cast<og::PathGeometric&>(*pdef->getSolutionPath()).getStates()) {
        const double* x = s->as<ob::RealVectorStateSpace::StateType>()->values;
        path.push_back(Eigen::Vector2d(x[0], x[1]));
      }
      rows[p].Add(first, JointMotion(path), planning::WeightedCost(measure.PathCost(path), w),
                  planning::MeanDistanceToDemonstrations(path, demos), took);
    }
  }
  Metric("planar_runs", runs);
  Metric("planar_cap_s", seconds, "s");
  Metric("planar_straight_motion_cost", planning::WeightedCost(measure.MotionCost(arm.start, arm.goal), w));
  rows[0].Print("planar_hd_rrtstar");
  rows[1].Print("planar_rrtstar");
  Ratio("planar_ratio_distance_rrtstar_to_hd", rows[1].Mean(rows[1].distance), rows[0].Mean(rows[0].distance));
  Ratio("planar_ratio_cost_rrtstar_to_hd", rows[1].Mean(rows[1].cost), rows[0].Mean(rows[0].cost));
  Ratio("planar_ratio_length_rrtstar_to_hd", rows[1].Mean(rows[1].length), rows[0].Mean(rows[0].length));
  Metric("thesis_planar_time_first_solution_s", 0.26, "s");
  Metric("thesis_planar_length_rad", 10.825, "rad");
  Metric("thesis_planar_cost", 1.195);
  Metric("thesis_planar_unit_cost", 0.111);
}

// ---- Table 4.6: MADAR's arms ----------------------------------------------------------------

struct Madar {
  robot::RobotModelPtr model;
  Eigen::VectorXd home, h, r, d1, d2;
};

std::shared_ptr<const synergy::SynergyBox> LineBox(const Madar& m) {
  // As tests/planning: samples q = home + t (ready - home) + noise along two fixed directions.
  std::mt19937_64 rng(42);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int i = 0; i < 24; ++i) normal(rng);
  Eigen::MatrixXd samples(400, 12);
  for (int s = 0; s < 400; ++s) {
    const double t = uniform(rng);
    Eigen::VectorXd q = m.h + t * (m.r - m.h) + 0.5 * normal(rng) * m.d1 + 0.3 * normal(rng) * m.d2;
    for (int i = 0; i < 12; ++i) q[i] += 0.01 * normal(rng);
    samples.row(s) = q.transpose();
  }
  const auto basis = synergy::ComputeBasis(
      samples, std::vector<synergy::CoordinateKind>(12, synergy::CoordinateKind::kAngular));
  return std::make_shared<synergy::SynergyBox>(basis, synergy::SynergyBoxParams{});
}

void MadarTable(const std::string& robots, int runs, double c_seconds, double bk_seconds) {
  Madar m;
  m.model = robot::RobotModel::Load(robots + "/madar/madar.urdf", robots + "/madar/madar.groups.xml");
  const auto& arms = m.model->FindGroup("arms");
  m.home = m.model->HomeState();
  Eigen::VectorXd ready = m.home;
  const auto& rs = m.model->FindNamedState("ready");
  m.model->SetGroupValues(m.model->FindGroup(rs.group), rs.values, ready);
  m.h = m.model->GetGroupValues(arms, m.home);
  m.r = m.model->GetGroupValues(arms, ready);
  {
    std::mt19937_64 rng(42);
    std::normal_distribution<double> normal(0.0, 1.0);
    m.d1.resize(12);
    m.d2.resize(12);
    for (int i = 0; i < 12; ++i) {
      m.d1[i] = normal(rng);
      m.d2[i] = normal(rng);
    }
    m.d1.normalize();
    m.d2 -= m.d2.dot(m.d1) * m.d1;
    m.d2.normalize();
  }
  std::vector<std::vector<Eigen::VectorXd>> demos;
  for (double a : {0.3, 0.45, 0.6}) {
    std::vector<Eigen::VectorXd> p;
    for (int k = 0; k <= 10; ++k) {
      const double t = k / 10.0;
      p.push_back(m.h + t * (m.r - m.h) + a * std::sin(M_PI * t) * m.d1);
    }
    demos.push_back(p);
  }
  const auto box = LineBox(m);
  const auto world = collision::CollisionWorld::Build(m.model, scene::Scene::Empty());
  planning::PotentialField measure(m.r, demos, {},
                                   std::make_shared<planning::CollisionArmDistances>(world, "arms", m.home));
  const planning::MotionCostWeights w = planning::WeightsFromStraightMotion(measure.MotionCost(m.h, m.r));
  planning::ThreadPool pool(2);
  planning::MotionPlanner planner(world, pool);
  struct Case {
    const char* key;
    const char* id;
    bool in_box;
    double cap;
  };
  const Case cases[3] = {{"madar_hd_rrtstar_C", planning::kHdRrtStar, false, c_seconds},
                         {"madar_hd_rrtstar_Bk", planning::kHdRrtStar, true, bk_seconds},
                         {"madar_rrtstar_C", planning::kRrtStar, false, c_seconds}};
  Row rows[3];
  for (int c = 0; c < 3; ++c) {
    for (int run = 0; run < runs; ++run) {
      planning::PlanningRequest req;
      req.group = "arms";
      req.start_state = m.home;
      req.goal = planning::ConfigurationSet::Single(m.r);
      req.planner = cases[c].id;
      req.box = box;
      req.allowed_time = cases[c].cap;
      req.seed = 900 + static_cast<std::uint64_t>(run);
      req.params.instances = 2;
      req.params.range = 0.5;
      req.hd.demonstrations = demos;
      req.hd.in_box = cases[c].in_box;
      ++rows[c].runs;
      const planning::PlanningResult res = planner.Plan(req);
      if (res.status != planning::PlanningStatus::kSolved) continue;
      const auto& win = res.instances[static_cast<std::size_t>(res.winning_instance)];
      rows[c].Add(win.first_solution_seconds, res.metrics.joint_motion_rad,
                  planning::WeightedCost(measure.PathCost(res.path), w),
                  planning::MeanDistanceToDemonstrations(res.path, demos), res.total_seconds);
    }
  }
  Metric("madar_runs", runs);
  Metric("madar_box_k", box->dimension());
  Metric("madar_cap_C_s", c_seconds, "s");
  Metric("madar_cap_Bk_s", bk_seconds, "s");
  for (int c = 0; c < 3; ++c) rows[c].Print(cases[c].key);
  Ratio("madar_ratio_cost_rrtstar_to_hd_C", rows[2].Mean(rows[2].cost), rows[0].Mean(rows[0].cost));
  Ratio("madar_ratio_distance_rrtstar_to_hd_C", rows[2].Mean(rows[2].distance), rows[0].Mean(rows[0].distance));
  Ratio("madar_ratio_cost_hd_Bk_to_hd_C", rows[1].Mean(rows[1].cost), rows[0].Mean(rows[0].cost));
  Ratio("madar_ratio_first_solution_hd_C_to_hd_Bk", rows[0].first_count ? rows[0].first / rows[0].first_count : 0,
        rows[1].first_count ? rows[1].first / rows[1].first_count : 0);
  Metric("thesis_madar_C_time_first_solution_s", 1.35, "s");
  Metric("thesis_madar_Bk_time_first_solution_s", 0.33, "s");
  Metric("thesis_madar_C_cost", 1.095);
  Metric("thesis_madar_Bk_cost", 1.186);
}

int RunHdBench(const std::vector<std::string>& args) {
  std::string robots = "robots";
  if (const char* env = std::getenv("SYNERGOS_ROBOTS_DIR")) robots = env;
  if (!args.empty()) robots = args[0];
  const int runs = args.size() > 1 ? std::max(1, std::atoi(args[1].c_str())) : 5;
  const double planar_s = args.size() > 2 ? std::atof(args[2].c_str()) : 1.0;
  const double c_s = args.size() > 3 ? std::atof(args[3].c_str()) : 3.0;
  const double bk_s = args.size() > 4 ? std::atof(args[4].c_str()) : 1.0;
  planning::InstallOmplLogHandler();
  PlanarTable(runs, planar_s > 0 ? planar_s : 1.0);
  MadarTable(robots, runs, c_s > 0 ? c_s : 3.0, bk_s > 0 ? bk_s : 1.0);
  return 0;
}

}  // namespace

SYNERGOS_BENCH_SUITE("hd", "HD-RRT* vs RRT*: planar arm (Table 4.5) and MADAR in C and B_k (Table 4.6)", RunHdBench);

}  // namespace synergos::bench
