// synergos-bench t42_queries: the parts of a Table 4.2 run (docs/experiments.md) a caller waits for
// before the tree search starts, for Assembly, Pouring and Box with their own synergies: the task-set
// sampling (N_c = 100 task draws turned into arm configurations by closed-form IK, the collision-free
// branch nearest to the own B_k's mean: SampleTable42Sets) and the query procedure (projections onto
// B_k, their segment checks, the n_c = 10 closest kept: planning::SelectQueries). Each is timed
// against its plain baseline (tests/bench/reference_queries.h) in the same process, on the same
// seeds, and the outputs are compared: the sets and the selected queries must be identical. The
// sampling runs on the 2-thread pool (its draws solved in parallel) and, for its own ratio, on one
// thread. Then the whole plan (MotionPlanner::Plan, 10 instances racing on the 2-thread pool) gives
// the planning time a caller waits: sampling + query procedure + search.
// Usage: synergos-bench t42_queries [--robots DIR] [--runs N] [--tasks assembly,pouring,box]
//        (defaults: $SYNERGOS_ROBOTS_DIR, else the source tree's robots; 20 runs, seeds 4200...)

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <sstream>
#include <string>
#include <vector>

#include "core/planning/ompl_bridge.h"
#include "core/planning/planner.h"
#include "core/planning/query.h"
#include "core/planning/thread_pool.h"
#include "core/robot/robot_model.h"
#include "core/synergy/box.h"
#include "core/synergy/storage.h"
#include "tests/bench/bench.h"
#include "tests/bench/reference_queries.h"
#include "tests/bench/task_world.h"

namespace synergos::bench {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// CPU time of the calling thread, s: the work of a one-thread path, whatever else runs on the
// machine (wall-clock figures of a shared machine wait for a core).
double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

bool SameVectors(const std::vector<Eigen::VectorXd>& a, const std::vector<Eigen::VectorXd>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].size() != b[i].size() || a[i] != b[i]) return false;
  }
  return true;
}

bool SameSets(const server::TaskSets& a, const server::TaskSets& b) {
  return SameVectors(a.start, b.start) && SameVectors(a.goal, b.goal) && a.draws == b.draws &&
         a.unreachable_start == b.unreachable_start && a.unreachable_goal == b.unreachable_goal &&
         a.first_reason == b.first_reason;
}

bool SameSelection(const planning::QuerySelection& a, const planning::QuerySelection& b) {
  if (a.queries.size() != b.queries.size() || a.num_valid != b.num_valid || a.stopped != b.stopped ||
      a.start_set_empty != b.start_set_empty || a.goal_set_empty != b.goal_set_empty) {
    return false;
  }
  for (std::size_t i = 0; i < a.queries.size(); ++i) {
    const planning::Query &x = a.queries[i], &y = b.queries[i];
    if (x.start != y.start || x.goal != y.goal || x.start_in_box != y.start_in_box ||
        x.goal_in_box != y.goal_in_box || x.box_distance != y.box_distance || x.order != y.order) {
      return false;
    }
  }
  return true;
}

int RunTaskQueries(const std::vector<std::string>& args) {
  std::string robots = SYNERGOS_BENCH_ROBOTS_DIR;
  if (const char* env = std::getenv("SYNERGOS_ROBOTS_DIR")) robots = env;
  int runs = 20;
  std::vector<std::string> task_names = {"assembly", "pouring", "box"};
  for (std::size_t i = 0; i < args.size(); ++i) {
    const bool has_value = i + 1 < args.size();
    if (args[i] == "--robots" && has_value) {
      robots = args[++i];
    } else if (args[i] == "--runs" && has_value) {
      runs = std::max(1, std::atoi(args[++i].c_str()));
    } else if (args[i] == "--tasks" && has_value) {
      task_names.clear();
      std::stringstream list(args[++i]);
      for (std::string item; std::getline(list, item, ',');) {
        if (!item.empty()) task_names.push_back(item);
      }
    } else {
      std::fprintf(stderr, "usage: synergos-bench t42_queries [--robots DIR] [--runs N] [--tasks a,b,c]\n");
      return 2;
    }
  }
  planning::InstallOmplLogHandler();
  const robot::RobotModelPtr model =
      robot::RobotModel::Load(robots + "/madar/madar.urdf", robots + "/madar/madar.groups.xml");
  const robot::Group& arms = model->FindGroup("arms");
  const Eigen::VectorXd home = model->HomeState();
  planning::ThreadPool pool(2);
  int mismatches = 0;
  for (const std::string& name : task_names) {
    const TaskWorld tw = BuildTaskWorld(model, robots, name);
    const std::string own = name == "bottle" ? "assembly" : name;
    const synergy::SynergyModel sm = synergy::LoadModel(robots + "/madar/models/" + own + ".synm");
    const auto box = std::make_shared<const synergy::SynergyBox>(sm.zero_order->Box());
    Eigen::VectorXd reference = home;
    model->SetGroupValues(arms, box->mean(), reference);
    planning::GroupChecker sampling_checker(tw.world, "arms", home, 0.02);
    auto accept = [&](const Eigen::VectorXd& full) {
      return sampling_checker.IsValid(model->GetGroupValues(arms, full));
    };
    planning::MotionPlanner planner(tw.world, pool);
    std::vector<double> ref_sampling_cpu, serial_sampling_cpu;
    std::vector<double> ref_sampling, serial_sampling, new_sampling, ref_query, new_query, plan_query,
        plan_search, total;
    int solved = 0, planned = 0;
    for (int r = 0; r < runs; ++r) {
      const std::uint64_t seed = 4200 + static_cast<std::uint64_t>(r);
      // Rotate which path runs first, so that none always finds the caches warm.
      server::TaskSets plain, serial, fast;
      double t_plain = 0, t_serial = 0, t_fast = 0;
      for (int order = 0; order < 3; ++order) {
        const int which = (order + r) % 3;
        const Clock::time_point t0 = Clock::now();
        const double c0 = ThreadCpuSeconds();
        if (which == 0) {
          plain = ReferenceSampleTaskSets(model, arms, tw.task, home, 100, seed, &reference, accept);
          t_plain = Since(t0);
          ref_sampling_cpu.push_back(ThreadCpuSeconds() - c0);
        } else if (which == 1) {
          serial = SampleTable42Sets(model, tw, *box, 100, seed, sampling_checker);
          t_serial = Since(t0);
          serial_sampling_cpu.push_back(ThreadCpuSeconds() - c0);
        } else {
          fast = SampleTable42Sets(model, tw, *box, 100, seed, sampling_checker, &pool);
          t_fast = Since(t0);
        }
      }
      ref_sampling.push_back(t_plain);
      serial_sampling.push_back(t_serial);
      new_sampling.push_back(t_fast);
      if (!SameSets(plain, fast) || !SameSets(plain, serial)) {
        ++mismatches;
        std::printf("MISMATCH %s seed %llu: task sets differ\n", name.c_str(),
                    static_cast<unsigned long long>(seed));
      }
      if (fast.start.empty() || fast.goal.empty()) continue;
      const auto start_set = planning::ConfigurationSet::List(fast.start);
      const auto goal_set = planning::ConfigurationSet::List(fast.goal);
      planning::QueryParams params;
      planning::QuerySelection sel_plain, sel_fast;
      double q_plain = 0, q_fast = 0;
      const planning::CancellationToken never;
      planning::QueryWorkers workers;  // as MotionPlanner::Plan: the list entries on the 2-thread pool
      workers.pool = &pool;
      workers.make_checker = [&] {
        return std::make_unique<planning::GroupChecker>(tw.world, "arms", home, 0.02);
      };
      for (int order = 0; order < 2; ++order) {
        planning::GroupChecker checker(tw.world, "arms", home, 0.02);
        std::mt19937_64 rng(seed);
        if ((order == 0) == (r % 2 == 0)) {
          const Clock::time_point t0 = Clock::now();
          sel_plain = ReferenceSelectQueries(start_set, goal_set, box.get(), params, 10, checker, rng, never);
          q_plain = Since(t0);
        } else {
          const Clock::time_point t0 = Clock::now();
          sel_fast = planning::SelectQueries(start_set, goal_set, box.get(), params, 10, checker, rng, never,
                                             &workers);
          q_fast = Since(t0);
        }
      }
      ref_query.push_back(q_plain);
      new_query.push_back(q_fast);
      if (!SameSelection(sel_plain, sel_fast)) {
        ++mismatches;
        std::printf("MISMATCH %s seed %llu: query selections differ\n", name.c_str(),
                    static_cast<unsigned long long>(seed));
      }
      // The plan as Table 4.2 runs it (its own synergies, 10 instances, 1 s).
      planning::PlanningRequest q;
      q.group = "arms";
      q.start_state = home;
      q.start_set = start_set;
      q.goal = goal_set;
      q.planner = planning::kZosRrtConnect;
      q.box = box;
      q.allowed_time = 1.0;
      q.seed = seed;
      q.params.instances = 10;
      q.params.query.num_sampled_queries = 100;
      const planning::PlanningResult res = planner.Plan(q);
      ++planned;
      if (res.status == planning::PlanningStatus::kSolved) {
        ++solved;
        plan_query.push_back(res.query_seconds);
        plan_search.push_back(res.total_seconds - res.query_seconds);
        total.push_back(t_fast + res.total_seconds);
      }
    }
    const std::string p = "t42_" + name + "_";
    Metric(p + "sampling_reference_ms", Median(ref_sampling) * 1e3, "ms");
    Metric(p + "sampling_ms", Median(new_sampling) * 1e3, "ms");
    Metric(p + "sampling_speedup", Median(ref_sampling) / Median(new_sampling), "x");
    Metric(p + "sampling_one_thread_ms", Median(serial_sampling) * 1e3, "ms");
    Metric(p + "sampling_pool_speedup", Median(serial_sampling) / Median(new_sampling), "x");
    Metric(p + "sampling_reference_cpu_ms", Median(ref_sampling_cpu) * 1e3, "ms");
    Metric(p + "sampling_one_thread_cpu_ms", Median(serial_sampling_cpu) * 1e3, "ms");
    if (!new_query.empty()) {
      Metric(p + "query_reference_ms", Median(ref_query) * 1e3, "ms");
      Metric(p + "query_ms", Median(new_query) * 1e3, "ms");
      Metric(p + "query_speedup", Median(ref_query) / Median(new_query), "x");
    }
    Metric(p + "plans", planned);
    Metric(p + "solved_within_1s", solved);
    if (!total.empty()) {
      Metric(p + "plan_query_ms", Median(plan_query) * 1e3, "ms");
      Metric(p + "plan_search_ms", Median(plan_search) * 1e3, "ms");
      Metric(p + "planning_time_median_ms", Median(total) * 1e3, "ms");
    }
  }
  Metric("t42_mismatches", mismatches);
  return mismatches == 0 ? 0 : 1;
}

}  // namespace

SYNERGOS_BENCH_SUITE(
    "t42_queries",
    "Table 4.2 task-set sampling and query procedure vs their plain baselines (identical output)",
    RunTaskQueries);

}  // namespace synergos::bench
