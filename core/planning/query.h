#pragma once
// The query procedure of thesis Section 4.2.2 (Fig 4.3): from a start set C_start and a goal set
// C_goal, collect N_c queries c = {q_start, q_goal} that satisfy
//   (a) q_start and q_goal are near B_k: |q - q'| <= max_box_distance, with q' the closest point of
//       B_k (SynergyBox::Project), and
//   (b) q', and the straight segments q_start -> q'_start and q'_goal -> q_goal, are collision-free,
// then keep the n_c queries closest to B_k (smallest |q_start - q'_start| + |q_goal - q'_goal|).
// Without a box, (a) and (b) reduce to "q_start and q_goal are valid" and the first n_c valid
// queries are kept in sampling order.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "core/planning/cancel.h"
#include "core/planning/group_checker.h"
#include "core/synergy/box.h"

namespace synergos::planning {

class ThreadPool;

/// A set of candidate group configurations: an explicit list or a sampler.
struct ConfigurationSet {
  /// Explicit candidates, in the group's order.
  std::vector<Eigen::VectorXd> configurations;
  /// Draws one candidate (group order) from the set, e.g. an IK solution of a random object pose.
  /// When set, `configurations` is ignored. Must be deterministic given the generator.
  std::function<Eigen::VectorXd(std::mt19937_64&)> sampler;

  static ConfigurationSet Single(Eigen::VectorXd q);
  static ConfigurationSet List(std::vector<Eigen::VectorXd> qs);
  static ConfigurationSet Sampled(std::function<Eigen::VectorXd(std::mt19937_64&)> fn);

  bool empty() const { return !sampler && configurations.empty(); }
  bool finite() const { return !sampler; }
};

/// Parameters of the query procedure.
struct QueryParams {
  /// N_c: queries collected before the n_c closest are kept, >= 1. Default 100 (thesis 4.2.3).
  int num_sampled_queries = 100;
  /// Threshold of condition (a): largest |q - q'| of a query end, rad (Euclidean in group
  /// coordinates), > 0. Default +infinity (the thesis gives no value: every projection is accepted
  /// when (b) holds).
  double max_box_distance = std::numeric_limits<double>::infinity();
  /// Most candidate draws per sampled set before giving up, >= 1; 0 means 100 N_c. Default 0.
  int max_attempts = 0;
};

/// One selected query. Group coordinates; *_in_box are the projections q' (equal to the ends when
/// the selection ran without a box).
struct Query {
  Eigen::VectorXd start, goal;
  Eigen::VectorXd start_in_box, goal_in_box;
  double box_distance = 0.0;  ///< |q_start - q'_start| + |q_goal - q'_goal|, rad
  int order = 0;              ///< index in sampling order
};

struct QuerySelection {
  std::vector<Query> queries;                ///< at most n_c, closest to B_k first
  int num_valid = 0;                         ///< valid queries collected (<= N_c)
  int num_attempts = 0;                      ///< candidate configurations drawn or visited
  bool stopped = false;                      ///< the token stopped the collection before N_c were found
  bool start_set_empty = false;              ///< no valid start candidate
  bool goal_set_empty = false;               ///< no valid goal candidate
  std::int64_t worker_collision_checks = 0;  ///< checks of the QueryWorkers' checkers
};

/// Helpers for evaluating the candidates of explicit lists in parallel: each list entry's
/// conditions (a)-(b) depend on the entry alone, so `pool`'s workers evaluate them at once, each
/// with its own checker from `make_checker` (one that agrees with the procedure's `checker`: same
/// world, group, state, resolution and allowed contacts), and the selection is the same as on one
/// thread. Sampled sets are drawn on the calling thread (their order is the generator's).
struct QueryWorkers {
  ThreadPool* pool = nullptr;
  std::function<std::unique_ptr<GroupChecker>()> make_checker;
};

/// Runs the procedure with `checker` (the request's group and start state). `box` may be null.
/// `n_c` >= 1. Sizes of list entries and sampler outputs must match the group. `workers` (may be
/// null): evaluate list entries in parallel; the collision checks of its checkers are counted in
/// QuerySelection::worker_collision_checks, not in `checker`.
/// @throws InvalidArgument naming "start_set"/"goal" for a candidate of the wrong size or NaN.
QuerySelection SelectQueries(const ConfigurationSet& start_set, const ConfigurationSet& goal_set,
                             const synergy::SynergyBox* box, const QueryParams& params, int n_c,
                             GroupChecker& checker, std::mt19937_64& rng, const CancellationToken& stop,
                             const QueryWorkers* workers = nullptr);

/// q with its continuous coordinates moved by whole turns to lie within π of the box mean, so that
/// Project and Contains see the representative of the angle nearest the box.
Eigen::VectorXd AlignToBox(const Eigen::VectorXd& q, const synergy::SynergyBox& box,
                           const std::vector<bool>& continuous);

}  // namespace synergos::planning
