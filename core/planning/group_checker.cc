#include "core/planning/group_checker.h"

#include <algorithm>
#include <cmath>

#include "core/common/angles.h"
#include "core/common/check.h"
#include "core/common/error.h"

namespace synergos::planning {
namespace {

constexpr double kMaxStepM = 0.01;  // prismatic step, as collision::MotionParams' default

}  // namespace

GroupChecker::GroupChecker(collision::CollisionWorldPtr world, const std::string& group,
                           const Eigen::VectorXd& base_state, double resolution_rad,
                           const collision::AllowedCollisions* allowed)
    : world_(std::move(world)), allowed_(allowed) {
  const robot::RobotModel& model = world_->robot();
  group_ = &model.FindGroup(group);
  pairs_ = world_->GroupPairs(group).get();
  model.CheckState(base_state, "start_state");
  if (!(std::isfinite(resolution_rad) && resolution_rad > 0)) {
    throw InvalidArgument("motion_resolution_rad",
                          "expected a positive resolution in rad, got " + std::to_string(resolution_rad));
  }
  resolution_ = resolution_rad;
  checker_ = std::make_unique<collision::CollisionChecker>(world_);
  const int n = size();
  continuous_.resize(n);
  prismatic_.resize(n);
  lower_.resize(n);
  upper_.resize(n);
  for (int i = 0; i < n; ++i) {
    const robot::Variable& v = model.variables()[group_->variables[i]];
    continuous_[i] = v.topology == robot::Topology::kContinuous;
    prismatic_[i] = model.joints()[v.joint].kind == robot::JointKind::kPrismatic;
    lower_[i] = v.limits.lower;
    upper_[i] = v.limits.upper;
  }
  full_ = base_state;
  full_b_ = base_state;
  qa_.resize(n);
  qb_.resize(n);
}

GroupChecker::~GroupChecker() = default;

bool GroupChecker::WithinLimits(const Eigen::VectorXd& q) const {
  for (int i = 0; i < size(); ++i) {
    if (continuous_[i]) continue;
    if (!(q[i] >= lower_[i] - 1e-9 && q[i] <= upper_[i] + 1e-9)) return false;
  }
  return true;
}

const Eigen::VectorXd& GroupChecker::FullState(const Eigen::VectorXd& q) {
  for (int i = 0; i < size(); ++i) {
    full_[group_->variables[i]] = continuous_[i] ? WrapToPi(q[i]) : q[i];
  }
  return full_;
}

bool GroupChecker::IsValid(const Eigen::VectorXd& q) {
  if (!WithinLimits(q)) return false;
  ++checks_;
  return !checker_->InCollision(FullState(q), *pairs_, collision::Margin::kPlanning, allowed_);
}

void GroupChecker::Interpolate(const Eigen::VectorXd& q1, const Eigen::VectorXd& q2, double t,
                               Eigen::VectorXd& out) const {
  for (int i = 0; i < size(); ++i) {
    const double d = continuous_[i] ? WrapToPi(q2[i] - q1[i]) : q2[i] - q1[i];
    out[i] = q1[i] + t * d;
  }
}

int GroupChecker::Steps(const Eigen::VectorXd& q1, const Eigen::VectorXd& q2) const {
  double steps = 1.0;
  for (int i = 0; i < size(); ++i) {
    const double d = std::abs(continuous_[i] ? WrapToPi(q2[i] - q1[i]) : q2[i] - q1[i]);
    steps = std::max(steps, std::ceil(d / (prismatic_[i] ? kMaxStepM : resolution_)));
  }
  return static_cast<int>(steps);
}

bool GroupChecker::CheckMotion(const Eigen::VectorXd& q1, const Eigen::VectorXd& q2,
                               const CancellationToken* stop) {
  // Limits: both ends inside the (convex) limit box means every interpolated state is inside.
  if (!WithinLimits(q2)) return false;
  const int n = Steps(q1, q2);
  collision::MotionParams params;
  params.max_step_rad = resolution_;
  params.max_step_m = kMaxStepM;
  if (n <= kChunkStates) {
    full_b_ = FullState(q1);
    const auto r = checker_->CheckMotion(full_b_, FullState(q2), *pairs_, collision::Margin::kPlanning,
                                         params, allowed_);
    checks_ += r.states_checked;
    return r.valid;
  }
  // Chunk c covers steps [c * kChunkStates, min((c + 1) * kChunkStates, n)]. Chunks are visited
  // last first, then in breadth-first bisection order of their indices, as CheckMotion visits
  // states, so a blocked motion is usually found after a few chunks.
  const int chunks = (n + kChunkStates - 1) / kChunkStates;
  auto check_chunk = [&](int c) {
    const int s0 = c * kChunkStates;
    const int s1 = std::min(n, s0 + kChunkStates);
    Interpolate(q1, q2, static_cast<double>(s0) / n, qa_);
    Interpolate(q1, q2, static_cast<double>(s1) / n, qb_);
    full_b_ = FullState(qa_);
    const auto r = checker_->CheckMotion(full_b_, FullState(qb_), *pairs_, collision::Margin::kPlanning,
                                         params, allowed_);
    checks_ += r.states_checked;
    return r.valid;
  };
  if (!check_chunk(chunks - 1)) return false;
  bisect_.clear();
  bisect_.emplace_back(-1, chunks - 1);
  for (std::size_t head = 0; head < bisect_.size(); ++head) {
    const auto [lo, hi] = bisect_[head];
    if (hi - lo < 2) continue;
    const int mid = lo + (hi - lo) / 2;
    if (stop != nullptr && stop->ShouldStop()) return false;
    if (!check_chunk(mid)) return false;
    bisect_.emplace_back(lo, mid);
    bisect_.emplace_back(mid, hi);
  }
  return true;
}

double GroupChecker::LastValidFraction(const Eigen::VectorXd& q1, const Eigen::VectorXd& q2) {
  const int n = Steps(q1, q2);
  for (int k = 1; k <= n; ++k) {
    Interpolate(q1, q2, static_cast<double>(k) / n, qa_);
    if (!IsValid(qa_)) return static_cast<double>(k - 1) / n;
  }
  return 1.0;
}

}  // namespace synergos::planning
