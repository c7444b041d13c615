#include "core/learning/adapter.h"

#include <map>

#include "core/common/error.h"

namespace synergos::learning {
namespace {

bool PointValid(const demo::PointTrack& t, std::size_t k) { return t.present && t.valid[k]; }

}  // namespace

std::vector<mapping::HumanFrame> ToHumanFrames(const demo::Recording& recording, const AdapterOptions& options,
                                               std::vector<int>* source_frame, AdapterSummary* summary) {
  if (options.stride < 1) {
    throw InvalidArgument("options.stride", "expected >= 1, got " + std::to_string(options.stride));
  }
  recording.Validate();
  const std::size_t n = recording.frame_count();

  // Column of each human hand angle in the recording's hand track, per side.
  std::vector<int> hand_columns[2];
  const auto& names = mapping::HumanHandJointNames();
  for (int s = 0; s < 2; ++s) {
    const demo::ArmTracks& arm = recording.arm(s == 0 ? demo::Side::kLeft : demo::Side::kRight);
    if (!options.use_hands || !arm.hand.present) continue;
    std::map<std::string, int> index;
    for (std::size_t j = 0; j < arm.hand.joint_names.size(); ++j) index[arm.hand.joint_names[j]] = static_cast<int>(j);
    for (const char* name : names) {
      auto it = index.find(name);
      if (it == index.end()) {
        throw InvalidArgument(std::string("recording.") + (s == 0 ? "left" : "right") + ".hand",
                              std::string("expected the human hand angle '") + name + "', not in the track");
      }
      hand_columns[s].push_back(it->second);
    }
  }

  AdapterSummary sum;
  std::vector<mapping::HumanFrame> frames;
  frames.reserve(n / static_cast<std::size_t>(options.stride) + 1);
  if (source_frame) source_frame->clear();
  for (std::size_t k = 0; k < n; k += static_cast<std::size_t>(options.stride)) {
    mapping::HumanFrame f;
    f.time = recording.time[k];
    for (int s = 0; s < 2; ++s) {
      const demo::ArmTracks& arm = recording.arm(s == 0 ? demo::Side::kLeft : demo::Side::kRight);
      mapping::HumanArmFrame& out = s == 0 ? f.left : f.right;
      const bool valid = PointValid(arm.shoulder, k) && PointValid(arm.elbow, k) && PointValid(arm.wrist, k);
      (s == 0 ? f.left_valid : f.right_valid) = valid;
      if (valid) {
        out.shoulder = arm.shoulder.values[k];
        out.elbow = arm.elbow.values[k];
        out.wrist = arm.wrist.values[k];
        ++sum.arm_valid[s];
        if (options.use_orientation && arm.wrist_orientation.present && arm.wrist_orientation.valid[k]) {
          out.wrist_orientation = arm.wrist_orientation.values[k];
          ++sum.orientation[s];
        }
      }
      sum.orientation_present[s] = options.use_orientation && arm.wrist_orientation.present;
      if (!hand_columns[s].empty()) {
        sum.hand_present[s] = true;
        if (arm.hand.valid[k]) {
          std::vector<double> angles(hand_columns[s].size());
          for (std::size_t j = 0; j < angles.size(); ++j) {
            angles[j] = arm.hand.angles(static_cast<Eigen::Index>(k), hand_columns[s][j]);
          }
          (s == 0 ? f.left_hand : f.right_hand) = std::move(angles);
          ++sum.hand[s];
        }
      }
    }
    if (recording.pelvis.present && recording.pelvis.valid[k]) {
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.linear() = recording.pelvis.orientations[k].normalized().toRotationMatrix();
      pose.translation() = recording.pelvis.positions[k];
      f.pelvis = pose;
    }
    frames.push_back(std::move(f));
    if (source_frame) source_frame->push_back(static_cast<int>(k));
  }
  sum.frames = static_cast<int>(frames.size());
  if (summary) *summary = sum;
  return frames;
}

}  // namespace synergos::learning
