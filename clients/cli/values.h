#pragma once
// Values typed on the command line: numbers, vectors, poses, key=value pairs and joint states.
// Each parser throws UsageError naming the flag, what it expected and what it got.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cli/session.h"

namespace synergos::cli {

/// Numbers separated by commas and/or spaces ("0.1,0.2 0.3"); `nan` and `inf` are passed on (the
/// server refuses them naming the field).
std::vector<double> ParseNumbers(const std::string& text, const std::string& flag);
/// Like ParseNumbers, without throwing: nullopt when `text` is not a list of numbers.
std::optional<std::vector<double>> TryParseNumbers(const std::string& text);
/// "x,y,z".
v1::Vector3 ParseVector3(const std::string& text, const std::string& flag);
/// "x,y,z" (identity rotation) or "x,y,z,qw,qx,qy,qz", metres and a quaternion.
v1::Pose ParsePose(const std::string& text, const std::string& flag);
/// "key=value" (or "key<sep>value").
std::pair<std::string, std::string> ParseKeyValue(const std::string& text, const std::string& flag, char sep = '=');
/// "a:b", a pair of bodies whose contact is allowed ("b" may be "*").
v1::AllowedCollision ParseAllowedCollision(const std::string& text, const std::string& flag);

/// The group's coordinates in group order (Robot.GetGroup; NOT_FOUND for an unknown group).
std::vector<std::string> GroupJoints(Session& session, const std::string& group);

/// A joint state from a spec:
///   `home`                  a named state, fetched with Robot.GetNamedState;
///   `j1=0.1,j2=-0.3`        named form (those joints over the field's base, usually `home`);
///   `0.1,-0.3,...`          unnamed form (the values the field expects, in order).
/// A named state is returned as the full state, or, with `group_joints`, as the values of those
/// joints only (in that order, names filled).
v1::JointState ResolveJointState(Session& session, const std::string& spec, const std::string& flag,
                                 const std::vector<std::string>* group_joints = nullptr);

}  // namespace synergos::cli
