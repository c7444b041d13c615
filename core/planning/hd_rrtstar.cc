#include "core/planning/hd_rrtstar.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/tools/config/SelfConfig.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/common/error.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace synergos::planning {

// ---- maps and objective ----------------------------------------------------------------------

void RealVectorValuesMap::ToGroupValues(const ob::State* state, Eigen::VectorXd& q) const {
  const double* x = state->as<ob::RealVectorStateSpace::StateType>()->values;
  for (int i = 0; i < size_; ++i) q[i] = x[i];
}

void RealVectorValuesMap::FromGroupValues(const Eigen::VectorXd& q, ob::State* state) const {
  double* x = state->as<ob::RealVectorStateSpace::StateType>()->values;
  for (int i = 0; i < size_; ++i) x[i] = q[i];
}

HdMotionCostObjective::HdMotionCostObjective(const ob::SpaceInformationPtr& si, const GroupValuesMap& map,
                                             std::shared_ptr<PotentialField> field)
    : ob::OptimizationObjective(si), map_(map), field_(std::move(field)) {
  if (!field_) throw InvalidArgument("field", "expected a potential field, got null");
  if (field_->dimension() != map_.group_size()) {
    throw InvalidArgument("field", "expected a field over " + std::to_string(map_.group_size()) +
                                       " coordinates, got " + std::to_string(field_->dimension()));
  }
  description_ = "HD motion cost (Eq 4.9)";
  q1_.resize(map_.group_size());
  q2_.resize(map_.group_size());
}

ob::Cost HdMotionCostObjective::stateCost(const ob::State*) const {
  return identityCost();
}

MotionCostTerms HdMotionCostObjective::MotionTerms(const ob::State* s1, const ob::State* s2) const {
  map_.ToGroupValues(s1, q1_);
  map_.ToGroupValues(s2, q2_);
  return field_->MotionCost(q1_, q2_);
}

double HdMotionCostObjective::MotionCost(const ob::State* s1, double v1, const ob::State* s2, double v2) const {
  map_.ToGroupValues(s1, q1_);
  map_.ToGroupValues(s2, q2_);
  return WeightedCost(field_->MotionCost(q1_, q2_, v1, v2), weights_);
}

ob::Cost HdMotionCostObjective::motionCost(const ob::State* s1, const ob::State* s2) const {
  return ob::Cost(WeightedCost(MotionTerms(s1, s2), weights_));
}

ob::Cost HdMotionCostObjective::motionCostHeuristic(const ob::State* s1, const ob::State* s2) const {
  map_.ToGroupValues(s1, q1_);
  map_.ToGroupValues(s2, q2_);
  // c_I, c_D >= 0 (V >= 0): ω_P c_P is a lower bound. Continuous coordinates the shorter way.
  return ob::Cost(weights_.length * field_->MotionLength(q1_, q2_));
}

void HdMotionCostObjective::SetWeights(const MotionCostWeights& w) {
  if (!(w.length >= 0 && w.integral >= 0 && w.variation >= 0 && std::isfinite(w.sum()))) {
    throw InvalidArgument("weights", "expected finite weights >= 0");
  }
  weights_ = w;
  has_weights_ = true;
}

void HdMotionCostObjective::SetWeightsFromStraightMotion(const ob::State* start, const ob::State* goal) {
  SetWeights(WeightsFromStraightMotion(MotionTerms(start, goal)));
}

double HdMotionCostObjective::Potential(const ob::State* s) const {
  map_.ToGroupValues(s, q1_);
  return field_->Value(q1_);
}

void HdMotionCostObjective::PotentialGradient(const ob::State* s, std::vector<double>& gradient) const {
  const auto& space = si_->getStateSpace();
  std::vector<double> x;
  space->copyToReals(x, s);
  const Eigen::Index d = static_cast<Eigen::Index>(x.size());
  const Eigen::Index n = map_.group_size();
  if (jacobian_.cols() != d) {
    // The map is affine (q = x reordered, or μ + U_k z): unit differences give J exactly.
    jacobian_.resize(n, d);
    ob::State* tmp = si_->allocState();
    Eigen::VectorXd q0(n), q(n);
    map_.ToGroupValues(s, q0);
    for (Eigen::Index j = 0; j < d; ++j) {
      std::vector<double> y = x;
      y[static_cast<std::size_t>(j)] += 1.0;
      space->copyFromReals(tmp, y);
      map_.ToGroupValues(tmp, q);
      jacobian_.col(j) = q - q0;
    }
    si_->freeState(tmp);
  }
  map_.ToGroupValues(s, q1_);
  const Eigen::VectorXd g = jacobian_.transpose() * field_->Gradient(q1_);
  gradient.assign(g.data(), g.data() + g.size());
}

// ---- HD-RRT* -------------------------------------------------------------------------------

struct HdRrtStar::Motion {
  ob::State* state = nullptr;
  Motion* parent = nullptr;
  double cost = 0.0;  // cost-to-come
  double inc = 0.0;   // cost of the motion parent -> this
  double potential = std::numeric_limits<double>::quiet_NaN();  // V at the state (HD objective)
  std::vector<Motion*> children;
};

HdRrtStar::HdRrtStar(const ob::SpaceInformationPtr& si) : ob::Planner(si, "HD-RRTstar") {
  specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
  specs_.optimizingPaths = true;
  specs_.canReportIntermediateSolutions = true;
  specs_.directed = true;
  declareParam<double>("range", this, &HdRrtStar::setRange, &HdRrtStar::getRange, "0.:1.:10000.");
  declareParam<double>("p_grad", this, &HdRrtStar::setGradientProbability, &HdRrtStar::getGradientProbability,
                       "0.:.05:1.");
  declareParam<double>("p_bias", this, &HdRrtStar::setPathBias, &HdRrtStar::getPathBias, "0.:.05:1.");
  declareParam<double>("goal_bias", this, &HdRrtStar::setGoalBias, &HdRrtStar::getGoalBias, "0.:.05:1.");
  declareParam<double>("rewire_factor", this, &HdRrtStar::setRewireFactor, &HdRrtStar::getRewireFactor,
                       "1.0:0.01:4.0");
  declareParam<bool>("node_rejection", this, &HdRrtStar::setNodeRejection, &HdRrtStar::getNodeRejection, "0,1");
  declareParam<unsigned int>("max_iterations", this, &HdRrtStar::setMaxIterations, &HdRrtStar::getMaxIterations,
                             "0:1000:100000000");
  declareParam<unsigned int>("seed", this, &HdRrtStar::setSeed, &HdRrtStar::getSeed, "0:1:4294967295");
}

HdRrtStar::~HdRrtStar() {
  FreeMemory();
}

void HdRrtStar::setSeed(unsigned int seed) {
  seed_ = seed;
  rng_.setLocalSeed(seed);
}

void HdRrtStar::setup() {
  ob::Planner::setup();
  auto check01 = [](double p, const char* field) {
    if (!(p >= 0 && p <= 1)) throw InvalidArgument(field, "expected a probability in [0, 1], got " + std::to_string(p));
  };
  check01(p_grad_, "p_grad");
  check01(p_bias_, "p_bias");
  check01(goal_bias_, "goal_bias");
  if (!(range_ >= 0 && std::isfinite(range_))) throw InvalidArgument("range", "expected a finite range >= 0");
  if (!(rewire_factor_ >= 1.0)) throw InvalidArgument("rewire_factor", "expected >= 1");
  step_ = range_ > 0 ? range_ : 0.2 * si_->getMaximumExtent();
  const double d = si_->getStateDimension();
  k_rrt_ = rewire_factor_ * (std::exp(1.0) + std::exp(1.0) / d);
  if (!nn_) nn_.reset(ompl::tools::SelfConfig::getDefaultNearestNeighbors<Motion*>(this));
  nn_->setDistanceFunction([this](const Motion* a, const Motion* b) { return si_->distance(a->state, b->state); });
}

void HdRrtStar::FreeMemory() {
  if (nn_) {
    std::vector<Motion*> motions;
    nn_->list(motions);
    for (Motion* m : motions) {
      if (m->state != nullptr) si_->freeState(m->state);
      delete m;
    }
  }
  if (goal_state_ != nullptr) {
    si_->freeState(goal_state_);
    goal_state_ = nullptr;
  }
}

void HdRrtStar::clear() {
  ob::Planner::clear();
  sampler_.reset();
  FreeMemory();
  if (nn_) nn_->clear();
  start_motion_ = nullptr;
  goal_motions_.clear();
  best_ = nullptr;
  history_.clear();
  iterations_ = attempts_ = grown_ = rejected_samples_ = rejected_nodes_ = gradient_steps_ = 0;
}

std::size_t HdRrtStar::tree_nodes() const {
  return nn_ ? nn_->size() : 0;
}

double HdRrtStar::best_cost() const {
  return best_ != nullptr ? best_cost_ : std::numeric_limits<double>::infinity();
}

double HdRrtStar::valid_motion_rate() const {
  return attempts_ == 0 ? 0.0 : static_cast<double>(grown_) / static_cast<double>(attempts_);
}

double HdRrtStar::EdgeCost(const Motion* a, const ob::State* s, double v) const {
  if (hd_ != nullptr) return hd_->MotionCost(a->state, a->potential, s, v);
  return opt_->motionCost(a->state, s).value();
}

std::vector<const HdRrtStar::Motion*> HdRrtStar::BestPath() const {
  std::vector<const Motion*> path;
  for (const Motion* m = best_; m != nullptr; m = m->parent) path.push_back(m);
  std::reverse(path.begin(), path.end());
  return path;
}

void HdRrtStar::SampleNearPath(ob::State* out) {
  // A point chosen uniformly along the best path (by length), then a uniform sample within ε of it.
  const std::vector<const Motion*> path = BestPath();
  std::vector<double> cumulative(path.size(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i) {
    cumulative[i] = cumulative[i - 1] + si_->distance(path[i - 1]->state, path[i]->state);
  }
  const double total = cumulative.back();
  ob::State* point = si_->allocState();
  if (path.size() < 2 || total <= 0) {
    si_->copyState(point, path.front()->state);
  } else {
    const double u = rng_.uniform01() * total;
    std::size_t i = static_cast<std::size_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin());
    i = std::clamp<std::size_t>(i, 1, path.size() - 1);
    const double seg = cumulative[i] - cumulative[i - 1];
    const double t = seg > 0 ? (u - cumulative[i - 1]) / seg : 0.0;
    si_->getStateSpace()->interpolate(path[i - 1]->state, path[i]->state, std::clamp(t, 0.0, 1.0), point);
  }
  sampler_->sampleUniformNear(out, point, step_);
  si_->freeState(point);
}

void HdRrtStar::StepAlong(const ob::State* from, const std::vector<double>& direction, double length,
                          ob::State* out) {
  const auto& space = si_->getStateSpace();
  std::vector<double> x;
  space->copyToReals(x, from);
  double norm = 0.0;
  for (double v : direction) norm += v * v;
  norm = std::sqrt(norm);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += length * direction[i] / norm;
  space->copyFromReals(out, x);
  space->enforceBounds(out);
}

bool HdRrtStar::NewConf(const Motion* near, const ob::State* q_rand, ob::State* out) {
  const auto& space = si_->getStateSpace();
  auto straight_towards = [&](const ob::State* target) {
    const double d = si_->distance(near->state, target);
    if (d <= 1e-12) return false;
    if (d > step_) {
      space->interpolate(near->state, target, step_ / d, out);
    } else {
      si_->copyState(out, target);
    }
    return true;
  };
  // Alg 7 line 1: the plain step with probability 1 - P_grad (always without the HD objective).
  if (hd_ == nullptr || p_grad_ <= 0 || rng_.uniform01() >= p_grad_) return straight_towards(q_rand);
  ++gradient_steps_;
  const MotionCostWeights& w = hd_->weights();
  const double omega = w.sum() * rng_.uniform01();  // line 3
  if (omega < w.length || w.sum() <= 0) return straight_towards(goal_state_);  // line 5: minimises c_P
  std::vector<double> g;
  hd_->PotentialGradient(near->state, g);
  double g2 = 0.0;
  for (double v : g) g2 += v * v;
  if (!(g2 > 1e-24) || !std::isfinite(g2)) return straight_towards(q_rand);  // flat field: no direction
  std::vector<double> dir(g.size());
  if (omega < w.length + w.integral) {
    // Line 7: along -∇V, minimises c_I.
    for (std::size_t i = 0; i < g.size(); ++i) dir[i] = -g[i];
  } else {
    // Line 9: a random unit vector orthogonal to ∇V, minimises c_D.
    if (g.size() < 2) return straight_towards(q_rand);
    double dot = 0.0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      dir[i] = rng_.gaussian01();
      dot += dir[i] * g[i];
    }
    double n2 = 0.0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      dir[i] -= dot / g2 * g[i];
      n2 += dir[i] * dir[i];
    }
    if (!(n2 > 1e-24)) return straight_towards(q_rand);
  }
  StepAlong(near->state, dir, step_, out);
  return si_->distance(near->state, out) > 1e-12;
}

void HdRrtStar::UpdateSubtreeCosts(Motion* m) {
  for (Motion* c : m->children) {
    c->cost = m->cost + c->inc;
    UpdateSubtreeCosts(c);
  }
}

void HdRrtStar::UpdateBest(double elapsed) {
  Motion* best = best_;
  double cost = best_ != nullptr ? best_->cost : std::numeric_limits<double>::infinity();
  for (Motion* g : goal_motions_) {
    if (g->cost < cost) {
      cost = g->cost;
      best = g;
    }
  }
  if (best == nullptr) return;
  const bool improved = best_ == nullptr || cost < best_cost_ - 1e-12 * std::max(1.0, std::abs(best_cost_));
  best_ = best;
  best_cost_ = cost;
  if (!improved) return;
  history_.push_back({elapsed, iterations_, cost});
  if (const auto& callback = pdef_->getIntermediateSolutionCallback()) {
    std::vector<const ob::State*> states;
    for (const Motion* m : BestPath()) states.push_back(m->state);
    callback(this, states, ob::Cost(cost));
  }
}

ob::PlannerStatus HdRrtStar::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  auto* goal = dynamic_cast<ob::GoalSampleableRegion*>(pdef_->getGoal().get());
  if (goal == nullptr) return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  if (pdef_->hasOptimizationObjective()) {
    opt_ = pdef_->getOptimizationObjective();
  } else {
    opt_ = std::make_shared<ob::PathLengthOptimizationObjective>(si_);
    pdef_->setOptimizationObjective(opt_);
  }
  hd_ = dynamic_cast<HdMotionCostObjective*>(opt_.get());
  using Clock = std::chrono::steady_clock;
  const Clock::time_point t0 = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };

  // Alg 5 line 1: T rooted at q_start.
  while (const ob::State* st = pis_.nextStart()) {
    auto* m = new Motion;
    m->state = si_->allocState();
    si_->copyState(m->state, st);
    m->cost = 0.0;
    if (hd_ != nullptr) m->potential = hd_->Potential(m->state);
    nn_->add(m);
    if (start_motion_ == nullptr) start_motion_ = m;
  }
  if (start_motion_ == nullptr) return ob::PlannerStatus::INVALID_START;
  if (goal_state_ == nullptr) {
    // q_goal of NEWCONF's goal direction, the heuristic and the weights: the first goal sample.
    const ob::State* g = pis_.nextGoal(ptc);
    if (g == nullptr) return ob::PlannerStatus::INVALID_GOAL;
    goal_state_ = si_->allocState();
    si_->copyState(goal_state_, g);
  }
  if (hd_ != nullptr && !hd_->has_weights()) hd_->SetWeightsFromStraightMotion(start_motion_->state, goal_state_);
  if (!sampler_) sampler_ = si_->allocStateSampler();

  ob::State* q_rand = si_->allocState();
  ob::State* q_new = si_->allocState();
  auto heuristic = [&](const ob::State* a, const ob::State* b) { return opt_->motionCostHeuristic(a, b).value(); };
  std::vector<Motion*> near;
  std::vector<double> costs, lower;
  std::vector<std::size_t> order;
  Motion probe;
  iterations_ = 0;

  while (!ptc) {
    if (max_iterations_ > 0 && iterations_ >= max_iterations_) break;
    if (best_ != nullptr && opt_->isSatisfied(ob::Cost(best_cost_))) break;
    ++iterations_;
    // Line 3: RANDCONF with the sampling bias around the best path.
    if (best_ != nullptr && p_bias_ > 0 && rng_.uniform01() < p_bias_) {
      SampleNearPath(q_rand);
    } else if (goal_bias_ > 0 && goal->canSample() && rng_.uniform01() < goal_bias_) {
      goal->sampleGoal(q_rand);
    } else {
      sampler_->sampleUniform(q_rand);
    }
    // Node rejection of the sample.
    if (node_rejection_ && best_ != nullptr &&
        heuristic(start_motion_->state, q_rand) + heuristic(q_rand, goal_state_) >= best_cost_) {
      ++rejected_samples_;
      continue;
    }
    ++attempts_;
    // Line 4: BESTEXTEND (Alg 6), line 2 by NEWCONF (Alg 7).
    probe.state = q_rand;
    Motion* q_near = nn_->nearest(&probe);
    if (!NewConf(q_near, q_rand, q_new)) continue;
    if (!si_->isValid(q_new)) continue;
    const double v_new = hd_ != nullptr ? hd_->Potential(q_new) : 0.0;
    // BESTPARENT: the k nearest within ε (Karaman-Frazzoli's ball radius is at most the step), by
    // cost-to-come through them; the lowest whose motion is collision-free. Exact costs (Eq 4.9
    // integrals) are computed lazily: candidates in order of the lower bound cost(x) + h(x, q_new),
    // stopping once the bound reaches the best collision-free candidate.
    probe.state = q_new;
    const std::size_t n = nn_->size();
    const auto k = static_cast<unsigned int>(std::ceil(k_rrt_ * std::log(static_cast<double>(n + 1))));
    nn_->nearestK(&probe, std::max(1u, k), near);
    near.erase(std::remove_if(near.begin(), near.end(),
                              [&](Motion* x) { return x != q_near && si_->distance(x->state, q_new) > step_ * (1 + 1e-9); }),
               near.end());
    if (std::find(near.begin(), near.end(), q_near) == near.end()) near.push_back(q_near);
    bool duplicate = false;
    lower.resize(near.size());
    costs.assign(near.size(), std::numeric_limits<double>::quiet_NaN());
    for (std::size_t i = 0; i < near.size(); ++i) {
      duplicate = duplicate || si_->distance(near[i]->state, q_new) <= 1e-12;
      lower[i] = near[i]->cost + heuristic(near[i]->state, q_new);
    }
    if (duplicate) continue;  // q_new is already in the tree
    order.resize(near.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return lower[a] < lower[b]; });
    std::size_t parent = near.size();
    double cost_new = std::numeric_limits<double>::infinity();
    bool stopped = false;
    for (std::size_t j : order) {
      if (ptc) {
        stopped = true;
        break;
      }
      if (lower[j] >= cost_new) break;
      costs[j] = EdgeCost(near[j], q_new, v_new);
      const double through = near[j]->cost + costs[j];
      if (through < cost_new && si_->checkMotion(near[j]->state, q_new)) {
        parent = j;
        cost_new = through;
      }
    }
    if (stopped) break;
    if (parent == near.size()) continue;
    // Node rejection of the new node.
    if (node_rejection_ && best_ != nullptr && cost_new + heuristic(q_new, goal_state_) >= best_cost_) {
      ++rejected_nodes_;
      continue;
    }
    ++grown_;
    auto* m = new Motion;
    m->state = si_->allocState();
    si_->copyState(m->state, q_new);
    m->parent = near[parent];
    m->inc = costs[parent];
    m->cost = cost_new;
    m->potential = v_new;
    near[parent]->children.push_back(m);
    nn_->add(m);
    // Line 6: REWIRE. The exact cost is computed only when the lower bound allows an improvement.
    const bool symmetric = opt_->isSymmetric();
    for (std::size_t i = 0; i < near.size(); ++i) {
      if (i == parent || ptc) continue;
      Motion* x = near[i];
      if (m->cost + heuristic(m->state, x->state) >= x->cost - 1e-12) continue;
      const double c = symmetric && !std::isnan(costs[i]) ? costs[i] : EdgeCost(m, x->state, x->potential);
      if (m->cost + c < x->cost - 1e-12 && si_->checkMotion(m->state, x->state)) {
        auto& siblings = x->parent->children;
        siblings.erase(std::remove(siblings.begin(), siblings.end(), x), siblings.end());
        x->parent = m;
        x->inc = c;
        x->cost = m->cost + c;
        m->children.push_back(x);
        UpdateSubtreeCosts(x);
      }
    }
    if (goal->isSatisfied(m->state)) goal_motions_.push_back(m);
    UpdateBest(elapsed());
  }
  si_->freeState(q_rand);
  si_->freeState(q_new);
  if (best_ == nullptr) return ob::PlannerStatus::TIMEOUT;
  auto path = std::make_shared<og::PathGeometric>(si_);
  for (const Motion* m : BestPath()) path->append(m->state);
  ob::PlannerSolution solution(path);
  solution.setPlannerName(getName());
  solution.setOptimized(opt_, ob::Cost(best_cost_), opt_->isSatisfied(ob::Cost(best_cost_)));
  pdef_->addSolutionPath(solution);
  return ob::PlannerStatus::EXACT_SOLUTION;
}

void HdRrtStar::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  if (!nn_) return;
  std::vector<Motion*> motions;
  nn_->list(motions);
  for (const Motion* m : motions) {
    if (m->parent == nullptr) {
      data.addStartVertex(ob::PlannerDataVertex(m->state));
    } else {
      data.addEdge(ob::PlannerDataVertex(m->parent->state), ob::PlannerDataVertex(m->state));
    }
  }
  for (const Motion* g : goal_motions_) data.tagState(g->state, 1);
  if (best_ != nullptr) data.markGoalState(best_->state);
}

// ---- MotionPlanner's anytime instances --------------------------------------------------------

namespace {

// OMPL's RRTstar with its goal-bias RNG seeded per instance (RRTstar's rng_ is protected and,
// unseeded, draws its seed from the process-wide generator).
class SeededRrtStar : public og::RRTstar {
 public:
  SeededRrtStar(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::RRTstar(si) {
    rng_.setLocalSeed(seed);
  }
};

constexpr std::uint64_t kPlannerStream = 0x504c414e4e4552ull;  // "PLANNER"

}  // namespace

bool IsAnytimePlanner(const std::string& id) {
  return id == kHdRrtStar || id == kRrtStar;
}

void ValidateHdRequest(const PlanningRequest& request, int n) {
  const double target = request.params.cost_target;
  if (!(std::isfinite(target) && target >= 0)) {
    throw InvalidArgument("cost_target", "expected a finite cost >= 0, got " + std::to_string(target));
  }
  if (request.planner != kHdRrtStar) return;
  const HdRrtStarOptions& hd = request.hd;
  auto check01 = [](double p, const char* field) {
    if (!(p >= 0 && p <= 1)) throw InvalidArgument(field, "expected a probability in [0, 1], got " + std::to_string(p));
  };
  check01(hd.p_grad, "p_grad");
  check01(hd.p_bias, "p_bias");
  check01(hd.goal_bias, "goal_bias");
  if (hd.in_box && (!request.box || request.box->dimension() < 1)) {
    throw InvalidArgument("box", std::string("planner \"") + kHdRrtStar +
                                     "\" with in_box plans in B_k and needs a box with k >= 1");
  }
  if (hd.arm_groups.empty() || hd.arm_groups.size() > 2) {
    throw InvalidArgument("arm_groups", "expected one or two arm groups");
  }
  // The field's own checks (sizes, finite values, λ, σ, resolution, step).
  PotentialField(Eigen::VectorXd::Zero(n), hd.demonstrations, hd.field);
}

ob::PlannerPtr MakeAnytimePlanner(const PlanningRequest& request, collision::CollisionWorldPtr world,
                                  const ob::SpaceInformationPtr& si, const ob::ProblemDefinitionPtr& pdef,
                                  const GroupValuesMap& map, const Eigen::VectorXd& goal_in_c,
                                  const std::vector<bool>& continuous, std::uint64_t seed, int budget,
                                  HdRrtStar** hd) {
  const PlanningParams& params = request.params;
  const auto planner_seed = static_cast<std::uint32_t>(MixSeed(seed, kPlannerStream));
  *hd = nullptr;
  if (request.planner == kHdRrtStar) {
    const PotentialFieldParams& fp = request.hd.field;
    std::shared_ptr<WorkspaceDistances> distances;
    if (fp.lambda_arms > 0 || fp.lambda_obstacle > 0) {
      distances = std::make_shared<CollisionArmDistances>(world, request.group, request.start_state,
                                                          request.hd.arm_groups);
    }
    auto field =
        std::make_shared<PotentialField>(goal_in_c, request.hd.demonstrations, fp, distances, continuous);
    auto objective = std::make_shared<HdMotionCostObjective>(si, map, field);
    if (params.cost_target > 0) objective->setCostThreshold(ob::Cost(params.cost_target));
    pdef->setOptimizationObjective(objective);
    auto p = std::make_shared<HdRrtStar>(si);
    p->setRange(params.range);
    p->setGradientProbability(request.hd.p_grad);
    p->setPathBias(request.hd.p_bias);
    p->setGoalBias(request.hd.goal_bias);
    p->setMaxIterations(static_cast<unsigned int>(std::max(0, budget)));
    p->setSeed(planner_seed);
    *hd = p.get();
    return p;
  }
  if (request.planner != kRrtStar) {
    throw InvalidArgument("planner", "not an anytime planner: \"" + request.planner + "\"");
  }
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  if (params.cost_target > 0) objective->setCostThreshold(ob::Cost(params.cost_target));
  pdef->setOptimizationObjective(objective);
  auto p = std::make_shared<SeededRrtStar>(si, planner_seed);
  if (params.range > 0) p->setRange(params.range);
  return p;
}

}  // namespace synergos::planning
