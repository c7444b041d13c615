#include "core/planning/ompl_bridge.h"

#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/util/Console.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <string>

#include "core/common/angles.h"
#include "core/common/error.h"
#include "core/common/log.h"

namespace ob = ompl::base;

namespace synergos::planning {

// ---- seeds ------------------------------------------------------------------

std::uint64_t MixSeed(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  auto splitmix = [](std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
  };
  const std::uint64_t h = splitmix(splitmix(splitmix(seed) ^ a) ^ (b * 0xD1B54A32D192ED03ull));
  return h & 0xFFFFFFFFull;
}

namespace {

template <class Base>
class SeededSampler : public Base {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint64_t seed) : Base(space) {
    this->rng_.setLocalSeed(static_cast<std::uint_fast32_t>(seed));
  }
};

void SeedComponent(ob::StateSpace& space, std::uint64_t seed, std::uint64_t component) {
  auto counter = std::make_shared<std::atomic<std::uint64_t>>(0);
  if (dynamic_cast<ob::SO2StateSpace*>(&space) != nullptr) {
    space.setStateSamplerAllocator([seed, component, counter](const ob::StateSpace* s) {
      return std::make_shared<SeededSampler<ob::SO2StateSampler>>(
          s, MixSeed(seed, component, counter->fetch_add(1)));
    });
  } else if (dynamic_cast<ob::RealVectorStateSpace*>(&space) != nullptr) {
    space.setStateSamplerAllocator([seed, component, counter](const ob::StateSpace* s) {
      return std::make_shared<SeededSampler<ob::RealVectorStateSampler>>(
          s, MixSeed(seed, component, counter->fetch_add(1)));
    });
  } else {
    throw InvalidArgument("state_space", "cannot seed the samplers of space " + space.getName() +
                                             ": expected real-vector, SO2 or compound of those");
  }
}

}  // namespace

void SeedSamplers(ob::StateSpace& space, std::uint64_t seed) {
  if (auto* compound = dynamic_cast<ob::CompoundStateSpace*>(&space)) {
    for (unsigned int c = 0; c < compound->getSubspaceCount(); ++c) {
      SeedComponent(*compound->getSubspace(c), seed, c);
    }
    return;
  }
  SeedComponent(space, seed, 0);
}

// ---- spaces -----------------------------------------------------------------

WeightedRealVectorStateSpace::WeightedRealVectorStateSpace(std::vector<double> weights)
    : RealVectorStateSpace(static_cast<unsigned int>(weights.size())), weights_(std::move(weights)) {
  setName("Weighted" + getName());
}

double WeightedRealVectorStateSpace::distance(const ob::State* a, const ob::State* b) const {
  const double* x = a->as<StateType>()->values;
  const double* y = b->as<StateType>()->values;
  double sum = 0.0;
  for (std::size_t i = 0; i < weights_.size(); ++i) {
    const double d = weights_[i] * (x[i] - y[i]);
    sum += d * d;
  }
  return std::sqrt(sum);
}

double WeightedRealVectorStateSpace::getMaximumExtent() const {
  double sum = 0.0;
  for (std::size_t i = 0; i < weights_.size(); ++i) {
    const double d = weights_[i] * (bounds_.high[i] - bounds_.low[i]);
    sum += d * d;
  }
  return std::sqrt(sum);
}

GroupStateSpace::GroupStateSpace(const robot::RobotModel& model, const robot::Group& group) {
  setName("Group_" + group.name);
  std::vector<double> weights;
  std::vector<int> bounded;
  slots_.resize(group.variables.size());
  for (std::size_t i = 0; i < group.variables.size(); ++i) {
    const robot::Variable& v = model.variables()[group.variables[i]];
    if (v.topology == robot::Topology::kBounded) {
      slots_[i] = {0, static_cast<int>(bounded.size())};
      bounded.push_back(static_cast<int>(i));
      weights.push_back(group.distance_weights.empty() ? 1.0 : group.distance_weights[i]);
    }
  }
  int component = 0;
  if (!bounded.empty()) {
    auto rv = std::make_shared<WeightedRealVectorStateSpace>(weights);
    ob::RealVectorBounds bounds(static_cast<unsigned int>(bounded.size()));
    for (std::size_t j = 0; j < bounded.size(); ++j) {
      const auto& lim = model.variables()[group.variables[bounded[j]]].limits;
      bounds.setLow(static_cast<unsigned int>(j), lim.lower);
      bounds.setHigh(static_cast<unsigned int>(j), lim.upper);
    }
    rv->setBounds(bounds);
    addSubspace(rv, 1.0);
    component = 1;
  }
  for (std::size_t i = 0; i < group.variables.size(); ++i) {
    const robot::Variable& v = model.variables()[group.variables[i]];
    if (v.topology == robot::Topology::kContinuous) {
      slots_[i] = {component++, -1};
      addSubspace(std::make_shared<ob::SO2StateSpace>(),
                  group.distance_weights.empty() ? 1.0 : group.distance_weights[i]);
    }
  }
  lock();
}

void GroupStateSpace::ToGroupValues(const ob::State* state, Eigen::VectorXd& q) const {
  const auto* cs = state->as<ob::CompoundState>();
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    const Slot& s = slots_[i];
    q[static_cast<Eigen::Index>(i)] =
        s.index >= 0 ? cs->components[s.component]->as<ob::RealVectorStateSpace::StateType>()->values[s.index]
                     : cs->components[s.component]->as<ob::SO2StateSpace::StateType>()->value;
  }
}

void GroupStateSpace::FromGroupValues(const Eigen::VectorXd& q, ob::State* state) const {
  auto* cs = state->as<ob::CompoundState>();
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    const Slot& s = slots_[i];
    const double v = q[static_cast<Eigen::Index>(i)];
    if (s.index >= 0) {
      cs->components[s.component]->as<ob::RealVectorStateSpace::StateType>()->values[s.index] = v;
    } else {
      cs->components[s.component]->as<ob::SO2StateSpace::StateType>()->value = WrapToPi(v);
    }
  }
}

BkStateSpace::BkStateSpace(std::shared_ptr<const synergy::SynergyBox> box, std::vector<bool> continuous)
    : RealVectorStateSpace(box ? static_cast<unsigned int>(box->dimension()) : 0u),
      box_(std::move(box)),
      continuous_(std::move(continuous)) {
  if (!box_ || box_->dimension() < 1) {
    throw InvalidArgument("box", "expected a synergy box B_k with k >= 1, got " +
                                     std::string(box_ ? "k = 0 (a single point)" : "none"));
  }
  setName("B_k");
  ob::RealVectorBounds bounds(static_cast<unsigned int>(box_->dimension()));
  for (int j = 0; j < box_->dimension(); ++j) {
    bounds.setLow(static_cast<unsigned int>(j), -box_->half_widths()[j]);
    bounds.setHigh(static_cast<unsigned int>(j), box_->half_widths()[j]);
  }
  setBounds(bounds);
}

void BkStateSpace::ToGroupValues(const ob::State* state, Eigen::VectorXd& q) const {
  // q = μ + U_k z (Section 3.1.3); no allocation: q has the right size.
  const Eigen::Map<const Eigen::VectorXd> z(state->as<StateType>()->values, box_->dimension());
  q.noalias() = box_->axes() * z;
  q += box_->mean();
}

void BkStateSpace::FromGroupValues(const Eigen::VectorXd& q, ob::State* state) const {
  Eigen::VectorXd aligned = q;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    if (continuous_[static_cast<std::size_t>(i)]) {
      aligned[i] = box_->mean()[i] + WrapToPi(q[i] - box_->mean()[i]);
    }
  }
  const Eigen::VectorXd z = box_->ToBoxCoordinates(aligned);
  double* out = state->as<StateType>()->values;
  for (int j = 0; j < box_->dimension(); ++j) {
    out[j] = std::clamp(z[j], -box_->half_widths()[j], box_->half_widths()[j]);
  }
}

// ---- validity -----------------------------------------------------------------

GroupValidityChecker::GroupValidityChecker(const ob::SpaceInformationPtr& si, const GroupValuesMap& map,
                                           GroupChecker& checker)
    : ob::StateValidityChecker(si), map_(map), checker_(checker), q_(map.group_size()) {}

bool GroupValidityChecker::isValid(const ob::State* state) const {
  map_.ToGroupValues(state, q_);
  return checker_.IsValid(q_);
}

GroupMotionValidator::GroupMotionValidator(const ob::SpaceInformationPtr& si, const GroupValuesMap& map,
                                           GroupChecker& checker, const CancellationToken* stop)
    : ob::MotionValidator(si),
      map_(map),
      checker_(checker),
      stop_(stop),
      q1_(map.group_size()),
      q2_(map.group_size()) {}

bool GroupMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  map_.ToGroupValues(s1, q1_);
  map_.ToGroupValues(s2, q2_);
  const bool ok = checker_.CheckMotion(q1_, q2_, stop_);
  if (ok) {
    ++valid_;
  } else {
    ++invalid_;
  }
  return ok;
}

bool GroupMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                       std::pair<ob::State*, double>& last_valid) const {
  map_.ToGroupValues(s1, q1_);
  map_.ToGroupValues(s2, q2_);
  const double t = checker_.LastValidFraction(q1_, q2_);
  if (t >= 1.0) {
    ++valid_;
    return true;
  }
  ++invalid_;
  last_valid.second = t;
  if (last_valid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, t, last_valid.first);
  return false;
}

// ---- termination ----------------------------------------------------------------

ob::PlannerTerminationCondition TerminationCondition(const CancellationToken& token,
                                                     std::int64_t max_evaluations,
                                                     std::int64_t* evaluations) {
  auto count = std::make_shared<std::int64_t>(0);
  return ob::PlannerTerminationCondition([&token, max_evaluations, evaluations, count] {
    ++*count;
    if (evaluations != nullptr) *evaluations = *count;
    return token.ShouldStop() || (max_evaluations > 0 && *count > max_evaluations);
  });
}

// ---- log -------------------------------------------------------------------------

namespace {

class OmplLogHandler : public ompl::msg::OutputHandler {
 public:
  void log(const std::string& text, ompl::msg::LogLevel level, const char* filename, int line) override {
    const std::string message = "ompl: " + text;
    switch (level) {
      case ompl::msg::LOG_WARN:
        log::Warn(message);
        break;
      case ompl::msg::LOG_ERROR:
        log::Error(message + " (" + (filename ? filename : "?") + ":" + std::to_string(line) + ")");
        break;
      case ompl::msg::LOG_NONE:
        break;
      default:
        log::Debug(message);
        break;
    }
  }
};

}  // namespace

void InstallOmplLogHandler() {
  static std::once_flag once;
  std::call_once(once, [] {
    static OmplLogHandler handler;
    ompl::msg::useOutputHandler(&handler);
    ompl::msg::setLogLevel(ompl::msg::LOG_INFO);
  });
}

}  // namespace synergos::planning
