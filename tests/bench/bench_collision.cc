// synergos-bench collision: collision checks per second (12-DOF arms with the hands fixed, and the
// whole body; empty and table scenes), FK time, motion-check time per 1 rad segment, and ratios to
// baselines measured in the same process: the arms check over one full FK call, and the fast path
// over plain FCL (every pair, every shape pair, one FCL call each) on the same states.
// Whole-body figures: uniform random states (mostly colliding, with their collision rate) and
// collision-free states near the free arms states with every joint moved.
// Headline states are collision-free arm states (arm joints within 0.6 rad of ready/home, filtered
// to be free at the planning margin); uniform random arm states are reported with their collision
// rate.
// Usage: synergos-bench collision [ROBOTS_DIR]   (default: $SYNERGOS_ROBOTS_DIR, else ./robots)

#include <algorithm>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "core/collision/collision_checker.h"
#include "core/collision/collision_world.h"
#include "core/robot/kinematics.h"
#include "core/robot/robot_model.h"
#include "core/scene/scene.h"
#include "tests/bench/bench.h"

namespace synergos::bench {
namespace {

using collision::CollisionChecker;
using collision::CollisionWorld;
using collision::Margin;

std::vector<Eigen::VectorXd> RandomStates(const robot::RobotModel& model, const robot::Group* group,
                                          int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Eigen::VectorXd> out;
  const Eigen::VectorXd home = model.HomeState();
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd q = home;
    for (int v = 0; v < model.num_variables(); ++v) {
      if (group != nullptr &&
          std::find(group->variables.begin(), group->variables.end(), v) == group->variables.end()) {
        continue;
      }
      const auto& lim = model.variables()[v].limits;
      q[v] = std::uniform_real_distribution<double>(lim.lower, lim.upper)(rng);
    }
    out.push_back(q);
  }
  return out;
}

// Arm joints of `center` moved uniformly by at most `spread` rad, hands fixed.
std::vector<Eigen::VectorXd> NearStates(const robot::RobotModel& model, const robot::Group& group,
                                        const std::vector<Eigen::VectorXd>& centers, double spread,
                                        int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Eigen::VectorXd> out;
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd q = centers[i % centers.size()];
    for (int v : group.variables) q[v] += std::uniform_real_distribution<double>(-spread, spread)(rng);
    out.push_back(q);
  }
  return out;
}

int RunCollisionBench(const std::vector<std::string>& args) {
  std::string robots = "robots";
  if (const char* env = std::getenv("SYNERGOS_ROBOTS_DIR")) robots = env;
  if (!args.empty()) robots = args[0];
  const auto model = robot::RobotModel::Load(robots + "/madar/madar.urdf", robots + "/madar/madar.groups.xml");
  const auto& arms = model->FindGroup("arms");
  const auto arm_states = RandomStates(*model, &arms, 4096, 1);
  Eigen::VectorXd ready = model->HomeState();
  model->SetGroupValues(model->FindGroup("whole_body"), model->FindNamedState("ready").values, ready);
  const auto near_states = NearStates(*model, arms, {ready, model->HomeState()}, 0.6, 20000, 4);
  const auto body_states = RandomStates(*model, nullptr, 4096, 2);
  const int calls = 20000;

  robot::Kinematics kin(model);
  std::size_t k = 0;
  const double fk = MedianSecondsPerCall([&] { DoNotOptimize(kin.ComputeLinkPoses(body_states[k++ & 4095])[1]); }, calls);
  Metric("fk_compute_link_poses_us", fk * 1e6, "us");
  Metric("fk_compute_link_poses_ns", fk * 1e9, "ns");

  const scene::ScenePtr scenes[2] = {scene::Scene::Empty(), scene::Scene::Load(robots + "/madar/scenes/table.json")};
  const char* names[2] = {"empty", "table"};
  double arms_free[2] = {0, 0};
  for (int s = 0; s < 2; ++s) {
    auto world = CollisionWorld::Build(model, scenes[s]);
    CollisionChecker checker(world);
    const auto& arm_pairs = *world->GroupPairs("arms");
    const auto& all_pairs = *world->AllPairs();
    const std::string n = names[s];
    Metric(n + "_pairs_arms", static_cast<double>(CollisionWorld::NumPairs(arm_pairs)));
    Metric(n + "_pairs_all", static_cast<double>(CollisionWorld::NumPairs(all_pairs)));
    int hits = 0;
    for (const auto& q : arm_states) hits += checker.InCollision(q, arm_pairs, Margin::kPlanning);
    Metric(n + "_arms_random_colliding_fraction", hits / 4096.0);
    k = 0;
    const double t_random = MedianSecondsPerCall(
        [&] { DoNotOptimize(checker.InCollision(arm_states[k++ & 4095], arm_pairs, Margin::kPlanning)); }, calls);
    Metric(n + "_arms12_random_checks_per_s", 1.0 / t_random, "1/s");
    Metric(n + "_arms12_random_check_us", t_random * 1e6, "us");
    // Headline: collision-free states (every pair is looked at; no early exit).
    std::vector<Eigen::VectorXd> free_states;
    for (const auto& q : near_states) {
      if (free_states.size() < 4096 && !checker.InCollision(q, arm_pairs, Margin::kPlanning)) free_states.push_back(q);
    }
    Metric(n + "_arms_near_free_fraction_of_samples", static_cast<double>(free_states.size()) / near_states.size());
    const std::size_t nf = free_states.size();
    k = 0;
    const double t_arms = MedianSecondsPerCall(
        [&] { DoNotOptimize(checker.InCollision(free_states[k++ % nf], arm_pairs, Margin::kPlanning)); }, calls);
    Metric(n + "_arms12_free_checks_per_s", 1.0 / t_arms, "1/s");
    Metric(n + "_arms12_free_check_us", t_arms * 1e6, "us");
    arms_free[s] = t_arms;
    k = 0;
    const double t_plain = MedianSecondsPerCall(
        [&] { DoNotOptimize(checker.InCollisionPlainFcl(free_states[k++ % nf], arm_pairs, Margin::kPlanning)); },
        calls / 20);
    Metric(n + "_arms12_free_plain_fcl_check_us", t_plain * 1e6, "us");
    Metric(n + "_ratio_plain_fcl_to_fast_arms12_free", t_plain / t_arms);
    k = 0;
    const double t_all_free = MedianSecondsPerCall(
        [&] { DoNotOptimize(checker.InCollision(free_states[k++ % nf], all_pairs, Margin::kNone)); }, calls);
    Metric(n + "_all_pairs_free_arms_zero_margin_check_us", t_all_free * 1e6, "us");
    k = 0;
    const double t_body = MedianSecondsPerCall(
        [&] { DoNotOptimize(checker.InCollision(body_states[k++ & 4095], all_pairs, Margin::kPlanning)); }, calls);
    int body_hits = 0;
    for (const auto& q : body_states) body_hits += checker.InCollision(q, all_pairs, Margin::kPlanning);
    Metric(n + "_whole_body_random_colliding_fraction", body_hits / 4096.0);
    Metric(n + "_whole_body_checks_per_s", 1.0 / t_body, "1/s");
    Metric(n + "_whole_body_check_us", t_body * 1e6, "us");
    // Whole body, collision-free: the free arms states with every other joint (base, fingers)
    // moved by up to 0.05 (rad or m) within its limits, kept when free at zero margin (with the
    // thumbs at 0 no open hand is free at the planning margin, docs/madar.md). Every joint moves
    // between calls, so the hands' cached geometry is rebuilt each time.
    std::vector<Eigen::VectorXd> body_free;
    {
      std::mt19937 rng(5);
      for (const auto& q0 : free_states) {
        Eigen::VectorXd q = q0;
        for (int v = 0; v < model->num_variables(); ++v) {
          if (std::find(arms.variables.begin(), arms.variables.end(), v) != arms.variables.end()) continue;
          const auto& lim = model->variables()[v].limits;
          q[v] = std::clamp(q[v] + std::uniform_real_distribution<double>(-0.05, 0.05)(rng), lim.lower, lim.upper);
        }
        if (!checker.InCollision(q, all_pairs, Margin::kNone)) body_free.push_back(q);
      }
    }
    Metric(n + "_whole_body_free_fraction_of_samples", static_cast<double>(body_free.size()) / nf);
    if (!body_free.empty()) {
      k = 0;
      const double t_body_free = MedianSecondsPerCall(
          [&] { DoNotOptimize(checker.InCollision(body_free[k++ % body_free.size()], all_pairs, Margin::kNone)); }, calls);
      Metric(n + "_whole_body_free_zero_margin_checks_per_s", 1.0 / t_body_free, "1/s");
      Metric(n + "_whole_body_free_zero_margin_check_us", t_body_free * 1e6, "us");
    }

    // Motion checks: free arms states, segments of 1 rad (max-norm) in a random direction,
    // 0.02 rad resolution (50 states for a free segment).
    std::mt19937 rng(3);
    std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> segments;
    for (const auto& q : free_states) {
      if (segments.size() >= 512) break;
      Eigen::VectorXd dir = Eigen::VectorXd::Zero(model->num_variables());
      for (int v : arms.variables) dir[v] = std::normal_distribution<double>()(rng);
      dir /= dir.cwiseAbs().maxCoeff();
      segments.emplace_back(q, q + dir);
    }
    collision::MotionParams mp;
    mp.max_step_rad = 0.02;
    int valid = 0;
    for (const auto& sg : segments) valid += checker.CheckMotion(sg.first, sg.second, arm_pairs, Margin::kPlanning, mp).valid;
    Metric(n + "_motion_1rad_valid_fraction", static_cast<double>(valid) / segments.size());
    k = 0;
    const double t_motion = MedianSecondsPerCall(
        [&] {
          const auto& sg = segments[k++ % segments.size()];
          DoNotOptimize(checker.CheckMotion(sg.first, sg.second, arm_pairs, Margin::kPlanning, mp).valid);
        },
        2000);
    Metric(n + "_motion_1rad_segment_us", t_motion * 1e6, "us");
  }
  Metric("ratio_arms12_free_check_to_fk", arms_free[0] / fk);
  Metric("ratio_table_arms12_free_check_to_fk", arms_free[1] / fk);
  return 0;
}

}  // namespace

SYNERGOS_BENCH_SUITE("collision", "collision checks/s, FK, motion checks", RunCollisionBench);

}  // namespace synergos::bench
