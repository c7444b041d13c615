#pragma once
// Least-squares rigid fit of two point sets (Kabsch / Arun et al. 1987), used to follow a marker
// cluster from its static-trial geometry to each movement frame.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace synergos::demo {

struct RigidFit {
  bool ok = false;  ///< false: fewer than 3 points or (nearly) collinear points
  /// current ≈ transform * reference, in the least-squares sense; a proper rotation (det +1).
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  double rms_residual = 0.0;  ///< root mean square distance after the fit, units of the input
};

/// Fits the rigid motion that carries `reference.col(i)` onto `current.col(i)`.
/// @pre both have the same number of columns; finite values.
RigidFit FitRigid(const Eigen::Matrix3Xd& reference, const Eigen::Matrix3Xd& current);

}  // namespace synergos::demo
