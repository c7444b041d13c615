#pragma once
// The planning scene: named frames and collision objects around the robot, and objects attached to
// robot links. Scenes are immutable and versioned (docs/scenes.md): share them as
// `std::shared_ptr<const Scene>`; Apply() returns a new scene, version + 1, that shares every object
// the diff did not touch (MoveIt's PlanningScene::diff idea, without mutable children).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/scene/geometry.h"

namespace synergos::scene {

/// One geometry placed in its object's frame.
struct ObjectShape {
  GeometryPtr geometry;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< object frame -> shape frame
};

/// A rigid collision object made of one or more shapes.
struct Object {
  std::string name;
  /// World -> object for scene objects; link frame -> object for attached objects.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  std::vector<ObjectShape> shapes;
};

using ObjectPtr = std::shared_ptr<const Object>;

/// An object carried by a robot link (a grasped bottle). It moves with `link`; its contacts with
/// `link` and with every link in `touch_links` (the fingers) are allowed.
struct AttachedObject {
  ObjectPtr object;  ///< pose relative to `link`
  std::string link;
  std::vector<std::string> touch_links;
};

using AttachedObjectPtr = std::shared_ptr<const AttachedObject>;

/// A named frame, e.g. `table` (the table top's centre), given in the world frame.
struct Frame {
  std::string name;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

/// One change to a scene. Build with the static helpers.
struct SceneChange {
  enum class Kind { kAdd, kRemove, kMove, kAttach, kDetach, kInsertPointCloud, kSetFrame };
  Kind kind = Kind::kAdd;
  std::string name;                 ///< object or frame name
  ObjectPtr object;                 ///< kAdd (world pose), kAttach of a new object (link pose)
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< kMove, kDetach, kAttach, kSetFrame
  bool has_pose = false;
  std::string link;                 ///< kAttach
  std::vector<std::string> touch_links;                     ///< kAttach
  std::vector<Eigen::Vector3d> points;                      ///< kInsertPointCloud
  Eigen::Vector3d sensor_origin = Eigen::Vector3d::Zero();  ///< kInsertPointCloud
  double resolution = 0.02;  ///< kInsertPointCloud, when the octree object does not exist yet (m)

  /// Adds a scene object (fails if the name is taken).
  static SceneChange Add(ObjectPtr object);
  static SceneChange Remove(const std::string& name);
  /// Sets the world pose of a scene object or the link-relative pose of an attached object.
  static SceneChange Move(const std::string& name, const Eigen::Isometry3d& pose);
  /// Attaches the existing scene object `name` to `link`. `link_pose` = link -> object (the pose
  /// the object has relative to the link while carried): the caller computes it from the robot
  /// state at grasp time.
  static SceneChange Attach(const std::string& name, const std::string& link,
                            const Eigen::Isometry3d& link_pose,
                            std::vector<std::string> touch_links);
  /// Attaches a new object (its pose is relative to `link`).
  static SceneChange AttachNew(ObjectPtr object, const std::string& link,
                               std::vector<std::string> touch_links);
  /// Detaches `name` and puts it back into the scene at `world_pose` (the caller computes it).
  static SceneChange Detach(const std::string& name, const Eigen::Isometry3d& world_pose);
  /// Inserts a point cloud (world frame) into the octree object `name`, creating it with
  /// `resolution` when it does not exist.
  static SceneChange InsertPointCloud(const std::string& name, std::vector<Eigen::Vector3d> points,
                                      const Eigen::Vector3d& sensor_origin, double resolution = 0.02);
  static SceneChange SetFrame(const std::string& name, const Eigen::Isometry3d& world_pose);
};

class Scene;
using ScenePtr = std::shared_ptr<const Scene>;

class Scene {
 public:
  /// An empty scene (no frames besides `world`, no objects), version 1.
  static ScenePtr Empty(const std::string& name = "empty");
  /// Reads a scene file (JSON, docs/scenes.md). Mesh and octree files are resolved relative to the
  /// scene file's folder.
  /// @throws InvalidArgument naming the file, the object and the field for anything malformed.
  static ScenePtr Load(const std::string& path);
  /// As Load, from the file's text; `source` names it in errors, `base_dir` resolves files.
  static ScenePtr FromString(const std::string& json_text, const std::string& source,
                             const std::string& base_dir);

  const std::string& name() const { return name_; }
  /// 1 for a loaded scene; each Apply() adds one.
  std::uint64_t version() const { return version_; }

  const std::vector<Frame>& frames() const { return frames_; }
  const std::vector<ObjectPtr>& objects() const { return objects_; }
  const std::vector<AttachedObjectPtr>& attached() const { return attached_; }

  /// @throws NotFound naming the frame. `world` is always present (identity).
  Eigen::Isometry3d FramePose(const std::string& name) const;
  /// nullptr when absent.
  ObjectPtr FindObject(const std::string& name) const;
  AttachedObjectPtr FindAttached(const std::string& name) const;

  /// Returns the scene after `changes` (applied in order), version + 1. Objects not named by a
  /// change are shared with this scene.
  /// @throws InvalidArgument for a malformed change (non-finite pose, duplicate name),
  ///         NotFound for an unknown object.
  ScenePtr Apply(const std::vector<SceneChange>& changes) const;

 private:
  Scene() = default;
  friend class SceneBuilder;

  std::string name_;
  std::uint64_t version_ = 1;
  std::vector<Frame> frames_;
  std::vector<ObjectPtr> objects_;
  std::vector<AttachedObjectPtr> attached_;
};

/// Normalises a (w, x, y, z) quaternion and builds a pose.
/// @throws InvalidArgument naming `field` for non-finite values or a zero quaternion.
Eigen::Isometry3d MakePose(const Eigen::Vector3d& position, const Eigen::Vector4d& wxyz,
                           const std::string& field);

/// @throws InvalidArgument naming `field` if the pose has a non-finite entry.
void RequireFinitePose(const Eigen::Isometry3d& pose, const std::string& field);

/// Checks a geometry's sizes (finite, positive) and its mesh/octree presence.
/// @throws InvalidArgument naming `field`.
void ValidateGeometry(const Geometry& geometry, const std::string& field);

}  // namespace synergos::scene
