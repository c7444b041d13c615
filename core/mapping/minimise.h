#pragma once
// Bounded derivative-free minimisation shared by the arm and hand mappers; NLopt stays in the .cc.

#include <functional>
#include <vector>

namespace synergos::mapping {

/// Minimises `f` over the box [lb, ub] from `x` (clamped into the box) with NLopt's BOBYQA (COBYLA
/// for a single variable): `step` is the initial step per coordinate, at most `max_evaluations`
/// evaluations, stopping once the point moves less than `xtol` per coordinate. Returns the best
/// point seen, its value in `best_value` (BOBYQA may stop by throwing, e.g. limited by roundoff: the
/// best point so far still counts).
std::vector<double> Minimise(std::vector<double> x, const std::vector<double>& lb,
                             const std::vector<double>& ub, const std::vector<double>& step,
                             int max_evaluations, double xtol, const std::function<double(const double*)>& f,
                             double& best_value);

}  // namespace synergos::mapping
