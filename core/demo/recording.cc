#include "core/demo/recording.h"

#include <cmath>
#include <limits>

#include "core/common/error.h"

namespace synergos::demo {

const char* SideName(Side side) {
  return side == Side::kLeft ? "left" : "right";
}

const char* IssueActionName(IssueAction action) {
  return action == IssueAction::kRepaired ? "repaired" : "dropped";
}

std::string Issue::ToString() const {
  std::string out = file + ":" + std::to_string(line);
  if (end_line != line) out += "-" + std::to_string(end_line);
  return out + ": " + what + " (" + IssueActionName(action) + ")";
}

Eigen::Vector3d NanVector() {
  return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
}

Eigen::Quaterniond NanQuaternion() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return Eigen::Quaterniond(nan, nan, nan, nan);
}

void ResetPointTrack(PointTrack& track, std::size_t n) {
  track.present = true;
  track.values.assign(n, NanVector());
  track.valid.assign(n, false);
}

void ResetOrientationTrack(OrientationTrack& track, std::size_t n) {
  track.present = true;
  track.values.assign(n, NanQuaternion());
  track.valid.assign(n, false);
}

namespace {

void CheckSizes(std::size_t values, std::size_t valid, std::size_t n, const std::string& name) {
  if (values != n || valid != n) {
    throw InvalidArgument(name, "expected " + std::to_string(n) + " frames, got " + std::to_string(values) +
                                    " values and " + std::to_string(valid) + " mask entries");
  }
}

template <typename Derived>
void CheckEntry(const Eigen::MatrixBase<Derived>& v, bool valid, std::size_t k, const std::string& name) {
  if (valid && !v.allFinite()) {
    throw InvalidArgument(name, "frame " + std::to_string(k) + " is marked valid but not finite");
  }
  if (!valid && !v.array().isNaN().all()) {
    throw InvalidArgument(name, "frame " + std::to_string(k) + " is marked invalid but not NaN");
  }
}

void CheckPoint(const PointTrack& t, std::size_t n, const std::string& name) {
  if (!t.present) return;
  CheckSizes(t.values.size(), t.valid.size(), n, name);
  for (std::size_t k = 0; k < n; ++k) CheckEntry(t.values[k], t.valid[k], k, name);
}

void CheckQuaternion(const Eigen::Quaterniond& q, bool valid, std::size_t k, const std::string& name) {
  CheckEntry(q.coeffs(), valid, k, name);
  if (valid && std::abs(q.norm() - 1.0) > 1e-9) {
    throw InvalidArgument(name, "frame " + std::to_string(k) + ": expected a unit quaternion, norm is " +
                                    std::to_string(q.norm()));
  }
}

void CheckOrientation(const OrientationTrack& t, std::size_t n, const std::string& name) {
  if (!t.present) return;
  CheckSizes(t.values.size(), t.valid.size(), n, name);
  for (std::size_t k = 0; k < n; ++k) CheckQuaternion(t.values[k], t.valid[k], k, name);
}

void CheckArm(const ArmTracks& arm, std::size_t n, const std::string& side) {
  CheckPoint(arm.shoulder, n, side + "_shoulder");
  CheckPoint(arm.elbow, n, side + "_elbow");
  CheckPoint(arm.wrist, n, side + "_wrist");
  CheckOrientation(arm.wrist_orientation, n, side + "_wrist_orientation");
  if (arm.hand.present) {
    const JointTrack& h = arm.hand;
    const std::string name = side + "_hand";
    if (h.angles.rows() != static_cast<Eigen::Index>(n) ||
        h.angles.cols() != static_cast<Eigen::Index>(h.joint_names.size()) || h.valid.size() != n) {
      throw InvalidArgument(name, "expected " + std::to_string(n) + " x " +
                                      std::to_string(h.joint_names.size()) + " angles, got " +
                                      std::to_string(h.angles.rows()) + " x " +
                                      std::to_string(h.angles.cols()));
    }
    for (std::size_t k = 0; k < n; ++k) CheckEntry(h.angles.row(k).transpose(), h.valid[k], k, name);
  }
}

}  // namespace

void Recording::Validate() const {
  const std::size_t n = time.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(time[k]) || (k > 0 && !(time[k] > time[k - 1]))) {
      throw InvalidArgument("time", "expected finite, strictly increasing time stamps; frame " +
                                        std::to_string(k) + " is " + std::to_string(time[k]));
    }
  }
  if (source_line.size() != n) {
    throw InvalidArgument("source_line", "expected " + std::to_string(n) + " entries, got " +
                                             std::to_string(source_line.size()));
  }
  CheckArm(left, n, "left");
  CheckArm(right, n, "right");
  if (pelvis.present) {
    CheckSizes(pelvis.positions.size(), pelvis.valid.size(), n, "pelvis");
    CheckSizes(pelvis.orientations.size(), pelvis.valid.size(), n, "pelvis");
    for (std::size_t k = 0; k < n; ++k) {
      CheckEntry(pelvis.positions[k], pelvis.valid[k], k, "pelvis");
      CheckQuaternion(pelvis.orientations[k], pelvis.valid[k], k, "pelvis");
    }
  }
}

}  // namespace synergos::demo
