#include "core/planning/first_order.h"

#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/planning/fos_kpiece.h"
#include "core/planning/planner.h"
#include "core/planning/vf_rrt.h"

namespace ob = ompl::base;

namespace synergos::planning {

Eigen::VectorXd BlendDirection(const Eigen::VectorXd& v_rand, const Eigen::VectorXd& v_field, double lambda) {
  const double c = std::clamp(v_rand.dot(v_field), -1.0, 1.0);
  // Component of v̂_rand orthogonal to v̂_field: the arc from v̂_field to v̂_rand lies in their plane.
  Eigen::VectorXd ortho = v_rand - c * v_field;
  const double ortho_norm = ortho.norm();
  if (ortho_norm < 1e-12) return c > 0 ? v_field : v_rand;  // parallel: both agree; opposite: no plane
  ortho /= ortho_norm;
  const double s = 0.5 * (1.0 - c);
  // a = cos(angle to v̂_field); log1p/expm1 keep it accurate for λ near λ_min and s near 0.
  double a = c;
  if (lambda > 0) a = 1.0 + std::log1p(-s * -std::expm1(-2.0 * lambda)) / lambda;
  a = std::clamp(a, c, 1.0);  // inside the arc (rounding only)
  return a * v_field + std::sqrt(std::max(0.0, 1.0 - a * a)) * ortho;
}

double UpdateLambda(double lambda, bool collided, double delta, double epsilon, double lambda_min,
                    double lambda_max) {
  double next;
  if (collided) {
    next = lambda * std::exp(-1.0);
  } else {
    const double ratio = epsilon > 0 ? std::clamp(delta / epsilon, 0.0, 1.0) : 1.0;
    next = lambda * std::exp(1.0 - 2.0 * std::pow(1.0 - ratio, 0.3));
  }
  return std::clamp(next, lambda_min, lambda_max);
}

StateValues::StateValues(const ob::StateSpace* space) : space_(space) {
  if ((map_ = dynamic_cast<const GroupValuesMap*>(space)) != nullptr) {
    size_ = map_->group_size();
  } else if (dynamic_cast<const ob::RealVectorStateSpace*>(space) != nullptr) {
    size_ = static_cast<int>(space->getDimension());
  } else {
    throw InvalidArgument("state_space", "expected a group space, B_k or a real-vector space, got " +
                                             (space ? space->getName() : std::string("null")));
  }
}

void StateValues::Get(const ob::State* state, Eigen::VectorXd& q) const {
  if (q.size() != size_) q.resize(size_);
  if (map_ != nullptr) {
    map_->ToGroupValues(state, q);
    return;
  }
  const double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
  for (int i = 0; i < size_; ++i) q[i] = v[i];
}

void StateValues::Set(const Eigen::VectorXd& q, ob::State* state) const {
  if (map_ != nullptr) {
    map_->FromGroupValues(q, state);
    return;
  }
  double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
  for (int i = 0; i < size_; ++i) v[i] = q[i];
}

std::function<Eigen::VectorXd(const ob::State*)> StateField(std::shared_ptr<const synergy::VectorField> field,
                                                             const ob::StateSpace* space) {
  auto values = std::make_shared<StateValues>(space);
  return [field = std::move(field), values](const ob::State* s) {
    Eigen::VectorXd q(values->size());
    values->Get(s, q);
    return field->At(q);
  };
}

double MeanFieldNorm(const synergy::VectorField& field, const ob::SpaceInformation& si, ob::StateSampler& sampler,
                     int samples) {
  StateValues values(si.getStateSpace().get());
  ob::State* s = si.allocState();
  Eigen::VectorXd q(values.size());
  double sum = 0.0;
  for (int i = 0; i < samples; ++i) {
    sampler.sampleUniform(s);
    values.Get(s, q);
    sum += field.At(q).norm();
  }
  si.freeState(s);
  const double mean = samples > 0 ? sum / samples : 0.0;
  return mean > 0 && std::isfinite(mean) ? mean : 1.0;
}

TreeCellFrame TreeCellFrame::FromTree(const synergy::SynergyTree& tree) {
  const auto& p = tree.parts();
  return {p.origin, p.axes, p.half_sides};
}

TreeCellFrame TreeCellFrame::FromBox(const synergy::SynergyBox& box) {
  return {box.mean(), box.axes(), box.half_widths()};
}

BoxProjection::BoxProjection(const ob::StateSpace* space, TreeCellFrame frame, int cells_per_axis)
    : ob::ProjectionEvaluator(space), frame_(std::move(frame)), values_(space), cells_(cells_per_axis) {
  const Eigen::Index n = frame_.origin.size(), k = frame_.half_sides.size();
  if (k < 1 || n != values_.size() || frame_.axes.rows() != n || frame_.axes.cols() != k ||
      !(frame_.half_sides.array() > 0).all() || !frame_.axes.allFinite() || !frame_.origin.allFinite()) {
    throw InvalidArgument("frame", "expected B_k over the " + std::to_string(values_.size()) +
                                       " state values with k >= 1 positive half sides, got n = " +
                                       std::to_string(n) + ", k = " + std::to_string(k));
  }
  if (cells_per_axis < 1) {
    throw InvalidArgument("cells_per_axis", "expected >= 1, got " + std::to_string(cells_per_axis));
  }
  q_.resize(n);
  defaultCellSizes();
}

void BoxProjection::project(const ob::State* state, Eigen::Ref<Eigen::VectorXd> projection) const {
  values_.Get(state, q_);
  q_ -= frame_.origin;
  projection.noalias() = frame_.axes.transpose() * q_;
}

void BoxProjection::defaultCellSizes() {
  cellSizes_.resize(static_cast<std::size_t>(frame_.half_sides.size()));
  for (Eigen::Index j = 0; j < frame_.half_sides.size(); ++j) {
    cellSizes_[static_cast<std::size_t>(j)] = 2.0 * frame_.half_sides[j] / cells_;
  }
}

void BoxProjection::SetCellsPerAxis(int cells) {
  if (cells < 1) throw InvalidArgument("cells_per_axis", "expected >= 1, got " + std::to_string(cells));
  cells_ = cells;
  defaultCellSizes();
}

std::uint32_t PlannerSeed(std::uint32_t seed, const ob::SpaceInformation& si, ob::StateSampler& sampler) {
  if (seed != 0) return seed;
  ob::State* s = si.allocState();
  sampler.sampleUniform(s);
  std::vector<double> reals;
  si.getStateSpace()->copyToReals(reals, s);
  si.freeState(s);
  std::uint64_t h = 0x243F6A8885A308D3ull;
  for (double r : reals) {
    std::uint64_t bits = 0;
    static_assert(sizeof(bits) == sizeof(r), "double is 64-bit");
    std::memcpy(&bits, &r, sizeof(bits));
    h = MixSeed(h ^ bits, 0x464F53ull);
  }
  const auto out = static_cast<std::uint32_t>(h);
  return out != 0 ? out : 1u;
}

bool IsFirstOrderPlanner(const std::string& id) {
  return id == kVfRrt || id == kVfRrtOriginal || id == kFosKpiece || id == kFosBkpiece;
}

void ValidateFirstOrderRequest(const std::string& id, const synergy::SynergyTree* tree, int n) {
  if (!IsFirstOrderPlanner(id)) return;
  if (tree == nullptr) {
    throw InvalidArgument("synergy_tree", "planner \"" + id + "\" follows a synergy tree; none was given");
  }
  if (tree->dimension() != n) {
    throw InvalidArgument("synergy_tree", "expected a tree over the " + std::to_string(n) +
                                              " group coordinates, got " + std::to_string(tree->dimension()));
  }
}

ob::PlannerPtr MakeFirstOrderPlanner(const std::string& id, const ob::SpaceInformationPtr& si,
                                     const std::shared_ptr<const synergy::SynergyTree>& tree, double range,
                                     std::uint32_t seed) {
  if (!tree) throw InvalidArgument("synergy_tree", "planner \"" + id + "\" follows a synergy tree; none was given");
  if (id == kVfRrt) {
    auto p = std::make_shared<VfRrt>(si, tree);
    p->setRange(range);
    p->setSeed(seed);
    return p;
  }
  if (id == kVfRrtOriginal) {
    auto p = std::make_shared<VfRrtOriginal>(si, tree);
    if (range > 0) p->setRange(range);
    p->setGoalTolerance(range);
    p->setSeed(seed);
    return p;
  }
  if (id == kFosKpiece || id == kFosBkpiece) {
    auto p = std::make_shared<FosKpiece>(si, tree, TreeCellFrame::FromTree(*tree), id == kFosBkpiece);
    p->setRange(range);
    p->setSeed(seed);
    return p;
  }
  return nullptr;
}

}  // namespace synergos::planning
