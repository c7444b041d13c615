#include "server/goals.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>

#include "core/common/error.h"
#include "core/ik/ur5.h"
#include "core/planning/thread_pool.h"
#include "core/robot/kinematics.h"
#include "core/tasks/random.h"
#include "core/tasks/sampling.h"
#include "core/tasks/task_file.h"
#include "server/convert.h"

namespace synergos::server {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;

const robot::Group* FindGroupOrNull(const robot::RobotModel& robot, const std::string& name) {
  for (const robot::Group& g : robot.groups()) {
    if (g.name == name) return &g;
  }
  return nullptr;
}

// The arm's variables in chain order (joints are sorted parents first).
std::vector<int> ArmChain(const robot::RobotModel& robot, const std::string& side) {
  std::vector<int> vars = robot.FindGroup(side + "_arm").variables;
  std::sort(vars.begin(), vars.end(), [&](int a, int b) {
    return robot.variables()[static_cast<std::size_t>(a)].joint <
           robot.variables()[static_cast<std::size_t>(b)].joint;
  });
  return vars;
}

// The 2π copy of `value` nearest to `target` inside [lower, upper].
double NearestCopy(double value, double target, double lower, double upper) {
  double best = value, best_d = std::abs(value - target);
  for (int k = -3; k <= 3; ++k) {
    const double c = value + k * kTwoPi;
    if (c < lower - 1e-12 || c > upper + 1e-12) continue;
    if (std::abs(c - target) < best_d) {
      best = c;
      best_d = std::abs(c - target);
    }
  }
  return best;
}

}  // namespace

std::vector<std::string> GroupArms(const robot::RobotModel& robot, const robot::Group& group) {
  std::vector<std::string> sides;
  for (const char* side : {"left", "right"}) {
    const robot::Group* arm = FindGroupOrNull(robot, std::string(side) + "_arm");
    if (arm == nullptr) continue;
    const bool contained = std::all_of(arm->variables.begin(), arm->variables.end(), [&](int v) {
      return std::find(group.variables.begin(), group.variables.end(), v) != group.variables.end();
    });
    if (contained) sides.push_back(side);
  }
  return sides;
}

std::string ArmOfLink(const robot::RobotModel& robot, const std::string& link, const std::string& field) {
  int id = -1;
  try {
    id = robot.FindLink(link);
  } catch (const NotFound&) {
    throw NotFound(field + ": no link '" + link + "' in robot '" + robot.name() + "'");
  }
  for (const char* side : {"left", "right"}) {
    if (IsCarriedBy(robot, id, robot.FindLink(std::string(side) + "_flange"))) return side;
  }
  throw InvalidArgument(field,
                        "expected a link carried by 'left_flange' or 'right_flange', got '" + link + "'");
}

namespace {

// One arm's IK data, looked up once: its variables in chain order, the link its IK frame is based
// on, and its joint limits.
struct ArmIk {
  std::string side;
  std::vector<int> vars;
  int base_link = -1;
  ik::Vector6d lower, upper;
};

ArmIk MakeArmIk(const robot::RobotModel& robot, const std::string& side) {
  ArmIk a;
  a.side = side;
  a.vars = ArmChain(robot, side);
  a.base_link = robot.FindLink(side + "_arm_base_link");
  for (int j = 0; j < 6; ++j) {
    const robot::Variable& v =
        robot.variables()[static_cast<std::size_t>(a.vars[static_cast<std::size_t>(j)])];
    a.lower[j] = v.limits.lower;
    a.upper[j] = v.limits.upper;
  }
  return a;
}

// The IK solutions of one arm for a world flange pose, each joint the 2π copy nearest to `state`'s
// value, nearest to `state` first. False (and `reason`) when none lies within the limits.
bool SolveArm(const ArmIk& arm, const Eigen::Isometry3d& world_arm_base,
              const Eigen::Isometry3d& world_flange, const Eigen::VectorXd& state,
              std::vector<ik::Vector6d>& out, std::string* reason) {
  Eigen::Isometry3d local = world_arm_base.inverse() * world_flange;
  local.linear() = Eigen::Quaterniond(local.linear()).normalized().toRotationMatrix();
  ik::Ur5IkOptions options;
  ik::Vector6d seed;
  for (int j = 0; j < 6; ++j) seed[j] = state[arm.vars[static_cast<std::size_t>(j)]];
  options.lower = arm.lower;
  options.upper = arm.upper;
  options.seed = seed;
  const ik::Ur5IkResult result = ik::SolveUr5Ik(local, options);
  if (result.status != ik::Ur5IkStatus::kSolved || result.solutions.empty()) {
    if (reason != nullptr) {
      *reason = arm.side + "_flange: " +
                (result.status == ik::Ur5IkStatus::kOutsideLimits
                     ? "the pose is reachable, but no solution lies within the joint limits"
                     : "no configuration of '" + arm.side + "_arm' reaches the pose");
    }
    return false;
  }
  std::vector<std::pair<double, ik::Vector6d>> ranked;
  ranked.reserve(result.solutions.size());
  for (ik::Ur5IkSolution s : result.solutions) {
    for (int j = 0; j < 6; ++j) s.q[j] = NearestCopy(s.q[j], seed[j], options.lower[j], options.upper[j]);
    ranked.emplace_back((s.q - seed).squaredNorm(), s.q);
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  out.clear();
  for (const auto& r : ranked) out.push_back(r.second);
  return true;
}

// The combinations of the arms' solutions (arm 0's index fastest), ranked by the summed squared
// distance to `state` (ties in enumeration order), at most `max_results`: each combination as its
// arms' solution indices, `arms.size()` entries per combination.
std::vector<std::size_t> RankCombinations(const std::vector<const ArmIk*>& arms,
                                          const std::vector<std::vector<ik::Vector6d>>& q,
                                          const Eigen::VectorXd& state, std::size_t max_results) {
  std::size_t total = 1;
  for (const auto& s : q) total *= s.size();
  std::vector<std::pair<double, std::size_t>> ranked;
  ranked.reserve(total);
  std::vector<std::size_t> index(arms.size(), 0);
  for (std::size_t id = 0; id < total; ++id) {
    // Summed in the same order as a full state's coordinates were (arm by arm, joint by joint).
    double d = 0.0;
    for (std::size_t a = 0; a < arms.size(); ++a) {
      const ik::Vector6d& v = q[a][index[a]];
      for (int j = 0; j < 6; ++j) {
        const double diff = v[j] - state[arms[a]->vars[static_cast<std::size_t>(j)]];
        d += diff * diff;
      }
    }
    ranked.emplace_back(d, id);
    for (std::size_t a = 0; a < arms.size(); ++a) {
      if (++index[a] < q[a].size()) break;
      index[a] = 0;
    }
  }
  // Ties in enumeration order: the order of a stable sort by distance, without its buffer. Only
  // the first `max_results` are ordered.
  const std::size_t n = std::min(max_results, ranked.size());
  const auto by_distance = [](const auto& x, const auto& y) {
    return x.first < y.first || (x.first == y.first && x.second < y.second);
  };
  if (n == 1) {
    std::iter_swap(ranked.begin(), std::min_element(ranked.begin(), ranked.end(), by_distance));
  } else {
    std::partial_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(n), ranked.end(),
                      by_distance);
  }
  std::vector<std::size_t> out;
  out.reserve(n * arms.size());
  for (std::size_t r = 0; r < n; ++r) {
    std::size_t id = ranked[r].second;
    for (std::size_t a = 0; a < arms.size(); ++a) {
      out.push_back(id % q[a].size());
      id /= q[a].size();
    }
  }
  return out;
}

// `state` with each arm's joints set to combination `combo` (arms.size() solution indices).
void SetCombination(const std::vector<const ArmIk*>& arms, const std::vector<std::vector<ik::Vector6d>>& q,
                    const std::size_t* combo, Eigen::VectorXd& state) {
  for (std::size_t a = 0; a < arms.size(); ++a) {
    const ik::Vector6d& v = q[a][combo[a]];
    for (int j = 0; j < 6; ++j) state[arms[a]->vars[static_cast<std::size_t>(j)]] = v[j];
  }
}

}  // namespace

std::vector<Eigen::VectorXd> SolveFlangeTargets(const robot::RobotModelPtr& model,
                                                const std::vector<FlangeTarget>& targets,
                                                const Eigen::VectorXd& state, std::size_t max_results,
                                                std::string* reason) {
  const robot::RobotModel& robot = *model;
  robot::Kinematics kin(model);
  const std::vector<Eigen::Isometry3d>& poses = kin.ComputeLinkPoses(state);
  std::vector<ArmIk> info;
  info.reserve(targets.size());
  std::vector<const ArmIk*> arms;
  std::vector<std::vector<ik::Vector6d>> q(targets.size());
  for (std::size_t t = 0; t < targets.size(); ++t) {
    info.push_back(MakeArmIk(robot, targets[t].side));
    arms.push_back(&info.back());
    if (!SolveArm(info.back(), poses[static_cast<std::size_t>(info.back().base_link)],
                  targets[t].world_flange, state, q[t], reason)) {
      return {};
    }
  }
  const std::vector<std::size_t> combos = RankCombinations(arms, q, state, max_results);
  std::vector<Eigen::VectorXd> out;
  const std::size_t n = arms.empty() ? 1 : combos.size() / arms.size();
  for (std::size_t r = 0; r < n && r < max_results; ++r) {
    Eigen::VectorXd s = state;
    SetCombination(arms, q, combos.data() + r * arms.size(), s);
    out.push_back(std::move(s));
  }
  return out;
}

FlangeTarget FlangeTargetOfLink(const robot::RobotModelPtr& model, const scene::Scene& scene,
                                const std::string& link, const Eigen::Isometry3d& pose,
                                const std::string& frame, const Eigen::VectorXd& state,
                                const std::string& field) {
  const robot::RobotModel& robot = *model;
  FlangeTarget t;
  t.side = ArmOfLink(robot, link, field + ".link");
  Eigen::Isometry3d world_from_frame = Eigen::Isometry3d::Identity();
  if (!frame.empty() && frame != "world") {
    if (const scene::ObjectPtr object = scene.FindObject(frame)) {
      world_from_frame = object->pose;
    } else {
      try {
        world_from_frame = scene.FramePose(frame);
      } catch (const NotFound&) {
        throw NotFound(field + ".frame: no frame or object '" + frame + "' in scene '" + scene.name() + "'");
      }
    }
  }
  robot::Kinematics kin(model);
  const std::vector<Eigen::Isometry3d>& poses = kin.ComputeLinkPoses(state);
  const Eigen::Isometry3d flange_from_link =
      poses[static_cast<std::size_t>(robot.FindLink(t.side + "_flange"))].inverse() *
      poses[static_cast<std::size_t>(robot.FindLink(link))];
  t.world_flange = world_from_frame * pose * flange_from_link.inverse();
  return t;
}

namespace {

// One solved set of one draw: no hand target (the state's group values), a configuration, or
// skipped (with the reason).
struct SetOutcome {
  enum class Kind { kNoTargets, kSolved, kSkipped } kind = Kind::kSkipped;
  Eigen::VectorXd q;
  std::string reason;
};

// The per-draw solver of SampleTaskSets: read-only setup shared by every worker, scratch and the
// accept tests its own.
class DrawSolver {
 public:
  struct Setup {
    const robot::RobotModel* robot = nullptr;
    const robot::Group* group = nullptr;
    std::vector<std::string> arms;
    std::vector<ArmIk> arm_ik;
    std::vector<Eigen::Isometry3d> world_arm_base;
    Eigen::Isometry3d world_from_base = Eigen::Isometry3d::Identity();
    // The state whose targeted arms hold the branch reference, per set of targeted arms (bit k:
    // arm_ik[k]).
    std::vector<Eigen::VectorXd> nearest_to;
  };

  // The tests are used by reference (on the calling thread the caller's own functions, not copies).
  DrawSolver(const Setup& setup, const std::function<bool(const Eigen::VectorXd&)>& accept,
             const std::function<bool(const std::string&, const Eigen::VectorXd&)>& accept_arm)
      : setup_(setup), accept_(accept), accept_arm_(accept_arm) {}

  static bool Needs(const tasks::ConstraintSet& set, tasks::Hand hand) {
    return set.hand(hand).kind != tasks::HandRequirement::Kind::kNone;
  }

  SetOutcome Solve(const tasks::SetPoses& poses, const tasks::ConstraintSet& set) {
    const Setup& su = setup_;
    const robot::RobotModel& robot = *su.robot;
    SetOutcome out;
    targeted_.clear();
    which_.clear();
    world_flange_.clear();
    std::size_t mask = 0;
    for (tasks::Hand hand : {tasks::Hand::kLeft, tasks::Hand::kRight}) {
      if (!Needs(set, hand) || !poses.hand(hand).present) continue;
      const std::size_t k = static_cast<std::size_t>(
          std::find(su.arms.begin(), su.arms.end(), tasks::HandName(hand)) - su.arms.begin());
      targeted_.push_back(&su.arm_ik[k]);
      which_.push_back(k);
      mask |= std::size_t{1} << k;
      world_flange_.push_back(su.world_from_base * poses.hand(hand).flange_in_base);
    }
    if (targeted_.empty()) {
      out.kind = SetOutcome::Kind::kNoTargets;
      return out;
    }
    // The reference differs from the state in the targeted arms only, whose joints the IK
    // replaces: the base (and so the world targets) and every other coordinate are the state's.
    const Eigen::VectorXd& reference = su.nearest_to[mask];
    q_.resize(targeted_.size());
    for (std::size_t a = 0; a < targeted_.size(); ++a) {
      if (!SolveArm(*targeted_[a], su.world_arm_base[which_[a]], world_flange_[a], reference, q_[a],
                    &out.reason)) {
        return out;
      }
    }
    const auto& accept = accept_;
    const auto& accept_arm = accept_arm_;
    // Of every combination of the arms' solutions, nearest to the reference first, the first one
    // `accept` takes. A combination holding a solution that `accept_arm` rejected is skipped: the
    // caller guarantees that `accept` would reject it too.
    const std::vector<std::size_t> combos =
        RankCombinations(targeted_, q_, reference, accept ? std::size_t{64} : std::size_t{1});
    const bool prune = accept && accept_arm && targeted_.size() > 1;
    if (prune) {
      arm_verdict_.resize(targeted_.size());
      for (std::size_t a = 0; a < targeted_.size(); ++a) arm_verdict_[a].assign(q_[a].size(), 0);
    }
    candidate_ = reference;
    for (std::size_t c = 0; c < combos.size(); c += targeted_.size()) {
      const std::size_t* combo = combos.data() + c;
      if (prune) {
        bool rejected = false;
        for (std::size_t a = 0; a < targeted_.size() && !rejected; ++a)
          rejected = arm_verdict_[a][combo[a]] < 0;
        if (rejected) continue;
      }
      SetCombination(targeted_, q_, combo, candidate_);
      if (!accept || accept(candidate_)) {
        out.kind = SetOutcome::Kind::kSolved;
        out.q = robot.GetGroupValues(*su.group, candidate_);
        return out;
      }
      if (prune) {
        // Until one arm explains the rejection (an arm whose verdict is left unknown is asked when
        // a later rejected combination holds its solution).
        for (std::size_t a = 0; a < targeted_.size(); ++a) {
          signed char& v = arm_verdict_[a][combo[a]];
          if (v == 0) v = accept_arm(targeted_[a]->side, candidate_) ? 1 : -1;
          if (v < 0) break;
        }
      }
    }
    out.reason = "no IK solution accepted";
    return out;
  }

 private:
  const Setup& setup_;
  const std::function<bool(const Eigen::VectorXd&)>& accept_;
  const std::function<bool(const std::string&, const Eigen::VectorXd&)>& accept_arm_;
  std::vector<const ArmIk*> targeted_;
  std::vector<std::size_t> which_;
  std::vector<Eigen::Isometry3d> world_flange_;
  std::vector<std::vector<ik::Vector6d>> q_;
  std::vector<std::vector<signed char>>
      arm_verdict_;  // per targeted arm and solution: 0 unknown, 1 kept, -1 rejected
  Eigen::VectorXd candidate_;
};

// Fewest draws worth a second thread (each extra worker builds its own tests).
constexpr int kMinParallelDraws = 8;

}  // namespace

TaskSets SampleTaskSets(const robot::RobotModelPtr& model, const robot::Group& group, const tasks::Task& task,
                        const Eigen::VectorXd& state, int draws, std::uint64_t seed,
                        const Eigen::VectorXd* branch_reference,
                        const std::function<bool(const Eigen::VectorXd&)>& accept,
                        const std::function<bool(const std::string&, const Eigen::VectorXd&)>& accept_arm,
                        const SamplingWorkers* workers) {
  const robot::RobotModel& robot = *model;
  DrawSolver::Setup setup;
  setup.robot = &robot;
  setup.group = &group;
  setup.arms = GroupArms(robot, group);
  robot::Kinematics kin(model);
  const std::vector<Eigen::Isometry3d>& link_poses = kin.ComputeLinkPoses(state);
  setup.world_from_base = link_poses[static_cast<std::size_t>(robot.FindLink("base_link"))];
  // Looked up once: the arms' IK data and the world poses of their bases, which no arm joint moves
  // (so they are the same for `state` and for the branch reference below).
  for (const std::string& side : setup.arms) {
    setup.arm_ik.push_back(MakeArmIk(robot, side));
    setup.world_arm_base.push_back(link_poses[static_cast<std::size_t>(setup.arm_ik.back().base_link)]);
  }
  for (const tasks::ConstraintSet* set : {&task.start, &task.goal}) {
    for (tasks::Hand hand : {tasks::Hand::kLeft, tasks::Hand::kRight}) {
      const std::string side = tasks::HandName(hand);
      if (DrawSolver::Needs(*set, hand) &&
          std::find(setup.arms.begin(), setup.arms.end(), side) == setup.arms.end()) {
        throw InvalidArgument("group", "task '" + task.name + "' moves the " + side + " arm; group '" +
                                           group.name + "' does not contain '" + side +
                                           "_arm' (use e.g. 'arms')");
      }
    }
  }
  if (branch_reference != nullptr && branch_reference->size() != state.size()) {
    throw InvalidArgument("branch_reference", "expected a full state of " + std::to_string(state.size()) +
                                                  " coordinates, got " +
                                                  std::to_string(branch_reference->size()));
  }
  setup.nearest_to.resize(std::size_t{1} << setup.arm_ik.size());
  for (std::size_t mask = 0; mask < setup.nearest_to.size(); ++mask) {
    Eigen::VectorXd& reference = setup.nearest_to[mask];
    reference = state;
    if (branch_reference == nullptr) continue;
    for (std::size_t k = 0; k < setup.arm_ik.size(); ++k) {
      if ((mask >> k & 1) == 0) continue;
      for (int v : setup.arm_ik[k].vars) reference[v] = (*branch_reference)[v];
    }
  }

  // The draws' poses, in order (one generator), then each draw's start and goal solved.
  tasks::TaskRng rng(seed);
  std::vector<tasks::TaskPoses> poses;
  poses.reserve(static_cast<std::size_t>(std::max(draws, 0)));
  for (int i = 0; i < draws; ++i) poses.push_back(tasks::SampleTaskPoses(task, rng));
  const std::size_t jobs = 2 * poses.size();
  std::vector<SetOutcome> outcomes(jobs);
  auto solve = [&](DrawSolver& solver, std::size_t k) {
    const tasks::TaskPoses& p = poses[k / 2];
    outcomes[k] = k % 2 == 0 ? solver.Solve(p.start, task.start) : solver.Solve(p.goal, task.goal);
  };
  const std::size_t threads = workers == nullptr || workers->pool == nullptr || !workers->make_tests ||
                                      workers->pool->IsWorkerThread() || draws < kMinParallelDraws
                                  ? 1
                                  : workers->pool->size();
  if (threads < 2) {
    DrawSolver solver(setup, accept, accept_arm);
    for (std::size_t k = 0; k < jobs; ++k) solve(solver, k);
  } else {
    std::vector<SamplingTests> extra;
    for (std::size_t t = 1; t < threads; ++t) extra.push_back(workers->make_tests());
    std::atomic<std::size_t> next{0};
    workers->pool->RunJob(threads, [&](std::size_t t) {
      DrawSolver solver(setup, t == 0 ? accept : extra[t - 1].accept,
                        t == 0 ? accept_arm : extra[t - 1].accept_arm);
      for (std::size_t k = next.fetch_add(1); k < jobs; k = next.fetch_add(1)) solve(solver, k);
    });
  }

  TaskSets sets;
  const Eigen::VectorXd fixed = robot.GetGroupValues(group, state);
  for (std::size_t k = 0; k < jobs; ++k) {
    SetOutcome& o = outcomes[k];
    std::vector<Eigen::VectorXd>& out = k % 2 == 0 ? sets.start : sets.goal;
    switch (o.kind) {
      case SetOutcome::Kind::kNoTargets:
        if (out.empty()) out.push_back(fixed);
        break;
      case SetOutcome::Kind::kSolved:
        out.push_back(std::move(o.q));
        break;
      case SetOutcome::Kind::kSkipped:
        ++(k % 2 == 0 ? sets.unreachable_start : sets.unreachable_goal);
        if (sets.first_reason.empty()) sets.first_reason = o.reason;
        break;
    }
    if (k % 2 == 1) ++sets.draws;
  }
  return sets;
}

tasks::Task LoadNamedTask(const std::string& robots_dir, const std::string& robot, const std::string& name,
                          const std::string& field) {
  const bool ok = !name.empty() && name.size() <= 128 && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  if (!ok)
    throw InvalidArgument(field, "expected a task name of [A-Za-z0-9_-], got '" + name.substr(0, 160) + "'");
  const std::filesystem::path path = std::filesystem::path(robots_dir) / robot / "tasks" / (name + ".json");
  if (!std::filesystem::exists(path)) {
    std::string known;
    for (const std::string& f :
         tasks::ListTaskFiles((std::filesystem::path(robots_dir) / robot / "tasks").string())) {
      known += (known.empty() ? "" : ", ") + std::filesystem::path(f).stem().string();
    }
    throw NotFound(field + ": no task '" + name + "' (known: " + known + ")");
  }
  return tasks::LoadTask(path.string());
}

}  // namespace synergos::server
