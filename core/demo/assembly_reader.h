#pragma once
// Reader for the bimanual LEGO-assembly recordings (shared data `human_assembly/`): 18 floats per
// line (left/right wrist, left/right elbow, left/right shoulder, X Y Z each, metres) in the camera's
// optical frame, no stated frame rate. See docs/recordings.md ("human_assembly").

#include <string>
#include <string_view>

#include "core/demo/recording.h"

namespace synergos::demo {

struct AssemblyParams {
  /// Assumed frame rate [Hz], (0, inf). Not stated by the source; 30 Hz is the D415/OpenPose rate.
  double assumed_rate_hz = 30.0;
  /// A frame whose shoulder, elbow or wrist is farther than this from the arm's last accepted
  /// frame is a jump [m], > 0. 0.15 m per frame at 30 Hz is 4.5 m/s.
  double jump_threshold_m = 0.15;
  /// Allowance added per extra frame between the frame and the last accepted one [m/frame], >= 0.
  double jump_slack_m_per_frame = 0.05;
  /// Longest run of faulty frames bridged by linear interpolation [frames], >= 0 (3 = 0.1 s).
  int max_gap_frames = 3;
  /// Half of the shoulder width used to place the origin when only one shoulder is valid [m].
  double half_shoulder_width_m = 0.16;
};

/// Parses the text of one trial. `source` is the file path relative to the data root; its last
/// three components give task, subject and trial ("Task3/Human2/trial2.txt").
/// @throws InvalidArgument naming file:line (or file:line:column) for an empty file, an
///         unparsable number, or a file in which no more than half the lines hold 18 values.
Recording ParseAssembly(std::string_view text, const std::string& source, const AssemblyParams& params = {});

/// Reads `data_root/relative_path` (data_root may be empty) and records its SHA-256.
/// @throws NotFound if the file cannot be opened; InvalidArgument as ParseAssembly.
Recording ReadAssembly(const std::string& data_root, const std::string& relative_path,
                       const AssemblyParams& params = {});

}  // namespace synergos::demo
