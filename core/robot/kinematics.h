#pragma once
// Forward kinematics and Jacobians. A Kinematics object holds per-thread scratch buffers: create one
// per thread; it never allocates after construction.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/robot/robot_model.h"

namespace synergos::robot {

class Kinematics {
 public:
  explicit Kinematics(RobotModelPtr model);

  const RobotModel& model() const { return *model_; }

  /// Poses of every link in the root frame, in one pass over the tree. The returned reference stays
  /// valid until the next call. `state` must have model().num_variables() entries (unchecked here:
  /// the hot path; check it where it enters with RobotModel::CheckState).
  const std::vector<Eigen::Isometry3d>& ComputeLinkPoses(const Eigen::VectorXd& state);

  /// Pose of one link in the root frame, walking only its chain.
  Eigen::Isometry3d LinkPose(const Eigen::VectorXd& state, int link) const;
  /// Pose of `link` expressed in the frame of `reference_link`.
  Eigen::Isometry3d RelativePose(const Eigen::VectorXd& state, int reference_link, int link) const;

  /// Geometric Jacobian (6 x num_variables, rows: linear velocity then angular velocity, both in the
  /// root frame) of the point `point_in_link` fixed to `link`. Columns of joints not on the chain are
  /// zero. `jacobian` is resized only if its size differs.
  void Jacobian(const Eigen::VectorXd& state, int link, const Eigen::Vector3d& point_in_link,
                Eigen::Matrix<double, 6, Eigen::Dynamic>& jacobian) const;

 private:
  static Eigen::Isometry3d JointTransform(const Joint& joint, double value);

  /// One joint of ComputeLinkPoses' pass, precomputed: the origin as rotation and translation, and
  /// for a rotation about +-x, +-y or +-z the axis index and sign (two columns turn instead of a
  /// matrix product).
  struct Step {
    int parent = 0;
    int child = 0;
    int variable = -1;
    bool prismatic = false;
    int axis_index = -1;  ///< 0..2, or -1 for any other axis
    double axis_sign = 1.0;
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  };

  RobotModelPtr model_;
  std::vector<Step> steps_;
  std::vector<Eigen::Isometry3d> link_poses_;
};

}  // namespace synergos::robot
