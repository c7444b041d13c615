#pragma once
// Mapping of human hand angles onto one 16-joint Allegro hand (end of thesis Section 3.1.4):
// the little finger is dropped; the flexion/extension joints are mapped joint to joint (clamped to
// the Allegro limits); the finger abductions and the two thumb base joints are chosen so that the
// robot fingertips come closest to the fingertips of a simple human hand model (docs/mapping.md).
// One HandMapper per thread: it holds scratch state.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "core/collision/collision_checker.h"
#include "core/mapping/human_frame.h"
#include "core/mapping/mapping_params.h"
#include "core/robot/kinematics.h"
#include "core/robot/robot_model.h"

namespace synergos::mapping {

/// Fingertips in HandMapper order: thumb, index, middle, ring.
inline constexpr int kMappedFingers = 4;
using Fingertips = std::array<Eigen::Vector3d, kMappedFingers>;

class HandMapper {
 public:
  /// @throws NotFound if the robot lacks the `{side}_hand` group or an Allegro link.
  /// @throws InvalidArgument naming "params.hand.<field>" for invalid settings.
  HandMapper(robot::RobotModelPtr robot, Side side, HandMappingParams params = {});

  Side side() const { return side_; }

  /// Makes the fingertip search avoid collisions: a candidate hand whose `pairs` collide at contact
  /// (Margin::kNone) costs `penalty` (m², default 1, far above squared fingertip errors). The
  /// checker must outlive this mapper and belong to the same thread. nullptr switches it off.
  void SetCollisionCheck(collision::CollisionChecker* checker, collision::PairSetPtr pairs,
                         double penalty = 1.0);

  /// Maps kHumanHandJoints angles (HumanHandJoint order). `start`: the 16 group values the
  /// fingertip search starts from (the previous frame), or empty for the open hand. `context`:
  /// the full robot state the hand is checked in (arms, base); the home state when null.
  /// @throws InvalidArgument naming `field` for a wrong count or a non-finite angle, and
  ///         `field` + ".start" for a bad start.
  HandMapping Map(const std::vector<double>& human, const Eigen::VectorXd& start,
                  const std::string& field = "hand", const Eigen::VectorXd* context = nullptr);

  /// The human model's fingertips in the robot's `{side}_palm_link` frame (m).
  Fingertips HumanFingertips(const std::vector<double>& human) const;
  /// The robot fingertips (`{side}_{finger}_tip_link` origins) in the palm frame for 16 group values.
  Fingertips RobotFingertips(const Eigen::VectorXd& hand) const;

  /// Group indices of the joints mapped joint to joint and their human angle (HumanHandJoint).
  struct JointToJoint {
    int group_index;
    int human_index;
  };
  const std::vector<JointToJoint>& joint_to_joint() const { return joint_to_joint_; }
  /// Group indices of the fingertip-mapped joints: index_0, middle_0, ring_0, thumb_0, thumb_1.
  const std::array<int, 5>& fingertip_joints() const { return fingertip_joints_; }

 private:
  double FingertipCost(const Eigen::VectorXd& hand, const Fingertips& human) const;

  robot::RobotModelPtr robot_;
  Side side_;
  HandMappingParams params_;
  const robot::Group* group_ = nullptr;
  int palm_link_ = -1;
  std::array<int, kMappedFingers> tip_links_{};
  std::vector<JointToJoint> joint_to_joint_;
  std::array<int, 5> fingertip_joints_{};
  Eigen::VectorXd lower_, upper_, open_;
  /// Human model geometry in the palm frame: finger bases (index, middle, ring), thumb base.
  std::array<Eigen::Vector3d, 3> finger_base_;
  Eigen::Vector3d thumb_base_ = Eigen::Vector3d::Zero();
  double thumb_metacarpal_ = 0.0;
  mutable Eigen::VectorXd state_;  ///< full robot state scratch for the fingertip FK
  collision::CollisionChecker* checker_ = nullptr;
  collision::PairSetPtr pairs_;
  double collision_penalty_ = 1.0;
  robot::Kinematics kinematics_;
};

}  // namespace synergos::mapping
