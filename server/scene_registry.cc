#include "server/scene_registry.h"

#include <string>

#include "core/common/error.h"

namespace synergos::server {

collision::CollisionWorldPtr SceneVersion::World() const {
  std::lock_guard<std::mutex> lock(world_mutex_);
  if (!world_) world_ = collision::CollisionWorld::Build(robot_, scene_, padding_);
  return world_;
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
