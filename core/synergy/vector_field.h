#pragma once
// Vector fields of desired velocities and the upstream criterion U (thesis Section 4.4.2, Eq 4.13,
// after Ko et al. 2014).

#include <Eigen/Core>
#include <vector>

namespace synergos::synergy {

/// f(q): the desired velocity at configuration q (same size as q).
class VectorField {
 public:
  virtual ~VectorField() = default;
  virtual Eigen::VectorXd At(const Eigen::VectorXd& q) const = 0;
};

struct UpstreamParams {
  /// Largest arc length (configuration units, e.g. rad) of one quadrature piece: each segment is
  /// cut into ceil(length / resolution) equal pieces, each evaluated at its midpoint. > 0;
  /// default 0.01.
  double resolution = 0.01;
};

/// Eq 4.13: U = ∫_P (|f(q)| - f(q)·q̇/|q̇|) ds >= 0 along the polyline `path` (rectilinear
/// segments, so q̇/|q̇| is the segment direction), by the midpoint rule at `resolution`. U = 0
/// when every piece points along the field; units are those of |f| times length.
/// @throws InvalidArgument naming "path" (fewer than 2 configurations, sizes, NaN), "resolution",
/// or "field" (f(q) of the wrong size or non-finite).
double UpstreamCriterion(const VectorField& field, const std::vector<Eigen::VectorXd>& path,
                         const UpstreamParams& params = {});

}  // namespace synergos::synergy
