#include "tests/bench/reference_queries.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "core/common/angles.h"
#include "core/common/check.h"
#include "core/common/error.h"
#include "core/ik/ur5.h"
#include "core/robot/kinematics.h"
#include "core/tasks/random.h"
#include "core/tasks/sampling.h"

namespace synergos::bench {
namespace {

using planning::CancellationToken;
using planning::ConfigurationSet;
using planning::GroupChecker;
using planning::Query;
using planning::QueryParams;
using planning::QuerySelection;

constexpr double kTwoPi = 2.0 * M_PI;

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

std::vector<Eigen::VectorXd> PlainSolveFlangeTargets(const robot::RobotModelPtr& model,
                                                     const std::vector<server::FlangeTarget>& targets,
                                                     const Eigen::VectorXd& state, std::size_t max_results,
                                                     std::string* reason) {
  const robot::RobotModel& robot = *model;
  robot::Kinematics kin(model);
  const std::vector<Eigen::Isometry3d> poses = kin.ComputeLinkPoses(state);
  struct ArmSolutions {
    std::vector<int> vars;
    std::vector<ik::Vector6d> q;  // nearest to the state first
  };
  std::vector<ArmSolutions> arms;
  for (const server::FlangeTarget& t : targets) {
    ArmSolutions a;
    a.vars = ArmChain(robot, t.side);
    const int arm_base = robot.FindLink(t.side + "_arm_base_link");
    Eigen::Isometry3d local = poses[static_cast<std::size_t>(arm_base)].inverse() * t.world_flange;
    local.linear() = Eigen::Quaterniond(local.linear()).normalized().toRotationMatrix();
    ik::Ur5IkOptions options;
    ik::Vector6d seed;
    for (int j = 0; j < 6; ++j) {
      const robot::Variable& v =
          robot.variables()[static_cast<std::size_t>(a.vars[static_cast<std::size_t>(j)])];
      options.lower[j] = v.limits.lower;
      options.upper[j] = v.limits.upper;
      seed[j] = state[a.vars[static_cast<std::size_t>(j)]];
    }
    options.seed = seed;
    const ik::Ur5IkResult result = ik::SolveUr5Ik(local, options);
    if (result.status != ik::Ur5IkStatus::kSolved || result.solutions.empty()) {
      if (reason != nullptr) {
        *reason = t.side + "_flange: " +
                  (result.status == ik::Ur5IkStatus::kOutsideLimits
                       ? "the pose is reachable, but no solution lies within the joint limits"
                       : "no configuration of '" + t.side + "_arm' reaches the pose");
      }
      return {};
    }
    std::vector<std::pair<double, ik::Vector6d>> ranked;
    for (ik::Ur5IkSolution s : result.solutions) {
      for (int j = 0; j < 6; ++j) s.q[j] = NearestCopy(s.q[j], seed[j], options.lower[j], options.upper[j]);
      ranked.emplace_back((s.q - seed).squaredNorm(), s.q);
    }
    std::stable_sort(ranked.begin(), ranked.end(),
                     [](const auto& x, const auto& y) { return x.first < y.first; });
    for (const auto& r : ranked) a.q.push_back(r.second);
    arms.push_back(std::move(a));
  }
  // Every combination, ranked by the summed distance to the state.
  std::vector<std::pair<double, Eigen::VectorXd>> all;
  std::vector<std::size_t> index(arms.size(), 0);
  for (;;) {
    Eigen::VectorXd s = state;
    double d = 0.0;
    for (std::size_t a = 0; a < arms.size(); ++a) {
      const ik::Vector6d& q = arms[a].q[index[a]];
      for (int j = 0; j < 6; ++j) {
        const int v = arms[a].vars[static_cast<std::size_t>(j)];
        d += (q[j] - state[v]) * (q[j] - state[v]);
        s[v] = q[j];
      }
    }
    all.emplace_back(d, std::move(s));
    std::size_t a = 0;
    for (; a < arms.size(); ++a) {
      if (++index[a] < arms[a].q.size()) break;
      index[a] = 0;
    }
    if (a == arms.size()) break;
  }
  std::stable_sort(all.begin(), all.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<Eigen::VectorXd> out;
  for (std::size_t i = 0; i < all.size() && i < max_results; ++i) out.push_back(std::move(all[i].second));
  return out;
}

struct Candidate {
  bool valid = false;
  Eigen::VectorXd q, q_box;
  double distance = 0.0;
};

class CandidateEvaluator {
 public:
  CandidateEvaluator(const synergy::SynergyBox* box, const QueryParams& params, GroupChecker& checker)
      : box_(box), params_(params), checker_(checker) {}

  Candidate Evaluate(const Eigen::VectorXd& q, const std::string& field) {
    RequireSize(q.size(), checker_.size(), field);
    RequireFinite(q, field);
    Candidate c;
    c.q = q;
    c.q_box = q;
    if (!checker_.IsValid(q)) return c;
    if (box_ != nullptr) {
      const Eigen::VectorXd aligned = planning::AlignToBox(q, *box_, checker_.continuous());
      c.q_box = box_->Project(aligned);
      c.distance = (aligned - c.q_box).norm();
      if (c.distance > params_.max_box_distance) return c;
      // Condition (b): q' and the segment q -> q' collision-free. The segment is checked from q (a
      // valid state) towards q'; validity is symmetric, so it also serves q'_goal -> q_goal.
      if (c.distance > 1e-12 && !(checker_.IsValid(c.q_box) && checker_.CheckMotion(q, c.q_box))) {
        return c;
      }
    }
    c.valid = true;
    return c;
  }

 private:
  const synergy::SynergyBox* box_;
  const QueryParams& params_;
  GroupChecker& checker_;
};

// Reproducible across standard libraries (std::uniform_int_distribution is not).
std::size_t UniformIndex(std::mt19937_64& rng, std::size_t n) {
  return static_cast<std::size_t>(rng() % static_cast<std::uint64_t>(n));
}

// One side (start or goal) of the query procedure.
class Side {
 public:
  Side(const ConfigurationSet& set, std::string field, CandidateEvaluator& eval)
      : set_(set), field_(std::move(field)), eval_(eval) {}

  /// Evaluates every list entry (finite sets only).
  void EvaluateList(int& attempts) {
    for (const auto& q : set_.configurations) {
      ++attempts;
      Candidate c = eval_.Evaluate(q, field_);
      if (c.valid) valid_.push_back(std::move(c));
    }
  }
  const std::vector<Candidate>& valid() const { return valid_; }

  /// A valid candidate: a random valid list entry, or sampler draws until one is valid. False when
  /// the attempts ran out or `stop` fired.
  bool Next(std::mt19937_64& rng, int max_attempts, int& attempts, const CancellationToken& stop,
            Candidate& out) {
    if (set_.finite()) {
      if (valid_.empty()) return false;
      out = valid_[UniformIndex(rng, valid_.size())];
      return true;
    }
    while (own_attempts_ < max_attempts) {
      if (stop.ShouldStop()) return false;
      ++own_attempts_;
      ++attempts;
      Candidate c = eval_.Evaluate(set_.sampler(rng), field_);
      if (c.valid) {
        out = std::move(c);
        ++num_valid_;
        return true;
      }
    }
    return false;
  }
  bool exhausted_without_valid() const { return set_.finite() ? valid_.empty() : num_valid_ == 0; }

 private:
  const ConfigurationSet& set_;
  std::string field_;
  CandidateEvaluator& eval_;
  std::vector<Candidate> valid_;
  int own_attempts_ = 0;
  int num_valid_ = 0;
};

}  // namespace

server::TaskSets ReferenceSampleTaskSets(const robot::RobotModelPtr& model, const robot::Group& group,
                                         const tasks::Task& task, const Eigen::VectorXd& state, int draws,
                                         std::uint64_t seed, const Eigen::VectorXd* branch_reference,
                                         const std::function<bool(const Eigen::VectorXd&)>& accept) {
  const robot::RobotModel& robot = *model;
  const std::vector<std::string> arms = server::GroupArms(robot, group);
  robot::Kinematics kin(model);
  const Eigen::Isometry3d world_from_base =
      kin.ComputeLinkPoses(state)[static_cast<std::size_t>(robot.FindLink("base_link"))];
  auto needs = [&](const tasks::ConstraintSet& set, tasks::Hand hand) {
    return set.hand(hand).kind != tasks::HandRequirement::Kind::kNone;
  };
  for (const tasks::ConstraintSet* set : {&task.start, &task.goal}) {
    for (tasks::Hand hand : {tasks::Hand::kLeft, tasks::Hand::kRight}) {
      const std::string side = tasks::HandName(hand);
      if (needs(*set, hand) && std::find(arms.begin(), arms.end(), side) == arms.end()) {
        throw InvalidArgument("group", "task '" + task.name + "' moves the " + side + " arm; group '" +
                                           group.name + "' does not contain '" + side +
                                           "_arm' (use e.g. 'arms')");
      }
    }
  }
  server::TaskSets sets;
  tasks::TaskRng rng(seed);
  const Eigen::VectorXd fixed = robot.GetGroupValues(group, state);
  auto solve = [&](const tasks::SetPoses& poses, const tasks::ConstraintSet& set,
                   std::vector<Eigen::VectorXd>& out, int& unreachable) {
    std::vector<server::FlangeTarget> targets;
    for (tasks::Hand hand : {tasks::Hand::kLeft, tasks::Hand::kRight}) {
      if (!needs(set, hand) || !poses.hand(hand).present) continue;
      targets.push_back({tasks::HandName(hand), world_from_base * poses.hand(hand).flange_in_base});
    }
    if (targets.empty()) {
      if (out.empty()) out.push_back(fixed);
      return;
    }
    std::string reason;
    // The reference differs from the state in the targeted arms only, whose joints the IK
    // replaces: the base (and so the world targets) and every other coordinate are the state's.
    Eigen::VectorXd nearest_to = state;
    if (branch_reference != nullptr) {
      if (branch_reference->size() != state.size()) {
        throw InvalidArgument("branch_reference", "expected a full state of " + std::to_string(state.size()) +
                                                      " coordinates, got " +
                                                      std::to_string(branch_reference->size()));
      }
      for (const server::FlangeTarget& t : targets) {
        const robot::Group& arm = robot.FindGroup(t.side + "_arm");
        robot.SetGroupValues(arm, robot.GetGroupValues(arm, *branch_reference), nearest_to);
      }
    }
    const std::vector<Eigen::VectorXd> solved = PlainSolveFlangeTargets(
        model, targets, nearest_to, accept ? std::size_t{64} : std::size_t{1}, &reason);
    for (const Eigen::VectorXd& q : solved) {
      if (accept && !accept(q)) continue;
      out.push_back(robot.GetGroupValues(group, q));
      return;
    }
    ++unreachable;
    if (sets.first_reason.empty()) sets.first_reason = solved.empty() ? reason : "no IK solution accepted";
  };
  for (int i = 0; i < draws; ++i) {
    const tasks::TaskPoses poses = tasks::SampleTaskPoses(task, rng);
    solve(poses.start, task.start, sets.start, sets.unreachable_start);
    solve(poses.goal, task.goal, sets.goal, sets.unreachable_goal);
    ++sets.draws;
  }
  return sets;
}

QuerySelection ReferenceSelectQueries(const ConfigurationSet& start_set, const ConfigurationSet& goal_set,
                                      const synergy::SynergyBox* box, const QueryParams& params, int n_c,
                                      GroupChecker& checker, std::mt19937_64& rng,
                                      const CancellationToken& stop) {
  if (params.num_sampled_queries < 1) {
    throw InvalidArgument("num_sampled_queries",
                          "expected N_c >= 1, got " + std::to_string(params.num_sampled_queries));
  }
  if (!(params.max_box_distance > 0)) {
    throw InvalidArgument("max_box_distance", "expected a positive distance in rad, got " +
                                                  std::to_string(params.max_box_distance));
  }
  if (params.max_attempts < 0) {
    throw InvalidArgument("max_attempts", "expected >= 0, got " + std::to_string(params.max_attempts));
  }
  if (n_c < 1) throw InvalidArgument("instances", "expected n_c >= 1, got " + std::to_string(n_c));
  if (start_set.empty()) throw InvalidArgument("start_set", "expected at least one candidate");
  if (goal_set.empty()) throw InvalidArgument("goal", "expected at least one candidate");

  const int big_n = params.num_sampled_queries;
  const int max_attempts = params.max_attempts > 0 ? params.max_attempts : 100 * big_n;
  CandidateEvaluator eval(box, params, checker);
  Side starts(start_set, "start_set", eval);
  Side goals(goal_set, "goal", eval);
  QuerySelection sel;
  std::vector<Query> collected;
  auto add = [&](const Candidate& s, const Candidate& g) {
    Query q;
    q.start = s.q;
    q.goal = g.q;
    q.start_in_box = s.q_box;
    q.goal_in_box = g.q_box;
    q.box_distance = s.distance + g.distance;
    q.order = static_cast<int>(collected.size());
    collected.push_back(std::move(q));
  };

  if (start_set.finite()) starts.EvaluateList(sel.num_attempts);
  if (goal_set.finite()) goals.EvaluateList(sel.num_attempts);
  if (start_set.finite() && goal_set.finite()) {
    // Both finite: every valid pair, or N_c of them drawn without replacement.
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    for (std::size_t i = 0; i < starts.valid().size(); ++i) {
      for (std::size_t j = 0; j < goals.valid().size(); ++j) pairs.emplace_back(i, j);
    }
    if (pairs.size() > static_cast<std::size_t>(big_n)) {
      for (std::size_t i = 0; i < static_cast<std::size_t>(big_n); ++i) {
        std::swap(pairs[i], pairs[i + UniformIndex(rng, pairs.size() - i)]);
      }
      pairs.resize(static_cast<std::size_t>(big_n));
    }
    for (const auto& [i, j] : pairs) add(starts.valid()[i], goals.valid()[j]);
  }
  if (!(start_set.finite() && goal_set.finite())) {
    Candidate s, g;
    while (static_cast<int>(collected.size()) < big_n) {
      if (!starts.Next(rng, max_attempts, sel.num_attempts, stop, s)) break;
      if (!goals.Next(rng, max_attempts, sel.num_attempts, stop, g)) break;
      add(s, g);
    }
    sel.stopped = static_cast<int>(collected.size()) < big_n && stop.ShouldStop();
  }
  sel.start_set_empty = starts.exhausted_without_valid();
  sel.goal_set_empty = goals.exhausted_without_valid();
  sel.num_valid = static_cast<int>(collected.size());
  std::stable_sort(collected.begin(), collected.end(),
                   [](const Query& a, const Query& b) { return a.box_distance < b.box_distance; });
  if (collected.size() > static_cast<std::size_t>(n_c)) collected.resize(static_cast<std::size_t>(n_c));
  sel.queries = std::move(collected);
  return sel;
}

}  // namespace synergos::bench
