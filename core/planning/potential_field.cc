#include "core/planning/potential_field.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/common/angles.h"
#include "core/common/error.h"

namespace synergos::planning {

// ---- workspace distances ------------------------------------------------------------------

CollisionArmDistances::CollisionArmDistances(collision::CollisionWorldPtr world, const std::string& group,
                                             const Eigen::VectorXd& base_state,
                                             const std::vector<std::string>& arm_groups)
    : world_(std::move(world)) {
  if (!world_) throw InvalidArgument("world", "expected a collision world, got null");
  if (arm_groups.empty() || arm_groups.size() > 2) {
    throw InvalidArgument("arm_groups", "expected one or two arm groups, got " + std::to_string(arm_groups.size()));
  }
  const robot::RobotModel& model = world_->robot();
  group_ = &model.FindGroup(group);
  model.CheckState(base_state, "base_state");
  full_ = base_state;
  for (const std::string& g : arm_groups) arms_.push_back(world_->BodiesMovedBy(g));
  if (arms_.size() == 2) {
    // A body moved by both arm groups (none on MADAR) belongs to neither arm.
    std::vector<int> a, b;
    for (int x : arms_[0]) {
      if (std::find(arms_[1].begin(), arms_[1].end(), x) == arms_[1].end()) a.push_back(x);
    }
    for (int x : arms_[1]) {
      if (std::find(arms_[0].begin(), arms_[0].end(), x) == arms_[0].end()) b.push_back(x);
    }
    arms_ = {a, b};
  }
  for (int body : world_->SceneObjectBodies()) obstacles_.push_back({body});
  checker_ = std::make_unique<collision::CollisionChecker>(world_);
}

CollisionArmDistances::~CollisionArmDistances() = default;

void CollisionArmDistances::Compute(const Eigen::VectorXd& q, WorkspaceDistanceValues& out) {
  world_->robot().SetGroupValues(*group_, q, full_);
  out.arm_arm = std::numeric_limits<double>::infinity();
  if (arms_.size() == 2) {
    out.arm_arm = checker_->MinDistance(full_, arms_[0], arms_[1]).distance;
    ++queries_;
  }
  out.arm_obstacle.resize(arms_.size() * obstacles_.size());
  for (std::size_t a = 0; a < arms_.size(); ++a) {
    for (std::size_t j = 0; j < obstacles_.size(); ++j) {
      out.arm_obstacle[a * obstacles_.size() + j] = checker_->MinDistance(full_, arms_[a], obstacles_[j]).distance;
      ++queries_;
    }
  }
}

// ---- weights ------------------------------------------------------------------------------

MotionCostWeights WeightsFromStraightMotion(const MotionCostTerms& straight) {
  auto inverse = [](double c) { return c > 1e-12 && std::isfinite(c) ? 1.0 / c : 0.0; };
  MotionCostWeights w;
  w.length = inverse(straight.length);
  w.integral = inverse(straight.integral);
  w.variation = inverse(straight.variation);
  return w;
}

// ---- the field ----------------------------------------------------------------------------

namespace {

void CheckNonNegative(double v, const char* field) {
  if (!(std::isfinite(v) && v >= 0)) {
    throw InvalidArgument(field, "expected a finite value >= 0, got " + std::to_string(v));
  }
}

void CheckPositive(double v, const char* field) {
  if (!(std::isfinite(v) && v > 0)) {
    throw InvalidArgument(field, "expected a finite value > 0, got " + std::to_string(v));
  }
}

}  // namespace

PotentialField::PotentialField(Eigen::VectorXd goal, std::vector<std::vector<Eigen::VectorXd>> demonstrations,
                               const PotentialFieldParams& params, std::shared_ptr<WorkspaceDistances> distances,
                               std::vector<bool> continuous)
    : goal_(std::move(goal)),
      demonstrations_(std::move(demonstrations)),
      params_(params),
      distances_(std::move(distances)),
      continuous_(std::move(continuous)) {
  const Eigen::Index n = goal_.size();
  if (n < 1 || !goal_.allFinite()) throw InvalidArgument("goal", "expected a finite configuration");
  for (std::size_t i = 0; i < demonstrations_.size(); ++i) {
    if (demonstrations_[i].empty()) {
      throw InvalidArgument("demonstrations", "path " + std::to_string(i) + " is empty");
    }
    for (const auto& q : demonstrations_[i]) {
      if (q.size() != n || !q.allFinite()) {
        throw InvalidArgument("demonstrations", "path " + std::to_string(i) + ": expected finite configurations of " +
                                                    std::to_string(n) + " values");
      }
    }
  }
  if (!continuous_.empty() && static_cast<Eigen::Index>(continuous_.size()) != n) {
    throw InvalidArgument("continuous", "expected 0 or " + std::to_string(n) + " flags");
  }
  CheckNonNegative(params_.lambda_goal, "lambda_goal");
  CheckNonNegative(params_.sigma_goal, "sigma_goal");
  CheckNonNegative(params_.lambda_path, "lambda_path");
  CheckNonNegative(params_.sigma_path, "sigma_path");
  CheckNonNegative(params_.lambda_arms, "lambda_arms");
  CheckNonNegative(params_.sigma_arms, "sigma_arms");
  CheckNonNegative(params_.lambda_obstacle, "lambda_obstacle");
  CheckNonNegative(params_.sigma_obstacle, "sigma_obstacle");
  CheckPositive(params_.cost_resolution, "cost_resolution");
  CheckPositive(params_.gradient_step, "gradient_step");
  scratch_.resize(n);
  scratch_b_.resize(n);
}

double PotentialField::SquaredDistanceToDemonstration(const Eigen::VectorXd& q, int i,
                                                      Eigen::VectorXd* closest) const {
  const auto& path = demonstrations_[static_cast<std::size_t>(i)];
  double best = (q - path.front()).squaredNorm();
  if (closest != nullptr) *closest = path.front();
  for (std::size_t s = 0; s + 1 < path.size(); ++s) {
    const Eigen::VectorXd& a = path[s];
    const Eigen::VectorXd& b = path[s + 1];
    const double len2 = (b - a).squaredNorm();
    double t = 0.0;
    if (len2 > 0.0) t = std::clamp((q - a).dot(b - a) / len2, 0.0, 1.0);
    const double d2 = (q - a - t * (b - a)).squaredNorm();
    if (d2 < best) {
      best = d2;
      if (closest != nullptr) *closest = a + t * (b - a);
    }
  }
  return best;
}

double PotentialField::DistanceToDemonstration(const Eigen::VectorXd& q, int i) const {
  if (i < 0 || i >= static_cast<int>(demonstrations_.size())) {
    throw InvalidArgument("i", "expected a demonstration index below " + std::to_string(demonstrations_.size()));
  }
  return std::sqrt(SquaredDistanceToDemonstration(q, i, nullptr));
}

void PotentialField::WorkspaceTerms(const Eigen::VectorXd& q, double& arms, double& obstacles) {
  arms = 0.0;
  obstacles = 0.0;
  if (!distances_) return;
  const bool want_arms = params_.lambda_arms > 0 && distances_->num_arms() == 2;
  const bool want_obs = params_.lambda_obstacle > 0 && distances_->num_obstacles() > 0;
  if (!want_arms && !want_obs) return;
  distances_->Compute(q, wd_);
  if (want_arms) {
    const double d = wd_.arm_arm;
    arms = params_.lambda_arms * std::exp(-params_.sigma_arms * d * d);  // Eq 4.7
  }
  if (want_obs) {
    const int m = distances_->num_obstacles();
    double sum = 0.0;
    for (double d : wd_.arm_obstacle) sum += std::exp(-params_.sigma_obstacle * d * d);
    obstacles = params_.lambda_obstacle / m * sum;  // Eq 4.8
  }
}

PotentialField::Terms PotentialField::Evaluate(const Eigen::VectorXd& q) {
  ++evaluations_;
  Terms t;
  if (params_.lambda_goal > 0) {
    t.goal = params_.lambda_goal * (1.0 - std::exp(-params_.sigma_goal * (q - goal_).squaredNorm()));  // Eq 4.5
  }
  if (params_.lambda_path > 0 && !demonstrations_.empty()) {
    double sum = 0.0;
    for (int i = 0; i < static_cast<int>(demonstrations_.size()); ++i) {
      sum += 1.0 - std::exp(-params_.sigma_path * SquaredDistanceToDemonstration(q, i, nullptr));
    }
    t.paths = params_.lambda_path / static_cast<double>(demonstrations_.size()) * sum;  // Eq 4.6
  }
  WorkspaceTerms(q, t.arms, t.obstacles);
  return t;
}

Eigen::VectorXd PotentialField::Gradient(const Eigen::VectorXd& q) {
  const Eigen::Index n = q.size();
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  if (params_.lambda_goal > 0) {
    const Eigen::VectorXd d = q - goal_;
    g += params_.lambda_goal * params_.sigma_goal * std::exp(-params_.sigma_goal * d.squaredNorm()) * 2.0 * d;
  }
  if (params_.lambda_path > 0 && !demonstrations_.empty()) {
    const double scale = params_.lambda_path / static_cast<double>(demonstrations_.size());
    Eigen::VectorXd closest(n);
    for (int i = 0; i < static_cast<int>(demonstrations_.size()); ++i) {
      const double d2 = SquaredDistanceToDemonstration(q, i, &closest);
      g += scale * params_.sigma_path * std::exp(-params_.sigma_path * d2) * 2.0 * (q - closest);
    }
  }
  if (distances_ && ((params_.lambda_arms > 0 && distances_->num_arms() == 2) ||
                     (params_.lambda_obstacle > 0 && distances_->num_obstacles() > 0))) {
    const double h = params_.gradient_step;
    Eigen::VectorXd x = q;
    for (Eigen::Index k = 0; k < n; ++k) {
      double a1, o1, a2, o2;
      x[k] = q[k] + h;
      WorkspaceTerms(x, a1, o1);
      x[k] = q[k] - h;
      WorkspaceTerms(x, a2, o2);
      x[k] = q[k];
      evaluations_ += 2;
      g[k] += ((a1 + o1) - (a2 + o2)) / (2.0 * h);
    }
  }
  return g;
}

Eigen::VectorXd PotentialField::Delta(const Eigen::VectorXd& from, const Eigen::VectorXd& to) const {
  Eigen::VectorXd d = to - from;
  for (std::size_t i = 0; i < continuous_.size(); ++i) {
    if (continuous_[i]) d[static_cast<Eigen::Index>(i)] = WrapToPi(d[static_cast<Eigen::Index>(i)]);
  }
  return d;
}

MotionCostTerms PotentialField::MotionCost(const Eigen::VectorXd& q_i, const Eigen::VectorXd& q_f, double v_i,
                                           double v_f) {
  MotionCostTerms c;
  const Eigen::VectorXd d = Delta(q_i, q_f);
  c.length = d.norm();
  if (std::isnan(v_i)) v_i = Value(q_i);
  if (c.length <= 0.0) return c;
  if (std::isnan(v_f)) v_f = Value(q_i + d);
  const int steps = std::max(1, static_cast<int>(std::ceil(c.length / params_.cost_resolution)));
  const double ds = c.length / steps;
  double prev = v_i;
  for (int k = 1; k <= steps; ++k) {
    double v;
    if (k == steps) {
      v = v_f;
    } else {
      scratch_ = q_i + (static_cast<double>(k) / steps) * d;
      v = Value(scratch_);
    }
    c.integral += 0.5 * (prev + v) * ds;  // trapezoid rule
    c.variation += std::abs(v - prev);    // ∫ |dV/ds| ds of the piecewise-linear V
    prev = v;
  }
  return c;
}

MotionCostTerms PotentialField::PathCost(const std::vector<Eigen::VectorXd>& path) {
  MotionCostTerms sum;
  for (std::size_t s = 0; s + 1 < path.size(); ++s) {
    const MotionCostTerms t = MotionCost(path[s], path[s + 1]);
    sum.length += t.length;
    sum.integral += t.integral;
    sum.variation += t.variation;
  }
  return sum;
}

double MeanDistanceToDemonstrations(const std::vector<Eigen::VectorXd>& path,
                                    const std::vector<std::vector<Eigen::VectorXd>>& demonstrations,
                                    double resolution) {
  if (demonstrations.empty()) throw InvalidArgument("demonstrations", "expected at least one path");
  if (path.empty()) throw InvalidArgument("path", "expected at least one configuration");
  CheckPositive(resolution, "resolution");
  // Only the distances are needed: a field without goal and workspace terms.
  PotentialFieldParams params;
  PotentialField field(path.front(), demonstrations, params);
  auto nearest = [&](const Eigen::VectorXd& q) {
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < static_cast<int>(demonstrations.size()); ++i) {
      best = std::min(best, field.DistanceToDemonstration(q, i));
    }
    return best;
  };
  double sum = 0.0;
  std::int64_t count = 0;
  for (std::size_t s = 0; s + 1 < path.size(); ++s) {
    const Eigen::VectorXd d = path[s + 1] - path[s];
    const int steps = std::max(1, static_cast<int>(std::ceil(d.norm() / resolution)));
    for (int k = 0; k < steps; ++k) {
      sum += nearest(path[s] + (static_cast<double>(k) / steps) * d);
      ++count;
    }
  }
  sum += nearest(path.back());
  ++count;
  return sum / static_cast<double>(count);
}

}  // namespace synergos::planning
