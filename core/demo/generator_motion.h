#pragma once
// Minimum-jerk motion primitives of the demonstration generator (docs/generated-demonstrations.md):
// Flash & Hogan (1985) point-to-point profiles, minimum-jerk paths through via points (quintic
// splines continuous up to the 4th derivative, at rest at both ends), orientation by slerp with
// minimum-jerk timing, and joint-angle keyframe tracks.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace synergos::demo {

/// s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 for tau in [0, 1], clamped outside.
double MinJerk(double tau);

/// A minimum-jerk path through points at given times, at rest (zero velocity and acceleration)
/// at the first and the last. With two points it is the straight Flash-Hogan profile.
class MinJerkPath {
 public:
  /// @throws InvalidArgument for fewer than 2 points, sizes that differ, or times not increasing.
  MinJerkPath(std::vector<Eigen::Vector3d> points, std::vector<double> times);

  /// Clamped to the first and last point outside [times.front(), times.back()].
  Eigen::Vector3d Position(double t) const;

  double start_time() const { return times_.front(); }
  double end_time() const { return times_.back(); }

 private:
  struct Segment {
    double t0 = 0, duration = 1;
    Eigen::Matrix<double, 3, 6> c;  ///< quintic coefficients per axis, c0..c5
  };
  std::vector<double> times_;
  std::vector<Eigen::Vector3d> points_;
  std::vector<Segment> segments_;
};

/// A keyframed orientation: between consecutive keyframes, slerp with minimum-jerk timing
/// (angular velocity zero at every keyframe). Clamped outside the keyframes.
struct OrientationKey {
  double t = 0;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};
Eigen::Quaterniond OrientationAt(const std::vector<OrientationKey>& keys, double t);

/// A keyframed joint-angle vector, minimum-jerk between consecutive keyframes.
struct JointKey {
  double t = 0;
  Eigen::VectorXd q;
};
Eigen::VectorXd JointsAt(const std::vector<JointKey>& keys, double t);

/// One wrist movement: a position path and its orientation keyframes over the same interval.
struct WristMovement {
  MinJerkPath path;
  std::vector<OrientationKey> orientation;
};

/// The wrist of one arm over a whole recording: a start pose and non-overlapping movements in
/// time order; between movements the wrist holds still.
class WristTrajectory {
 public:
  explicit WristTrajectory(const Eigen::Isometry3d& start) : current_(start), start_(start) {}

  /// Moves from the current end pose to `target` over [t0, t1], through `via` points at the
  /// fractions `via_fraction` of the interval (increasing, in (0, 1)); `via_orientation` gives
  /// an orientation keyframe per via point (nullptr entries: none).
  /// @throws InvalidArgument if t0 is before the end of the previous movement or t1 <= t0.
  void MoveTo(double t0, double t1, const Eigen::Isometry3d& target, const std::vector<Eigen::Vector3d>& via = {},
              const std::vector<double>& via_fraction = {},
              const std::vector<const Eigen::Quaterniond*>& via_orientation = {});

  Eigen::Isometry3d At(double t) const;
  const Eigen::Isometry3d& end_pose() const { return current_; }
  double end_time() const { return movements_.empty() ? 0.0 : movements_.back().path.end_time(); }

 private:
  Eigen::Isometry3d current_;
  Eigen::Isometry3d start_;
  std::vector<WristMovement> movements_;
};

}  // namespace synergos::demo
