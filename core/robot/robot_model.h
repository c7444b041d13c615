#pragma once
// The kinematic and geometric model of a robot: joints, links, collision shapes, planning groups,
// named states, per-joint topology and limits. Loaded once from a URDF (urdfdom) and a planning-
// groups file (docs/robot-description.md), then immutable and shared between threads.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace synergos::robot {

/// How a coordinate behaves at its ends. Bounded joints (UR5 ±2π, fingers, base x/y) are never
/// wrapped; continuous joints (the base yaw) are, by planners and statistics alike.
enum class Topology { kBounded, kContinuous };

/// Limits of one coordinate. Units: rad (revolute) or m (prismatic), per second, per second².
/// For continuous joints `lower`/`upper` are -π/π: the range a sampler draws from.
struct JointLimits {
  double lower = 0.0;
  double upper = 0.0;
  double max_velocity = 0.0;
  double max_acceleration = 0.0;
};

enum class JointKind { kFixed, kRevolute, kContinuous, kPrismatic };

/// One joint of the kinematic tree, fixed or actuated.
struct Joint {
  std::string name;
  JointKind kind = JointKind::kFixed;
  int parent_link = -1;
  int child_link = -1;
  /// Parent link frame -> joint frame (the child link frame at q = 0).
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  /// Unit axis in the joint frame (rotation axis or translation direction).
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  /// Index of this joint's coordinate in the full state vector; -1 for fixed joints.
  int variable = -1;
};

/// One coordinate of the robot state (an actuated joint).
struct Variable {
  std::string name;  ///< the joint's name
  int joint = -1;    ///< index into RobotModel::joints()
  Topology topology = Topology::kBounded;
  JointLimits limits;
};

enum class ShapeType { kSphere, kBox, kCylinder, kCapsule, kMesh };

/// A collision shape fixed to a link.
struct Shape {
  ShapeType type = ShapeType::kSphere;
  /// sphere: (radius, 0, 0); box: full side lengths (x, y, z); cylinder and capsule: (radius,
  /// length, 0) with the axis along the shape's z (a capsule's length excludes its hemispherical
  /// caps); mesh: scale (x, y, z).
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  /// Mesh file, resolved to a path the process can open; empty for primitives.
  std::string mesh_path;
  /// Link frame -> shape frame.
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
};

struct Link {
  std::string name;
  int parent_joint = -1;  ///< -1 for the root link
  std::vector<Shape> collision;
};

/// A named subset of the state, in a fixed order.
struct Group {
  std::string name;
  std::vector<int> variables;  ///< indices into the full state vector, in group order
  /// Weight of each coordinate in the group's distance metric (1 for joint angles in rad; the base's
  /// x and y, in m, carry the weight given in the groups file). Same order as `variables`.
  std::vector<double> distance_weights;
};

/// A named configuration of a group, e.g. `home` or `left_hand_open`.
struct NamedState {
  std::string name;
  std::string group;
  Eigen::VectorXd values;  ///< in the group's order
};

/// A pair of links whose collision is not checked, with the reason (adjacent, always).
struct DisabledPair {
  int link_a = -1;
  int link_b = -1;
  std::string reason;
};

class RobotModel {
 public:
  /// Loads a robot from a URDF file and its planning-groups file. Mesh file names in the URDF are
  /// resolved relative to the URDF's folder (`package://` is not supported).
  /// @throws InvalidArgument naming the file, element and problem for anything malformed.
  static std::shared_ptr<const RobotModel> Load(const std::string& urdf_path,
                                                const std::string& groups_path);
  /// As Load, from file contents; `base_dir` resolves relative mesh paths.
  static std::shared_ptr<const RobotModel> FromStrings(const std::string& urdf_xml,
                                                       const std::string& groups_xml,
                                                       const std::string& base_dir);

  const std::string& name() const { return name_; }
  /// SHA-256 of the URDF bytes followed by the groups-file bytes: a model's provenance names it.
  const std::string& description_hash() const { return description_hash_; }

  int num_variables() const { return static_cast<int>(variables_.size()); }
  const std::vector<Variable>& variables() const { return variables_; }
  /// Joints sorted so that every parent link's joint precedes its children's.
  const std::vector<Joint>& joints() const { return joints_; }
  /// links()[0] is the root.
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Group>& groups() const { return groups_; }
  const std::vector<NamedState>& named_states() const { return named_states_; }
  const std::vector<DisabledPair>& disabled_pairs() const { return disabled_pairs_; }
  /// True when the collision of links a and b is not checked.
  bool IsPairDisabled(int link_a, int link_b) const;

  /// @throws NotFound naming the unknown name.
  int FindLink(const std::string& name) const;
  int FindVariable(const std::string& name) const;
  const Group& FindGroup(const std::string& name) const;
  const NamedState& FindNamedState(const std::string& name) const;

  /// The full state of the named state `home` (every coordinate).
  Eigen::VectorXd HomeState() const;
  /// Writes a group's values into a full state.
  void SetGroupValues(const Group& group, const Eigen::VectorXd& values, Eigen::VectorXd& state) const;
  Eigen::VectorXd GetGroupValues(const Group& group, const Eigen::VectorXd& state) const;

  /// Checks a full state: size, finite values, bounded joints within limits (with `tolerance`).
  /// @throws InvalidArgument naming `field`, the joint, the limit and the value.
  void CheckState(const Eigen::VectorXd& state, const std::string& field,
                  double tolerance = 1e-9) const;
  /// As CheckState for a group's values.
  void CheckGroupValues(const Group& group, const Eigen::VectorXd& values, const std::string& field,
                        double tolerance = 1e-9) const;

 private:
  RobotModel() = default;
  friend class RobotModelBuilder;

  std::string name_;
  std::string description_hash_;
  std::vector<Variable> variables_;
  std::vector<Joint> joints_;
  std::vector<Link> links_;
  std::vector<Group> groups_;
  std::vector<NamedState> named_states_;
  std::vector<DisabledPair> disabled_pairs_;
  std::vector<std::vector<bool>> disabled_matrix_;
  std::unordered_map<std::string, int> link_index_;
  std::unordered_map<std::string, int> variable_index_;
};

using RobotModelPtr = std::shared_ptr<const RobotModel>;

}  // namespace synergos::robot
