#pragma once
// The potential field V(q) of HD-RRT* (thesis Section 4.3.1, Eq 4.4-4.8) and the motion cost
// c(q_i, q_f) of Eq 4.9 (docs/planning.md, "HD-RRT*"). OMPL-free: planner.h includes it for the
// request's parameters; the OMPL objective that wraps it lives in hd_rrtstar.h.
//
//   V(q)       = V_goal + V_paths + V_arms + V_obs                               (4.4)
//   V_goal(q)  = λ_goal (1 - exp(-σ_goal |q - q_goal|²))                          (4.5)
//   V_paths(q) = Σ_i λ_i/|P| (1 - exp(-σ_i d(q, P_i)²))                          (4.6)
//   V_arms(q)  = λ_arms exp(-σ_arms d(L_q, R_q)²)                                 (4.7)
//   V_obs(q)   = Σ_j λ_j/|O| (exp(-σ_j d(L_q, O_j)²) + exp(-σ_j d(R_q, O_j)²))   (4.8)
//   c(q_i, q_f) = ω_P c_P + ω_I c_I + ω_D c_D,  c_P = |q_f - q_i|, c_I = ∫ V ds, c_D = ∫ |dV/ds| ds
//                                                                                 (4.9)
// with ω_Γ = 1 / c_Γ(q_start, q_goal) (the straight start-goal motion, Section 4.3.1).

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/collision/collision_checker.h"
#include "core/collision/collision_world.h"

namespace synergos::planning {

/// Strengths λ (dimensionless, >= 0) and diffusions σ (>= 0) of Eq 4.5-4.8, and the numerics.
/// Defaults: the thesis's empirical values (Section 4.3.1), the same for every demonstration and
/// every obstacle. σ_goal and σ_path act on squared configuration distances (1/rad²), σ_arms and
/// σ_obstacle on squared workspace distances (1/m²). A term with λ = 0 is not evaluated (no
/// distance query).
struct PotentialFieldParams {
  double lambda_goal = 0.1;
  double sigma_goal = 0.1;
  double lambda_path = 0.1;  ///< λ_i of every demonstration
  double sigma_path = 7.0;   ///< σ_i of every demonstration
  double lambda_arms = 0.3;
  double sigma_arms = 10.0;
  double lambda_obstacle = 0.3;  ///< λ_j of every obstacle
  double sigma_obstacle = 10.0;  ///< σ_j of every obstacle
  /// Largest step between the points at which V is sampled for the integrals c_I and c_D of
  /// Eq 4.9 (trapezoid rule for c_I, Σ |ΔV| for c_D), rad (Euclidean in C), > 0. Default 0.05.
  double cost_resolution = 0.05;
  /// Step of the central differences of the workspace terms' gradient (V_arms, V_obs), rad, > 0.
  /// Default 1e-3.
  double gradient_step = 1e-3;
};

/// Workspace distances of Eq 4.7-4.8 at one configuration, metres (0 when touching).
struct WorkspaceDistanceValues {
  /// d(L_q, R_q); +inf with fewer than two arms.
  double arm_arm = std::numeric_limits<double>::infinity();
  /// d(arm a, O_j) at [a * num_obstacles + j].
  std::vector<double> arm_obstacle;
};

/// The workspace distances V_arms and V_obs need. One instance per thread (implementations hold
/// per-thread query state, e.g. a CollisionChecker).
class WorkspaceDistances {
 public:
  virtual ~WorkspaceDistances() = default;
  /// Arms (1 or 2): V_arms needs 2, V_obs sums over every arm.
  virtual int num_arms() const = 0;
  /// |O|.
  virtual int num_obstacles() const = 0;
  /// Distances at group configuration `q`; `out.arm_obstacle` is resized by the callee.
  virtual void Compute(const Eigen::VectorXd& q, WorkspaceDistanceValues& out) = 0;
};

/// WorkspaceDistances of a robot in a collision world through CollisionChecker::MinDistance
/// (exact for sphere/capsule pairs, GJK otherwise): each arm is the set of bodies moved by one arm
/// group (BodiesMovedBy, so a hand and attached objects count as part of their arm), each
/// obstacle O_j one scene object (SceneObjectBodies; the robot's own torso is not an obstacle,
/// self-collision is the collision checker's job). Joints outside `group` come from `base_state`.
class CollisionArmDistances : public WorkspaceDistances {
 public:
  /// @param arm_groups one or two groups of the robot, default {"left_arm", "right_arm"}.
  /// @throws NotFound for an unknown group, InvalidArgument (field "arm_groups") for an empty
  ///         list or more than two, (field "base_state") for a bad state.
  CollisionArmDistances(collision::CollisionWorldPtr world, const std::string& group,
                        const Eigen::VectorXd& base_state,
                        const std::vector<std::string>& arm_groups = {"left_arm", "right_arm"});
  ~CollisionArmDistances() override;

  int num_arms() const override { return static_cast<int>(arms_.size()); }
  int num_obstacles() const override { return static_cast<int>(obstacles_.size()); }
  void Compute(const Eigen::VectorXd& q, WorkspaceDistanceValues& out) override;
  /// MinDistance calls so far.
  std::int64_t distance_queries() const { return queries_; }

 private:
  collision::CollisionWorldPtr world_;
  const robot::Group* group_ = nullptr;
  std::unique_ptr<collision::CollisionChecker> checker_;
  Eigen::VectorXd full_;
  std::vector<std::vector<int>> arms_;
  std::vector<std::vector<int>> obstacles_;
  std::int64_t queries_ = 0;
};

/// The three parts of Eq 4.9 for one straight motion.
struct MotionCostTerms {
  double length = 0.0;     ///< c_P = |q_f - q_i|, rad
  double integral = 0.0;   ///< c_I = ∫ V ds
  double variation = 0.0;  ///< c_D = ∫ |dV/ds| ds (the total variation of V along the motion)
};

/// ω_P, ω_I, ω_D of Eq 4.9 (>= 0).
struct MotionCostWeights {
  double length = 1.0;
  double integral = 1.0;
  double variation = 1.0;
  double sum() const { return length + integral + variation; }
};

/// ω_Γ = 1 / c_Γ(q_start, q_goal) (Section 4.3.1), so the straight start-goal motion costs 1 per
/// term; a term that is 0 (below 1e-12) along that motion gets ω_Γ = 0 instead of infinity.
MotionCostWeights WeightsFromStraightMotion(const MotionCostTerms& straight);

/// ω_P c_P + ω_I c_I + ω_D c_D.
inline double WeightedCost(const MotionCostTerms& t, const MotionCostWeights& w) {
  return w.length * t.length + w.integral * t.integral + w.variation * t.variation;
}

/// V(q) of Eq 4.4 over the group's configuration space C (group coordinates), with its gradient and
/// the motion cost of Eq 4.9. Not thread-safe (the workspace distances keep per-thread state): one
/// per planner instance.
///
/// d(q, P_i) is the Euclidean distance in C from q to the polyline of the i-th demonstration
/// (Eq 4.6: "the minimum Euclidean distance in C between q and the rectilinear segments"). Straight
/// motions take continuous coordinates (flags `continuous`) the shorter way round; the goal and
/// demonstration distances use the coordinates as given (give demonstrations angle-adjusted next to
/// the plan).
///
/// Gradient (Gradient()): analytic for V_goal and V_paths (∇ d(q, P_i)² = 2 (q - p*), p* the
/// closest point of P_i; exact except where two segments are equally close), central differences
/// with step `gradient_step` for V_arms and V_obs (2 n distance evaluations).
class PotentialField {
 public:
  /// @param goal q_goal (n values).
  /// @param demonstrations P: paths of >= 1 configuration of n values each; may be empty (then
  ///        V_paths = 0).
  /// @param distances for V_arms and V_obs; null: both terms are 0.
  /// @param continuous empty or n flags (true: continuous joint).
  /// @throws InvalidArgument naming "goal", "demonstrations", "continuous" or the parameter (a
  ///         negative or non-finite λ/σ, non-positive resolution or step).
  PotentialField(Eigen::VectorXd goal, std::vector<std::vector<Eigen::VectorXd>> demonstrations,
                 const PotentialFieldParams& params = {},
                 std::shared_ptr<WorkspaceDistances> distances = nullptr, std::vector<bool> continuous = {});

  int dimension() const { return static_cast<int>(goal_.size()); }
  const Eigen::VectorXd& goal() const { return goal_; }
  const std::vector<std::vector<Eigen::VectorXd>>& demonstrations() const { return demonstrations_; }
  const PotentialFieldParams& params() const { return params_; }

  /// The four terms of Eq 4.4 at q.
  struct Terms {
    double goal = 0.0, paths = 0.0, arms = 0.0, obstacles = 0.0;
    double total() const { return goal + paths + arms + obstacles; }
  };
  /// @pre q has dimension() entries (unchecked: hot path).
  Terms Evaluate(const Eigen::VectorXd& q);
  /// V(q) = Evaluate(q).total().
  double Value(const Eigen::VectorXd& q) { return Evaluate(q).total(); }
  /// ∇V(q) (see the class comment for how).
  Eigen::VectorXd Gradient(const Eigen::VectorXd& q);

  /// d(q, P_i), rad.
  double DistanceToDemonstration(const Eigen::VectorXd& q, int i) const;

  /// c_P, c_I, c_D of the straight motion q_i -> q_f, V sampled at ceil(|q_f - q_i| / cost_resolution)
  /// + 1 evenly spaced points. `v_i`, `v_f`: V at the ends when the caller knows them (NaN: computed).
  MotionCostTerms MotionCost(const Eigen::VectorXd& q_i, const Eigen::VectorXd& q_f,
                             double v_i = std::numeric_limits<double>::quiet_NaN(),
                             double v_f = std::numeric_limits<double>::quiet_NaN());
  /// c_P = |q_f - q_i| alone (continuous coordinates the shorter way), no V evaluation.
  double MotionLength(const Eigen::VectorXd& q_i, const Eigen::VectorXd& q_f) const { return Delta(q_i, q_f).norm(); }
  /// c_P, c_I, c_D summed over the segments of a path (Section 4.3.1: a path's cost is the sum of
  /// its segments' costs).
  MotionCostTerms PathCost(const std::vector<Eigen::VectorXd>& path);

  /// V evaluations so far (Evaluate calls, gradient differences included).
  std::int64_t evaluations() const { return evaluations_; }

 private:
  void WorkspaceTerms(const Eigen::VectorXd& q, double& arms, double& obstacles);
  Eigen::VectorXd Delta(const Eigen::VectorXd& from, const Eigen::VectorXd& to) const;
  // Squared distance from q to demonstration i and the closest point.
  double SquaredDistanceToDemonstration(const Eigen::VectorXd& q, int i, Eigen::VectorXd* closest) const;

  Eigen::VectorXd goal_;
  std::vector<std::vector<Eigen::VectorXd>> demonstrations_;
  PotentialFieldParams params_;
  std::shared_ptr<WorkspaceDistances> distances_;
  std::vector<bool> continuous_;
  WorkspaceDistanceValues wd_;
  Eigen::VectorXd scratch_, scratch_b_;
  std::int64_t evaluations_ = 0;
};

/// Mean over the path, sampled every `resolution` rad of arc length (ends included), of the
/// distance to the nearest demonstration, min_i d(q, P_i): how closely a path follows P (the
/// comparison of Table 4.5-style benchmarks and the tests). rad; for a path of one state, that
/// state's distance.
/// @throws InvalidArgument (field "demonstrations") when empty, (field "path") when empty.
double MeanDistanceToDemonstrations(const std::vector<Eigen::VectorXd>& path,
                                    const std::vector<std::vector<Eigen::VectorXd>>& demonstrations,
                                    double resolution = 0.01);

}  // namespace synergos::planning
