#pragma once
// The simple CSV format for users' own recordings (docs/recordings.md, "Synergos recording CSV"):
// `# key: value` metadata lines, one header row of named columns, one row per frame; canonical
// frame, SI units; an empty cell is a missing value.

#include <ostream>
#include <string>
#include <string_view>

#include "core/demo/recording.h"

namespace synergos::demo {

/// Parses a recording CSV. `source` names the file in issues and errors.
/// @throws InvalidArgument naming file:line:column for a missing header or `t` column, an unknown
///         or duplicated column, an incomplete column group (x without z), a row with the wrong
///         number of fields, an unparsable number, or non-increasing time stamps.
Recording ParseRecordingCsv(std::string_view text, const std::string& source);

/// Reads `data_root/relative_path` (data_root may be empty) and records its SHA-256.
Recording ReadRecordingCsv(const std::string& data_root, const std::string& relative_path);

/// Writes every present track; invalid entries become empty cells. Reading the output back gives
/// the same recording (values are written with 17 significant digits).
/// @throws InvalidArgument if `recording.Validate()` fails.
void WriteRecordingCsv(const Recording& recording, std::ostream& out);

/// Writes to `path` through a temporary file renamed into place.
/// @throws InvalidArgument if the file cannot be written.
void WriteRecordingCsvFile(const Recording& recording, const std::string& path);

}  // namespace synergos::demo
