#include "server/goals.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/common/error.h"
#include "core/ik/ur5.h"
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
    return robot.variables()[static_cast<std::size_t>(a)].joint < robot.variables()[static_cast<std::size_t>(b)].joint;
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
  throw InvalidArgument(field, "expected a link carried by 'left_flange' or 'right_flange', got '" + link + "'");
}

std::vector<Eigen::VectorXd> SolveFlangeTargets(const robot::RobotModelPtr& model, const std::vector<FlangeTarget>& targets,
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
  for (const FlangeTarget& t : targets) {
    ArmSolutions a;
    a.vars = ArmChain(robot, t.side);
    const int arm_base = robot.FindLink(t.side + "_arm_base_link");
    Eigen::Isometry3d local = poses[static_cast<std::size_t>(arm_base)].inverse() * t.world_flange;
    local.linear() = Eigen::Quaterniond(local.linear()).normalized().toRotationMatrix();
    ik::Ur5IkOptions options;
    ik::Vector6d seed;
    for (int j = 0; j < 6; ++j) {
      const robot::Variable& v = robot.variables()[static_cast<std::size_t>(a.vars[static_cast<std::size_t>(j)])];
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

FlangeTarget FlangeTargetOfLink(const robot::RobotModelPtr& model, const scene::Scene& scene, const std::string& link,
                                const Eigen::Isometry3d& pose, const std::string& frame, const Eigen::VectorXd& state,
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
  const Eigen::Isometry3d flange_from_link = poses[static_cast<std::size_t>(robot.FindLink(t.side + "_flange"))].inverse() *
                                             poses[static_cast<std::size_t>(robot.FindLink(link))];
  t.world_flange = world_from_frame * pose * flange_from_link.inverse();
  return t;
}

TaskSets SampleTaskSets(const robot::RobotModelPtr& model, const robot::Group& group, const tasks::Task& task,
                        const Eigen::VectorXd& state, int draws, std::uint64_t seed,
                        const Eigen::VectorXd* branch_reference,
                        const std::function<bool(const Eigen::VectorXd&)>& accept) {
  const robot::RobotModel& robot = *model;
  const std::vector<std::string> arms = GroupArms(robot, group);
  robot::Kinematics kin(model);
  const Eigen::Isometry3d world_from_base = kin.ComputeLinkPoses(state)[static_cast<std::size_t>(robot.FindLink("base_link"))];
  auto needs = [&](const tasks::ConstraintSet& set, tasks::Hand hand) {
    return set.hand(hand).kind != tasks::HandRequirement::Kind::kNone;
  };
  for (const tasks::ConstraintSet* set : {&task.start, &task.goal}) {
    for (tasks::Hand hand : {tasks::Hand::kLeft, tasks::Hand::kRight}) {
      const std::string side = tasks::HandName(hand);
      if (needs(*set, hand) && std::find(arms.begin(), arms.end(), side) == arms.end()) {
        throw InvalidArgument("group", "task '" + task.name + "' moves the " + side + " arm; group '" + group.name +
                                           "' does not contain '" + side + "_arm' (use e.g. 'arms')");
      }
    }
  }
  TaskSets sets;
  tasks::TaskRng rng(seed);
  const Eigen::VectorXd fixed = robot.GetGroupValues(group, state);
  auto solve = [&](const tasks::SetPoses& poses, const tasks::ConstraintSet& set, std::vector<Eigen::VectorXd>& out,
                   int& unreachable) {
    std::vector<FlangeTarget> targets;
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
                                                      " coordinates, got " + std::to_string(branch_reference->size()));
      }
      for (const FlangeTarget& t : targets) {
        const robot::Group& arm = robot.FindGroup(t.side + "_arm");
        robot.SetGroupValues(arm, robot.GetGroupValues(arm, *branch_reference), nearest_to);
      }
    }
    const std::vector<Eigen::VectorXd> solved =
        SolveFlangeTargets(model, targets, nearest_to, accept ? std::size_t{64} : std::size_t{1}, &reason);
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

tasks::Task LoadNamedTask(const std::string& robots_dir, const std::string& robot, const std::string& name,
                          const std::string& field) {
  const bool ok = !name.empty() && name.size() <= 128 && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  if (!ok) throw InvalidArgument(field, "expected a task name of [A-Za-z0-9_-], got '" + name.substr(0, 160) + "'");
  const std::filesystem::path path = std::filesystem::path(robots_dir) / robot / "tasks" / (name + ".json");
  if (!std::filesystem::exists(path)) {
    std::string known;
    for (const std::string& f : tasks::ListTaskFiles((std::filesystem::path(robots_dir) / robot / "tasks").string())) {
      known += (known.empty() ? "" : ", ") + std::filesystem::path(f).stem().string();
    }
    throw NotFound(field + ": no task '" + name + "' (known: " + known + ")");
  }
  return tasks::LoadTask(path.string());
}

}  // namespace synergos::server
