#include "server/model_registry.h"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <system_error>

#include "core/common/error.h"
#include "core/common/hash.h"
#include "core/common/log.h"
#include "core/synergy/storage.h"

namespace synergos::server {
namespace fs = std::filesystem;

ModelRegistry::ModelRegistry(robot::RobotModelPtr robot, std::string defaults_dir, std::string models_dir)
    : robot_(std::move(robot)), defaults_dir_(std::move(defaults_dir)), models_dir_(std::move(models_dir)) {}

void ModelRegistry::CheckName(const std::string& name, const std::string& field) {
  if (name.empty() || name.size() > 128) {
    throw InvalidArgument(field, "expected a model name of 1 to 128 characters, got " +
                                     std::to_string(name.size()));
  }
  if (name[0] == '.') throw InvalidArgument(field, "expected a name not starting with '.', got '" + name + "'");
  for (const char ch : name) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
                    ch == '.' || ch == '_' || ch == '-';
    if (!ok) throw InvalidArgument(field, "expected characters [A-Za-z0-9._-], got '" + name + "'");
  }
}

ModelEntryPtr ModelRegistry::Parse(const std::string& name, const std::string& bytes,
                                   const std::string& origin) const {
  synergy::ModelExpectations expect;
  auto entry = std::make_shared<ModelEntry>();
  entry->name = name;
  entry->model = synergy::ParseModel(bytes, origin, expect);
  const synergy::ModelProvenance& p = entry->model.provenance;
  // A model without a recorded description hash is accepted on its joint names alone.
  if (!p.robot_description_sha256.empty() && p.robot_description_sha256 != robot_->description_hash()) {
    throw FailedPrecondition(origin + ": model learned on robot description " + p.robot_description_sha256 +
                             ", the server's '" + robot_->name() + "' is " + robot_->description_hash());
  }
  const robot::Group* group = nullptr;
  for (const robot::Group& g : robot_->groups()) {
    if (g.name == p.group_name) group = &g;
  }
  if (group == nullptr) {
    throw FailedPrecondition(origin + ": model of group '" + p.group_name + "', which robot '" +
                             robot_->name() + "' does not define");
  }
  std::vector<std::string> names;
  for (int v : group->variables) names.push_back(robot_->variables()[static_cast<std::size_t>(v)].name);
  if (names != p.joint_names) {
    throw FailedPrecondition(origin + ": the model's joint names are not those of group '" +
                             p.group_name + "' of robot '" + robot_->name() + "'");
  }
  if (entry->model.zero_order) entry->box.emplace(entry->model.zero_order->Box());
  if (entry->model.synergy_tree) {
    entry->tree = std::make_shared<const synergy::SynergyTree>(*entry->model.synergy_tree);
  }
  entry->sha256 = Sha256Hex(bytes);
  entry->bytes = bytes;
  return entry;
}

ModelEntryPtr ModelRegistry::Find(const std::string& name, const std::string& field) const {
  RefreshIfChanged();
  return FindNoRefresh(name, field);
}

ModelEntryPtr ModelRegistry::FindNoRefresh(const std::string& name, const std::string& field) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = models_.find(name);
  if (it == models_.end()) throw NotFound(field + ": no model '" + name + "'");
  return it->second;
}

std::vector<ModelEntryPtr> ModelRegistry::List() const {
  RefreshIfChanged();
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<ModelEntryPtr> out;
  for (const auto& kv : models_) out.push_back(kv.second);
  return out;
}

std::size_t ModelRegistry::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return models_.size();
}

std::vector<std::int64_t> ModelRegistry::FolderStamps() const {
  std::vector<std::int64_t> out;
  for (const std::string* dir : {&defaults_dir_, &models_dir_}) {
    struct stat st {};
    if (dir->empty() || ::stat(dir->c_str(), &st) != 0) {
      out.push_back(-1);
    } else {
      out.push_back(static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec);
    }
  }
  return out;
}

void ModelRegistry::RefreshIfChanged() const {
  const std::vector<std::int64_t> now_stamps = FolderStamps();
  {
    std::lock_guard<std::mutex> lock(stamps_mutex_);
    if (!stamps_.empty() && stamps_ == now_stamps) return;
  }
  // Reload changes the registry's contents, not what it promises: Find and List stay logically const.
  auto* self = const_cast<ModelRegistry*>(this);
  std::lock_guard<std::mutex> writer(write_mutex_);
  {
    // Another caller may have re-read the folders while this one waited for the lock.
    std::lock_guard<std::mutex> lock(stamps_mutex_);
    if (!stamps_.empty() && stamps_ == FolderStamps()) return;
  }
  const LoadReport report = self->ReloadLocked(/*only_changed_files=*/true);
  for (const std::string& n : report.added) log::Info("model store: added '" + n + "'");
  for (const std::string& n : report.replaced) log::Info("model store: replaced '" + n + "'");
  for (const std::string& n : report.removed) log::Info("model store: removed '" + n + "'");
  for (const std::string& r : report.refused) log::Warn("model store: refused " + r);
}

ModelRegistry::LoadReport ModelRegistry::Reload() {
  std::lock_guard<std::mutex> writer(write_mutex_);
  return ReloadLocked(/*only_changed_files=*/false);
}

ModelRegistry::LoadReport ModelRegistry::ReloadLocked(bool only_changed_files) {
  // The stamps are taken before reading: a change during the read makes the next call read again.
  // A folder changed within the last second may change again within the file system's timestamp
  // granularity without a visible difference, so such a stamp is not trusted (the next call reads
  // again until it is older).
  std::vector<std::int64_t> stamps = FolderStamps();
  const std::int64_t now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                  std::chrono::system_clock::now().time_since_epoch())
                                  .count();
  for (const std::int64_t t : stamps) {
    if (t >= 0 && now_ns - t < 1000000000) stamps.clear();
    if (stamps.empty()) break;
  }
  {
    std::lock_guard<std::mutex> lock(stamps_mutex_);
    stamps_ = stamps;
  }
  LoadReport report;
  // name -> (path, source); the models directory overrides the shipped defaults.
  std::map<std::string, std::pair<std::string, std::string>> files;
  auto scan = [&](const std::string& dir, const char* source) {
    std::error_code ec;
    if (dir.empty() || !fs::is_directory(dir, ec)) return;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      if (!e.is_regular_file() || e.path().extension() != ".synm") continue;
      const std::string name = e.path().stem().string();
      try {
        CheckName(name, "file");
      } catch (const std::exception& ex) {
        report.refused.push_back(e.path().filename().string() + ": " + ex.what());
        continue;
      }
      files[name] = {e.path().string(), source};
    }
  };
  std::error_code ec;
  const bool same = !defaults_dir_.empty() && !models_dir_.empty() &&
                    fs::equivalent(defaults_dir_, models_dir_, ec);
  if (!same) scan(defaults_dir_, "defaults");
  scan(models_dir_, "models_dir");

  std::map<std::string, FileStamp> files_seen;
  std::map<std::string, ModelEntryPtr> next;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    next = models_;
  }
  for (const auto& [name, where] : files) {
    const auto& [path, source] = where;
    try {
      struct stat st {};
      FileStamp stamp;
      if (::stat(path.c_str(), &st) == 0) {
        stamp = {static_cast<std::uint64_t>(st.st_ino), static_cast<std::int64_t>(st.st_size),
                 static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec, ""};
      }
      const auto old = next.find(name);
      const auto seen = files_seen_.find(name);
      // A refresh skips a file whose inode, size and time are those of the last read (an atomic
      // replace is a new inode).
      if (only_changed_files && old != next.end() && seen != files_seen_.end() &&
          !seen->second.sha256.empty() && seen->second.inode == stamp.inode &&
          seen->second.size == stamp.size && seen->second.mtime_ns == stamp.mtime_ns) {
        files_seen[name] = seen->second;
        continue;
      }
      const std::string bytes = ReadFile(path);
      const std::string sha = Sha256Hex(bytes);
      const bool file_changed = seen == files_seen_.end() || seen->second.sha256 != sha;
      stamp.sha256 = sha;
      files_seen[name] = stamp;
      if (old != next.end() && old->second->sha256 == sha) continue;
      // A refresh replaces a model only for a file that changed since the last read, so an upload kept
      // in memory (persist = false) under the name of an unchanged file stays.
      if (only_changed_files && old != next.end() && !file_changed) continue;
      ModelEntryPtr parsed = Parse(name, bytes, path);
      auto entry = std::const_pointer_cast<ModelEntry>(parsed);
      entry->source = source;
      entry->path = path;
      if (old != next.end()) {
        entry->revision = old->second->revision + 1;
        report.replaced.push_back(name);
      } else {
        report.added.push_back(name);
      }
      next[name] = entry;
    } catch (const std::exception& e) {
      report.refused.push_back(fs::path(path).filename().string() + ": " + e.what());
    }
  }
  for (auto it = next.begin(); it != next.end();) {
    if (it->second->source != "upload" && files.find(it->first) == files.end()) {
      report.removed.push_back(it->first);
      it = next.erase(it);
    } else {
      ++it;
    }
  }
  files_seen_ = std::move(files_seen);
  std::lock_guard<std::mutex> lock(mutex_);
  models_ = std::move(next);
  return report;
}

std::pair<ModelEntryPtr, bool> ModelRegistry::Put(const std::string& name, const std::string& bytes,
                                                  bool replace, bool persist) {
  CheckName(name, "name");
  RefreshIfChanged();
  std::lock_guard<std::mutex> writer(write_mutex_);
  ModelEntryPtr old;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = models_.find(name);
    if (it != models_.end()) old = it->second;
  }
  if (old && !replace) {
    throw FailedPrecondition("name: a model '" + name + "' exists (revision " +
                             std::to_string(old->revision) + "); set replace to replace it");
  }
  auto entry = std::const_pointer_cast<ModelEntry>(Parse(name, bytes, "file"));
  entry->revision = old ? old->revision + 1 : 1;
  entry->source = "upload";
  if (persist) {
    if (models_dir_.empty()) {
      throw FailedPrecondition("persist: the server has no models directory; set persist = false");
    }
    std::error_code ec;
    fs::create_directories(models_dir_, ec);
    const std::string path = (fs::path(models_dir_) / (name + ".synm")).string();
    // storage.h writes atomically: the previous file stays intact until the rename.
    synergy::SaveModel(entry->model, path);
    entry->path = path;
    entry->source = "models_dir";
    // SaveModel serialises the parsed model; the stored bytes are those of the file written.
    entry->bytes = ReadFile(path);
    entry->sha256 = Sha256Hex(entry->bytes);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  models_[name] = entry;
  return {entry, old != nullptr};
}

bool ModelRegistry::Delete(const std::string& name, bool delete_file) {
  RefreshIfChanged();
  std::lock_guard<std::mutex> writer(write_mutex_);
  ModelEntryPtr old = FindNoRefresh(name, "name");
  bool deleted = false;
  if (delete_file && old->source == "models_dir" && !old->path.empty()) {
    std::error_code ec;
    deleted = fs::remove(old->path, ec);
    if (ec) throw std::system_error(ec, "removing " + fs::path(old->path).filename().string());
  }
  std::lock_guard<std::mutex> lock(mutex_);
  models_.erase(name);
  return deleted;
}

}  // namespace synergos::server
