// The trees shared by ZOS-RRTConnect, the approach planner and the hand-arm planner
// (core/planning/bidirectional_trees.h), on the unit square with a wall: both connection
// strategies, several goal roots, the budgets, the statistics and the planner data.

#include "core/planning/bidirectional_trees.h"

#include <gtest/gtest.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <memory>

namespace synergos::planning {
namespace {

namespace ob = ompl::base;
using Trees = BidirectionalTrees;

/// The unit square; the wall 0.45 < x < 0.55, y < 0.8 is invalid.
ob::SpaceInformationPtr Square() {
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  space->setBounds(0.0, 1.0);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([](const ob::State* s) {
    const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    return !(v[0] > 0.45 && v[0] < 0.55 && v[1] < 0.8);
  });
  si->setStateValidityCheckingResolution(0.005);
  si->setup();
  return si;
}

/// Only for the nearest-neighbour structure's choice.
class Host : public ob::Planner {
 public:
  explicit Host(const ob::SpaceInformationPtr& si) : ob::Planner(si, "Host") {}
  ob::PlannerStatus solve(const ob::PlannerTerminationCondition&) override {
    return ob::PlannerStatus::ABORT;
  }
};

class BidirectionalTreesTest : public ::testing::Test {
 protected:
  BidirectionalTreesTest() : si_(Square()), host_(si_), trees_(si_), sampler_(si_->allocStateSampler()) {
    trees_.Setup(&host_);
  }

  ob::State* At(double x, double y) {
    ob::State* s = si_->allocState();
    s->as<ob::RealVectorStateSpace::StateType>()->values[0] = x;
    s->as<ob::RealVectorStateSpace::StateType>()->values[1] = y;
    owned_.push_back(s);
    return s;
  }
  ~BidirectionalTreesTest() override {
    for (ob::State* s : owned_) si_->freeState(s);
  }

  /// RRT's EXTEND: one step of at most 0.1 towards the target, kept when the motion is valid.
  Trees::Extend StepExtend() {
    return [this](Trees::Side side, const Trees::Motion& target, bool& reached) -> Trees::Motion* {
      Trees::Motion* near = trees_.Nearest(side, target);
      const double d = si_->distance(near->state, target.state);
      ob::State* s = si_->allocState();
      reached = d <= 0.1;
      si_->getStateSpace()->interpolate(near->state, target.state, reached ? 1.0 : 0.1 / d, s);
      if (d <= 1e-12 || !si_->checkMotion(near->state, s)) {
        si_->freeState(s);
        return nullptr;
      }
      return trees_.Add(side, near, s);
    };
  }
  Trees::Sample Uniform() { return Trees::UniformSample(*sampler_); }

  void ExpectValidPath(const ompl::geometric::PathGeometric& path, const ob::State* start,
                       const ob::State* goal) const {
    ASSERT_GE(path.getStateCount(), 2u);
    EXPECT_EQ(si_->distance(path.getState(0), start), 0.0);
    EXPECT_EQ(si_->distance(path.getState(path.getStateCount() - 1), goal), 0.0);
    for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i) {
      EXPECT_TRUE(si_->checkMotion(path.getState(i), path.getState(i + 1))) << "segment " << i;
      EXPECT_LE(si_->distance(path.getState(i), path.getState(i + 1)), 0.1 + 1e-9) << "segment " << i;
    }
  }

  ob::SpaceInformationPtr si_;
  Host host_;
  Trees trees_;
  ob::StateSamplerPtr sampler_;
  std::vector<ob::State*> owned_;
};

TEST_F(BidirectionalTreesTest, GreedyConnectionFindsAPathAroundTheWall) {
  ob::State* start = At(0.1, 0.1);
  ob::State* goal = At(0.9, 0.1);
  trees_.AddRoot(Trees::kStart, start, -1);
  trees_.AddRoot(Trees::kGoal, goal, 3);
  const ob::PlannerTerminationCondition never([] { return false; });
  const auto path = trees_.Grow(never, {20000, 0}, Trees::Connection::kGreedy, Uniform(), StepExtend());
  ASSERT_NE(path, nullptr);
  ExpectValidPath(*path, start, goal);
  EXPECT_EQ(trees_.reached_root(), 3);
  // Statistics: every node but the roots came from a successful EXTEND.
  const TreeStats& st = trees_.stats();
  EXPECT_GE(st.iterations, 1u);
  EXPECT_EQ(st.extend_successes, trees_.num_nodes() - 2);
  EXPECT_GT(st.extend_calls, st.extend_successes);  // the wall makes some steps fail
  EXPECT_EQ(trees_.num_nodes(), trees_.size(Trees::kStart) + trees_.size(Trees::kGoal));
  // Planner data: the tree edges, plus the connection edge when asked for.
  ob::PlannerData without(si_), with(si_);
  trees_.GetPlannerData(without, false);
  trees_.GetPlannerData(with, true);
  EXPECT_EQ(without.numVertices(), trees_.num_nodes());
  EXPECT_EQ(without.numEdges(), trees_.num_nodes() - 2);
  EXPECT_EQ(with.numEdges(), without.numEdges() + 1);
  EXPECT_EQ(without.numStartVertices(), 1u);
  EXPECT_EQ(without.numGoalVertices(), 1u);

  trees_.Clear();
  EXPECT_EQ(trees_.num_nodes(), 0u);
  EXPECT_EQ(trees_.reached_root(), -1);
  EXPECT_EQ(trees_.stats().extend_calls, 0u);
}

TEST_F(BidirectionalTreesTest, AlternatingConnectionReachesTheGoalRootThatCanBeReached) {
  ob::State* start = At(0.1, 0.1);
  ob::State* walled_in = At(0.5, 0.4);  // inside the wall: no step to it is valid
  ob::State* goal = At(0.9, 0.3);
  trees_.AddRoot(Trees::kStart, start, -1);
  trees_.AddRoot(Trees::kGoal, walled_in, 0);
  trees_.AddRoot(Trees::kGoal, goal, 1);
  const ob::PlannerTerminationCondition never([] { return false; });
  const auto path = trees_.Grow(never, {20000, 0}, Trees::Connection::kAlternating, Uniform(), StepExtend());
  ASSERT_NE(path, nullptr);
  ExpectValidPath(*path, start, goal);
  EXPECT_EQ(trees_.reached_root(), 1);
  EXPECT_EQ(trees_.stats().extend_successes, trees_.num_nodes() - 3);
}

TEST_F(BidirectionalTreesTest, StopsAtTheBudgetsAndTheTerminationCondition) {
  ob::State* start = At(0.1, 0.1);
  ob::State* walled_in = At(0.5, 0.4);
  trees_.AddRoot(Trees::kStart, start, -1);
  trees_.AddRoot(Trees::kGoal, walled_in, 0);
  const ob::PlannerTerminationCondition never([] { return false; });
  EXPECT_EQ(trees_.Grow(never, {25, 0}, Trees::Connection::kGreedy, Uniform(), StepExtend()), nullptr);
  EXPECT_EQ(trees_.stats().iterations, 25u);
  // Only the start tree grows, at most one node an iteration: the node budget stops it exactly.
  trees_.Clear();
  trees_.AddRoot(Trees::kStart, start, -1);
  trees_.AddRoot(Trees::kGoal, walled_in, 0);
  EXPECT_EQ(trees_.Grow(never, {0, 12}, Trees::Connection::kAlternating, Uniform(), StepExtend()), nullptr);
  EXPECT_EQ(trees_.num_nodes(), 12u);
  EXPECT_EQ(trees_.size(Trees::kGoal), 1u);
  int polls = 0;
  const ob::PlannerTerminationCondition soon([&polls] { return ++polls > 5; });
  EXPECT_EQ(trees_.Grow(soon, {0, 0}, Trees::Connection::kGreedy, Uniform(), StepExtend()), nullptr);
  EXPECT_LE(trees_.stats().iterations, 5u);
  EXPECT_EQ(trees_.reached_root(), -1);
}

}  // namespace
}  // namespace synergos::planning
