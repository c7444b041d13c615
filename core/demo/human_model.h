#pragma once
// The parametric human upper body of the demonstration generator (docs/generated-demonstrations.md):
// anthropometric subjects, the shoulder points, the elbow from analytic 2-link inverse kinematics
// with a human-like swivel angle, the resting posture, and the placement of robot task geometry in
// a subject's canonical frame. Everything is in the canonical human frame of core/demo/recording.h
// (x forward, y left, z up, origin between the shoulders), SI units.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/demo/recording.h"

namespace synergos::demo {

/// One generated demonstrator. Lengths in metres, joint centre to joint centre.
struct Subject {
  std::string name;         ///< "P05F", "P50M", "P95M"
  std::string description;
  double stature = 0.0;
  double shoulder_width = 0.0;   ///< between the two glenohumeral centres
  double upper_arm = 0.0;        ///< shoulder centre to elbow centre
  double forearm = 0.0;          ///< elbow centre to wrist centre
  double hand = 0.0;             ///< wrist centre to the tip of the middle finger
  double palm = 0.0;             ///< wrist centre to the finger base (MCP line)
  double shoulder_height = 0.0;  ///< standing, floor to the shoulder centres
  double hip_height = 0.0;       ///< standing, floor to the hip joint centres (pelvis height)

  /// upper_arm + forearm: the largest shoulder-to-wrist distance.
  double reach() const { return upper_arm + forearm; }
};

/// The three standard subjects: 5th-percentile adult female, 50th- and 95th-percentile adult male
/// (statures 1.52, 1.755, 1.87 m; segment lengths from Winter's proportions of stature, see
/// docs/generated-demonstrations.md).
const std::vector<Subject>& StandardSubjects();

/// @throws NotFound for a name that is not a standard subject.
const Subject& FindSubject(const std::string& name);

/// @throws InvalidArgument naming the field for non-finite or non-positive lengths.
void ValidateSubject(const Subject& subject);

/// MADAR's arm reach used for scaling (|a2| + |a3| of the UR5, docs/madar.md) and its shoulder
/// midpoint (the arm bases' midpoint) in base_link.
inline constexpr double kMadarArmReach = 0.81725;
inline constexpr double kMadarShoulderHeight = 1.22994;

/// The shoulder centre (0, +-shoulder_width / 2, 0).
Eigen::Vector3d ShoulderPoint(const Subject& subject, Side side);

/// The scale from robot body geometry to this subject: reach() / kMadarArmReach.
double RobotToHumanScale(const Subject& subject);

/// Places a pose given in the robot's base frame (base_link) in the subject's canonical frame:
/// the robot's shoulder midpoint (0, 0, kMadarShoulderHeight) goes to the origin and distances are
/// scaled by RobotToHumanScale; orientations are kept.
Eigen::Isometry3d RobotBaseToHuman(const Subject& subject, const Eigen::Isometry3d& pose_in_base);

/// The resting hand pose (arm hanging, slightly flexed, palm on the thigh, thumb forward).
Eigen::Isometry3d RestHandPose(const Subject& subject, Side side);

/// The elbow from the shoulder, the wrist and a swivel angle.
struct ArmSolution {
  Eigen::Vector3d elbow = Eigen::Vector3d::Zero();
  Eigen::Vector3d wrist = Eigen::Vector3d::Zero();  ///< the wrist used (moved into reach if needed)
  bool moved = false;  ///< the requested wrist was outside the reachable shell
};

/// Analytic 2-link IK. The elbow lies on the circle of points at upper_arm from the shoulder and
/// forearm from the wrist; the swivel angle turns it about the shoulder-wrist axis, starting (0)
/// from the lowest point of the circle with respect to "down and slightly back" (0, 0, -1) +
/// 0.3 (-1, 0, 0), positive towards the subject's outside (left arm +y, right arm -y). A wrist
/// closer than 1.02 |upper_arm - forearm| + 0.02 m or farther than 0.995 reach() is moved
/// radially onto that shell, so segment lengths are always exact.
ArmSolution SolveElbow(const Subject& subject, Side side, const Eigen::Vector3d& shoulder,
                       const Eigen::Vector3d& wrist, double swivel);

/// The swivel angle model: `base` (per subject and repetition, about 0.3 rad) plus 0.5 times the
/// elevation of the shoulder-wrist direction above the horizontal when positive (the elbow rises
/// and swings out as the hand goes up). Smooth in the wrist position.
double HumanSwivel(double base, const Eigen::Vector3d& shoulder, const Eigen::Vector3d& wrist);

/// The 20 human hand joint angles of generated hand tracks, in the order and with the names of
/// core/mapping's HumanHandJointNames(): thumb CMC abduction and opposition, thumb MCP and IP
/// flexion, then for index, middle, ring and little: abduction, MCP, PIP and DIP flexion.
/// Flexion is positive towards the palm, abduction positive towards the thumb (radial) side.
const std::vector<std::string>& HumanHandJointNames();

}  // namespace synergos::demo
