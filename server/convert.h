#pragma once
// Conversions between API messages and core types, with the input checks of the API's conventions
// (common.proto): finite values, sizes, normalised quaternions, known joint names. Every check
// names the request field it reports on.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/robot/robot_model.h"
#include "core/scene/scene.h"
#include "synergos/v1/common.pb.h"
#include "synergos/v1/scene.pb.h"

namespace synergos::server {

/// A pose message: absent position = origin, absent orientation = identity; the quaternion is
/// normalised. @throws InvalidArgument naming `field` for non-finite values or a zero quaternion.
Eigen::Isometry3d PoseFromProto(const v1::Pose& pose, const std::string& field);
/// As PoseFromProto; `present` false (the field was absent) gives the identity.
Eigen::Isometry3d OptionalPose(bool present, const v1::Pose& pose, const std::string& field);
void PoseToProto(const Eigen::Isometry3d& pose, v1::Pose* out);

/// @throws InvalidArgument naming `field` for a non-finite component.
Eigen::Vector3d VectorFromProto(const v1::Vector3& v, const std::string& field);
void VectorToProto(const Eigen::Vector3d& v, v1::Vector3* out);

/// A full robot state from a JointState (common.proto): unnamed = every coordinate in order, named
/// = those joints over `base`; empty = `base`. Checked with RobotModel::CheckState.
/// @throws InvalidArgument (sizes, NaN, limits, duplicates) and NotFound (unknown joint), naming
///         `field`.
Eigen::VectorXd FullStateFromProto(const robot::RobotModel& robot, const v1::JointState& state,
                                   const std::string& field, const Eigen::VectorXd& base);
/// As FullStateFromProto, but an unnamed state holds the values of `group` (group order) written
/// over `base`.
Eigen::VectorXd GroupStateFromProto(const robot::RobotModel& robot, const robot::Group& group,
                                    const v1::JointState& state, const std::string& field,
                                    const Eigen::VectorXd& base);

/// Fills names and positions.
void JointStateToProto(const robot::RobotModel& robot, const std::vector<int>& variables,
                       const Eigen::VectorXd& values, v1::JointState* out);
/// The whole state, names filled.
void FullStateToProto(const robot::RobotModel& robot, const Eigen::VectorXd& state, v1::JointState* out);

/// Joint names of a group, in group order.
std::vector<std::string> GroupJointNames(const robot::RobotModel& robot, const robot::Group& group);

/// Lookups that name the request field in their NotFound message.
const robot::Group& FindGroup(const robot::RobotModel& robot, const std::string& name, const std::string& field);
int FindLink(const robot::RobotModel& robot, const std::string& name, const std::string& field);

/// @throws InvalidArgument naming `field` unless finite.
double FiniteValue(double v, const std::string& field);
/// A number given as text (string-valued options): the whole text must be one finite number.
/// @throws InvalidArgument naming `field` otherwise.
double ParseNumber(const std::string& text, const std::string& field);

/// A scene object as a message (`frame` left empty). `summary`: mesh shapes without their vertices
/// and triangles.
void ObjectToProto(const scene::Object& o, bool summary, v1::CollisionObject* out);

/// True when `link` is `ancestor` or moves with it (lies below it in the kinematic tree).
bool IsCarriedBy(const robot::RobotModel& robot, int link, int ancestor);

}  // namespace synergos::server
