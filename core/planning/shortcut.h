#pragma once
// Randomised shortcutting of a solution path (docs/planning.md, "Chapter 5 planners"), independent
// of the planner: two random points of the path are joined by a straight motion when that motion is
// collision-free, shorter than the stretch it replaces and, when asked, stays in B_k. OMPL-free.

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "core/planning/cancel.h"
#include "core/planning/group_checker.h"
#include "core/synergy/box.h"

namespace synergos::planning {

struct ShortcutOptions {
  /// Shortcut the solution at all. Default false (the thesis's planners return unsmoothed paths).
  bool enabled = false;
  /// Accept only shortcuts whose every state (sampled at the motion resolution) lies in B_k of the
  /// request's box (SynergyBox::Contains, tolerance 1e-6: box coordinates within the box and on
  /// its flat, as PathMetrics::fraction_in_box measures). Needs a box. Default false.
  bool keep_in_box = false;
  /// Shortcut attempts, >= 1. Default 100.
  int attempts = 100;
};

struct ShortcutReport {
  bool applied = false;
  int attempts = 0;   ///< attempts made (fewer when the path became a single segment or it stopped)
  int accepted = 0;   ///< shortcuts kept
  double length_before = 0.0;  ///< joint motion, rad (Σ |Δq_j|, continuous joints the shorter way)
  double length_after = 0.0;
  double fraction_in_box_before = -1.0;  ///< PathMetrics::fraction_in_box, -1 without a box
  double fraction_in_box_after = -1.0;
  std::int64_t collision_checks = 0;
};

/// Σ over segments of Σ over coordinates |Δq_j| (continuous coordinates wrapped to the shorter way).
double JointMotion(const std::vector<Eigen::VectorXd>& path, const std::vector<bool>& continuous);

/// Shortcuts `path` (group configurations, consecutive states joined by checked straight motions)
/// in place. Each attempt draws two points uniformly by joint motion along the path, on different
/// segments; the replacement q_i -> a -> b -> q_{j+1} is kept when a is valid, the three motions
/// pass `checker.CheckMotion` (the request's resolution), its joint motion is below the replaced
/// stretch's by more than 1e-9 rad and, with `keep_in_box`, every state of a -> b sampled at the
/// checker's resolution is in `box`. So the length never increases, the ends stay, the path stays
/// collision-free and (with keep_in_box) no state that was in B_k leaves it. `stop` is polled per
/// attempt. Fills length_* and counts; fraction_in_box_* are the caller's.
/// @throws InvalidArgument (field "shortcut.attempts") for attempts < 1, ("shortcut.keep_in_box")
///         when keep_in_box is asked without a box.
ShortcutReport ShortcutPath(std::vector<Eigen::VectorXd>& path, GroupChecker& checker,
                            const synergy::SynergyBox* box, const ShortcutOptions& options,
                            std::mt19937_64& rng, const CancellationToken* stop = nullptr);

}  // namespace synergos::planning
