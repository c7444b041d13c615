#pragma once
// The learning pipeline (docs/models.md): recordings -> mapped robot configurations (Eq 3.9-3.11,
// core/mapping) -> angle adjustment (Eq 3.12-3.13) -> zero-order basis and box, first-order basis,
// synergy tree, sector tree, phase splits (core/synergy) -> a SynergyModel whose provenance names
// the robot description hash, the group and its joints, every source recording with its SHA-256,
// α, β, m, the mapping parameters and the notes that qualify the data.
//
// Two steps, so that one mapping serves several models (the grasp demonstrations give the pre-grasp
// model and one model per grasp family): MapSources, then LearnModel per model.

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "core/collision/collision_world.h"
#include "core/demo/recording.h"
#include "core/learning/adapter.h"
#include "core/mapping/mapping_params.h"
#include "core/robot/robot_model.h"
#include "core/synergy/model.h"

namespace synergos::learning {

/// One demonstration to learn from.
struct Source {
  demo::Recording recording;
  std::string name;    ///< provenance name: the file relative to the data root, or "generated:..."
  std::string sha256;  ///< SHA-256 of the source bytes (of the canonical CSV for generated ones)
  std::vector<synergy::RecordingRef> extra_refs;  ///< other inputs (a Vicon static trial)
  std::string label;   ///< free grouping key (the grasp type of a grasp demonstration)
};

/// SHA-256 of the recording written as a Synergos recording CSV: the content hash of a generated
/// demonstration, which has no source file.
std::string RecordingContentSha256(const demo::Recording& recording);

/// How the sources are mapped.
struct MapSpec {
  mapping::MappingParams params;
  AdapterOptions adapter;
  /// The human frame in the world is the recording's frame.canonical_from_source inverted (the
  /// approach demonstrations: the source frame is the task's world). Otherwise params.human_in_world.
  bool human_in_world_from_recording = false;
  /// Mobile base (the approach): the size calibration is taken over the last `final_stand_frames`
  /// frames with the robot base at the final pelvis pose, and the first frame's base starts at the
  /// first pelvis pose (both in the world). Needs a pelvis track.
  bool calibrate_at_final_pose = false;
  int final_stand_frames = 20;
  /// Worker threads; each maps whole recordings with its own Mapper (results do not depend on it).
  int jobs = 1;
};

/// One mapped recording: per kept frame the full state and the mapping quality.
struct MappedRecording {
  std::string name;
  std::string sha256;
  std::string label;
  std::vector<synergy::RecordingRef> extra_refs;
  std::vector<std::string> notes;  ///< the recording's notes, then the mapping run's
  std::vector<double> time;        ///< s, kept frames
  Eigen::MatrixXd states;          ///< kept frames x robot variables (whole_body order)
  std::vector<char> ok;            ///< mapped (not failed)
  std::vector<char> jump;          ///< flagged jump against the previous mapped frame
  /// An arm was relaxed to avoid a collision; may be empty (none: e.g. configurations given as such).
  std::vector<char> frame_collision_relaxed;
  std::vector<char> tracked[2];    ///< arm tracked (index mapping::Side)
  std::vector<char> hand_mapped[2];
  std::vector<double> tracking_error;   ///< E_l + E_r (Eq 3.9) of the frame
  std::vector<double> dissimilarity;    ///< A_l + A_r (Eq 3.10), m²
  std::vector<double> position_error;   ///< largest flange position error of the frame, m
  std::vector<double> orientation_error;  ///< largest flange orientation error, rad (NaN: none)
  int failed = 0;
  int relaxed = 0;
  int collision_relaxed = 0;  ///< of them, relaxed to avoid a collision
  int jumps = 0;
  int position_only = 0;
  int issues_repaired = 0;
  int issues_dropped = 0;
  std::map<std::string, int> failures;  ///< failed frames per reason (mapping::ToString)
  std::string first_failure;            ///< message of the first failed frame
  Eigen::Vector3d fixed_base = Eigen::Vector3d::Zero();
  mapping::HumanCalibration calibration;
};

/// Maps every source (validated, adapted, calibrated, mapped in frame order). Deterministic: each
/// recording is mapped by a fresh Mapper sharing `world`, whatever spec.jobs is.
/// @throws as the adapter and Mapper::MapRecording, naming the source.
std::vector<MappedRecording> MapSources(const collision::CollisionWorldPtr& world, const std::vector<Source>& sources,
                                        const MapSpec& spec);

/// The mapping parameters as the text pairs stored in a model's provenance.
std::map<std::string, std::string> MappingParametersText(const MapSpec& spec);

/// Which part of each demonstration a model learns from (Section 5.2.2).
enum class PhasePart {
  kAll,       ///< every usable frame
  kPreGrasp,  ///< frames before each demonstration's detected transition
  kGrasp,     ///< frames from the transition on
};

struct ModelSpec {
  std::string name;   ///< model (file) name
  std::string task;   ///< task label stored in the model
  std::string group;  ///< planning group
  std::string origin = "generated";  ///< "recorded" or "generated"
  double alpha = 0.05;
  double beta = 0.05;
  int finite_difference_order = 2;
  bool first_order = false;   ///< Section 3.1.2 basis of the velocities
  bool synergy_tree = false;  ///< Section 4.4.1 tree (implies velocities)
  synergy::SynergyTreeParams tree_params;
  bool sector_tree = false;   ///< Section 5.1.2 tree over the base position in the table frame
  synergy::SectorTreeParams sector_params;
  /// Table pose in the world (x, y, yaw) for the sector tree.
  Eigen::Vector3d table_pose = Eigen::Vector3d::Zero();
  PhasePart phase = PhasePart::kAll;
  /// Group whose configurations the phase detection reads (e.g. "right_hand"); empty: `group`.
  std::string phase_group;
  /// Only recordings with one of these labels (empty: all).
  std::vector<std::string> labels;
  /// Use the frames in which an arm was relaxed to avoid a collision (docs/mapping.md, "In
  /// collision at the target") as samples. Default false: they are mapped (they keep the warm
  /// start and the mobile base tracking, and their E/A are reported) but are not samples, because
  /// their posture is MADAR's way around its own body, not the demonstrated one. When any are
  /// left out, the provenance says how many ("collision_relaxed_frames").
  bool use_collision_relaxed = false;
  /// Shortest run of consecutive usable frames differentiated for velocities, > order.
  int min_segment_frames = 5;
  /// Stored in the provenance beside the mapping parameters ("note.01", ...).
  std::vector<std::string> notes;
  std::map<std::string, std::string> mapping_parameters;
};

/// Summary of a learned model (the JSON report and docs/models.md are made from it).
struct ModelStats {
  int recordings = 0;
  int frames_total = 0;  ///< kept frames of the recordings used
  int frames_used = 0;   ///< samples of the zero-order basis
  int failed = 0, relaxed = 0, collision_relaxed = 0, jumps = 0, position_only = 0;
  std::map<std::string, int> failures;  ///< failed frames per reason
  int segments = 0;           ///< runs differentiated for velocities
  int velocity_samples = 0;
  double tracking_error_mean = 0, tracking_error_max = 0;
  double dissimilarity_mean = 0, dissimilarity_max = 0;
  double position_error_mean = 0, position_error_max = 0;
  double orientation_error_mean = 0, orientation_error_max = 0;  ///< NaN when no orientation
  std::vector<double> variances;  ///< σ_j², decreasing
  double total_variance = 0;
  int k = 0;
  double lambda = 0;
  int angle_shifts = 0;
  int tree_leaves = 0, tree_depth = 0;
  int sector_leaves = 0, sector_depth = 0;
  double transition_mean_s = 0, transition_likeness_mean = 0;
  int phase_splits = 0;
};

struct LearnedModel {
  synergy::SynergyModel model;
  ModelStats stats;
};

/// Learns one model from mapped recordings. Frames used: mapped, and every arm (hand) of the group
/// tracked (mapped) in the frame. Velocities are differentiated only inside runs of consecutive
/// usable frames without a jump.
/// @throws InvalidArgument naming the spec field or "mapped" when too little data is left.
LearnedModel LearnModel(const robot::RobotModel& robot, const std::vector<MappedRecording>& mapped,
                        const ModelSpec& spec);

}  // namespace synergos::learning
