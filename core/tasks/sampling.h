#pragma once
// Sampling task queries (thesis Section 4.2.2-4.2.3: N_c start/goal pairs drawn from the task's
// constraint sets): object poses and the hand, wrist and flange targets of both hands.

#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

#include "core/tasks/random.h"
#include "core/tasks/task.h"

namespace synergos::tasks {

/// MADAR's flange in the hand frame of docs/recordings.md: flange z = hand x (distal), flange
/// x = -hand z (the Allegro palm's grasp side is palmar), flange y = hand y, and the flange
/// 0.010 m behind the wrist centre, so that the Allegro finger-base plane (0.115 m beyond the
/// flange, docs/madar.md) lies where a 50th-percentile human's is (palm 0.105 m). Both hands.
Eigen::Isometry3d MadarFlangeInHand();

struct SampleOptions {
  /// Parameters held at given values instead of sampled (a grid cell of the approach task).
  std::map<std::string, double> fixed;
  Eigen::Isometry3d flange_in_hand = MadarFlangeInHand();
};

struct HandTarget {
  bool present = false;
  std::string grasp;   ///< empty for a pose requirement
  std::string object;
  std::string type;
  int family = 0;
  Eigen::Isometry3d hand_world = Eigen::Isometry3d::Identity();    ///< hand (wrist) frame
  Eigen::Isometry3d flange_world = Eigen::Isometry3d::Identity();  ///< robot IK target
  Eigen::Isometry3d flange_in_base = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d pregrasp_hand_world = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d pregrasp_flange_world = Eigen::Isometry3d::Identity();
};

struct SetPoses {
  Eigen::Isometry3d base_world = Eigen::Isometry3d::Identity();  ///< the robot base (base_link)
  std::map<std::string, Eigen::Isometry3d> objects;              ///< world poses
  HandTarget left, right;
  const HandTarget& hand(Hand h) const { return h == Hand::kLeft ? left : right; }
};

struct TaskPoses {
  std::map<std::string, double> parameters;  ///< every sampled parameter (task and sets)
  SetPoses start, goal;
};

/// One query of `task`. Draws, in this order: task parameters, areas, start parameters, goal
/// parameters (file order each), then the grasp alternative of each hand (start left, start
/// right, goal left, goal right). Deterministic for a given rng state.
/// @throws InvalidArgument for a fixed value outside its range;
///         FailedPrecondition for a from_recordings task whose queries are not filled yet.
TaskPoses SampleTaskPoses(const Task& task, TaskRng& rng, const SampleOptions& options = {});

/// Every combination of the discrete parameters (task and sets), first parameter slowest.
/// The approach task has 216 (thesis Section 5.1.1).
std::vector<std::map<std::string, double>> EnumerateDiscreteParameters(const Task& task);

/// Builds URDF rpy rotation Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d RpyToMatrix(double roll, double pitch, double yaw);

}  // namespace synergos::tasks
