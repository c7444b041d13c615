#pragma once
// Recordings for Mapping and Synergies.Learn (docs/server.md, "Mapping"): files of the server's
// data directory (paths that escape it are refused), their format (given, or from the extension
// and the first line), client-streamed frames, the mapping options, and the mapping itself
// (core/learning's adapter, core/mapping's Mapper) with per-frame results.

#include <string>

#include "core/collision/collision_world.h"
#include "core/demo/recording.h"
// NOTE: mapping_params.h uses mapping::Side without including human_frame.h, which declares it.
#include "core/mapping/human_frame.h"
#include "core/mapping/mapping_params.h"
#include "server/call.h"
#include "synergos/v1/mapping.pb.h"

namespace synergos::server {

/// `file` relative to `data_dir`, normalised. @throws FailedPrecondition when the server has no
/// data directory; InvalidArgument naming `field` for an empty or absolute path, "..", or a path
/// that leaves the data directory (symbolic links included); NotFound naming `field` when absent.
std::string ResolveDataFile(const std::string& data_dir, const std::string& file, const std::string& field);

/// Reads a recording of the data directory (`relative` as ResolveDataFile returns it). Format:
/// `format`, or from the extension and content (docs/api.md, "Recording formats"). Vicon trials
/// are calibrated with `static_trial` (relative; empty: `<folder>/<folder name>_static.csv`).
/// @throws InvalidArgument naming `field` ("format", the reader's "file:line" messages), NotFound.
demo::Recording ReadDataRecording(const std::string& data_dir, const std::string& relative, v1::RecordingFormat format,
                                  const std::string& static_trial, const std::string& field);

/// What MappingOptions ask for.
struct MappingSetup {
  mapping::MappingParams params;
  bool left = true, right = true;  ///< arms mapped
  bool hands = false;
  double resample_hz = 0.0;        ///< 0: the recording's rate
};
/// @throws InvalidArgument naming `field`.<option>.
MappingSetup MappingFromProto(const v1::MappingOptions& options, const std::string& field);

/// The recording with the arms not mapped removed and resampled when asked.
demo::Recording PrepareRecording(demo::Recording recording, const MappingSetup& setup);

/// Maps `recording` in `world` and fills frames, errors, issues and notes of `out` (status,
/// recording name and SHA-256 included). Checks `call` for a stop between frames.
void MapRecordingToResponse(const collision::CollisionWorldPtr& world, const demo::Recording& recording,
                            const MappingSetup& setup, const Call& call, v1::MapResponse* out);

}  // namespace synergos::server
