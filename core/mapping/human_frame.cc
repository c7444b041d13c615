#include "core/mapping/human_frame.h"

#include <cmath>

#include "core/common/check.h"
#include "core/common/error.h"

namespace synergos::mapping {

const char* SideName(Side side) { return side == Side::kLeft ? "left" : "right"; }

const std::array<const char*, kHumanHandJoints>& HumanHandJointNames() {
  static const std::array<const char*, kHumanHandJoints> names = {
      "thumb_cmc_abduction", "thumb_cmc_opposition", "thumb_mcp_flexion", "thumb_ip_flexion",
      "index_abduction",     "index_mcp_flexion",    "index_pip_flexion", "index_dip_flexion",
      "middle_abduction",    "middle_mcp_flexion",   "middle_pip_flexion", "middle_dip_flexion",
      "ring_abduction",      "ring_mcp_flexion",     "ring_pip_flexion",  "ring_dip_flexion",
      "little_abduction",    "little_mcp_flexion",   "little_pip_flexion", "little_dip_flexion"};
  return names;
}

namespace {

void ValidateArm(const HumanArmFrame& arm, const std::string& field) {
  RequireFinite(arm.shoulder, field + ".shoulder");
  RequireFinite(arm.elbow, field + ".elbow");
  RequireFinite(arm.wrist, field + ".wrist");
  if (arm.wrist_orientation) {
    const Eigen::Vector4d c = arm.wrist_orientation->coeffs();
    RequireFinite(c, field + ".wrist_orientation");
    if (c.norm() < 1e-9) {
      throw InvalidArgument(field + ".wrist_orientation",
                            "expected a non-zero quaternion, got norm " + std::to_string(c.norm()));
    }
  }
}

void ValidateHand(const std::optional<std::vector<double>>& hand, const std::string& field) {
  if (!hand) return;
  if (static_cast<int>(hand->size()) != kHumanHandJoints) {
    throw InvalidArgument(field, "expected " + std::to_string(kHumanHandJoints) +
                                     " human hand angles (thumb_cmc_abduction ... little_dip_flexion), got " +
                                     std::to_string(hand->size()));
  }
  for (int i = 0; i < kHumanHandJoints; ++i) {
    if (!std::isfinite((*hand)[i])) {
      throw InvalidArgument(field + "." + HumanHandJointNames()[i],
                            "expected a finite angle, got " + std::to_string((*hand)[i]));
    }
  }
}

}  // namespace

void ValidateHumanFrame(const HumanFrame& frame, const std::string& field) {
  RequireFinite(frame.time, field + ".time");
  if (frame.left_valid) ValidateArm(frame.left, field + ".left");
  if (frame.right_valid) ValidateArm(frame.right, field + ".right");
  ValidateHand(frame.left_hand, field + ".left_hand");
  ValidateHand(frame.right_hand, field + ".right_hand");
  if (frame.pelvis) {
    RequireFinite(frame.pelvis->matrix(), field + ".pelvis");
    const Eigen::Matrix3d r = frame.pelvis->linear();
    const double err = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (err > 1e-6 || r.determinant() < 0) {
      throw InvalidArgument(field + ".pelvis", "expected a rigid pose (orthonormal rotation, det +1), "
                                               "got max|RᵀR − I| = " + std::to_string(err));
    }
  }
}

HumanFrame NormalisedHumanFrame(const HumanFrame& frame) {
  HumanFrame out = frame;
  if (out.left.wrist_orientation) out.left.wrist_orientation->normalize();
  if (out.right.wrist_orientation) out.right.wrist_orientation->normalize();
  return out;
}

}  // namespace synergos::mapping
