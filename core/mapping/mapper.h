#pragma once
// The mapping of human arm and hand motion onto MADAR (thesis Section 3.1.4, Eq 3.9-3.11):
// per frame, the collision-free configuration of least anthropomorphic dissimilarity A_l + A_r
// (Eq 3.10) among those of least wrist tracking error E_l + E_r (Eq 3.9), as Eq 3.11 orders them.
// The closed-form UR5 inverse kinematics removes the 12 arm dimensions; NLopt (BOBYQA) searches
// what remains: the base (x, y, yaw = θ_t) in mobile mode and the flange tilt of arms without a
// wrist orientation. Formulation, choices and deviations: docs/mapping.md.
//
// A Mapper holds per-thread state (collision checker, kinematics scratch, the previous frame for
// the warm start): one Mapper per thread; several Mappers may share one CollisionWorld.

#include <memory>
#include <vector>

#include "core/collision/collision_world.h"
#include "core/mapping/human_frame.h"
#include "core/mapping/mapping_params.h"
#include "core/robot/robot_model.h"

namespace synergos::mapping {

class Mapper {
 public:
  /// Builds the collision world of `robot` in params.scene (empty when null).
  /// @throws InvalidArgument naming "params.<field>" for invalid settings, or "robot" when the
  ///         robot is not MADAR-like (base x, y, yaw; two UR5 arms `{side}_arm`; Allegro hands).
  /// @throws NotFound for a missing group, link or named state (params.seed_state).
  explicit Mapper(robot::RobotModelPtr robot, MappingParams params = {});
  /// Shares an existing world (built for the robot and scene to map against).
  explicit Mapper(collision::CollisionWorldPtr world, MappingParams params = {});
  ~Mapper();
  Mapper(const Mapper&) = delete;
  Mapper& operator=(const Mapper&) = delete;

  const MappingParams& params() const;
  const robot::RobotModel& robot() const;
  const collision::CollisionWorldPtr& world() const;

  /// Robot arm length of the scale rule (params.robot_arm_length_m or the `ready` value), m.
  double robot_arm_length() const;

  /// The size calibration for a recording: s_i = robot arm length / median human arm length
  /// (shoulder–elbow + elbow–wrist over the arm's valid frames), o_i = robot shoulder at
  /// params.base_pose − mean human shoulder in the world. An arm without valid frames gets s = 1,
  /// o = 0.
  /// @throws InvalidArgument naming "frames[k]..." for a bad frame.
  HumanCalibration Calibrate(const std::vector<HumanFrame>& frames) const;
  const HumanCalibration& calibration() const;
  /// @throws InvalidArgument naming "calibration.scale" / "calibration.shoulder_offset".
  void SetCalibration(const HumanCalibration& calibration);

  /// The base of the fixed modes (x, y, yaw); params.base_pose until set.
  const Eigen::Vector3d& fixed_base() const;
  /// @throws InvalidArgument naming "base" for a non-finite pose or x, y outside the base limits.
  void SetFixedBase(const Eigen::Vector3d& base);
  /// kFixedOptimised: the one base pose minimising Σ_t (A_l + A_r + penalties) over up to
  /// params.base_search_frames frames, within params.base_search_* of params.base_pose. Sets and
  /// returns fixed_base(). Uses the current calibration.
  Eigen::Vector3d OptimiseFixedBase(const std::vector<HumanFrame>& frames);

  /// Maps one frame, warm-started from the previous successful frame (Reset() forgets it).
  /// @throws InvalidArgument naming "frame.<field>" for bad input (ValidateHumanFrame).
  FrameMapping MapFrame(const HumanFrame& frame);
  void Reset();

  /// Maps a whole recording: validates every frame, calibrates (unless params.calibration),
  /// optimises the fixed base (kFixedOptimised), then maps the frames in order.
  /// @throws InvalidArgument naming "frames[k].<field>" for bad input.
  MappingResult MapRecording(const std::vector<HumanFrame>& frames);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace synergos::mapping
