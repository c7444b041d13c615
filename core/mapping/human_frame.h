#pragma once
// The input of the mapping (thesis Section 3.1.4): one time instant of a human demonstration in the
// canonical human frame (REP 103: x forward, y left, z up, metres; docs/recordings.md). Independent
// of the recording readers of core/demo: an adapter fills these from a demo::Recording.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace synergos::mapping {

enum class Side { kLeft = 0, kRight = 1 };

/// "left" or "right".
const char* SideName(Side side);

/// One human arm at one instant.
struct HumanArmFrame {
  Eigen::Vector3d shoulder = Eigen::Vector3d::Zero();  ///< m, canonical frame
  Eigen::Vector3d elbow = Eigen::Vector3d::Zero();     ///< m
  Eigen::Vector3d wrist = Eigen::Vector3d::Zero();     ///< m, the wrist centre
  /// Rotation of the hand frame in the canonical frame (docs/recordings.md: x distal, z dorsal,
  /// y = z × x; identity = palm down, fingers forward, both hands). Normalised on input; absent in
  /// the assembly recordings (the arm is then mapped position-only, docs/mapping.md).
  std::optional<Eigen::Quaterniond> wrist_orientation;
};

/// Number of human hand joint angles in HumanFrame::left_hand / right_hand.
inline constexpr int kHumanHandJoints = 20;

/// The human hand angles, in this order (radians). Flexions are positive towards the palm;
/// abductions are positive towards the thumb (radial) side; thumb CMC abduction is palmar
/// abduction (out of the palm plane), thumb CMC opposition the rotation of the thumb across the
/// palm. The model that turns them into fingertips is in docs/mapping.md.
enum HumanHandJoint : int {
  kThumbCmcAbduction = 0,
  kThumbCmcOpposition = 1,
  kThumbMcpFlexion = 2,
  kThumbIpFlexion = 3,
  kIndexAbduction = 4,
  kIndexMcpFlexion = 5,
  kIndexPipFlexion = 6,
  kIndexDipFlexion = 7,
  kMiddleAbduction = 8,
  kMiddleMcpFlexion = 9,
  kMiddlePipFlexion = 10,
  kMiddleDipFlexion = 11,
  kRingAbduction = 12,
  kRingMcpFlexion = 13,
  kRingPipFlexion = 14,
  kRingDipFlexion = 15,
  kLittleAbduction = 16,
  kLittleMcpFlexion = 17,
  kLittlePipFlexion = 18,
  kLittleDipFlexion = 19,
};

/// Names of the human hand angles in HumanHandJoint order ("thumb_cmc_abduction", ...).
const std::array<const char*, kHumanHandJoints>& HumanHandJointNames();

/// One instant of a demonstration.
struct HumanFrame {
  double time = 0.0;  ///< s
  HumanArmFrame left;
  HumanArmFrame right;
  /// An arm whose flag is false is not tracked in this frame (its points may be NaN): the robot
  /// arm keeps its previous configuration.
  bool left_valid = false;
  bool right_valid = false;
  /// kHumanHandJoints angles (rad) in HumanHandJoint order, when a glove measured the hand.
  std::optional<std::vector<double>> left_hand;
  std::optional<std::vector<double>> right_hand;
  /// Pelvis pose in the canonical frame. Validated (finite) but not used by the mapping
  /// (docs/mapping.md: the base follows the shoulders).
  std::optional<Eigen::Isometry3d> pelvis;

  const HumanArmFrame& arm(Side side) const { return side == Side::kLeft ? left : right; }
  bool arm_valid(Side side) const { return side == Side::kLeft ? left_valid : right_valid; }
  const std::optional<std::vector<double>>& hand(Side side) const {
    return side == Side::kLeft ? left_hand : right_hand;
  }
};

/// Checks a frame where it enters the mapping: finite time; finite points of every valid arm;
/// finite, non-zero wrist quaternions; hand angle vectors of kHumanHandJoints finite values; a
/// finite rigid pelvis pose.
/// @throws InvalidArgument naming `field` + ".left.wrist", ".right_hand", ... and stating what
///         was expected and what was given.
void ValidateHumanFrame(const HumanFrame& frame, const std::string& field);

/// The frame with its wrist quaternions normalised (after ValidateHumanFrame).
HumanFrame NormalisedHumanFrame(const HumanFrame& frame);

}  // namespace synergos::mapping
