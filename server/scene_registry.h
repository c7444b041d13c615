#pragma once
// The scenes of one robot (docs/server.md, "Scenes"): the current immutable scene with its padding,
// plus the most recent versions for GetScene and Evaluation. A SceneVersion's CollisionWorld is
// built the first time a call needs it and then shared by every call on that version.

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/collision/collision_world.h"
#include "core/robot/robot_model.h"
#include "core/scene/scene.h"

namespace synergos::server {

class SceneVersion {
 public:
  SceneVersion(robot::RobotModelPtr robot, scene::ScenePtr scene, collision::CollisionParams padding)
      : robot_(std::move(robot)), scene_(std::move(scene)), padding_(padding) {}

  std::uint64_t version() const { return scene_->version(); }
  const scene::ScenePtr& scene() const { return scene_; }
  const collision::CollisionParams& padding() const { return padding_; }
  /// The collision world of this version, built on first use (thread-safe; a failed build is
  /// retried by the next caller).
  /// @throws as CollisionWorld::Build.
  collision::CollisionWorldPtr World() const;
  /// A collision world of this version's scene under another padding (a Plan request's own
  /// `padding`), built on first use; the last kPaddedWorlds are kept. The version itself (its
  /// padding, World()) is unchanged. `padding` equal to padding() gives World().
  /// @throws as CollisionWorld::Build.
  collision::CollisionWorldPtr WorldWithPadding(const collision::CollisionParams& padding) const;
  static constexpr std::size_t kPaddedWorlds = 4;
  /// A collision world of a scene derived from this version for one call (a task plan's carried
  /// objects, docs/server.md "Task goals"): `derive` makes the scene from this version's (it is never
  /// published: version, objects and padding of this version stay), built under `padding`. `key`
  /// names what `derive` does, so that calls deriving the same share the world; the last
  /// kDerivedWorlds are kept.
  /// @throws whatever `derive` throws; as CollisionWorld::Build.
  collision::CollisionWorldPtr DerivedWorld(
      const std::string& key, const collision::CollisionParams& padding,
      const std::function<scene::ScenePtr(const scene::Scene&)>& derive) const;
  static constexpr std::size_t kDerivedWorlds = 4;

 private:
  robot::RobotModelPtr robot_;
  scene::ScenePtr scene_;
  collision::CollisionParams padding_;
  mutable std::mutex world_mutex_;
  mutable collision::CollisionWorldPtr world_;
  mutable std::deque<collision::CollisionWorldPtr> padded_;  // most recent last; guarded by world_mutex_
  struct Derived {
    std::string key;
    collision::CollisionParams padding;
    collision::CollisionWorldPtr world;
  };
  mutable std::deque<Derived> derived_;  // most recent last; guarded by world_mutex_
};

using SceneVersionPtr = std::shared_ptr<const SceneVersion>;

class SceneRegistry {
 public:
  /// `initial` becomes the current version; `history` (>= 1) versions are held.
  SceneRegistry(robot::RobotModelPtr robot, scene::ScenePtr initial, collision::CollisionParams padding,
                std::size_t history);

  SceneVersionPtr Current() const;
  /// A held version. @throws NotFound naming the version and the held range.
  SceneVersionPtr Get(std::uint64_t version) const;
  std::vector<std::uint64_t> HeldVersions() const;

  /// What an update makes of the current version: the next scene (its version must be current + 1,
  /// as Scene::Apply gives) and its padding.
  struct Next {
    scene::ScenePtr scene;
    collision::CollisionParams padding;
  };
  /// Runs `update` on the current version under the writers' lock and publishes its result.
  /// `expected_version` 0 accepts any current version.
  /// @throws FailedPrecondition (field "expected_version") when the current version differs;
  ///         whatever `update` throws (nothing is published then).
  SceneVersionPtr Update(std::uint64_t expected_version,
                         const std::function<Next(const SceneVersion& current)>& update);

 private:
  robot::RobotModelPtr robot_;
  std::size_t history_;
  std::mutex writer_mutex_;        // serialises updates (held while `update` runs)
  mutable std::mutex state_mutex_; // guards versions_ (held briefly)
  std::deque<SceneVersionPtr> versions_;  // oldest first; back() is current
};

}  // namespace synergos::server
