// synergos-bench planning: racing planners on MADAR's arms, home -> ready, in the empty and the
// table scene. For RRTConnect (full 12-D group space, the baseline) and ZOS-RRTConnect (in B_k of a
// synthetic synergy box around the line home -> ready): success rate, median planning time, median
// collision checks per plan, median path joint motion and fraction in B_k, over RUNS runs with
// different seeds; and the ratio of the medians (RRTConnect / ZOS), measured in the same process.
// Usage: synergos-bench planning [ROBOTS_DIR [RUNS [INSTANCES]]]
//        (defaults: $SYNERGOS_ROBOTS_DIR, else ./robots; 20 runs; 4 instances per race)

#include <algorithm>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "core/collision/collision_world.h"
#include "core/planning/planner.h"
#include "core/planning/thread_pool.h"
#include "core/robot/robot_model.h"
#include "core/scene/scene.h"
#include "core/synergy/basis.h"
#include "core/synergy/box.h"
#include "tests/bench/bench.h"

namespace synergos::bench {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// As tests/planning: samples q = home + t (ready - home) + noise along two fixed directions.
std::shared_ptr<const synergy::SynergyBox> LineBox(const Eigen::VectorXd& h, const Eigen::VectorXd& r,
                                                   double beta, double iso) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const int n = static_cast<int>(h.size());
  Eigen::VectorXd d1(n), d2(n);
  for (int i = 0; i < n; ++i) {
    d1[i] = normal(rng);
    d2[i] = normal(rng);
  }
  d1.normalize();
  d2 -= d2.dot(d1) * d1;
  d2.normalize();
  Eigen::MatrixXd samples(400, n);
  for (int s = 0; s < 400; ++s) {
    const double t = uniform(rng);
    Eigen::VectorXd q = h + t * (r - h) + 0.5 * normal(rng) * d1 + 0.3 * normal(rng) * d2;
    for (int i = 0; i < n; ++i) q[i] += iso * normal(rng);
    samples.row(s) = q.transpose();
  }
  const auto basis = synergy::ComputeBasis(
      samples,
      std::vector<synergy::CoordinateKind>(static_cast<std::size_t>(n), synergy::CoordinateKind::kAngular));
  synergy::SynergyBoxParams params;
  params.beta = beta;
  return std::make_shared<synergy::SynergyBox>(basis, params);
}

int RunPlanningBench(const std::vector<std::string>& args) {
  std::string robots = "robots";
  if (const char* env = std::getenv("SYNERGOS_ROBOTS_DIR")) robots = env;
  if (!args.empty()) robots = args[0];
  const int runs = args.size() > 1 ? std::max(1, std::atoi(args[1].c_str())) : 20;
  const int instances = args.size() > 2 ? std::max(1, std::atoi(args[2].c_str())) : 4;
  const auto model =
      robot::RobotModel::Load(robots + "/madar/madar.urdf", robots + "/madar/madar.groups.xml");
  const auto& arms = model->FindGroup("arms");
  const Eigen::VectorXd home = model->HomeState();
  Eigen::VectorXd ready = home;
  const auto& ready_state = model->FindNamedState("ready");
  model->SetGroupValues(model->FindGroup(ready_state.group), ready_state.values, ready);
  const Eigen::VectorXd h = model->GetGroupValues(arms, home);
  const Eigen::VectorXd r = model->GetGroupValues(arms, ready);
  // As tests/planning: k = 2 B_k in the empty scene; the full box B of wider samples in the table
  // scene, where the line's 2-D B_k holds no path (docs/planning.md).
  const auto line_box = LineBox(h, r, 0.05, 0.01);
  const auto wide_box = LineBox(h, r, 0.0, 0.3);
  Metric("empty_box_k", line_box->dimension());
  Metric("table_box_k", wide_box->dimension());
  Metric("runs", runs);
  Metric("instances", instances);
  planning::ThreadPool pool;
  Metric("pool_threads", static_cast<double>(pool.size()));

  const char* scenes[2] = {"empty", "table"};
  for (const char* scene_name : scenes) {
    const auto scene = std::string(scene_name) == "empty"
                           ? scene::Scene::Empty()
                           : scene::Scene::Load(robots + "/madar/scenes/" + scene_name + ".json");
    const auto world = collision::CollisionWorld::Build(model, scene);
    planning::MotionPlanner planner(world, pool);
    double median_time[2] = {0, 0}, median_checks[2] = {0, 0};
    const char* ids[2] = {planning::kRrtConnect, planning::kZosRrtConnect};
    for (int p = 0; p < 2; ++p) {
      std::vector<double> times, checks, motion, in_box;
      int solved = 0;
      for (int run = 0; run < runs; ++run) {
        planning::PlanningRequest req;
        req.group = "arms";
        req.start_state = home;
        req.goal = planning::ConfigurationSet::Single(r);
        req.planner = ids[p];
        req.box = std::string(scene_name) == "empty" ? line_box : wide_box;
        req.allowed_time = 10.0;
        req.seed = 1000 + static_cast<std::uint64_t>(run);
        req.params.instances = instances;
        const planning::PlanningResult res = planner.Plan(req);
        times.push_back(res.total_seconds);
        checks.push_back(static_cast<double>(res.collision_checks));
        if (res.status == planning::PlanningStatus::kSolved) {
          ++solved;
          motion.push_back(res.metrics.joint_motion_rad);
          in_box.push_back(res.metrics.fraction_in_box);
        }
      }
      const std::string key = std::string(scene_name) + "_" + ids[p];
      median_time[p] = Median(times);
      median_checks[p] = Median(checks);
      Metric(key + "_success_rate", static_cast<double>(solved) / runs);
      Metric(key + "_median_time_ms", median_time[p] * 1e3, "ms");
      Metric(key + "_median_collision_checks", median_checks[p]);
      Metric(key + "_median_joint_motion_rad", Median(motion), "rad");
      Metric(key + "_median_fraction_in_box", Median(in_box));
    }
    const std::string s = scene_name;
    Metric(s + "_ratio_time_rrtconnect_to_zos", median_time[1] > 0 ? median_time[0] / median_time[1] : 0.0);
    Metric(s + "_ratio_checks_rrtconnect_to_zos",
           median_checks[1] > 0 ? median_checks[0] / median_checks[1] : 0.0);
  }
  return 0;
}

}  // namespace

SYNERGOS_BENCH_SUITE("planning", "racing planners on MADAR", RunPlanningBench);

}  // namespace synergos::bench
