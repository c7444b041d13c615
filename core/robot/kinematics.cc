#include "core/robot/kinematics.h"

#include <cmath>

#include "core/common/error.h"

namespace synergos::robot {

Kinematics::Kinematics(RobotModelPtr model)
    : model_(std::move(model)), link_poses_(model_->links().size(), Eigen::Isometry3d::Identity()) {
  for (const Joint& j : model_->joints()) {
    Step s;
    s.parent = j.parent_link;
    s.child = j.child_link;
    s.variable = j.kind == JointKind::kFixed ? -1 : j.variable;
    s.prismatic = j.kind == JointKind::kPrismatic;
    s.rotation = j.origin.linear();
    s.translation = j.origin.translation();
    s.axis = j.axis;
    for (int k = 0; k < 3; ++k) {
      for (const double sign : {1.0, -1.0}) {
        if (j.axis == sign * Eigen::Vector3d::Unit(k)) {
          s.axis_index = k;
          s.axis_sign = sign;
        }
      }
    }
    steps_.push_back(s);
  }
}

Eigen::Isometry3d Kinematics::JointTransform(const Joint& joint, double value) {
  switch (joint.kind) {
    case JointKind::kFixed:
      return joint.origin;
    case JointKind::kPrismatic: {
      Eigen::Isometry3d t = joint.origin;
      t.translation() += joint.origin.linear() * (joint.axis * value);
      return t;
    }
    case JointKind::kRevolute:
    case JointKind::kContinuous:
    default:
      return joint.origin * Eigen::AngleAxisd(value, joint.axis);
  }
}

const std::vector<Eigen::Isometry3d>& Kinematics::ComputeLinkPoses(const Eigen::VectorXd& state) {
  link_poses_[0].setIdentity();
  // joints() is sorted parent-first, so one forward pass fills every link. Each step composes
  // parent * origin * motion as 3x3 rotation and translation (the last row stays 0 0 0 1).
  for (const Step& s : steps_) {
    Eigen::Matrix3d r = s.rotation;
    Eigen::Vector3d t = s.translation;
    if (s.variable >= 0) {
      const double v = state[s.variable];
      if (s.prismatic) {
        t.noalias() += s.rotation * (s.axis * v);
      } else if (s.axis_index >= 0) {
        const double c = std::cos(v);
        const double sn = s.axis_sign * std::sin(v);
        const int ci = (s.axis_index + 1) % 3;
        const int cj = (s.axis_index + 2) % 3;
        const Eigen::Vector3d x = r.col(ci);
        const Eigen::Vector3d y = r.col(cj);
        r.col(ci) = c * x + sn * y;
        r.col(cj) = c * y - sn * x;
      } else {
        r = s.rotation * Eigen::AngleAxisd(v, s.axis).toRotationMatrix();
      }
    }
    const Eigen::Isometry3d& parent = link_poses_[s.parent];
    Eigen::Isometry3d& child = link_poses_[s.child];
    const Eigen::Matrix3d pr = parent.linear();
    const Eigen::Vector3d pt = parent.translation();
    child.linear().noalias() = pr * r;
    child.translation().noalias() = pr * t;
    child.translation() += pt;
  }
  return link_poses_;
}

Eigen::Isometry3d Kinematics::LinkPose(const Eigen::VectorXd& state, int link) const {
  const auto& links = model_->links();
  const auto& joints = model_->joints();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  // Walk up to the root composing on the left; depth is small (< 20) for every robot we load.
  for (int l = link; links[l].parent_joint >= 0;) {
    const Joint& j = joints[links[l].parent_joint];
    pose = JointTransform(j, j.variable >= 0 ? state[j.variable] : 0.0) * pose;
    l = j.parent_link;
  }
  return pose;
}

Eigen::Isometry3d Kinematics::RelativePose(const Eigen::VectorXd& state, int reference_link,
                                           int link) const {
  return LinkPose(state, reference_link).inverse() * LinkPose(state, link);
}

void Kinematics::Jacobian(const Eigen::VectorXd& state, int link, const Eigen::Vector3d& point_in_link,
                          Eigen::Matrix<double, 6, Eigen::Dynamic>& jacobian) const {
  const auto& links = model_->links();
  const auto& joints = model_->joints();
  if (jacobian.cols() != model_->num_variables()) jacobian.resize(6, model_->num_variables());
  jacobian.setZero();
  const Eigen::Vector3d point = LinkPose(state, link) * point_in_link;
  for (int l = link; links[l].parent_joint >= 0;) {
    const Joint& j = joints[links[l].parent_joint];
    if (j.variable >= 0) {
      // The joint frame is the child link's frame: its pose is the child link's pose.
      const Eigen::Isometry3d frame = LinkPose(state, j.child_link);
      const Eigen::Vector3d axis = frame.linear() * j.axis;
      if (j.kind == JointKind::kPrismatic) {
        jacobian.col(j.variable).head<3>() = axis;
      } else {
        jacobian.col(j.variable).head<3>() = axis.cross(point - frame.translation());
        jacobian.col(j.variable).tail<3>() = axis;
      }
    }
    l = j.parent_link;
  }
}

}  // namespace synergos::robot
