#pragma once
// The synergy models the server holds (docs/server.md, "Models"): an in-memory map name -> model,
// loaded at start from the shipped defaults and the models directory, changed at run time by
// PutModel, DeleteModel and ReloadModels. Files are <name>.synm, written atomically by
// core/synergy/storage.h. Entries are immutable: a replace publishes a new entry, and calls that
// hold the old one keep using it.
//
// Shared model store: several servers may use one models directory (replicas behind a proxy). Every
// Find and List first looks at the folders' modification times (one stat each) and re-reads them when
// a file was added, replaced (atomically, by rename) or removed since the last read, so a model that
// one replica writes is used by the others on their next call (docs/deploy.md, "Shared model store").

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/robot/robot_model.h"
#include "core/synergy/box.h"
#include "core/synergy/model.h"

namespace synergos::server {

struct ModelEntry {
  std::string name;
  synergy::SynergyModel model;
  std::optional<synergy::SynergyBox> box;  ///< B_k when the model has zero-order synergies
  /// The synergy tree (Section 4.4.1) when the model has one: what the first-order planners follow.
  std::shared_ptr<const synergy::SynergyTree> tree;
  std::string sha256;      ///< of the file bytes
  std::uint64_t revision = 1;
  std::string source;      ///< "defaults", "models_dir" or "upload"
  std::string path;        ///< file it was read from or written to; empty for memory only
  std::string bytes;       ///< the file bytes
};

using ModelEntryPtr = std::shared_ptr<const ModelEntry>;

class ModelRegistry {
 public:
  /// `defaults_dir`: shipped models, read only (may be missing or equal to models_dir).
  /// `models_dir`: writable folder (created on the first write when missing).
  ModelRegistry(robot::RobotModelPtr robot, std::string defaults_dir, std::string models_dir);

  struct LoadReport {
    std::vector<std::string> added, replaced, removed, refused;
  };
  /// (Re)reads both folders. New names are added, changed files replace their models, models of
  /// those folders whose files disappeared are removed; uploads kept in memory only stay. A file
  /// that fails to load is reported in `refused` and changes nothing.
  LoadReport Reload();

  /// Reloads when a folder's modification time changed since the last Reload (or is too recent to
  /// tell a later change apart); otherwise does nothing. Find and List call it.
  void RefreshIfChanged() const;

  /// @throws NotFound naming `field` and the model.
  ModelEntryPtr Find(const std::string& name, const std::string& field = "name") const;
  std::vector<ModelEntryPtr> List() const;  ///< sorted by name

  /// Parses and checks `bytes`, then adds or replaces the model (and writes it when `persist`).
  /// @throws InvalidArgument (bad name or file), FailedPrecondition (exists without `replace`,
  ///         another robot description, joint names not the group's).
  std::pair<ModelEntryPtr, bool> Put(const std::string& name, const std::string& bytes, bool replace,
                                     bool persist);
  /// Removes the model; also its file in the models directory when `delete_file`.
  /// @returns whether a file was deleted. @throws NotFound.
  bool Delete(const std::string& name, bool delete_file);

  /// @throws InvalidArgument naming `field` unless 1-128 characters of [A-Za-z0-9._-], no leading '.'.
  static void CheckName(const std::string& name, const std::string& field);

  std::size_t size() const;

 private:
  ModelEntryPtr Parse(const std::string& name, const std::string& bytes, const std::string& origin) const;
  // write_mutex_ held. `only_changed_files`: replace a model only when its file changed since the last
  // read (the refresh); otherwise whenever the file differs from the model held (Reload).
  LoadReport ReloadLocked(bool only_changed_files);
  ModelEntryPtr FindNoRefresh(const std::string& name, const std::string& field) const;
  std::vector<std::int64_t> FolderStamps() const;  // mtimes (ns) of both folders, -1 when missing

  robot::RobotModelPtr robot_;
  std::string defaults_dir_;
  std::string models_dir_;
  mutable std::mutex mutex_;
  std::map<std::string, ModelEntryPtr> models_;
  mutable std::mutex write_mutex_;  // serialises Put/Delete/Reload against each other
  mutable std::mutex stamps_mutex_;
  struct FileStamp {
    std::uint64_t inode = 0;
    std::int64_t size = -1, mtime_ns = -1;
    std::string sha256;
  };
  std::map<std::string, FileStamp> files_seen_;  // name -> its file at the last read
  std::vector<std::int64_t> stamps_;  // FolderStamps() seen by the last Reload; empty: reload next time
};

}  // namespace synergos::server
