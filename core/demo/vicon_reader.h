#pragma once
// Reader for Vicon Nexus "Trajectories" CSV exports (shared data `ue_adl/raw/`): joint centres of
// the recorded arm rebuilt from the marker clusters with a static-trial calibration, wrist
// orientation from the hand cluster. See docs/recordings.md ("ue_adl raw").

#include <Eigen/Core>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/demo/recording.h"

namespace synergos::demo {

/// One Trajectories section, as in the file: millimetres, lab frame, NaN where a marker is missing.
struct ViconTrajectories {
  std::string source;
  std::string sha256;
  double rate_hz = 0.0;
  std::vector<std::string> marker_names;  ///< without the "Subject:" prefix
  std::vector<int> frame_numbers;
  std::vector<int> lines;  ///< 1-based file line of each frame
  /// markers[m] is 3 x frames.
  std::vector<Eigen::Matrix3Xd> markers;
  std::vector<Issue> issues;  ///< partial triplets and NaN cells (treated as missing)
  std::vector<std::string> notes;

  /// Index of `name` in marker_names, or -1.
  int Find(const std::string& name) const;
};

/// Parses a Trajectories export (optional UTF-8 BOM; line 1 "Trajectories", line 2 the rate,
/// line 3 marker names, line 4 "Frame,Sub Frame,X,Y,Z,...", line 5 units "mm", then frames; a blank
/// line ends the section).
/// @throws InvalidArgument naming file:line[:column] for a missing or wrong header line, a wrong
///         field count, an unparsable number, non-increasing frame numbers, or no frames.
ViconTrajectories ParseViconTrajectories(std::string_view text, const std::string& source);

/// A rigid marker cluster with the anatomical landmarks it carries, from the static trial.
struct ClusterCalibration {
  std::vector<std::string> markers;  ///< e.g. RLAR1..RLAR4
  Eigen::Matrix3Xd reference;        ///< static-trial marker positions, lab frame, mm
  std::vector<std::string> landmark_names;
  Eigen::Matrix3Xd landmarks;  ///< static-trial landmark positions, lab frame, mm
};

/// Per side: SHO carries the shoulder point (GTH), UAR the elbow centre (LEP/MEP midpoint), LAR
/// the wrist centre (SPR/SPU midpoint), HAN the hand frame (built from SPR, SPU and FB).
struct ViconSideCalibration {
  ClusterCalibration shoulder;                                  ///< landmark "shoulder"
  ClusterCalibration elbow;                                     ///< landmark "elbow"
  ClusterCalibration wrist;                                     ///< landmark "wrist"
  ClusterCalibration hand;                                      ///< no landmarks; see hand_rotation
  Eigen::Matrix3d hand_rotation = Eigen::Matrix3d::Identity();  ///< hand frame in lab, static
  /// Static-trial segment lengths [m], for checks.
  double upper_arm_m = 0.0;
  double forearm_m = 0.0;
};

struct ViconCalibration {
  std::string source;
  std::string subject;
  std::string sha256;
  std::map<Side, ViconSideCalibration> sides;  ///< only the sides whose markers were all seen
  std::vector<std::string> notes;
};

struct ViconParams {
  /// Longest run of frames without a usable cluster that is bridged by interpolation [frames],
  /// >= 0. 10 frames = 0.1 s at 100 Hz.
  int max_gap_frames = 10;
  /// A cluster fit whose RMS residual exceeds this is rejected (a swapped or mislabelled marker)
  /// [mm], > 0.
  double max_fit_residual_mm = 10.0;
};

/// Builds the cluster/landmark calibration of both sides from a static trial: each marker and
/// landmark is averaged over the frames in which it was seen.
/// @throws InvalidArgument as ParseViconTrajectories, or if no side has all its markers.
ViconCalibration CalibrateVicon(const ViconTrajectories& static_trial);

/// Rebuilds the recorded arm (side letter after the task letter in the file name, "ADL001DR1")
/// of a movement trial. The other arm's tracks are absent.
/// @throws InvalidArgument if the file name carries no side, the calibration lacks that side, or
///         the trial lacks one of its cluster markers.
Recording BuildViconRecording(const ViconTrajectories& trial, const ViconCalibration& calibration,
                              const ViconParams& params = {});

/// Reads the static trial `data_root/static_relative_path`.
ViconCalibration ReadViconCalibration(const std::string& data_root, const std::string& static_relative_path);

/// Reads the movement trial `data_root/relative_path`.
Recording ReadViconTrial(const std::string& data_root, const std::string& relative_path,
                         const ViconCalibration& calibration, const ViconParams& params = {});

}  // namespace synergos::demo
