#include "server/scene_registry.h"

#include <string>

#include "core/common/error.h"

namespace synergos::server {

collision::CollisionWorldPtr SceneVersion::World() const {
  std::lock_guard<std::mutex> lock(world_mutex_);
  if (!world_) world_ = collision::CollisionWorld::Build(robot_, scene_, padding_);
  return world_;
}

collision::CollisionWorldPtr SceneVersion::WorldWithPadding(const collision::CollisionParams& padding) const {
  auto same = [](const collision::CollisionParams& a, const collision::CollisionParams& b) {
    return a.planning_margin == b.planning_margin && a.validation_margin == b.validation_margin;
  };
  if (same(padding, padding_)) return World();
  std::lock_guard<std::mutex> lock(world_mutex_);
  for (auto it = padded_.begin(); it != padded_.end(); ++it) {
    if (same((*it)->params(), padding)) {
      collision::CollisionWorldPtr world = *it;
      padded_.erase(it);
      padded_.push_back(world);
      return world;
    }
  }
  padded_.push_back(collision::CollisionWorld::Build(robot_, scene_, padding));
  if (padded_.size() > kPaddedWorlds) padded_.pop_front();
  return padded_.back();
}

collision::CollisionWorldPtr SceneVersion::DerivedWorld(
    const std::string& key, const collision::CollisionParams& padding,
    const std::function<scene::ScenePtr(const scene::Scene&)>& derive) const {
  std::lock_guard<std::mutex> lock(world_mutex_);
  for (auto it = derived_.begin(); it != derived_.end(); ++it) {
    // A world has one padding: it is part of the key.
    if (it->key == key && it->padding.planning_margin == padding.planning_margin &&
        it->padding.validation_margin == padding.validation_margin) {
      Derived hit = *it;
      derived_.erase(it);
      derived_.push_back(hit);
      return hit.world;
    }
  }
  derived_.push_back({key, padding, collision::CollisionWorld::Build(robot_, derive(*scene_), padding)});
  if (derived_.size() > kDerivedWorlds) derived_.pop_front();
  return derived_.back().world;
}

SceneRegistry::SceneRegistry(robot::RobotModelPtr robot, scene::ScenePtr initial,
                             collision::CollisionParams padding, std::size_t history)
    : robot_(std::move(robot)), history_(history < 1 ? 1 : history) {
  versions_.push_back(std::make_shared<SceneVersion>(robot_, std::move(initial), padding));
}

SceneVersionPtr SceneRegistry::Current() const {
  std::lock_guard<std::mutex> lock(state_mutex_);
  return versions_.back();
}

SceneVersionPtr SceneRegistry::Get(std::uint64_t version) const {
  std::lock_guard<std::mutex> lock(state_mutex_);
  for (const SceneVersionPtr& v : versions_) {
    if (v->version() == version) return v;
  }
  throw NotFound("scene_version: version " + std::to_string(version) + " is not held (held: " +
                 std::to_string(versions_.front()->version()) + " to " +
                 std::to_string(versions_.back()->version()) + ")");
}

std::vector<std::uint64_t> SceneRegistry::HeldVersions() const {
  std::lock_guard<std::mutex> lock(state_mutex_);
  std::vector<std::uint64_t> out;
  for (const SceneVersionPtr& v : versions_) out.push_back(v->version());
  return out;
}

SceneVersionPtr SceneRegistry::Update(std::uint64_t expected_version,
                                      const std::function<Next(const SceneVersion&)>& update) {
  std::lock_guard<std::mutex> writer(writer_mutex_);
  const SceneVersionPtr current = Current();
  if (expected_version != 0 && expected_version != current->version()) {
    throw FailedPrecondition("expected_version: expected the current scene version to be " +
                             std::to_string(expected_version) + ", it is " +
                             std::to_string(current->version()));
  }
  Next next = update(*current);
  auto published = std::make_shared<SceneVersion>(robot_, std::move(next.scene), next.padding);
  std::lock_guard<std::mutex> lock(state_mutex_);
  versions_.push_back(published);
  while (versions_.size() > history_) versions_.pop_front();
  return published;
}

}  // namespace synergos::server
