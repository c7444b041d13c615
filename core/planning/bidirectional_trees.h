#pragma once
// The two trees of the bidirectional planners: ZOS-RRTConnect (thesis Algorithms 2-4), the approach
// planner (Algorithm 12 inside RRT-Connect) and the hand-arm multi-goal planner (Algorithms 13-14).
// OMPL-facing (see ompl_bridge.h).

#include <ompl/base/Planner.h>
#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/geometric/PathGeometric.h>

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>

#include "core/planning/ompl_bridge.h"

namespace synergos::planning {

/// What the tree planners report besides OMPL's planner data (the search metrics of a result).
class PlannerCounters {
 public:
  virtual ~PlannerCounters() = default;
  virtual std::uint64_t iterations() const = 0;  ///< outer-loop iterations of the last solve()
  virtual std::size_t tree_nodes() const = 0;
};

/// A node of one of the trees.
struct TreeMotion {
  ompl::base::State* state = nullptr;  ///< owned by the trees
  Eigen::VectorXd q;                   ///< group values, for planners that steer in group coordinates
  TreeMotion* parent = nullptr;        ///< null at a root
  int root = -1;                       ///< the planner's tag of the tree's root, shared by its nodes
};

/// Growth statistics of the last solve().
struct TreeStats {
  std::uint64_t iterations = 0;        ///< outer-loop iterations (samples drawn)
  std::uint64_t extend_calls = 0;      ///< EXTEND calls, in the outer loop and in CONNECT
  std::uint64_t extend_successes = 0;  ///< EXTEND calls that added a node (the valid motion rate)
};

/// The start tree T_A and the goal tree T_B (or the goal graph of several roots) of a bidirectional
/// planner, with the parts the planners share: the nearest-neighbour structures, node ownership,
/// the outer loop of Alg 2 / Alg 14 (sample, EXTEND, connect, swap; stop criteria), the two
/// connection strategies (Alg 4 and Alg 14 lines 11-17), PATH(T_A, T_B) and the planner data.
/// EXTEND and sampling stay with the planner (they are what distinguishes them).
class BidirectionalTrees {
 public:
  using Motion = TreeMotion;
  enum Side : int { kStart = 0, kGoal = 1 };
  static Side Other(Side s) { return s == kStart ? kGoal : kStart; }

  /// The planner's EXTEND: from the nearest node of tree `side` towards `target` (a sample or the
  /// other tree's node; either its state or its q, as the planner steers). Returns the node added
  /// (by Add), an existing node at the target, or nullptr when the step fails; `reached` tells
  /// whether the returned node is at the target.
  using Extend = std::function<Motion*(Side side, const Motion& target, bool& reached)>;
  /// Fills the sample q_rand: its state (allocated) and, when the planner steers in group values, q
  /// (empty at the first call).
  using Sample = std::function<void(Motion& q_rand)>;
  enum class Connection {
    kGreedy,       ///< Alg 4: EXTEND the other tree towards q_new until it is reached or a step fails
    kAlternating,  ///< Alg 14 lines 11-17: the trees step in turn towards each other's last node
  };
  struct Budget {
    unsigned int max_iterations = 0;  ///< 0 = none
    unsigned int max_tree_nodes = 0;  ///< 0 = none
  };

  /// Alg 2 line 4: a uniform sample of `sampler` (which must outlive the function) and, when `map`
  /// is given, its group values.
  static Sample UniformSample(ompl::base::StateSampler& sampler, const GroupValuesMap* map = nullptr);

  explicit BidirectionalTrees(ompl::base::SpaceInformationPtr si) : si_(std::move(si)) {}
  ~BidirectionalTrees() { FreeMemory(); }
  BidirectionalTrees(const BidirectionalTrees&) = delete;
  BidirectionalTrees& operator=(const BidirectionalTrees&) = delete;

  /// For Planner::setup(): OMPL's default nearest-neighbour structure for `planner`, ordered by
  /// `distance` (empty: the space's distance between the states).
  void Setup(const ompl::base::Planner* planner,
             std::function<double(const Motion*, const Motion*)> distance = nullptr);
  /// For Planner::clear(): frees every node, resets the statistics and the connection.
  void Clear();

  /// A root of tree `side`: a copy of `state`, with its group values when `map` is given.
  Motion* AddRoot(Side side, const ompl::base::State* state, int root, const GroupValuesMap* map = nullptr);
  /// The nearest node of tree `side` to `query` (compared by the distance given to Setup).
  Motion* Nearest(Side side, const Motion& query) const {
    return tree(side).nearest(const_cast<Motion*>(&query));
  }
  /// Adds a node below `parent` in tree `side` (taking over `state`; same root tag as the parent)
  /// and counts a successful EXTEND.
  Motion* Add(Side side, Motion* parent, ompl::base::State* state, Eigen::VectorXd q = Eigen::VectorXd());

  /// The outer loop (Alg 2 lines 3-8, Alg 14 lines 7-18) from tree kStart: while `ptc` and the
  /// budget allow, sample q_rand, EXTEND the current tree towards it and, when that added or found a
  /// node, connect the trees by `connection`; on a meeting, PATH(T_A, T_B) is the solution and the
  /// loop ends; else the trees swap roles. Returns the path or nullptr. `ptc` is polled per
  /// iteration and per connection step (so that a cancel reaches a long CONNECT promptly).
  std::shared_ptr<ompl::geometric::PathGeometric> Grow(const ompl::base::PlannerTerminationCondition& ptc,
                                                       const Budget& budget, Connection connection,
                                                       const Sample& sample, const Extend& extend);

  /// Root tag of the goal-side tree the last solution reached, -1 before one.
  int reached_root() const { return connection_.second != nullptr ? connection_.second->root : -1; }
  std::size_t size(Side side) const { return trees_[side] ? trees_[side]->size() : 0; }
  std::size_t num_nodes() const { return size(kStart) + size(kGoal); }
  const TreeStats& stats() const { return stats_; }

  /// Start-tree edges point away from the roots, goal-tree edges towards them (as the path runs);
  /// with `connection_edge`, the edge from the meeting node of the start tree to its successor.
  void GetPlannerData(ompl::base::PlannerData& data, bool connection_edge) const;

 private:
  ompl::NearestNeighbors<Motion*>& tree(Side side) const { return *trees_[side]; }
  Motion* CountedExtend(Side side, const Motion& target, bool& reached, const Extend& extend);
  /// PATH: the start root .. `from_start`, then the ancestors of `from_goal` (which holds the same
  /// configuration as `from_start`) to the goal root.
  std::shared_ptr<ompl::geometric::PathGeometric> Path(Motion* from_start, Motion* from_goal);
  void FreeMemory();

  ompl::base::SpaceInformationPtr si_;
  std::shared_ptr<ompl::NearestNeighbors<Motion*>> trees_[2];
  TreeStats stats_;
  std::pair<Motion*, Motion*> connection_{nullptr, nullptr};  // (start side, goal side) of the meeting
};

}  // namespace synergos::planning
