#pragma once
// The planning job API (docs/planning.md): a PlanningRequest in, a PlanningResult out. One call
// runs the query procedure of thesis Section 4.2.2 (query.h), then races n_c planner instances on
// a shared ThreadPool; the first success wins and stops the others. OMPL stays behind this header:
// including it costs Eigen, the collision and synergy headers and the standard library.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/collision/collision_world.h"
#include "core/planning/cancel.h"
#include "core/planning/potential_field.h"
#include "core/planning/query.h"
#include "core/planning/shortcut.h"
#include "core/planning/thread_pool.h"
#include "core/synergy/box.h"
#include "core/synergy/sector_tree.h"
#include "core/synergy/synergy_tree.h"

namespace synergos::collision {
class AllowedCollisions;
}  // namespace synergos::collision

namespace synergos::planning {

/// Planner ids of PlanningRequest::planner.
inline constexpr const char* kZosRrtConnect = "zos_rrtconnect";  ///< ZosRrtConnect in B_k
inline constexpr const char* kRrtConnect = "rrtconnect";         ///< OMPL's RRTConnect, full group space
inline constexpr const char* kHdRrtStar = "hd_rrtstar";  ///< HD-RRT* (hd_rrtstar.h), C or B_k; anytime
inline constexpr const char* kRrtStar = "rrtstar";       ///< OMPL's RRTstar, path length, C; anytime
/// First-order planners (first_order.h; need `synergy_tree`), full group space.
inline constexpr const char* kVfRrt = "vf_rrt";                   ///< VF-RRT with the adaptive λ (Eq 4.12)
inline constexpr const char* kVfRrtOriginal = "vf_rrt_original";  ///< OMPL's VFRRT (Ko et al. 2014)
inline constexpr const char* kFosKpiece = "fos_kpiece";           ///< FOS-KPIECE (Section 4.4.2)
inline constexpr const char* kFosBkpiece = "fos_bkpiece";         ///< FOS-BKPIECE (Algorithms 9-10)
/// Chapter 5 planners (docs/planning.md, "Chapter 5 planners"), full group space.
inline constexpr const char* kApproach = "approach";  ///< base + upper body, sector tree (Alg 12)
inline constexpr const char* kHandArm = "hand_arm";   ///< hand-arm multi-goal (Algorithms 13-14)

/// Every planner id PlanningRequest::planner accepts, in the order above (the one list the server's
/// errors and help use).
const std::vector<std::string>& PlannerIds();
/// True when `id` is one of PlannerIds() (exact, lower case).
bool IsPlannerId(const std::string& id);
/// PlannerIds() as text: "\"zos_rrtconnect\", \"rrtconnect\", ...".
std::string PlannerIdList();
/// True for the planners that follow PlanningRequest::synergy_tree (first_order.h).
bool NeedsSynergyTree(const std::string& id);

/// Tunables of a planning job. Every field: default, unit, valid range.
struct PlanningParams {
  /// n_c: planner instances raced, >= 1. Default 10 (thesis 4.2.3). Instance i solves query
  /// i mod (number of selected queries), with its own seed.
  int instances = 10;
  /// Iteration budget per instance, >= 0; 0 = none (deterministic mode then uses 20000).
  /// Default 0.
  int max_iterations = 0;
  /// ε, the largest tree step, rad (state-space units), >= 0; 0 = 0.2 x the planning space's
  /// maximum extent (OMPL's rule for RRTConnect). Default 1.0: OMPL's rule gives 8.7 rad for the
  /// 12-D arms (±2π limits), steps that nearly always collide (docs/planning.md).
  double range = 1.0;
  /// Largest joint step between collision-checked states of a straight motion, rad, > 0.
  /// Default 0.02 (prismatic joints: 0.01 m).
  double motion_resolution_rad = 0.02;
  /// The query procedure (N_c, condition (a) threshold, attempts).
  QueryParams query;
  /// Anytime planners (kHdRrtStar, kRrtStar): an instance whose best cost falls below this stops,
  /// and in a race it stops the others; >= 0, 0 = none (run to the deadline or the budget).
  /// Default 0.
  double cost_target = 0.0;
  /// Before the race, try the straight motion of the first selected query: for kRrtConnect
  /// q_start -> q_goal, for kZosRrtConnect q'_start -> q'_goal inside B_k (the path stays
  /// q_start -> q'_start -> q'_goal -> q_goal, Fig 4.3). When it is collision-free it is the plan
  /// and no instance runs (PlanningResult::direct_motion); the other planners ignore it. Default
  /// false: the thesis experiments measure the planners themselves. The server turns it on unless
  /// a request says otherwise (PlanRequest.try_direct_motion).
  bool try_direct_motion = false;
};

/// HD-RRT* (thesis Section 4.3; docs/planning.md "HD-RRT*").
struct HdRrtStarOptions {
  /// P: demonstration paths in the group's coordinates (C), each >= 1 configuration.
  std::vector<std::vector<Eigen::VectorXd>> demonstrations;
  /// λ, σ of Eq 4.5-4.8 and the numerics of Eq 4.9.
  PotentialFieldParams field;
  double p_grad = 0.1;      ///< P_grad of Alg 7, [0, 1]; thesis 0.1
  double p_bias = 0.1;      ///< P_bias, sampling near the best path, [0, 1]; thesis 0.1
  double goal_bias = 0.05;  ///< probability of sampling q_goal, [0, 1]
  /// Plan in B_k of PlanningRequest::box (k >= 1) instead of the full group space C.
  bool in_box = false;
  /// The arms of Eq 4.7-4.8 (body sets of these groups).
  std::vector<std::string> arm_groups = {"left_arm", "right_arm"};
};

/// The approach planner (thesis Section 5.1.3, Algorithm 12; approach_planner.h).
struct ApproachOptions {
  /// The sector tree of upper-body bases (required); its dimension = the size of upper_body_group.
  std::shared_ptr<const synergy::SectorTree> sector_tree;
  /// Table frame in the world: x, y (m), yaw (rad); base positions are looked up in this frame.
  Eigen::Vector3d table_pose = Eigen::Vector3d::Zero();
  /// θ: the group whose coordinates the sector tree's bases span (MADAR: yaw + arms, n = 13).
  /// The planning group holds base_x_joint, base_y_joint (χ) and every θ coordinate.
  std::string upper_body_group = "upper_body";
  /// α, β of each leaf's B_k.
  synergy::SynergyBoxParams box;
  double base_range = 0.3;        ///< ε_χ, m, > 0
  double upper_body_range = 0.0;  ///< ε_θ, rad, >= 0; 0 = PlanningParams::range
};

/// The hand-arm multi-goal planner (thesis Section 5.2.3, Algorithms 13-14; hand_arm_planner.h).
/// The goal roots are the configurations of PlanningRequest::goal (a finite list, e.g. from
/// GraspGoalConfigurations); all of them are roots of one planner instance.
struct HandArmOptions {
  /// The hand group inside the planning group (boxes span its coordinates).
  std::string hand_group = "right_hand";
  /// Pre-grasp B_k (start tree); null = no projection.
  std::shared_ptr<const synergy::SynergyBox> pregrasp_box;
  /// Grasp-family B_k, index family - 1; null entries = no projection.
  std::vector<std::shared_ptr<const synergy::SynergyBox>> family_boxes;
  /// Family (1..) of each goal configuration, aligned with PlanningRequest::goal.configurations.
  std::vector<int> goal_families;
};

struct PlanningRequest {
  /// Planning group, e.g. "arms" (robots/madar/madar.groups.xml).
  std::string group;
  /// Full robot state: the joints outside the group keep these values; checked against every
  /// collision pair (AllPairs) before planning.
  Eigen::VectorXd start_state;
  /// C_start, group configurations. Empty: the group's values in start_state.
  ConfigurationSet start_set;
  /// C_goal, group configurations: a single state, a list or a sampler.
  ConfigurationSet goal;
  /// kZosRrtConnect (needs `box`), kRrtConnect, kHdRrtStar (`hd`; `box` with hd.in_box) or kRrtStar.
  std::string planner = kZosRrtConnect;
  /// The synergy box B_k over the group's coordinates (ambient dimension = group size, k >= 1).
  /// Required by kZosRrtConnect; with kRrtConnect it only selects the queries (so the baseline
  /// races the same queries) and measures the path's fraction in B_k.
  std::shared_ptr<const synergy::SynergyBox> box;
  /// Wall-clock budget of the whole call (query procedure and search), s, > 0. Default 5.
  double allowed_time = 5.0;
  /// Seed of the query procedure and of every instance (instance i: MixSeed(seed, i)). Absent: a
  /// seed drawn from std::random_device, reported in PlanningResult::seed.
  std::optional<std::uint64_t> seed;
  /// Fixed iteration budgets (PlanningParams::max_iterations, default 20000) and lowest-index
  /// success wins: the same request and seed give the same path, provided the budgets finish
  /// before the deadline. Slower than racing: an instance stops only when a lower one succeeded.
  bool deterministic = false;
  PlanningParams params;
  /// Used by kHdRrtStar only.
  HdRrtStarOptions hd;
  /// The synergy tree (its field and its B_k) followed by kVfRrt, kVfRrtOriginal, kFosKpiece and
  /// kFosBkpiece (required by them, unused by the others); dimension = group size.
  std::shared_ptr<const synergy::SynergyTree> synergy_tree;
  /// Used by kApproach / kHandArm only.
  ApproachOptions approach;
  HandArmOptions hand_arm;
  /// Optional shortcutting of the solution (shortcut.h); `keep_in_box` uses `box`.
  ShortcutOptions shortcut;
  /// Contacts that do not invalidate a state for this request only (the fingers with a grasped
  /// object): honoured by the start check, the query procedure, every instance and the
  /// shortcutting. Null: every contact counts. Must be resolved against the planner's world.
  std::shared_ptr<const collision::AllowedCollisions> allowed_collisions;
};

enum class PlanningStatus {
  kSolved,
  kTimeout,       ///< the deadline passed before any instance succeeded
  kCancelled,     ///< the caller's token was cancelled
  kInvalidStart,  ///< start_state in collision, or no valid start candidate
  kInvalidGoal,   ///< no valid goal candidate
  kNoValidQuery,  ///< candidates exist but no query satisfied conditions (a) and (b) in time
  kNotSolved,     ///< every instance used its iteration budget without success
};
const char* ToString(PlanningStatus status);

/// What one planner instance did.
struct InstanceReport {
  int index = 0;
  std::uint64_t seed = 0;  ///< OMPL local seed base of this instance
  int query = 0;           ///< index into the selected queries
  bool solved = false;
  bool stopped = false;  ///< returned because the race was won or the job stopped
  std::int64_t iterations = 0;
  std::int64_t tree_nodes = 0;
  std::int64_t collision_checks = 0;
  /// Straight motions the instance's motion validator found valid / invalid (the thesis's
  /// "valid motion rate" is valid / (valid + invalid): iterations whose motion was collision-free).
  std::int64_t valid_motions = 0;
  std::int64_t invalid_motions = 0;
  /// From this instance's start to its return; in a time-sliced race (docs/planning.md,
  /// "Racing") the sum of its slices.
  double search_seconds = 0.0;
  /// From the moment the race was won (or the job stopped) to this instance's return, s (0 for an
  /// instance paused between the slices of a time-sliced race); -1 when it finished on its own.
  double stop_latency_seconds = -1.0;
  /// Anytime planners: cost of the best path in the planner's objective (HD-RRT*: Eq 4.9; RRT*:
  /// length), -1 otherwise or unsolved; and seconds from the solve's start to its first solution.
  double cost = -1.0;
  double first_solution_seconds = -1.0;
};

struct PathMetrics {
  /// Σ over segments of Σ over joints |Δq_j| (continuous joints the shorter way), rad.
  double joint_motion_rad = 0.0;
  /// Fraction of the path (sampled at the motion resolution) inside B_k (tolerance 1e-6); -1
  /// without a box.
  double fraction_in_box = -1.0;
};

struct PlanningResult {
  PlanningStatus status = PlanningStatus::kNotSolved;
  std::string message;  ///< why it was not solved, for logs and RPC details
  /// Group configurations: q_start [, q'_start], plan, [q'_goal,] q_goal. Consecutive states are
  /// joined by straight, collision-checked motions.
  std::vector<Eigen::VectorXd> path;
  PathMetrics metrics;
  /// With PlanningRequest::shortcut.enabled: what the shortcutting did (metrics are after it).
  ShortcutReport shortcut;
  std::uint64_t seed = 0;  ///< the request's seed (drawn when absent)
  /// -1 without a winner, and when the direct motion was the plan (direct_motion).
  int winning_instance = -1;
  /// PlanningParams::try_direct_motion found the straight motion free: no instance ran.
  bool direct_motion = false;
  std::uint64_t winning_seed = 0;
  int winning_query = -1;
  /// Wall-clock seconds: the whole call, its query procedure, its race (pool start to last
  /// instance's return).
  double total_seconds = 0.0;
  double query_seconds = 0.0;
  double search_seconds = 0.0;
  /// The winner's InstanceReport::cost (anytime planners: the lowest cost of the race wins).
  double cost = -1.0;
  std::int64_t iterations = 0;        ///< of the winner
  std::int64_t tree_nodes = 0;        ///< of the winner
  std::int64_t collision_checks = 0;  ///< all instances plus the query procedure
  std::int64_t query_collision_checks = 0;
  int num_valid_queries = 0;   ///< collected by the query procedure (<= N_c)
  int num_query_attempts = 0;  ///< candidates drawn or visited
  /// The winner's valid / (valid + invalid) motions (InstanceReport), in [0, 1]; -1 without a
  /// winner or without motions.
  double valid_motion_rate = -1.0;
  std::vector<InstanceReport> instances;
};

/// Plans for one robot in one scene version. Thread-safe: concurrent Plan() calls share the world
/// and the pool; each instance builds its own checker and OMPL objects.
class MotionPlanner {
 public:
  /// @pre `pool` outlives this object.
  MotionPlanner(collision::CollisionWorldPtr world, ThreadPool& pool);

  /// @param cancel optional: cancelling it stops the call (status kCancelled).
  /// @throws InvalidArgument naming the request field for a malformed request (unknown planner,
  ///         box of the wrong dimension, bad sizes, NaN, non-positive time); NotFound for an
  ///         unknown group. Planning outcomes are statuses, not exceptions.
  PlanningResult Plan(const PlanningRequest& request, const CancellationToken* cancel = nullptr) const;

  const collision::CollisionWorld& world() const { return *world_; }

 private:
  collision::CollisionWorldPtr world_;
  ThreadPool& pool_;
};

/// PathMetrics of `path` (group configurations of `group`); `box` may be null.
PathMetrics ComputePathMetrics(const robot::RobotModel& model, const robot::Group& group,
                               const std::vector<Eigen::VectorXd>& path, const synergy::SynergyBox* box,
                               double resolution_rad = 0.02);

}  // namespace synergos::planning
