#pragma once
// The immutable collision world of one robot in one scene version (docs/collision.md): every
// collision body (robot link, scene object, attached object), its shapes in FCL form for each
// margin, and the precomputed pair lists of every planning group. Built once per (robot, scene
// version), shared by any number of CollisionChecker objects (one per thread). FCL stays behind the
// pimpl: including this header costs Eigen and the robot/scene headers only.

#include <memory>
#include <string>
#include <vector>

#include "core/robot/robot_model.h"
#include "core/scene/scene.h"

namespace synergos::collision {

/// Padding. A pair of bodies "collides" under a margin m when their distance is below m.
struct CollisionParams {
  /// Margin used while planning, metres, >= 0. Default 0.01.
  double planning_margin = 0.01;
  /// Margin used when a finished path is validated, metres, 0 <= validation <= planning.
  /// Default 0.002.
  double validation_margin = 0.002;
};

/// Which margin a query uses: the planning margin, the validation margin, or none (touching).
enum class Margin { kPlanning = 0, kValidation = 1, kNone = 2 };

enum class BodyKind { kLink, kObject, kAttached };

/// One collision body: a robot link with at least one collision shape, a scene object or an
/// attached object.
struct BodyInfo {
  std::string name;  ///< the link's or the object's name
  BodyKind kind = BodyKind::kLink;
  int link = -1;  ///< the link (kLink) or carrying link (kAttached); -1 for scene objects
};

/// A precomputed list of body pairs to check. Opaque; obtained from CollisionWorld.
class PairSet;
using PairSetPtr = std::shared_ptr<const PairSet>;

class CollisionWorld {
 public:
  /// Builds the world: FCL geometry of every link shape (robot_model.h Shape: sphere, box, cylinder,
  /// capsule, mesh) and of every scene/attached object, inflated copies for both margins, and the
  /// pair list of every group of the robot.
  /// @throws InvalidArgument for bad margins, an attached object on an unknown link or an unknown
  ///         touch link (naming it), a mesh that cannot be read.
  static std::shared_ptr<const CollisionWorld> Build(robot::RobotModelPtr robot, scene::ScenePtr scene,
                                                     const CollisionParams& params = {});
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  const robot::RobotModel& robot() const { return *robot_; }
  const robot::RobotModelPtr& robot_ptr() const { return robot_; }
  const scene::ScenePtr& scene() const { return scene_; }
  const CollisionParams& params() const { return params_; }
  /// The margin in metres of `margin`.
  double MarginValue(Margin margin) const;

  int num_bodies() const;
  const BodyInfo& body(int index) const;
  /// @throws NotFound naming the body.
  int FindBody(const std::string& name) const;
  /// Body of a link, -1 when the link has no collision shape.
  int LinkBody(int link) const;

  /// Bodies (links with shapes, attached objects) whose pose changes with any variable of `group`.
  /// @throws NotFound for an unknown group.
  std::vector<int> BodiesMovedBy(const std::string& group) const;
  /// The bodies of the named links and objects (links without shapes are skipped).
  /// @throws NotFound for an unknown name.
  std::vector<int> BodiesNamed(const std::vector<std::string>& names) const;
  /// Every scene object (not attached ones).
  std::vector<int> SceneObjectBodies() const;

  /// Every enabled pair: robot self-collision (honouring RobotModel::IsPairDisabled), robot and
  /// attached objects against the scene and each other. Scene objects are never paired with each
  /// other.
  const PairSetPtr& AllPairs() const;
  /// The pairs whose relative pose depends on at least one variable of `group`: the pairs that a
  /// motion of the group alone can change. For the 12-DOF `arms` this skips torso-scene,
  /// palm-finger (hands fixed) and every other pair that the arms cannot move apart or together.
  /// @pre the state's other pairs were checked (e.g. the start state passed an AllPairs check).
  /// @throws NotFound for an unknown group.
  const PairSetPtr& GroupPairs(const std::string& group) const;
  /// The pairs with at least one body on one of `active_links` (link indices), the "active links"
  /// form of GroupPairs.
  /// @throws InvalidArgument for a link index out of range.
  PairSetPtr PairsForActiveLinks(const std::vector<int>& active_links) const;
  /// The pairs of `pairs` in which neither body is one of `bodies` (body indices): e.g. the pairs of
  /// the `arms` group without the bodies the right arm moves, which the left arm's joints alone
  /// decide.
  /// @throws InvalidArgument for a body index out of range.
  PairSetPtr PairsWithout(const PairSet& pairs, const std::vector<int>& bodies) const;
  /// The pairs of `pairs` with one body in `bodies_a` and the other in `bodies_b` (body indices):
  /// e.g. the pairs of the `arms` group between the bodies of the left and of the right arm.
  /// @throws InvalidArgument for a body index out of range.
  PairSetPtr PairsBetween(const PairSet& pairs, const std::vector<int>& bodies_a,
                          const std::vector<int>& bodies_b) const;
  /// Every robot link pair, disabled ones included, no scene: what synergos-collision-pairs samples.
  PairSetPtr AllRobotLinkPairs() const;

  /// Number of body pairs in a pair set.
  static std::size_t NumPairs(const PairSet& pairs);

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  CollisionWorld() = default;

  robot::RobotModelPtr robot_;
  scene::ScenePtr scene_;
  CollisionParams params_;
  std::unique_ptr<Impl> impl_;
};

using CollisionWorldPtr = std::shared_ptr<const CollisionWorld>;

}  // namespace synergos::collision
