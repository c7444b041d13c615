#pragma once
// Settings and results of the human-to-robot mapping (thesis Section 3.1.4, Eq 3.9-3.11).
// Every field documents its default, unit and valid range; docs/mapping.md explains the choices.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/collision/collision_world.h"
#include "core/ik/ur5.h"
#include "core/mapping/arm_points.h"
#include "core/mapping/human_frame.h"
#include "core/scene/scene.h"

namespace synergos::mapping {

/// Where the mobile base is (Section 3.1.4, last paragraph on arms).
enum class BaseMode {
  kFixedGiven,      ///< the same base pose for every frame: MappingParams::base_pose
  kFixedOptimised,  ///< one pose for the recording, minimising the sum over frames (MapRecording)
  kMobile,          ///< base x, y and yaw (the torso joint θ_t) optimised per frame
};

const char* ToString(BaseMode mode);

/// Fingertip mapping of the Allegro hands (end of Section 3.1.4).
struct HandMappingParams {
  /// Map the abduction and thumb rotation joints by fingertip positions; false keeps them at the
  /// previous frame's values (the open hand at first). Default true.
  bool fingertip_mapping = true;
  /// Evaluation budget of the fingertip optimisation (NLopt BOBYQA over 5 joints), [10, 100000].
  /// Default 400.
  int max_evaluations = 400;
  /// Stop when a BOBYQA step moves every joint less than this, rad, (0, 0.1]. Default 1e-6.
  double xtol_rad = 1e-6;
};

/// Per-arm size calibration (docs/mapping.md, "Size differences"):
///   S^t = o_i + S^w,  X^t = S^t + s_i (X^w − S^w) for X = elbow, wrist
/// where X^w is a human point in the world (MappingParams::human_in_world).
struct HumanCalibration {
  /// s_i: robot arm length / human arm length, per side (index Side). Dimensionless, > 0.
  std::array<double, 2> scale{{1.0, 1.0}};
  /// o_i: added to every point of the arm, m. Mapper::Calibrate sets it to the robot shoulder at
  /// the reference base pose minus the mean human shoulder, removing the difference in shoulder
  /// width and height while keeping the human's torso motion.
  std::array<Eigen::Vector3d, 2> shoulder_offset{{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}};
};

struct MappingParams {
  BaseMode base_mode = BaseMode::kFixedGiven;
  /// Base pose (x m, y m, yaw rad) for kFixedGiven; the start of the search for kFixedOptimised
  /// and of the first frame for kMobile; the reference pose of Mapper::Calibrate. Finite, x and y
  /// inside the base joint limits. Default (0, 0, 0).
  Eigen::Vector3d base_pose = Eigen::Vector3d::Zero();
  /// The canonical human frame in the robot's world frame. Rigid. Default identity (the human
  /// faces the world's +x; Calibrate's shoulder offsets absorb the translation).
  Eigen::Isometry3d human_in_world = Eigen::Isometry3d::Identity();
  /// Size calibration. When empty, MapRecording computes it with Mapper::Calibrate and MapFrame
  /// uses Mapper::calibration() (identity until set).
  std::optional<HumanCalibration> calibration;
  /// Robot arm length in the scale rule s_i = robot / human arm length, m, > 0. 0 (default): the
  /// shoulder–elbow plus elbow–flange distances of the `ready` state (≈ 1.04 m, docs/mapping.md).
  double robot_arm_length_m = 0.0;

  /// ρ of Eq 3.9, (0, 1]: weight of the squared position error (m²) against the squared
  /// Frobenius norm of the rotation log (2θ², rad²). Default 0.9. Arms without a wrist
  /// orientation always use ρ = 1.
  double rho = 0.9;
  /// ω_j of Eq 3.10, one per point (arm_points.h order), each >= 0, not all 0. Default all 1.
  PointWeights point_weights{{1, 1, 1, 1, 1, 1, 1, 1, 1}};
  /// Rotation of the flange frame in the human hand frame (columns: flange x, y, z in hand
  /// coordinates). Default: flange z = hand x (distal), flange x = −hand z (palmar side, the
  /// Allegro grasp side), flange y = hand y. Orthonormal, det +1.
  Eigen::Matrix3d flange_in_hand = (Eigen::Matrix3d() << 0, 0, 1, 0, 1, 0, -1, 0, 0).finished();

  /// Largest change of any arm joint (or of the base yaw) between consecutive mapped frames
  /// before the frame is flagged `jump`, rad, > 0. Default 0.5.
  double jump_threshold_rad = 0.5;
  /// Largest base x/y travel between consecutive frames before `jump` is flagged, m, > 0.
  /// Default 0.2.
  double base_jump_threshold_m = 0.2;
  /// An arm whose wrist target cannot be tracked exactly is mapped to the configuration of least
  /// tracking error, then least A (Eq 3.11; flag `relaxed`): a target out of reach, or, with
  /// `relax_collisions`, one at which every branch combination collides (the nearest
  /// collision-free flange position, flag `collision_relaxed`). false makes such frames fail with
  /// kUnreachable / kInCollision. Default true.
  bool allow_relaxation = true;
  /// With `allow_relaxation`: relax frames at which every branch combination collides instead of
  /// failing them (kInCollision). Default false: such a frame is not the human's posture, and a
  /// task model leaves it out anyway (learning::ModelSpec::use_collision_relaxed); the mapping of
  /// the approach set turns it on so that its mapped motion stays continuous through the walking
  /// frames (docs/mapping.md, "Collision-free").
  bool relax_collisions = false;

  /// The planning scene for the collision checks (nullptr = empty scene). Ignored when the Mapper
  /// is built from a CollisionWorld.
  scene::ScenePtr scene;
  /// Margin of the collision checks of mapped configurations. Default kPlanning (1 cm).
  collision::Margin margin = collision::Margin::kPlanning;
  /// Named whole-body state whose arm values choose the 2π copies of the first frame and seed the
  /// relaxation. Default "ready".
  std::string seed_state = "ready";

  /// kMobile: per frame, the base stays within this distance of the previous frame's base, m,
  /// (0, 5]. Default 0.3.
  double base_step_m = 0.3;
  /// kMobile: per frame, the base yaw stays within this of the previous yaw, rad, (0, π]. Default 0.5.
  double base_step_rad = 0.5;
  /// kFixedOptimised: search box half-widths around base_pose, m and rad, > 0. Defaults 1.0, 0.7.
  double base_search_m = 1.0;
  double base_search_rad = 0.7;
  /// kFixedOptimised: at most this many frames (evenly spaced) enter the base objective, >= 1.
  /// Default 40.
  int base_search_frames = 40;
  /// Evaluation budget of each per-frame NLopt run (base and/or flange tilt), [10, 100000].
  /// Default 300. The relaxation and the recording-wide base search use 2x and 4x.
  int max_evaluations = 300;
  /// Stop when a step moves every variable less than this (m or rad), (0, 0.1]. Default 1e-6.
  double xtol = 1e-6;
  /// Penalties added to the objective inside the optimisation (m², far above any A_i): an arm
  /// without an inverse-kinematics solution (plus the distance beyond reach), a candidate in
  /// collision, a branch change larger than jump_threshold_rad. Each > 0. Defaults 1e3, 1e2, 10.
  double penalty_unreachable = 1e3;
  double penalty_collision = 1e2;
  double penalty_jump = 10.0;

  HandMappingParams hand;
};

/// Why a frame could not be mapped.
enum class FailureReason {
  kNone,
  kUnreachable,   ///< a wrist target is out of reach and allow_relaxation is false
  kInCollision,   ///< every inverse-kinematics branch combination collides
  kJointLimit,    ///< the target is reachable but no solution lies inside the joint limits
};

const char* ToString(FailureReason reason);

/// The mapping of one arm in one frame.
struct ArmMapping {
  bool tracked = false;         ///< the human arm was valid in this frame
  bool position_only = false;   ///< no wrist orientation: ρ = 1, flange tilt chosen to minimise A
  /// E = 0 was impossible: the wrist target was out of reach, or every configuration at it
  /// collides (collision_relaxed); the configuration of least E, then least A (Eq 3.11).
  bool relaxed = false;
  /// Relaxed because every inverse-kinematics branch at the target collides: the flange was moved
  /// to the nearest collision-free position (docs/mapping.md, "Collision-free").
  bool collision_relaxed = false;
  bool jump = false;            ///< max_joint_step > jump_threshold_rad
  double max_joint_step = 0.0;  ///< largest |Δq| against the previous mapped frame, rad
  ik::Vector6d q = ik::Vector6d::Zero();  ///< pan ... wrist_3, rad
  double tracking_error = 0.0;  ///< E_i, Eq 3.9 (0 for an untracked arm)
  double dissimilarity = 0.0;   ///< A_i, Eq 3.10, m² (0 for an untracked arm)
  double position_error_m = 0.0;        ///< ||p^h_W − p_W|| of the flange
  double orientation_error_rad = 0.0;   ///< angle of R_Wᵀ R^h_W; NaN when position_only
  Eigen::Isometry3d flange_target = Eigen::Isometry3d::Identity();  ///< world, after scaling
  FailureReason failure = FailureReason::kNone;
};

/// The mapping of one Allegro hand in one frame.
struct HandMapping {
  bool mapped = false;  ///< the frame had angles for this hand
  Eigen::VectorXd q;    ///< 16 values in the `{side}_hand` group order
  /// Human angle names whose joint-to-joint value was clamped to an Allegro limit.
  std::vector<std::string> clamped;
  /// RMS distance of the 4 robot fingertips to the human-model fingertips, m: after the fingertip
  /// mapping, and with the fingertip joints at their starting values.
  double fingertip_error_m = 0.0;
  double fingertip_error_start_m = 0.0;
};

struct FrameMapping {
  double time = 0.0;
  bool ok = false;
  FailureReason failure = FailureReason::kNone;
  std::string message;  ///< the failure, or empty
  Eigen::VectorXd state;  ///< full 47-value state (whole_body order); the best attempt if !ok
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  ///< x, y, yaw (θ_t)
  ArmMapping left;
  ArmMapping right;
  HandMapping left_hand;
  HandMapping right_hand;
  bool base_jump = false;  ///< the base moved more than the jump thresholds
  bool jump = false;       ///< any arm or the base jumped
  /// How this frame was mapped: "left: pose" / "left: position-only (rho = 1)" / "relaxed" ...
  std::string provenance;

  const ArmMapping& arm(Side side) const { return side == Side::kLeft ? left : right; }
  const HandMapping& hand(Side side) const { return side == Side::kLeft ? left_hand : right_hand; }
};

struct MappingResult {
  std::vector<FrameMapping> frames;
  HumanCalibration calibration;
  BaseMode base_mode = BaseMode::kFixedGiven;
  Eigen::Vector3d fixed_base = Eigen::Vector3d::Zero();  ///< the base of the fixed modes
  int failed = 0;
  int jumps = 0;
  int relaxed = 0;            ///< frames with at least one relaxed arm (either reason)
  int collision_relaxed = 0;  ///< frames with at least one arm relaxed to avoid a collision
  int position_only = 0;  ///< frames with at least one arm mapped position-only
  std::vector<std::string> notes;  ///< provenance of the whole run
};

}  // namespace synergos::mapping
