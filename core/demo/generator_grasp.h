#pragma once
// Hand postures of the demonstration generator (thesis Section 5.2.1, Fig 5.5): one posture
// template per grasp type (15 types, 4 families, core/tasks/grasp_taxonomy.h), the common
// pre-grasp opening, and the keyframes of a reach-to-grasp hand track: relaxed -> open (pre-grasp
// phase) -> the type's closed posture (grasp phase). Angles follow HumanHandJointNames().

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/demo/generator_motion.h"
#include "core/tasks/random.h"

namespace synergos::demo {

/// The closed posture of a grasp type (rad, HumanHandJointNames() order), before noise.
/// @throws NotFound for a name that is not one of the 15 types.
Eigen::VectorXd GraspPostureTemplate(const std::string& grasp_type);

/// The relaxed hand (slightly flexed fingers) and the fully opened pre-grasp hand.
Eigen::VectorXd RelaxedHandPosture();
Eigen::VectorXd OpenHandPosture();

/// Clamps each angle to the human range of docs/generated-demonstrations.md.
Eigen::VectorXd ClampHandPosture(const Eigen::VectorXd& q);

struct HandNoise {
  double template_sigma_rad = 0.06;  ///< per-joint Gaussian noise on the closed posture
  double open_sigma_rad = 0.04;      ///< per-joint noise on the open posture
};

/// Appends to `keys` (which must end at or before t_start) the pre-grasp opening and the closing
/// of one grasp: the hand opens fully (aperture scaled by a random 0.8-1.1) by
/// t_start + open_fraction (t_end - t_start), then closes to the noisy template at t_end.
void AppendGraspKeys(std::vector<JointKey>& keys, const std::string& grasp_type, double t_start, double t_end,
                     double open_fraction, tasks::TaskRng& rng, const HandNoise& noise = {});

}  // namespace synergos::demo
