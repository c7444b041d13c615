#pragma once
// The canonical demonstration: what every reader in core/demo produces and what the mapping
// (thesis Section 3.1.4, Eq 3.9-3.11) consumes — shoulder, elbow and wrist positions of both arms,
// wrist orientations and hand joint angles, all in one documented human frame. See
// docs/recordings.md for the formats, frames and repair rules.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace synergos::demo {

enum class Side { kLeft, kRight };

/// "left" or "right".
const char* SideName(Side side);

/// The canonical human frame (REP 103): x forward (out of the chest), y left, z up, right-handed,
/// metres; origin at the midpoint between the two shoulder points of the recording.
inline constexpr const char* kCanonicalFrameText =
    "canonical human frame: x forward, y left, z up (REP 103), metres, origin at the midpoint "
    "between the two shoulder points";

/// A 3-D point per frame, in the canonical frame (metres).
/// Invariant: `values.size() == valid.size() == frame count` when `present`; `values[k]` is NaN
/// wherever `valid[k]` is false, so a consumer that ignores the mask still cannot use it silently.
struct PointTrack {
  bool present = false;  ///< false: the source does not measure this point at all
  std::vector<Eigen::Vector3d> values;
  std::vector<bool> valid;
};

/// A unit quaternion (w, x, y, z) per frame: the rotation from the canonical frame to the body
/// frame, i.e. R * v maps body-frame vectors into the canonical frame. Same invariants as
/// PointTrack (invalid entries hold NaN coefficients).
struct OrientationTrack {
  bool present = false;
  std::vector<Eigen::Quaterniond> values;
  std::vector<bool> valid;
};

/// Named joint angles (radians) per frame, e.g. from a data glove. `angles` is frames x joints.
/// A frame is valid only if all its joints are; invalid rows hold NaN.
struct JointTrack {
  bool present = false;
  std::vector<std::string> joint_names;
  Eigen::MatrixXd angles;
  std::vector<bool> valid;
};

/// A rigid pose per frame (pelvis or mobile base): position and orientation, one mask.
struct PoseTrack {
  bool present = false;
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Quaterniond> orientations;
  std::vector<bool> valid;
};

/// One arm of the demonstrator. The hand frame of `wrist_orientation` is documented in
/// docs/recordings.md: x distal (wrist centre to the finger base), z out of the back of the hand,
/// y = z × x; with the palm down and the fingers forward it coincides with the canonical axes.
struct ArmTracks {
  PointTrack shoulder;
  PointTrack elbow;
  PointTrack wrist;
  OrientationTrack wrist_orientation;
  JointTrack hand;
};

/// What a reader did about a fault it found. Nothing faulty is ever used as measured.
enum class IssueAction {
  kRepaired,  ///< replaced by interpolation between valid neighbours (rule in docs/recordings.md)
  kDropped,   ///< marked invalid in the masks
};

const char* IssueActionName(IssueAction action);

/// A fault in a source file, with where it is (1-based lines, inclusive range) and what was done.
struct Issue {
  std::string file;  ///< the source as given (relative to the data root)
  int line = 0;
  int end_line = 0;  ///< == line for a single line
  std::string what;
  IssueAction action = IssueAction::kDropped;

  /// "file:line[-end_line]: what (action)".
  std::string ToString() const;
};

/// How the source's coordinates relate to the canonical frame.
struct FrameDescription {
  std::string source_frame;  ///< which axes of the source mean what, and its units
  std::string canonical_frame = kCanonicalFrameText;
  /// p_canonical = canonical_from_source * (source_units_to_metres * p_source).
  Eigen::Isometry3d canonical_from_source = Eigen::Isometry3d::Identity();
  double source_units_to_metres = 1.0;
  std::string rule;  ///< how canonical_from_source was obtained from the data
};

/// A demonstration in canonical form. All tracks have one entry per time stamp.
struct Recording {
  std::vector<double> time;      ///< seconds from the first frame, strictly increasing
  double rate_hz = 0.0;          ///< nominal sampling rate (stated by the source or assumed, see notes)
  std::vector<int> source_line;  ///< 1-based line of each frame in the source file (0 if none)

  ArmTracks left;
  ArmTracks right;
  PoseTrack pelvis;

  std::string task;
  std::string subject;
  std::string trial;
  std::string source;  ///< file path relative to the data root, as given to the reader
  std::string source_sha256;
  FrameDescription frame;

  std::vector<Issue> issues;
  std::vector<std::string> notes;  ///< assumptions and absences ("no wrist orientation", ...)

  std::size_t frame_count() const { return time.size(); }
  ArmTracks& arm(Side side) { return side == Side::kLeft ? left : right; }
  const ArmTracks& arm(Side side) const { return side == Side::kLeft ? left : right; }

  /// @throws InvalidArgument if a present track's size differs from the frame count, the time
  /// stamps are not finite and strictly increasing, a valid entry is non-finite or an invalid one
  /// is not NaN, or a valid quaternion is not unit length (1e-9).
  void Validate() const;
};

/// Makes `track` present with `n` invalid (NaN) frames.
void ResetPointTrack(PointTrack& track, std::size_t n);
void ResetOrientationTrack(OrientationTrack& track, std::size_t n);

/// A quaternion with NaN coefficients, the value of invalid orientation entries.
Eigen::Quaterniond NanQuaternion();
/// A vector with NaN coefficients, the value of invalid point entries.
Eigen::Vector3d NanVector();

}  // namespace synergos::demo
