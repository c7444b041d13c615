#pragma once
// Shared by the readers: marks faulty frames of a group of tracks invalid, bridges short gaps by
// interpolation (linear for points, slerp for quaternions) and reports every fault as an Issue.
// The rules are documented in docs/recordings.md ("Repair and drop rules").

#include <limits>
#include <string>
#include <vector>

#include "core/demo/recording.h"

namespace synergos::demo {

/// Why one frame of a group is unusable. An empty `kind` means the frame is fine.
struct FrameFault {
  std::string kind;    ///< groups consecutive frames into one Issue ("not finite", "jump")
  std::string detail;  ///< the first frame's detail goes into the Issue text
  bool report = true;  ///< false: a documented missing value (invalid, but no Issue)
};

struct GapRepairParams {
  /// Runs of at most this many faulty frames with valid frames on both sides are interpolated;
  /// longer runs, and runs at either end of the recording, are dropped. 0 disables repair.
  int max_gap_frames = 0;
  /// A run is bridged only if the valid frames on its two sides are within
  /// `max_bridge_m + bridge_slack_m_per_frame * run_length` of each other (every point of the
  /// group); otherwise the two sides disagree (a step, not a spike) and the run is dropped.
  double max_bridge_m = std::numeric_limits<double>::infinity();
  double bridge_slack_m_per_frame = 0.0;
};

/// Tracks that share one fault mask, such as the shoulder, elbow and wrist of one arm.
struct TrackGroup {
  std::string label;  ///< "right arm", "left wrist (LAR cluster)"
  std::vector<PointTrack*> points;
  std::vector<OrientationTrack*> orientations;
  std::vector<JointTrack*> joints;
  std::vector<PoseTrack*> poses;
};

/// @pre every track of `group` is present with `faults.size()` frames and finite values at the
///      frames without a fault; `source_line.size() == faults.size()`.
/// Sets the masks (NaN at invalid frames), interpolates bridgeable runs and appends one Issue per
/// maximal run of frames with the same fault kind (except faults with `report == false`).
void RepairGroup(const TrackGroup& group, const std::vector<FrameFault>& faults,
                 const std::vector<int>& source_line, const std::string& file, const GapRepairParams& params,
                 std::vector<Issue>* issues);

}  // namespace synergos::demo
