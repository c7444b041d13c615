#pragma once
// Task likeness (thesis Section 3.2.1, Eq 3.14-3.17) and proximity (Eq 4.1).

#include "core/synergy/basis.h"

namespace synergos::synergy {

/// L(A, B) in (0, 1], Eq 3.14-3.17: the Bhattacharyya-type overlap of the two Gaussians. Mean
/// differences of angular coordinates are wrapped to [-π, π). Computed with log-determinants;
/// near-singular covariances are regularised (docs/synergy-deviations.md).
/// @throws InvalidArgument if the bases have different dimensions or kinds.
double TaskLikeness(const SynergyBasis& a, const SynergyBasis& b);

/// D = 1 - L (Eq 4.1).
inline double Proximity(const SynergyBasis& a, const SynergyBasis& b) { return 1.0 - TaskLikeness(a, b); }

}  // namespace synergos::synergy
