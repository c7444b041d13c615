#pragma once
// Resampling of a recording onto a uniform time grid.

#include "core/demo/recording.h"

namespace synergos::demo {

/// Samples every present track at t = k / rate_hz, k = 0 .. floor(t_end * rate_hz): positions,
/// joint angles and pelvis positions linearly, quaternions by slerp (shorter arc), each between
/// the two source frames around t. A sample is valid only if both of those frames are valid (or t
/// falls on a valid frame within 1e-9 s). Issues are kept (they cite source lines); a note records
/// the resampling; `source_line` becomes 0.
/// @throws InvalidArgument if rate_hz is not finite and > 0 or the recording has no frames.
Recording Resample(const Recording& recording, double rate_hz);

}  // namespace synergos::demo
