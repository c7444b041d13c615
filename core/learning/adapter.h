#pragma once
// The adapter from the canonical demonstration (core/demo/recording.h) to the input of the mapping
// (core/mapping/human_frame.h). core/mapping does not depend on core/demo; this is the one place
// that knows both. Masks are carried frame by frame: an arm is valid in a frame only when its
// shoulder, elbow and wrist are all valid there; a wrist orientation is passed only where the
// recording measures it (present) and it is valid, so an arm of the assembly recordings (no
// orientation) is mapped position-only (rho = 1, docs/mapping.md).

#include <string>
#include <vector>

#include "core/demo/recording.h"
#include "core/mapping/human_frame.h"

namespace synergos::learning {

struct AdapterOptions {
  /// Keep every stride-th frame (1 = all), >= 1. The mapping warm-starts from the previous mapped
  /// frame, so a stride lowers the cost of long recordings without breaking continuity.
  int stride = 1;
  /// false: drop the wrist orientations even where they are measured (position-only mapping).
  bool use_orientation = true;
  /// false: drop the hand joint angles.
  bool use_hands = true;
};

/// What the adapter found, per arm (index mapping::Side).
struct AdapterSummary {
  int frames = 0;                 ///< frames produced (after the stride)
  int arm_valid[2] = {0, 0};      ///< frames in which the arm is tracked
  int orientation[2] = {0, 0};    ///< frames with a wrist orientation
  int hand[2] = {0, 0};           ///< frames with hand angles
  bool orientation_present[2] = {false, false};  ///< the recording measures the wrist orientation
  bool hand_present[2] = {false, false};
};

/// One mapping frame per kept recording frame; `source_frame[i]` (when non-null) receives the
/// recording frame index of output frame i.
/// Hand angles are reordered by name into mapping::HumanHandJointNames() order; a hand track
/// lacking one of those names is an error.
/// @throws InvalidArgument naming "recording.<field>" when the recording fails Validate(), a hand
/// joint is missing, or "options.stride" < 1.
std::vector<mapping::HumanFrame> ToHumanFrames(const demo::Recording& recording,
                                               const AdapterOptions& options = {},
                                               std::vector<int>* source_frame = nullptr,
                                               AdapterSummary* summary = nullptr);

}  // namespace synergos::learning
