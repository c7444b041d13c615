#include "server/convert.h"

#include <cmath>
#include <exception>
#include <string>
#include <unordered_set>

#include "core/common/check.h"
#include "core/common/error.h"
#include "core/scene/scene.h"

namespace synergos::server {

double FiniteValue(double v, const std::string& field) {
  RequireFinite(v, field);
  return v;
}

double ParseNumber(const std::string& text, const std::string& field) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v)) {
    throw InvalidArgument(field, "expected a finite number, got '" + text.substr(0, 64) + "'");
  }
  return v;
}

bool IsCarriedBy(const robot::RobotModel& robot, int link, int ancestor) {
  for (int l = link; l >= 0;) {
    if (l == ancestor) return true;
    const int j = robot.links()[static_cast<std::size_t>(l)].parent_joint;
    if (j < 0) return false;
    l = robot.joints()[static_cast<std::size_t>(j)].parent_link;
  }
  return false;
}

Eigen::Vector3d VectorFromProto(const v1::Vector3& v, const std::string& field) {
  const Eigen::Vector3d out(v.x(), v.y(), v.z());
  RequireFinite(out, field);
  return out;
}

void VectorToProto(const Eigen::Vector3d& v, v1::Vector3* out) {
  out->set_x(v.x());
  out->set_y(v.y());
  out->set_z(v.z());
}

Eigen::Isometry3d PoseFromProto(const v1::Pose& pose, const std::string& field) {
  const Eigen::Vector3d p = VectorFromProto(pose.position(), field + ".position");
  if (!pose.has_orientation()) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = p;
    return t;
  }
  const v1::Quaternion& q = pose.orientation();
  return scene::MakePose(p, Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()), field + ".orientation");
}

Eigen::Isometry3d OptionalPose(bool present, const v1::Pose& pose, const std::string& field) {
  return present ? PoseFromProto(pose, field) : Eigen::Isometry3d::Identity();
}

void PoseToProto(const Eigen::Isometry3d& pose, v1::Pose* out) {
  VectorToProto(pose.translation(), out->mutable_position());
  Eigen::Quaterniond q(pose.rotation());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;  // one of the two equal quaternions, w >= 0
  out->mutable_orientation()->set_w(q.w());
  out->mutable_orientation()->set_x(q.x());
  out->mutable_orientation()->set_y(q.y());
  out->mutable_orientation()->set_z(q.z());
}

namespace {

void ApplyNamed(const robot::RobotModel& robot, const v1::JointState& state, const std::string& field,
                Eigen::VectorXd& full) {
  if (state.names_size() != state.positions_size()) {
    throw InvalidArgument(field, "expected as many positions as names (" + std::to_string(state.names_size()) +
                                     "), got " + std::to_string(state.positions_size()));
  }
  std::unordered_set<std::string> seen;
  for (int i = 0; i < state.names_size(); ++i) {
    const std::string& name = state.names(i);
    const std::string f = field + ".names[" + std::to_string(i) + "]";
    if (!seen.insert(name).second) throw InvalidArgument(f, "joint '" + name + "' given twice");
    int v = -1;
    try {
      v = robot.FindVariable(name);
    } catch (const NotFound&) {
      throw NotFound(f + ": robot '" + robot.name() + "' has no actuated joint '" + name + "'");
    }
    full[v] = FiniteValue(state.positions(i), field + ".positions[" + std::to_string(i) + "] ('" + name + "')");
  }
}

void RequireFinitePositions(const v1::JointState& state, const std::string& field) {
  for (int i = 0; i < state.positions_size(); ++i) {
    FiniteValue(state.positions(i), field + ".positions[" + std::to_string(i) + "]");
  }
}

}  // namespace

Eigen::VectorXd FullStateFromProto(const robot::RobotModel& robot, const v1::JointState& state,
                                   const std::string& field, const Eigen::VectorXd& base) {
  Eigen::VectorXd full = base;
  if (state.names_size() == 0) {
    if (state.positions_size() != 0) {
      if (state.positions_size() != robot.num_variables()) {
        throw InvalidArgument(field, "expected " + std::to_string(robot.num_variables()) +
                                         " joint values (the full state) or named joints, got " +
                                         std::to_string(state.positions_size()));
      }
      RequireFinitePositions(state, field);
      for (int i = 0; i < state.positions_size(); ++i) full[i] = state.positions(i);
    }
  } else {
    ApplyNamed(robot, state, field, full);
  }
  robot.CheckState(full, field);
  return full;
}

Eigen::VectorXd GroupStateFromProto(const robot::RobotModel& robot, const robot::Group& group,
                                    const v1::JointState& state, const std::string& field,
                                    const Eigen::VectorXd& base) {
  Eigen::VectorXd full = base;
  if (state.names_size() == 0) {
    if (state.positions_size() != 0) {
      const int n = static_cast<int>(group.variables.size());
      if (state.positions_size() != n) {
        throw InvalidArgument(field, "expected " + std::to_string(n) + " joint values (group '" + group.name +
                                         "') or named joints, got " + std::to_string(state.positions_size()));
      }
      RequireFinitePositions(state, field);
      for (int i = 0; i < n; ++i) full[group.variables[static_cast<std::size_t>(i)]] = state.positions(i);
    }
  } else {
    ApplyNamed(robot, state, field, full);
  }
  robot.CheckState(full, field);
  return full;
}

void JointStateToProto(const robot::RobotModel& robot, const std::vector<int>& variables,
                       const Eigen::VectorXd& values, v1::JointState* out) {
  out->Clear();
  for (std::size_t i = 0; i < variables.size(); ++i) {
    out->add_names(robot.variables()[static_cast<std::size_t>(variables[i])].name);
    out->add_positions(values[static_cast<Eigen::Index>(i)]);
  }
}

void FullStateToProto(const robot::RobotModel& robot, const Eigen::VectorXd& state, v1::JointState* out) {
  out->Clear();
  for (int i = 0; i < robot.num_variables(); ++i) {
    out->add_names(robot.variables()[static_cast<std::size_t>(i)].name);
    out->add_positions(state[i]);
  }
}

std::vector<std::string> GroupJointNames(const robot::RobotModel& robot, const robot::Group& group) {
  std::vector<std::string> names;
  for (int v : group.variables) names.push_back(robot.variables()[static_cast<std::size_t>(v)].name);
  return names;
}

const robot::Group& FindGroup(const robot::RobotModel& robot, const std::string& name, const std::string& field) {
  if (name.empty()) throw InvalidArgument(field, "expected a planning group name, got an empty string");
  for (const robot::Group& g : robot.groups()) {
    if (g.name == name) return g;
  }
  std::string known;
  for (const robot::Group& g : robot.groups()) known += (known.empty() ? "" : ", ") + g.name;
  throw NotFound(field + ": robot '" + robot.name() + "' has no group '" + name + "' (groups: " + known + ")");
}

int FindLink(const robot::RobotModel& robot, const std::string& name, const std::string& field) {
  try {
    return robot.FindLink(name);
  } catch (const NotFound&) {
    throw NotFound(field + ": robot '" + robot.name() + "' has no link '" + name + "'");
  }
}

void ObjectToProto(const scene::Object& o, bool summary, v1::CollisionObject* out) {
  out->set_name(o.name);
  PoseToProto(o.pose, out->mutable_pose());
  for (const scene::ObjectShape& s : o.shapes) {
    v1::ObjectShape* os = out->add_shapes();
    PoseToProto(s.pose, os->mutable_pose());
    const scene::Geometry& g = *s.geometry;
    v1::Geometry* pg = os->mutable_geometry();
    switch (g.type) {
      case scene::GeometryType::kBox:
        VectorToProto(g.size, pg->mutable_box()->mutable_size());
        break;
      case scene::GeometryType::kSphere:
        pg->mutable_sphere()->set_radius(g.radius);
        break;
      case scene::GeometryType::kCylinder:
        pg->mutable_cylinder()->set_radius(g.radius);
        pg->mutable_cylinder()->set_length(g.length);
        break;
      case scene::GeometryType::kCapsule:
        pg->mutable_capsule()->set_radius(g.radius);
        pg->mutable_capsule()->set_length(g.length);
        break;
      case scene::GeometryType::kMesh: {
        v1::Geometry::Mesh* m = pg->mutable_mesh();
        if (!summary && g.mesh) {
          for (const Eigen::Vector3d& v : g.mesh->vertices) {
            m->add_vertices(v.x());
            m->add_vertices(v.y());
            m->add_vertices(v.z());
          }
          for (const Eigen::Vector3i& t : g.mesh->triangles) {
            for (int k = 0; k < 3; ++k) m->add_triangles(static_cast<std::uint32_t>(t[k]));
          }
        }
        break;
      }
      case scene::GeometryType::kOctree:
        pg->mutable_octree()->set_resolution(g.octree ? g.octree->resolution() : 0.0);
        pg->mutable_octree()->set_num_occupied(g.octree ? g.octree->NumOccupied() : 0);
        break;
    }
  }
}

}  // namespace synergos::server
