#include "core/planning/planner.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <mutex>
#include <random>
#include <sstream>

#include "core/collision/collision_checker.h"
#include "core/common/angles.h"
#include "core/common/error.h"
#include "core/common/log.h"
#include "core/planning/approach_planner.h"
#include "core/planning/first_order.h"
#include "core/planning/group_checker.h"
#include "core/planning/hand_arm_planner.h"
#include "core/planning/hd_rrtstar.h"
#include "core/planning/ompl_bridge.h"
#include "core/planning/zos_rrtconnect.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace synergos::planning {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

constexpr int kDeterministicIterations = 20000;
// The slices of a time-sliced race: the first, then doubling up to the last.
constexpr double kFirstSliceSeconds = 0.005;
constexpr double kMaxSliceSeconds = 0.08;

// Stream tags of MixSeed: the query procedure and the instances draw from unrelated sequences.
constexpr std::uint64_t kQueryStream = 0x5155455259ull;     // "QUERY"
constexpr std::uint64_t kShortcutStream = 0x53484f5254ull;  // "SHORT"

struct InstanceOutcome {
  InstanceReport report;
  std::vector<Eigen::VectorXd> plan;  // group configurations, from the planner's start to goal
};

void ValidateRequest(const collision::CollisionWorld& world, const robot::Group& group,
                     const PlanningRequest& r) {
  const robot::RobotModel& model = world.robot();
  const bool zos = r.planner == kZosRrtConnect;
  if (!IsPlannerId(r.planner)) {
    throw InvalidArgument("planner", "expected one of " + PlannerIdList() + ", got \"" + r.planner + "\"");
  }
  model.CheckState(r.start_state, "start_state");
  if (!(std::isfinite(r.allowed_time) && r.allowed_time > 0)) {
    throw InvalidArgument("allowed_time",
                          "expected a positive finite time in s, got " + std::to_string(r.allowed_time));
  }
  const PlanningParams& p = r.params;
  if (p.instances < 1) {
    throw InvalidArgument("instances", "expected n_c >= 1, got " + std::to_string(p.instances));
  }
  if (p.max_iterations < 0) {
    throw InvalidArgument("max_iterations", "expected >= 0, got " + std::to_string(p.max_iterations));
  }
  if (!(std::isfinite(p.range) && p.range >= 0)) {
    throw InvalidArgument("range", "expected a finite range >= 0 in rad, got " + std::to_string(p.range));
  }
  const int n = static_cast<int>(group.variables.size());
  if (zos && !r.box) {
    throw InvalidArgument("box", std::string("planner \"") + kZosRrtConnect +
                                     "\" plans in B_k and needs a synergy box; none was given");
  }
  if (r.box) {
    if (r.box->ambient_dimension() != n) {
      throw InvalidArgument("box", "expected a box over the " + std::to_string(n) + " coordinates of group " +
                                       group.name + ", got " + std::to_string(r.box->ambient_dimension()));
    }
    if (zos && r.box->dimension() < 1) {
      throw InvalidArgument("box", "expected B_k with k >= 1, got k = 0 (a single point)");
    }
  }
  if (r.goal.empty()) throw InvalidArgument("goal", "expected a goal state, list or sampler");
  ValidateHdRequest(r, n);
  ValidateFirstOrderRequest(r.planner, r.synergy_tree.get(), n);
  if (r.planner == kApproach) ValidateApproachRequest(model, group, r);
  if (r.planner == kHandArm) ValidateHandArmRequest(model, group, r);
  if (r.shortcut.enabled && r.shortcut.attempts < 1) {
    throw InvalidArgument("shortcut.attempts", "expected >= 1, got " + std::to_string(r.shortcut.attempts));
  }
  if (r.allowed_collisions && &r.allowed_collisions->world() != &world) {
    throw InvalidArgument("allowed_collisions",
                          "resolved against another collision world than the planner's");
  }
  if (r.shortcut.enabled && r.shortcut.keep_in_box && !r.box) {
    throw InvalidArgument("shortcut.keep_in_box", "keeping the path in B_k needs a box");
  }
}

std::string DescribeContacts(const std::vector<collision::Contact>& contacts) {
  std::ostringstream s;
  for (std::size_t i = 0; i < contacts.size() && i < 5; ++i) {
    s << (i ? ", " : "") << contacts[i].body_a << "-" << contacts[i].body_b;
  }
  if (contacts.size() > 5) s << ", ... (" << contacts.size() << " pairs)";
  return s.str();
}

}  // namespace

const std::vector<std::string>& PlannerIds() {
  static const std::vector<std::string> ids = {kZosRrtConnect, kRrtConnect, kHdRrtStar,  kRrtStar,  kVfRrt,
                                               kVfRrtOriginal, kFosKpiece,  kFosBkpiece, kApproach, kHandArm};
  return ids;
}

bool IsPlannerId(const std::string& id) {
  const std::vector<std::string>& ids = PlannerIds();
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

std::string PlannerIdList() {
  std::string known;
  for (const std::string& id : PlannerIds()) known += (known.empty() ? "\"" : ", \"") + id + "\"";
  return known;
}

bool NeedsSynergyTree(const std::string& id) {
  return IsFirstOrderPlanner(id);
}

const char* ToString(PlanningStatus status) {
  switch (status) {
    case PlanningStatus::kSolved:
      return "solved";
    case PlanningStatus::kTimeout:
      return "timeout";
    case PlanningStatus::kCancelled:
      return "cancelled";
    case PlanningStatus::kInvalidStart:
      return "invalid_start";
    case PlanningStatus::kInvalidGoal:
      return "invalid_goal";
    case PlanningStatus::kNoValidQuery:
      return "no_valid_query";
    case PlanningStatus::kNotSolved:
      return "not_solved";
  }
  return "unknown";
}

MotionPlanner::MotionPlanner(collision::CollisionWorldPtr world, ThreadPool& pool)
    : world_(std::move(world)), pool_(pool) {
  if (!world_) throw InvalidArgument("world", "expected a collision world, got null");
}

PlanningResult MotionPlanner::Plan(const PlanningRequest& request, const CancellationToken* cancel) const {
  InstallOmplLogHandler();
  const Clock::time_point t0 = Clock::now();
  const robot::RobotModel& model = world_->robot();
  const robot::Group& group = model.FindGroup(request.group);
  ValidateRequest(*world_, group, request);
  const collision::AllowedCollisions* allowed = request.allowed_collisions.get();
  const bool zos = request.planner == kZosRrtConnect;
  // Anytime planners (HD-RRT*, RRT*) run to the deadline, budget or cost target; lowest cost wins.
  const bool anytime = IsAnytimePlanner(request.planner);
  const bool in_box = zos || (request.planner == kHdRrtStar && request.hd.in_box);
  const PlanningParams& params = request.params;

  PlanningResult result;
  result.seed = request.seed
                    ? *request.seed
                    : (static_cast<std::uint64_t>(std::random_device{}()) << 32) ^ std::random_device{}();
  CancellationToken job(cancel);
  job.SetTimeout(request.allowed_time);
  auto finish = [&](PlanningStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.total_seconds = Seconds(t0, Clock::now());
    return result;
  };
  auto stop_status = [&]() {
    return cancel != nullptr && cancel->IsCancelled() ? PlanningStatus::kCancelled : PlanningStatus::kTimeout;
  };

  // GroupPairs' precondition: the pairs the group cannot move are checked once, on the start.
  // NOTE: without margin (contact only). Those pairs keep their distance during the whole plan, so
  // the planning margin (padding against what happens between checked states of a motion) adds
  // nothing for them; and MADAR's open thumbs sit 0.59 mm from the palm (docs/madar.md), inside
  // any margin. The group's own pairs are checked at the planning margin by the query procedure.
  {
    collision::CollisionChecker all(world_);
    if (all.InCollision(request.start_state, *world_->AllPairs(), collision::Margin::kNone, allowed)) {
      const auto contacts =
          all.Contacts(request.start_state, *world_->AllPairs(), collision::Margin::kNone, allowed);
      return finish(PlanningStatus::kInvalidStart, "start_state in collision: " + DescribeContacts(contacts));
    }
  }

  // ---- query procedure (Section 4.2.2, Fig 4.3) ----
  const Clock::time_point tq = Clock::now();
  GroupChecker query_checker(world_, request.group, request.start_state, params.motion_resolution_rad,
                             allowed);
  const ConfigurationSet start_set =
      request.start_set.empty() ? ConfigurationSet::Single(model.GetGroupValues(group, request.start_state))
                                : request.start_set;
  std::mt19937_64 query_rng(MixSeed(result.seed, kQueryStream) ^ (result.seed << 32));
  // The list entries are evaluated on the pool, idle before the race (the same selection).
  QueryWorkers workers;
  workers.pool = &pool_;
  workers.make_checker = [&] {
    return std::make_unique<GroupChecker>(world_, request.group, request.start_state,
                                          params.motion_resolution_rad, allowed);
  };
  const QuerySelection selection = SelectQueries(start_set, request.goal, request.box.get(), params.query,
                                                 params.instances, query_checker, query_rng, job, &workers);
  result.query_seconds = Seconds(tq, Clock::now());
  result.query_collision_checks = query_checker.collision_checks() + selection.worker_collision_checks;
  result.collision_checks = result.query_collision_checks;
  result.num_valid_queries = selection.num_valid;
  result.num_query_attempts = selection.num_attempts;
  if (selection.queries.empty()) {
    if (cancel != nullptr && cancel->IsCancelled()) return finish(PlanningStatus::kCancelled, "cancelled");
    if (selection.start_set_empty && !selection.stopped) {
      return finish(PlanningStatus::kInvalidStart,
                    "no start candidate is valid" +
                        std::string(request.box ? " with a valid projection onto B_k" : ""));
    }
    if (selection.goal_set_empty && !selection.stopped) {
      return finish(
          PlanningStatus::kInvalidGoal,
          "no goal candidate is valid" + std::string(request.box ? " with a valid projection onto B_k" : ""));
    }
    if (job.ShouldStop()) return finish(stop_status(), "stopped while sampling queries");
    return finish(PlanningStatus::kNoValidQuery, "no query met conditions (a) and (b) after " +
                                                     std::to_string(selection.num_attempts) + " candidates");
  }

  // q_start -> q'_start + plan + q'_goal -> q_goal (Fig 4.3), shortcut on request, and its metrics.
  // For RRTConnect the plan's ends are q_start and q_goal themselves (up to the SO2 wrap of a
  // continuous joint).
  auto complete = [&](const Query& query, const std::vector<Eigen::VectorXd>& plan) {
    auto differs = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
      return (a - b).lpNorm<Eigen::Infinity>() > 1e-9;
    };
    std::vector<Eigen::VectorXd>& path = result.path;
    if (in_box) {
      path.push_back(query.start);
      for (const auto& q : plan) {
        if (differs(q, path.back())) path.push_back(q);
      }
      if (differs(query.goal, path.back())) path.push_back(query.goal);
    } else {
      path = plan;
      path.front() = query.start;
      if (request.planner != kHandArm) path.back() = query.goal;  // hand_arm: the goal it reached
    }
    if (request.shortcut.enabled) {
      const PathMetrics before =
          ComputePathMetrics(model, group, path, request.box.get(), params.motion_resolution_rad);
      std::mt19937_64 shortcut_rng(MixSeed(result.seed, kShortcutStream));
      result.shortcut =
          ShortcutPath(path, query_checker, request.box.get(), request.shortcut, shortcut_rng, &job);
      result.shortcut.fraction_in_box_before = before.fraction_in_box;
      result.collision_checks += result.shortcut.collision_checks;
    }
    result.metrics = ComputePathMetrics(model, group, path, request.box.get(), params.motion_resolution_rad);
    result.shortcut.fraction_in_box_after = request.shortcut.enabled ? result.metrics.fraction_in_box : -1.0;
    return finish(PlanningStatus::kSolved, "");
  };

  // ---- the direct motion (PlanningParams::try_direct_motion) ----
  // The first query is the one closest to B_k; its ends and their connections to B_k were checked
  // by the query procedure, so only the straight motion between the ends is left to check.
  if (params.try_direct_motion && (zos || request.planner == kRrtConnect)) {
    const Query& query = selection.queries.front();
    const Eigen::VectorXd& from = in_box ? query.start_in_box : query.start;
    const Eigen::VectorXd& to = in_box ? query.goal_in_box : query.goal;
    const std::int64_t checks_before = query_checker.collision_checks();
    const bool free = query_checker.CheckMotion(from, to, &job);
    result.collision_checks += query_checker.collision_checks() - checks_before;
    if (free && !job.ShouldStop()) {
      result.direct_motion = true;
      result.winning_query = 0;
      result.valid_motion_rate = 1.0;
      return complete(query, {from, to});
    }
  }

  // ---- the race ----
  const int n = params.instances;
  const int num_queries = static_cast<int>(selection.queries.size());
  const int budget = params.max_iterations > 0 ? params.max_iterations
                                               : (request.deterministic ? kDeterministicIterations : 0);
  std::vector<std::unique_ptr<CancellationToken>> tokens;
  tokens.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) tokens.push_back(std::make_unique<CancellationToken>(&job));
  std::vector<InstanceOutcome> outcomes(static_cast<std::size_t>(n));
  std::atomic<int> race_winner{-1};
  std::mutex best_mutex;
  int best = -1;  // deterministic mode: lowest successful index

  // One instance's planner, kept between the slices of a time-sliced race (below).
  struct Running {
    std::unique_ptr<GroupChecker> checker;
    const GroupValuesMap* map = nullptr;
    ob::SpaceInformationPtr si;
    ob::ProblemDefinitionPtr pdef;
    ob::PlannerPtr planner;
    HdRrtStar* hd_planner = nullptr;
    PlannerCounters* counters = nullptr;  // the tree planners (ZOS, chapter 5, the first-order ones)
    bool budget_in_condition = false;     // counters, but the budget is the termination condition's
    std::int64_t evaluations = 0;         // of the termination condition, over every slice
    std::int64_t slices = 0;
    bool done = false;  // solved, failed or stopped: no further slice
  };
  std::vector<Running> running(static_cast<std::size_t>(n));

  // Runs instance `index` for at most `slice` seconds (0: until it solves, fails or is stopped),
  // resuming its trees from the previous slice.
  auto run_instance = [&](std::size_t index, double slice) {
    const int i = static_cast<int>(index);
    InstanceOutcome& out = outcomes[index];
    InstanceReport& rep = out.report;
    Running& run = running[index];
    const Clock::time_point ts = Clock::now();
    CancellationToken& token = *tokens[index];
    auto note_stop = [&] {
      const Clock::time_point now = Clock::now();
      rep.search_seconds += Seconds(ts, now);
      const Clock::time_point stop_time = token.StopTime();
      if (stop_time != Clock::time_point::max() && !rep.stopped) {
        rep.stopped = true;
        rep.stop_latency_seconds = std::max(0.0, Seconds(stop_time, now));
      }
    };
    if (!run.planner) {
      rep.index = i;
      rep.seed = MixSeed(result.seed, static_cast<std::uint64_t>(i) + 1);
      rep.query = i % num_queries;
    }
    if (token.ShouldStop()) {
      run.done = true;
      note_stop();
      return;
    }
    const Query& query = selection.queries[static_cast<std::size_t>(rep.query)];
    if (!run.planner) {
      run.checker = std::make_unique<GroupChecker>(world_, request.group, request.start_state,
                                                   params.motion_resolution_rad, allowed);
      GroupChecker& checker = *run.checker;
      std::shared_ptr<ob::StateSpace> space;
      if (in_box) {
        auto bk = std::make_shared<BkStateSpace>(request.box, checker.continuous());
        run.map = bk.get();
        space = bk;
      } else {
        auto gs = std::make_shared<GroupStateSpace>(model, group);
        run.map = gs.get();
        space = gs;
      }
      const GroupValuesMap* map = run.map;
      SeedSamplers(*space, rep.seed);
      auto si = std::make_shared<ob::SpaceInformation>(space);
      si->setStateValidityChecker(std::make_shared<GroupValidityChecker>(si, *map, checker));
      si->setMotionValidator(std::make_shared<GroupMotionValidator>(si, *map, checker, &token));
      si->setup();
      ob::ScopedState<> start(space), goal(space);
      map->FromGroupValues(in_box ? query.start_in_box : query.start, start.get());
      map->FromGroupValues(in_box ? query.goal_in_box : query.goal, goal.get());
      auto pdef = std::make_shared<ob::ProblemDefinition>(si);
      pdef->setStartAndGoalStates(start, goal);

      ob::PlannerPtr planner;
      if (request.planner == kApproach) {
        auto p = MakeApproachPlanner(request, model, group, si, *map, static_cast<unsigned int>(budget));
        run.counters = p.get();
        planner = p;
      } else if (request.planner == kHandArm) {
        auto p = MakeHandArmPlanner(request, model, group, si, *map, *pdef, static_cast<unsigned int>(budget));
        run.counters = p.get();
        planner = p;
      } else if (anytime) {
        planner = MakeAnytimePlanner(request, world_, si, pdef, *map, in_box ? query.goal_in_box : query.goal,
                                     checker.continuous(), rep.seed, budget, &run.hd_planner);
      } else if (IsFirstOrderPlanner(request.planner)) {
        // Seed 0: the planner seeds its RNG from this instance's seeded sampler.
        planner = MakeFirstOrderPlanner(request.planner, si, request.synergy_tree, params.range, 0);
        run.counters = dynamic_cast<PlannerCounters*>(planner.get());  // not OMPL's VFRRT
        run.budget_in_condition = true;
      } else if (zos) {
        auto p = std::make_shared<ZosRrtConnect>(si);
        p->setRange(params.range);
        p->setMaxIterations(static_cast<unsigned int>(budget));
        run.counters = p.get();
        planner = p;
      } else {
        auto p = std::make_shared<og::RRTConnect>(si);
        if (params.range > 0) p->setRange(params.range);
        planner = p;
      }
      planner->setProblemDefinition(pdef);
      planner->setup();
      run.si = si;
      run.pdef = pdef;
      run.planner = planner;
    }
    const GroupValuesMap* map = run.map;
    const ob::SpaceInformationPtr& si = run.si;
    // The tree planners count their own iterations; RRTConnect's budget is its termination condition's
    // evaluations (one per iteration, plus one for the first goal of each solve()).
    const ob::PlannerTerminationCondition to_end = TerminationCondition(
        token,
        run.hd_planner != nullptr || (run.counters != nullptr && !run.budget_in_condition) ? 0 : budget,
        &run.evaluations);
    const Clock::time_point slice_end =
        slice > 0 ? ts + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(slice))
                  : Clock::time_point::max();
    const ob::PlannerTerminationCondition ptc =
        slice > 0 ? ob::PlannerTerminationCondition([&] { return to_end() || Clock::now() >= slice_end; })
                  : to_end;
    const ob::PlannerStatus status = run.planner->solve(ptc);
    ++run.slices;
    rep.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
    // A slice that ran out resumes in the next round; anything else ends the instance.
    run.done = rep.solved || slice <= 0 || token.ShouldStop() || Clock::now() < slice_end ||
               !(status == ob::PlannerStatus::TIMEOUT || status == ob::PlannerStatus::APPROXIMATE_SOLUTION);
    if (run.counters != nullptr) {
      // Growth statistics are per solve(): summed over the slices.
      rep.iterations += static_cast<std::int64_t>(run.counters->iterations());
      rep.tree_nodes = static_cast<std::int64_t>(run.counters->tree_nodes());
    } else if (run.hd_planner != nullptr) {
      rep.iterations = static_cast<std::int64_t>(run.hd_planner->iterations());
      rep.tree_nodes = static_cast<std::int64_t>(run.hd_planner->tree_nodes());
      rep.first_solution_seconds = run.hd_planner->first_solution_seconds();
    } else {
      rep.iterations = std::max<std::int64_t>(0, run.evaluations - run.slices);
      ob::PlannerData data(si);
      run.planner->getPlannerData(data);
      rep.tree_nodes = data.numVertices();
    }
    rep.collision_checks = run.checker->collision_checks();
    rep.valid_motions = static_cast<std::int64_t>(si->getMotionValidator()->getValidMotionCount());
    rep.invalid_motions = static_cast<std::int64_t>(si->getMotionValidator()->getInvalidMotionCount());
    if (rep.solved) {
      auto& path = static_cast<og::PathGeometric&>(*run.pdef->getSolutionPath());
      Eigen::VectorXd q(map->group_size());
      for (const ob::State* s : path.getStates()) {
        map->ToGroupValues(s, q);
        out.plan.push_back(q);
      }
      if (anytime) {
        rep.cost = path.cost(run.pdef->getOptimizationObjective()).value();
        // The lowest cost wins after every instance returned; reaching the cost target ends the race.
        if (!request.deterministic && params.cost_target > 0 && rep.cost < params.cost_target) {
          for (int j = 0; j < n; ++j) {
            if (j != i) tokens[static_cast<std::size_t>(j)]->Cancel();
          }
        }
      } else if (!request.deterministic) {
        int expected = -1;
        if (race_winner.compare_exchange_strong(expected, i)) {
          for (int j = 0; j < n; ++j) {
            if (j != i) tokens[static_cast<std::size_t>(j)]->Cancel();
          }
        }
      } else {
        std::lock_guard<std::mutex> lock(best_mutex);
        if (best < 0 || i < best) best = i;
        for (int j = i + 1; j < n; ++j) tokens[static_cast<std::size_t>(j)]->Cancel();
      }
    }
    note_stop();
    if (rep.solved) {
      rep.stopped = false;
      rep.stop_latency_seconds = -1.0;
    }
  };
  auto run_job = [&](std::size_t count, const std::function<void(std::size_t)>& task) {
    pool_.RunJob(count, [&](std::size_t k) {
      try {
        task(k);
      } catch (...) {
        // One failing instance must not leave the others running until the deadline.
        for (auto& t : tokens) t->Cancel();
        throw;
      }
    });
  };

  const Clock::time_point tr = Clock::now();
  // More instances than the pool runs at once: a time-sliced race (docs/planning.md, "Racing"),
  // as the operating system would share the thesis's n_c threads between its cores. Every
  // instance runs a slice in turn, resuming its trees, the slices doubling from 5 ms to 80 ms, so
  // that instances whose queries are hard cannot hold the workers until the deadline while the
  // others wait. Only for the planners whose solve() resumes exactly where the previous one stopped
  // (RRTConnect, ZOS-RRTConnect, the modified VF-RRT, FOS-KPIECE, FOS-BKPIECE; not OMPL's VFRRT,
  // which re-estimates its field norm from the sampler in every solve()) and when the budget is
  // time alone.
  const std::size_t concurrent = pool_.IsWorkerThread() ? 1 : pool_.size();
  const bool resumes = request.planner == kRrtConnect || zos || request.planner == kVfRrt ||
                       request.planner == kFosKpiece || request.planner == kFosBkpiece;
  const bool sliced = !request.deterministic && !anytime && budget == 0 && resumes &&
                      static_cast<std::size_t>(n) > concurrent;
  if (!sliced) {
    run_job(static_cast<std::size_t>(n), [&](std::size_t index) { run_instance(index, 0.0); });
  } else {
    std::vector<std::size_t> live(static_cast<std::size_t>(n));
    for (std::size_t k = 0; k < live.size(); ++k) live[k] = k;
    double slice = kFirstSliceSeconds;
    while (!live.empty()) {
      run_job(live.size(), [&](std::size_t k) { run_instance(live[k], slice); });
      live.erase(std::remove_if(live.begin(), live.end(), [&](std::size_t k) { return running[k].done; }),
                 live.end());
      if (race_winner.load() >= 0 || job.ShouldStop()) break;
      slice = std::min(2.0 * slice, kMaxSliceSeconds);
    }
    // Instances paused between slices when the race ended: stopped at once, using no worker.
    for (std::size_t k : live) {
      InstanceReport& rep = outcomes[k].report;
      if (!rep.solved && !rep.stopped) {
        rep.stopped = true;
        rep.stop_latency_seconds = 0.0;
      }
    }
  }
  result.search_seconds = Seconds(tr, Clock::now());

  for (const auto& o : outcomes) {
    result.collision_checks += o.report.collision_checks;
    result.instances.push_back(o.report);
  }
  int winner = request.deterministic ? best : race_winner.load();
  if (anytime) {
    winner = -1;  // lowest cost, ties to the lowest index
    for (int i = 0; i < n; ++i) {
      const InstanceReport& r = outcomes[static_cast<std::size_t>(i)].report;
      if (r.solved && (winner < 0 || r.cost < outcomes[static_cast<std::size_t>(winner)].report.cost))
        winner = i;
    }
  }
  if (winner < 0) {
    if (cancel != nullptr && cancel->IsCancelled()) return finish(PlanningStatus::kCancelled, "cancelled");
    if (job.IsExpired()) return finish(PlanningStatus::kTimeout, "no instance succeeded before the deadline");
    return finish(PlanningStatus::kNotSolved, "every instance used its iteration budget (" +
                                                  std::to_string(budget) + ") without success");
  }
  const InstanceOutcome& win = outcomes[static_cast<std::size_t>(winner)];
  const Query& query = selection.queries[static_cast<std::size_t>(win.report.query)];
  result.winning_instance = winner;
  result.winning_seed = win.report.seed;
  result.winning_query = win.report.query;
  result.cost = win.report.cost;
  result.iterations = win.report.iterations;
  result.tree_nodes = win.report.tree_nodes;
  if (win.report.valid_motions + win.report.invalid_motions > 0) {
    result.valid_motion_rate = static_cast<double>(win.report.valid_motions) /
                               static_cast<double>(win.report.valid_motions + win.report.invalid_motions);
  }

  return complete(query, win.plan);
}

PathMetrics ComputePathMetrics(const robot::RobotModel& model, const robot::Group& group,
                               const std::vector<Eigen::VectorXd>& path, const synergy::SynergyBox* box,
                               double resolution_rad) {
  PathMetrics m;
  const std::size_t n = group.variables.size();
  std::vector<bool> continuous(n);
  for (std::size_t i = 0; i < n; ++i) {
    continuous[i] = model.variables()[group.variables[i]].topology == robot::Topology::kContinuous;
  }
  auto delta = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b, std::size_t i) {
    const double d = b[static_cast<Eigen::Index>(i)] - a[static_cast<Eigen::Index>(i)];
    return continuous[i] ? WrapToPi(d) : d;
  };
  std::int64_t inside = 0, total = 0;
  auto sample = [&](const Eigen::VectorXd& q) {
    ++total;
    if (box->Contains(AlignToBox(q, *box, continuous), 1e-6)) ++inside;
  };
  for (std::size_t s = 0; s + 1 < path.size(); ++s) {
    double largest = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double d = std::abs(delta(path[s], path[s + 1], i));
      m.joint_motion_rad += d;
      largest = std::max(largest, d);
    }
    if (box != nullptr) {
      const int steps = std::max(1, static_cast<int>(std::ceil(largest / resolution_rad)));
      Eigen::VectorXd q(static_cast<Eigen::Index>(n));
      for (int k = 0; k < steps; ++k) {
        const double t = static_cast<double>(k) / steps;
        for (std::size_t i = 0; i < n; ++i) {
          q[static_cast<Eigen::Index>(i)] =
              path[s][static_cast<Eigen::Index>(i)] + t * delta(path[s], path[s + 1], i);
        }
        sample(q);
      }
    }
  }
  if (box != nullptr && !path.empty()) {
    sample(path.back());
    m.fraction_in_box = static_cast<double>(inside) / static_cast<double>(total);
  }
  return m;
}

}  // namespace synergos::planning
