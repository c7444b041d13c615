#include "core/planning/vf_rrt.h"

#include <ompl/base/goals/GoalRegion.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/tools/config/SelfConfig.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/common/error.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace synergos::planning {

struct VfRrt::Motion {
  ob::State* state = nullptr;
  Motion* parent = nullptr;
};

VfRrt::VfRrt(const ob::SpaceInformationPtr& si, std::shared_ptr<const synergy::VectorField> field)
    : ob::Planner(si, "VF-RRT-modified"), field_(std::move(field)) {
  if (!field_) throw InvalidArgument("field", "expected a vector field, got null");
  specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
  specs_.directed = true;
  declareParam<double>("range", this, &VfRrt::setRange, &VfRrt::getRange, "0.:0.01:10000.");
  declareParam<double>("goal_bias", this, &VfRrt::setGoalBias, &VfRrt::getGoalBias, "0.:.05:1.");
  declareParam<double>("lambda_min", this, &VfRrt::setLambdaMin, &VfRrt::getLambdaMin, "0.:0.001:1.");
  declareParam<double>("lambda_max", this, &VfRrt::setLambdaMax, &VfRrt::getLambdaMax, "1.:1.:1000000.");
  declareParam<unsigned int>("max_iterations", this, &VfRrt::setMaxIterations, &VfRrt::getMaxIterations,
                             "0:1000:10000000");
  declareParam<unsigned int>("seed", this, &VfRrt::setSeed, &VfRrt::getSeed, "0:1:4294967295");
}

VfRrt::~VfRrt() {
  FreeMemory();
}

void VfRrt::setup() {
  ob::Planner::setup();
  values_ = std::make_unique<StateValues>(si_->getStateSpace().get());
  // ε: the thesis calls it problem-dependent; without one, 5 % of the maximum extent.
  step_ = range_ > 0 ? range_ : 0.05 * si_->getMaximumExtent();
  if (!(lambda_min_ > 0 && lambda_min_ <= lambda_max_)) {
    throw InvalidArgument("lambda_min", "expected 0 < lambda_min <= lambda_max");
  }
  if (!nn_) nn_.reset(ompl::tools::SelfConfig::getDefaultNearestNeighbors<Motion*>(this));
  nn_->setDistanceFunction([this](const Motion* a, const Motion* b) { return si_->distance(a->state, b->state); });
}

void VfRrt::FreeMemory() {
  if (goal_state_ != nullptr) {
    si_->freeState(goal_state_);
    goal_state_ = nullptr;
  }
  if (!nn_) return;
  std::vector<Motion*> motions;
  nn_->list(motions);
  for (Motion* m : motions) {
    si_->freeState(m->state);
    delete m;
  }
  nn_->clear();
}

void VfRrt::clear() {
  ob::Planner::clear();
  sampler_.reset();
  FreeMemory();
  goal_motion_ = nullptr;
  iterations_ = motions_checked_ = motions_valid_ = 0;
  lambda_ = lambda_max_;
}

std::size_t VfRrt::tree_nodes() const {
  return nn_ ? nn_->size() : 0;
}

ob::PlannerStatus VfRrt::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  auto* goal = dynamic_cast<ob::GoalSampleableRegion*>(pdef_->getGoal().get());
  if (goal == nullptr) return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  std::vector<Motion*> roots;  // added by this solve()
  while (const ob::State* st = pis_.nextStart()) {
    auto* m = new Motion;
    m->state = si_->allocState();
    si_->copyState(m->state, st);
    nn_->add(m);
    roots.push_back(m);
  }
  if (nn_->size() == 0) return ob::PlannerStatus::INVALID_START;
  if (goal_state_ == nullptr) {
    // Kept: a resumed solve() must not ask for the goal again (OMPL's input states hand a GoalState
    // out once, then wait for the termination condition).
    const ob::State* gs = pis_.nextGoal(ptc);
    if (gs == nullptr) return ob::PlannerStatus::INVALID_GOAL;
    goal_state_ = si_->allocState();
    si_->copyState(goal_state_, gs);
  }
  const ob::State* goal_state = goal_state_;
  // Join the goal when a node is within one step of it (Algorithm 10, line 1, with q_bias the
  // goal): every new node, and the roots too, so a goal within a step of the start is not left
  // to the field to find.
  const auto join_goal = [&](Motion* m) {
    if (si_->distance(m->state, goal_state) > step_) return false;
    ++motions_checked_;
    if (!si_->checkMotion(m->state, goal_state)) return false;
    ++motions_valid_;
    auto* g = new Motion;
    g->state = si_->allocState();
    si_->copyState(g->state, goal_state);
    g->parent = m;
    nn_->add(g);
    goal_motion_ = g;
    return true;
  };
  bool solved = false;
  if (goal_motion_ == nullptr) {
    for (Motion* m : roots) {
      if (join_goal(m)) {
        solved = true;
        break;
      }
    }
  }

  if (!sampler_) {
    sampler_ = si_->allocStateSampler();
    rng_.setLocalSeed(PlannerSeed(seed_, *si_, *sampler_));
    mean_norm_ = MeanFieldNorm(*field_, *si_, *sampler_);
    lambda_ = lambda_max_;
  }
  const int n = values_->size();
  Eigen::VectorXd q_near(n), q_rand(n), q_new(n), v_rand(n), f(n), v_new(n);
  Motion rmotion;
  rmotion.state = si_->allocState();
  ob::State* new_state = si_->allocState();
  iterations_ = 0;

  while (!solved && !ptc) {
    if (max_iterations_ > 0 && iterations_ >= max_iterations_) break;
    ++iterations_;
    const bool to_goal = rng_.uniform01() < goal_bias_;
    if (to_goal) {
      si_->copyState(rmotion.state, goal_state);
    } else {
      sampler_->sampleUniform(rmotion.state);
    }
    Motion* near = nn_->nearest(&rmotion);
    values_->Get(near->state, q_near);
    values_->Get(rmotion.state, q_rand);
    v_rand = q_rand - q_near;
    const double d = v_rand.norm();
    if (d < 1e-12) continue;
    v_rand /= d;
    // Eq 4.11 at q_near; with no field there, the random direction alone.
    f = field_->At(q_near);
    const double fn = f.norm();
    v_new = fn > 1e-12 ? BlendDirection(v_rand, f / fn, lambda_ * fn / mean_norm_) : v_rand;
    q_new = q_near + step_ * v_new;
    values_->Set(q_new, new_state);
    ++motions_checked_;
    const bool valid = si_->checkMotion(near->state, new_state);
    double delta = 0.0;
    if (valid) {
      Motion probe;
      probe.state = new_state;
      delta = si_->distance(nn_->nearest(&probe)->state, new_state);
    }
    lambda_ = UpdateLambda(lambda_, !valid, delta, step_, lambda_min_, lambda_max_);  // Eq 4.12
    if (!valid) continue;
    ++motions_valid_;
    auto* m = new Motion;
    m->state = si_->allocState();
    si_->copyState(m->state, new_state);
    m->parent = near;
    nn_->add(m);
    if (join_goal(m)) {
      solved = true;
      break;
    }
  }
  si_->freeState(rmotion.state);
  si_->freeState(new_state);
  if (!solved) return ob::PlannerStatus::TIMEOUT;
  std::vector<const Motion*> chain;
  for (const Motion* m = goal_motion_; m != nullptr; m = m->parent) chain.push_back(m);
  auto path = std::make_shared<og::PathGeometric>(si_);
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) path->append((*it)->state);
  pdef_->addSolutionPath(path, false, 0.0, getName());
  return ob::PlannerStatus::EXACT_SOLUTION;
}

void VfRrt::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  if (!nn_) return;
  std::vector<Motion*> motions;
  nn_->list(motions);
  if (goal_motion_ != nullptr) data.addGoalVertex(ob::PlannerDataVertex(goal_motion_->state));
  for (const Motion* m : motions) {
    if (m->parent == nullptr) {
      data.addStartVertex(ob::PlannerDataVertex(m->state));
    } else {
      data.addEdge(ob::PlannerDataVertex(m->parent->state), ob::PlannerDataVertex(m->state));
    }
  }
}

// ---- OMPL's VFRRT, seeded ------------------------------------------------------------------

VfRrtOriginal::VfRrtOriginal(const ob::SpaceInformationPtr& si, std::shared_ptr<const synergy::VectorField> field,
                             double exploration, double initial_lambda, unsigned int update_freq)
    : og::VFRRT(si, StateField(std::move(field), si->getStateSpace().get()), exploration, initial_lambda,
                update_freq) {
  setName("VF-RRT-original");
  declareParam<unsigned int>("seed", this, &VfRrtOriginal::setSeed, &VfRrtOriginal::getSeed, "0:1:4294967295");
  declareParam<double>("goal_tolerance", this, &VfRrtOriginal::setGoalTolerance,
                       &VfRrtOriginal::getGoalTolerance, "0.:0.01:10000.");
}

void VfRrtOriginal::setup() {
  og::VFRRT::setup();
  if (!seeded_) {
    // OMPL's RRT draws the goal bias from rng_ (seeded from the process-wide generator): re-seed it
    // locally, from a sampler of this instance's space when no seed was given.
    auto sampler = si_->allocStateSampler();
    rng_.setLocalSeed(PlannerSeed(seed_, *si_, *sampler));
    seeded_ = true;
  }
}

ob::PlannerStatus VfRrtOriginal::solve(const ob::PlannerTerminationCondition& ptc) {
  auto* region = dynamic_cast<ob::GoalRegion*>(pdef_->getGoal().get());
  auto* goal_state = dynamic_cast<ob::GoalState*>(pdef_->getGoal().get());
  if (region == nullptr || goal_state == nullptr) return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  const double saved = region->getThreshold();
  region->setThreshold(goal_tolerance_ > 0 ? goal_tolerance_ : getRange());
  ob::PlannerStatus status = ob::PlannerStatus::TIMEOUT;
  while (!ptc) {
    status = og::VFRRT::solve(ptc);
    if (status != ob::PlannerStatus::EXACT_SOLUTION) break;
    auto path = std::static_pointer_cast<og::PathGeometric>(pdef_->getSolutionPath());
    const ob::State* last = path->getState(path->getStateCount() - 1);
    if (si_->distance(last, goal_state->getState()) <= 0 || si_->checkMotion(last, goal_state->getState())) {
      if (si_->distance(last, goal_state->getState()) > 0) path->append(goal_state->getState());
      break;
    }
    // The reached node cannot see the goal: drop the solution and keep growing the same tree.
    pdef_->clearSolutionPaths();
    status = ob::PlannerStatus::TIMEOUT;
  }
  region->setThreshold(saved);
  return status;
}

}  // namespace synergos::planning
