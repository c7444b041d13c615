#pragma once
// Synergy model files (DESIGN.md "Models are data"; byte layout in docs/model-format.md):
// "SYNM", format version (uint32 LE), payload length (uint64 LE), payload (synergos.v1.SynergyModel,
// deterministic protobuf serialisation), SHA-256 of everything before it. Written atomically
// (temp file in the same folder, write, fsync, rename, fsync of the folder). A file is verified
// completely before anything is returned: a corrupt, truncated or mismatched file is refused and
// never half-loaded. The protobuf types stay inside storage.cc (target synergos::synergy_storage).

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/synergy/model.h"

namespace synergos::synergy {

/// What the caller expects of a model; unset members are not checked.
struct ModelExpectations {
  /// SHA-256 (64 lower-case hex digits) of the robot description in use.
  std::optional<std::string> robot_description_sha256;
  /// The planning group's coordinates, in order.
  std::optional<std::vector<std::string>> joint_names;
};

struct ModelWriteOptions {
  /// Test seam for crash safety: called with the temp file's path after it has been written and
  /// fsynced, before the rename. If it throws, the temp file is removed, the exception propagates
  /// and the previous file at the destination is untouched. Default: none.
  std::function<void(const std::string& temp_path)> before_rename;
};

/// The complete file bytes of `model`: header, payload, checksum. Deterministic: the same model
/// gives the same bytes. Eigenvector columns are written with the basis.h sign rule applied.
/// @throws InvalidArgument (ValidateModel) on an inconsistent model.
std::string SerializeModel(const SynergyModel& model);

/// Parses file bytes. `origin` names the source in error messages (a path, "upload").
/// @throws InvalidArgument (field `origin`) on a bad magic, an unsupported version, a length that
/// disagrees with the size (truncated or trailing bytes), a checksum mismatch, a payload that does
/// not parse or is inconsistent, or joint names other than expected; FailedPrecondition when the
/// model was learned on another robot description than expected.
SynergyModel ParseModel(std::string_view bytes, const std::string& origin,
                        const ModelExpectations& expected = {});

/// Writes `model` to `path` atomically (the previous file, if any, stays intact until the rename).
/// @throws InvalidArgument as SerializeModel; std::system_error (naming the file) on I/O failure.
void SaveModel(const SynergyModel& model, const std::string& path, const ModelWriteOptions& options = {});

/// Reads and verifies the model at `path`.
/// @throws NotFound if the file cannot be opened; otherwise as ParseModel with origin = path.
SynergyModel LoadModel(const std::string& path, const ModelExpectations& expected = {});

}  // namespace synergos::synergy
