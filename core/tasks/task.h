#pragma once
// Tasks as data (docs/tasks.md): a thesis task — Assembly, Pouring, Box, Bottle (Section 4.1,
// 4.2.3), the approach to a table (Section 5.1.1), the bookshelf grasp (Section 5.2.4) — is a
// task file in robots/madar/tasks/. It names its scene, its objects, the areas where they start,
// the start and goal constraint sets (parameter ranges plus relative object poses) and the grasps.
// Three readers use it: the demonstration generator (core/demo/generator.h), the planners' N_c
// query sampling (SampleTaskPoses, core/tasks/sampling.h) and the API.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <utility>
#include <vector>

namespace synergos::tasks {

enum class Hand { kLeft, kRight };

/// "left" or "right".
const char* HandName(Hand hand);

/// A number in a pose expression: `sign * value(parameter) + offset`, or just `offset` when
/// `parameter` is empty. Written in files as a number or as "[-]name[(+|-)number]".
struct Scalar {
  std::string parameter;
  double sign = 1.0;
  double offset = 0.0;
};

/// T(position) * Rz(yaw) * Ry(pitch) * Rx(roll) (URDF rpy), metres and radians.
struct TransformExpr {
  std::array<Scalar, 3> position;
  std::array<Scalar, 3> rpy;
};

/// How a pose in a constraint set is obtained. Every result is a world pose.
struct PoseExpr {
  enum class Kind {
    kChain,  ///< reference frame * chain[0] * chain[1] * ...
    kArea,   ///< uniformly in a start area (sampled once per query, shared by start and goal)
    kPolar,  ///< on a circle about a frame, facing its centre (the approach start grid)
  };
  Kind kind = Kind::kChain;
  /// kChain, kPolar: "world", a scene frame, or "base" (the set's robot base pose).
  std::string frame = "world";
  /// kChain: an object defined earlier in the same set; replaces `frame` when not empty.
  std::string relative_to;
  std::vector<TransformExpr> chain;  ///< kChain
  std::string area;                  ///< kArea
  /// kPolar: position = F * (r cos(a + a0), r sin(a + a0), height); heading about z =
  /// (a + a0) + pi + heading_offset (pi: facing the frame's origin).
  Scalar radius, azimuth, heading, height;
  double azimuth_offset = 0.0;
};

/// A parameter of a constraint set: a continuous range or a list of values (a grid axis).
struct Parameter {
  std::string name;
  double lo = 0.0;
  double hi = 0.0;
  std::vector<double> values;  ///< non-empty: discrete, sampled uniformly among these
  std::string unit;            ///< "m", "rad" or "" (documentation only)
  std::string description;
  bool discrete() const { return !values.empty(); }
};

/// A region on the table where an object starts: frame * T(center + u) * Rz(yaw) with u uniform
/// in the box of full side lengths `size` and yaw uniform in [yaw_lo, yaw_hi].
struct Area {
  std::string name;
  std::string frame = "world";
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  double yaw_lo = 0.0;
  double yaw_hi = 0.0;
  std::string description;
};

/// A simple shape for a task object that is not in the scene (a cap, a box cover).
struct ShapeSpec {
  std::string type;  ///< "", "box", "cylinder" or "sphere"
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box: full side lengths (m)
  double radius = 0.0;
  double length = 0.0;
};

struct TaskObject {
  std::string name;
  /// true: the object is `scene_object` of the task's scene (checked on load); false: the task
  /// adds it (the consumer builds it from `shape` at the sampled pose).
  bool in_scene = true;
  std::string scene_object;
  ShapeSpec shape;
  std::string description;
};

/// A grasp of an object by one hand. The grasp frame is the hand frame of docs/recordings.md
/// (origin at the wrist centre, x distal, z dorsal, y = z x x), given relative to the object.
struct Grasp {
  std::string name;
  std::string object;
  Hand hand = Hand::kRight;
  std::string type;  ///< one of GraspTypes() (core/tasks/grasp_taxonomy.h)
  int family = 0;    ///< 1..4, from the type
  Eigen::Isometry3d hand_in_object = Eigen::Isometry3d::Identity();
  /// The pre-grasp wrist position relative to the grasp, in the hand frame (m).
  Eigen::Vector3d pregrasp_offset = Eigen::Vector3d::Zero();
  std::string description;
};

/// What a constraint set asks of one hand.
struct HandRequirement {
  enum class Kind { kNone, kGrasp, kPose };
  Kind kind = Kind::kNone;
  std::vector<std::string> grasps;  ///< kGrasp: alternatives, one is sampled per query
  PoseExpr pose;                    ///< kPose: the hand frame's world pose
};

struct ObjectPlacement {
  std::string object;
  PoseExpr pose;
};

/// A start or goal constraint set (thesis Section 4.2.3): its own parameters, the robot base
/// pose, the object poses (in order; a pose may be relative to an earlier object) and the hands.
struct ConstraintSet {
  std::string description;
  std::vector<Parameter> parameters;
  bool has_base = false;  ///< false: the task's nominal base
  PoseExpr base;
  std::vector<ObjectPlacement> objects;
  HandRequirement left, right;
  int declared_dimension = -1;  ///< "dimension" in the file; -1 when not given
  int dimension = 0;            ///< counted on load (see docs/tasks.md)
  const HandRequirement& hand(Hand h) const { return h == Hand::kLeft ? left : right; }
};

/// One phase of a generated demonstration: both wrists move from where they are to the hand
/// targets of a constraint set (core/demo/generator.h).
struct DemoPhase {
  std::string name;
  std::string to = "goal";  ///< "start" or "goal"
  double duration_lo = 1.0, duration_hi = 1.5;  ///< s
  bool pregrasp = false;    ///< pass through the grasp's pre-grasp point
  double lift_m = 0.0;      ///< via point at mid-path raised by this much
  double descend_m = 0.0;   ///< via point this much above the target at 80 % of the phase
  double hold_s = 0.25;     ///< stillness after the phase
};

struct DemonstrationSpec {
  /// "bimanual" (phases), "free_movement" (goal-set hand poses as random targets), "approach"
  /// (walk from the start base to the goal base, then reach), or "none".
  std::string style = "none";
  /// bimanual: where a recording begins — "rest" (the arms hang; the first phase reaches the
  /// objects) or "start" (each hand already holds its start-set grasp, as the thesis's Table 4.2
  /// queries start: the recording is the task motion alone). Default "rest".
  std::string begin = "rest";
  /// bimanual: the mean base swivel angle of the generated elbows (docs/generated-demonstrations.md,
  /// "The human model"), rad, in [0, π/2]; each arm of a recording draws it ± 0.08 rad. Default
  /// 0.30 (elbows low and slightly out).
  double elbow_swivel_rad = 0.30;
  std::vector<DemoPhase> phases;
  int targets = 10;                                    ///< free_movement: targets per recording
  double duration_lo = 0.8, duration_hi = 1.3;         ///< free_movement: s per movement
  double walk_speed_lo = 0.8, walk_speed_hi = 1.1;     ///< approach: mean speed (m/s)
  double reach_start_fraction = 0.6;                   ///< approach: reach starts at this fraction of the walk
  double reach_lo = 1.0, reach_hi = 1.4;               ///< approach: reach duration (s)
};

/// A recorded start or goal: the robot base and the flange poses, world frame.
struct RecordedPoses {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  bool has_left = false, has_right = false;
  Eigen::Isometry3d left_flange = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d right_flange = Eigen::Isometry3d::Identity();
};

/// One recording's mapped first (start) and last (goal) frame.
struct RecordedQuery {
  std::string source;
  RecordedPoses start, goal;
};

/// kind "from_recordings": a task defined by real recordings (docs/tasks.md). The tool
/// synergos-recorded-task maps each source and fills `queries`; sampling picks one query and
/// perturbs it by the spread. On load, Task::start and Task::goal get a pose requirement
/// (HandRequirement::Kind::kPose) for every hand some query has, and no other content.
struct RecordingsSpec {
  std::vector<std::string> sources;  ///< relative to the data root, as given to the readers
  double position_spread_m = 0.0;    ///< half-width of the uniform position perturbation
  double orientation_spread_rad = 0.0;  ///< half-width per rotation-vector component
  std::vector<RecordedQuery> queries;
};

struct SceneFrame {
  std::string name;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

struct Task {
  std::string name;
  std::string kind = "sampled";  ///< "sampled" or "from_recordings"
  std::string thesis;            ///< where the thesis defines it
  std::string description;
  std::string source;            ///< the task file as given to LoadTask
  std::string file_sha256;       ///< SHA-256 of the task file's bytes
  std::string scene;             ///< as written: relative to the task file's folder
  std::string scene_path;        ///< resolved path
  std::vector<SceneFrame> frames;  ///< the scene's named frames (world poses), copied on load
  Eigen::Isometry3d nominal_base = Eigen::Isometry3d::Identity();
  std::vector<Parameter> parameters;  ///< task-level: shared by the start and goal sets
  std::vector<Area> areas;
  std::vector<TaskObject> objects;
  std::vector<Grasp> grasps;
  ConstraintSet start, goal;
  DemonstrationSpec demonstration;
  RecordingsSpec recordings;

  const Grasp* FindGrasp(const std::string& name) const;
  const TaskObject* FindObject(const std::string& name) const;
  const Area* FindArea(const std::string& name) const;
  /// nullptr when absent; "world" is not listed.
  const SceneFrame* FindFrame(const std::string& name) const;
};

}  // namespace synergos::tasks
