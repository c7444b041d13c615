#include "core/planning/fos_kpiece.h"

#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/datastructures/GridB.h>
#include <ompl/geometric/PathGeometric.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/common/error.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace synergos::planning {

namespace {
constexpr std::size_t kDeltaCellMotions = 64;  // δ of Eq 4.12: latest configurations of q_new's cell
}  // namespace

struct FosKpiece::Motion {
  ob::State* state = nullptr;
  Motion* parent = nullptr;
};

// One tree and its grid of tree cells (the G of Algorithms 9-10).
struct FosKpiece::TreeGrid {
  struct CellData {
    std::vector<Motion*> motions;
    double coverage = 0.0;        // configurations in the cell
    unsigned int selections = 1;  // times chosen by SELECTCELL
    double score = 1.0;           // recency and closeness to the other tree; halved on failures
    unsigned int iteration = 0;   // when the cell was created
    double importance = 0.0;
  };
  struct MoreImportant {
    bool operator()(const CellData* a, const CellData* b) const { return a->importance > b->importance; }
  };
  using Grid = ompl::GridB<CellData*, MoreImportant>;

  TreeGrid(unsigned int dim, bool at_goal, double lambda) : grid(dim), rooted_at_goal(at_goal), lambda(lambda) {
    grid.onCellUpdate(&TreeGrid::ComputeImportance, nullptr);
  }
  ~TreeGrid() {
    std::vector<CellData*> content;
    grid.getContent(content);
    for (CellData* c : content) delete c;
    grid.clear();
  }
  TreeGrid(const TreeGrid&) = delete;
  TreeGrid& operator=(const TreeGrid&) = delete;

  static void ComputeImportance(Grid::Cell* cell, void*) {
    CellData& d = *cell->data;
    d.importance = d.score / ((cell->neighbors + 1) * d.coverage * d.selections);
  }

  Grid grid;
  std::vector<Motion*> motions;  // every configuration of the tree, for memory and planner data
  bool rooted_at_goal;
  double lambda;              // the tree's adaptive λ (Eq 4.12)
  unsigned int iteration = 1;  // iterations in which this tree was grown
};

FosKpiece::FosKpiece(const ob::SpaceInformationPtr& si, std::shared_ptr<const synergy::VectorField> field,
                     TreeCellFrame frame, bool bidirectional)
    : ob::Planner(si, bidirectional ? "FOS-BKPIECE" : "FOS-KPIECE"),
      field_(std::move(field)),
      frame_(std::move(frame)),
      bidirectional_(bidirectional) {
  if (!field_) throw InvalidArgument("field", "expected a vector field, got null");
  specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
  specs_.directed = true;
  declareParam<double>("range", this, &FosKpiece::setRange, &FosKpiece::getRange, "0.:0.01:10000.");
  declareParam<double>("p_bias", this, &FosKpiece::setPBias, &FosKpiece::getPBias, "0.:.05:1.");
  declareParam<unsigned int>("cells_per_axis", this, &FosKpiece::setCellsPerAxis, &FosKpiece::getCellsPerAxis,
                             "1:1:1000");
  declareParam<double>("border_fraction", this, &FosKpiece::setBorderFraction, &FosKpiece::getBorderFraction,
                       "0.:.05:1.");
  declareParam<double>("failed_expansion_score_factor", this, &FosKpiece::setFailedExpansionScoreFactor,
                       &FosKpiece::getFailedExpansionScoreFactor, "0.:.05:1.");
  declareParam<double>("lambda_min", this, &FosKpiece::setLambdaMin, &FosKpiece::getLambdaMin, "0.:0.001:1.");
  declareParam<double>("lambda_max", this, &FosKpiece::setLambdaMax, &FosKpiece::getLambdaMax,
                       "1.:1.:1000000.");
  declareParam<unsigned int>("max_iterations", this, &FosKpiece::setMaxIterations, &FosKpiece::getMaxIterations,
                             "0:1000:10000000");
  declareParam<unsigned int>("seed", this, &FosKpiece::setSeed, &FosKpiece::getSeed, "0:1:4294967295");
}

FosKpiece::~FosKpiece() {
  clear();
}

void FosKpiece::setup() {
  ob::Planner::setup();
  values_ = std::make_unique<StateValues>(si_->getStateSpace().get());
  step_ = range_ > 0 ? range_ : 0.05 * si_->getMaximumExtent();
  if (!(p_bias_ >= 0 && p_bias_ <= 1)) throw InvalidArgument("p_bias", "expected a probability in [0, 1]");
  if (!(border_fraction_ > 0 && border_fraction_ <= 1)) {
    throw InvalidArgument("border_fraction", "expected a fraction in (0, 1]");
  }
  if (!(failed_factor_ > 0 && failed_factor_ <= 1)) {
    throw InvalidArgument("failed_expansion_score_factor", "expected a factor in (0, 1]");
  }
  if (!(lambda_min_ > 0 && lambda_min_ <= lambda_max_)) {
    throw InvalidArgument("lambda_min", "expected 0 < lambda_min <= lambda_max");
  }
  projection_ = std::make_shared<BoxProjection>(si_->getStateSpace().get(), frame_,
                                                static_cast<int>(cells_per_axis_));
  projection_->setup();
}

void FosKpiece::clear() {
  ob::Planner::clear();
  sampler_.reset();
  for (auto* g : {&start_, &goal_}) {
    if (!*g) continue;
    for (Motion* m : (*g)->motions) {
      si_->freeState(m->state);
      delete m;
    }
    g->reset();
  }
  connection_ = {nullptr, nullptr};
  grow_goal_tree_ = false;
  iterations_ = motions_checked_ = motions_valid_ = 0;
}

std::size_t FosKpiece::tree_nodes() const {
  return (start_ ? start_->motions.size() : 0) + (goal_ ? goal_->motions.size() : 0);
}

std::size_t FosKpiece::tree_cells() const {
  return (start_ ? start_->grid.size() : 0) + (goal_ ? goal_->grid.size() : 0);
}

void FosKpiece::AddMotion(TreeGrid& g, Motion* m, double d) {
  // ADDSEGMENT: the motion joins the cell of its projection onto B_k (created when new, scored by
  // recency and by d, the estimated distance to the other tree).
  Eigen::VectorXi coord(projection_->getDimension());
  projection_->computeCoordinates(m->state, coord);
  g.motions.push_back(m);
  TreeGrid::Grid::Cell* cell = g.grid.getCell(coord);
  if (cell != nullptr) {
    cell->data->motions.push_back(m);
    cell->data->coverage += 1.0;
    g.grid.update(cell);
    return;
  }
  cell = g.grid.createCell(coord);
  cell->data = new TreeGrid::CellData;
  cell->data->motions.push_back(m);
  cell->data->coverage = 1.0;
  cell->data->iteration = g.iteration;
  cell->data->score = (1.0 + std::log(static_cast<double>(g.iteration))) / (1.0 + d);
  g.grid.add(cell);
}

FosKpiece::Motion* FosKpiece::RandomMotionIn(const TreeGrid& g, const Eigen::VectorXi& coord) {
  const TreeGrid::Grid::Cell* cell = g.grid.getCell(coord);
  if (cell == nullptr || cell->data->motions.empty()) return nullptr;
  const auto& ms = cell->data->motions;
  return ms[static_cast<std::size_t>(rng_.uniformInt(0, static_cast<int>(ms.size()) - 1))];
}

FosKpiece::Motion* FosKpiece::Extend(TreeGrid& g, Motion* init, const Motion* bias) {
  const int n = values_->size();
  Eigen::VectorXd q_init(n), q_bias(n), q_new(n);
  values_->Get(init->state, q_init);
  values_->Get(bias->state, q_bias);
  ob::State* new_state = si_->allocState();
  if (si_->distance(bias->state, init->state) <= step_) {
    si_->copyState(new_state, bias->state);  // Alg 10 lines 1-2
    q_new = q_bias;
  } else {
    Eigen::VectorXd f = field_->At(q_init);  // line 4
    if (g.rooted_at_goal) f = -f;            // lines 5-6
    Eigen::VectorXd v_rand(n);
    if (rng_.uniform01() < p_bias_) {  // lines 7-8
      v_rand = q_bias - q_init;
    } else {  // lines 10-11: a random unit vector not pointing back to the parent
      for (int i = 0; i < n; ++i) v_rand[i] = rng_.gaussian01();
      if (init->parent != nullptr) {
        Eigen::VectorXd q_parent(n);
        values_->Get(init->parent->state, q_parent);
        if (v_rand.dot(q_init - q_parent) < 0) v_rand = -v_rand;
      }
    }
    const double vn = v_rand.norm();
    if (vn > 0) v_rand /= vn;
    const double fn = f.norm();
    // Line 12 (Eq 4.11); no field at q_init: the random direction alone.
    const Eigen::VectorXd v_new =
        fn > 1e-12 && vn > 0 ? BlendDirection(v_rand, f / fn, g.lambda * fn / mean_norm_) : v_rand;
    q_new = q_init + step_ * v_new;  // line 13
    values_->Set(q_new, new_state);
  }
  ++motions_checked_;
  const bool valid = si_->checkMotion(init->state, new_state);  // line 14
  double delta = 0.0;
  if (valid) {
    delta = si_->distance(init->state, new_state);
    Eigen::VectorXi coord(projection_->getDimension());
    projection_->computeCoordinates(new_state, coord);
    if (const auto* cell = g.grid.getCell(coord)) {
      const auto& ms = cell->data->motions;
      const std::size_t from = ms.size() > kDeltaCellMotions ? ms.size() - kDeltaCellMotions : 0;
      for (std::size_t i = from; i < ms.size(); ++i) delta = std::min(delta, si_->distance(ms[i]->state, new_state));
    }
  }
  g.lambda = UpdateLambda(g.lambda, !valid, delta, step_, lambda_min_, lambda_max_);  // Eq 4.12
  if (!valid) {
    si_->freeState(new_state);
    return nullptr;
  }
  ++motions_valid_;
  auto* m = new Motion;
  m->state = new_state;
  m->parent = init;
  AddMotion(g, m, si_->distance(bias->state, new_state));  // line 15
  return m;
}

ob::PlannerStatus FosKpiece::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  auto* goal = dynamic_cast<ob::GoalSampleableRegion*>(pdef_->getGoal().get());
  if (goal == nullptr) return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  const unsigned int k = projection_->getDimension();
  if (!start_) start_ = std::make_unique<TreeGrid>(k, false, lambda_max_);
  if (!goal_) goal_ = std::make_unique<TreeGrid>(k, true, lambda_max_);

  std::vector<const ob::State*> starts;
  while (const ob::State* st = pis_.nextStart()) starts.push_back(st);
  if (goal_->motions.empty()) {
    if (const ob::State* gs = pis_.nextGoal(ptc)) {
      auto* m = new Motion;
      m->state = si_->allocState();
      si_->copyState(m->state, gs);
      // Alg 9 line 2: d = |q_start - q_goal| (the first start; 0 without one yet).
      AddMotion(*goal_, m, starts.empty() ? 0.0 : si_->distance(starts.front(), gs));
    }
  }
  if (goal_->motions.empty()) return ob::PlannerStatus::INVALID_GOAL;
  for (const ob::State* st : starts) {  // Alg 9 line 1
    auto* m = new Motion;
    m->state = si_->allocState();
    si_->copyState(m->state, st);
    AddMotion(*start_, m, si_->distance(st, goal_->motions.front()->state));
  }
  if (start_->motions.empty()) return ob::PlannerStatus::INVALID_START;

  if (!sampler_) {
    sampler_ = si_->allocStateSampler();
    rng_.setLocalSeed(PlannerSeed(seed_, *si_, *sampler_));
    mean_norm_ = MeanFieldNorm(*field_, *si_, *sampler_);
  }

  // A resumed solve() grows the tree the previous one would have grown next.
  TreeGrid* a = grow_goal_tree_ ? goal_.get() : start_.get();
  TreeGrid* b = grow_goal_tree_ ? start_.get() : goal_.get();
  Eigen::VectorXi coord(k);
  bool solved = false;
  iterations_ = 0;
  while (!ptc) {  // Alg 9 line 3
    if (max_iterations_ > 0 && iterations_ >= max_iterations_) break;
    ++iterations_;
    ++a->iteration;
    // Line 4: SELECTCELL, KPIECE's choice between exterior and interior cells.
    TreeGrid::Grid::Cell* cell = rng_.uniform01() < std::max(border_fraction_, a->grid.fracExternal())
                                     ? a->grid.topExternal()
                                     : a->grid.topInternal();
    if (cell->data->score < std::numeric_limits<double>::epsilon()) {
      // Scores underflow after many halvings: lift them all, as KPIECE does.
      std::vector<TreeGrid::CellData*> content;
      a->grid.getContent(content);
      for (TreeGrid::CellData* c : content) c->score += 1.0 + std::log(static_cast<double>(c->iteration));
      a->grid.updateAll();
    }
    ++cell->data->selections;
    const auto& in_cell = cell->data->motions;
    Motion* init = in_cell[static_cast<std::size_t>(rng_.uniformInt(0, static_cast<int>(in_cell.size()) - 1))];
    // Line 5: q_bias from the other grid's top exterior cell.
    const TreeGrid::Grid::Cell* bias_cell = b->grid.topExternal();
    const auto& in_bias = bias_cell->data->motions;
    const Motion* bias =
        in_bias[static_cast<std::size_t>(rng_.uniformInt(0, static_cast<int>(in_bias.size()) - 1))];
    Motion* q_new = Extend(*a, init, bias);  // line 6
    if (q_new == nullptr) cell->data->score *= failed_factor_;
    a->grid.update(cell);
    if (q_new != nullptr) {  // lines 7-11
      projection_->computeCoordinates(q_new->state, coord);
      Motion* bridge = RandomMotionIn(*b, coord);
      if (bridge != nullptr) {
        ++motions_checked_;
        if (si_->checkMotion(q_new->state, bridge->state)) {
          ++motions_valid_;
          using Pair = std::pair<const Motion*, const Motion*>;
          connection_ = a == start_.get() ? Pair(q_new, bridge) : Pair(bridge, q_new);
          std::vector<const Motion*> head, tail;
          for (const Motion* m = connection_.first; m != nullptr; m = m->parent) head.push_back(m);
          for (const Motion* m = connection_.second; m != nullptr; m = m->parent) tail.push_back(m);
          auto path = std::make_shared<og::PathGeometric>(si_);
          const ob::State* last = nullptr;
          auto append = [&](const Motion* m) {
            if (last != nullptr && si_->distance(last, m->state) <= 0.0) return;
            path->append(m->state);
            last = m->state;
          };
          for (auto it = head.rbegin(); it != head.rend(); ++it) append(*it);
          for (const Motion* m : tail) append(m);
          pdef_->addSolutionPath(path, false, 0.0, getName());
          solved = true;
          break;
        }
      }
    }
    if (bidirectional_) std::swap(a, b);  // line 12
  }
  grow_goal_tree_ = a == goal_.get();
  return solved ? ob::PlannerStatus::EXACT_SOLUTION : ob::PlannerStatus::TIMEOUT;
}

void FosKpiece::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  for (const TreeGrid* g : {start_.get(), goal_.get()}) {
    if (g == nullptr) continue;
    const int tag = g->rooted_at_goal ? 2 : 1;
    for (const Motion* m : g->motions) {
      if (m->parent == nullptr) {
        if (g->rooted_at_goal) {
          data.addGoalVertex(ob::PlannerDataVertex(m->state, tag));
        } else {
          data.addStartVertex(ob::PlannerDataVertex(m->state, tag));
        }
      } else if (g->rooted_at_goal) {
        data.addEdge(ob::PlannerDataVertex(m->state, tag), ob::PlannerDataVertex(m->parent->state, tag));
      } else {
        data.addEdge(ob::PlannerDataVertex(m->parent->state, tag), ob::PlannerDataVertex(m->state, tag));
      }
    }
  }
  if (connection_.first != nullptr && connection_.second != nullptr) {
    data.addEdge(data.vertexIndex(connection_.first->state), data.vertexIndex(connection_.second->state));
  }
}

}  // namespace synergos::planning
