#pragma once
// The blended path of the time-optimal profile (Kunz & Stilman 2012, Sec. III): straight segments
// between the waypoints, each interior waypoint replaced by a circular arc tangent to both segments
// whose distance from the waypoint is at most the maximum deviation. Arc-length parameterised, so
// |f'(s)| = 1 everywhere. Internal to core/trajectory; public for tests.

#include <Eigen/Core>
#include <vector>

namespace synergos::trajectory {

/// A straight segment or a circular arc of a path, parameterised by arc length s in [0, length].
struct PathSegment {
  enum class Kind { kLinear, kCircular };
  Kind kind = Kind::kLinear;
  double length = 0.0;
  /// Linear: f(s) = start + s·x. Circular: f(s) = start + r·sin(s/r)·y − 2r·sin²(s/2r)·x, with
  /// `start` the arc's first point, y the tangent there and x the unit vector from the centre to the
  /// first point (this form stays exact for large radii, unlike centre + r·(cos, sin)).
  Eigen::VectorXd start;
  Eigen::VectorXd x;
  Eigen::VectorXd y;
  double radius = 0.0;

  void Position(double s, Eigen::VectorXd& out) const;
  /// f'(s) and f''(s).
  void Derivatives(double s, Eigen::VectorXd& first, Eigen::VectorXd& second) const;
};

/// A path with continuous tangent from rest to rest.
struct BlendedPath {
  std::vector<PathSegment> segments;
  Eigen::VectorXd first;  ///< exact first waypoint
  Eigen::VectorXd last;   ///< exact last waypoint
  int blends = 0;
};

/// Builds the blended paths through `waypoints` (no two consecutive equal; at least two). The path is
/// split into separate rest-to-rest paths where it reverses (turn angle within 1e-3 rad of π), since a
/// blend there would have a vanishing radius. Waypoints whose turn angle is below 1e-10 rad are passed
/// straight (no blend).
/// @pre max_deviation > 0.
std::vector<BlendedPath> BuildBlendedPaths(const std::vector<Eigen::VectorXd>& waypoints, double max_deviation);

}  // namespace synergos::trajectory
