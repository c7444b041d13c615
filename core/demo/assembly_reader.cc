#include "core/demo/assembly_reader.h"

#include <cmath>
#include <cstdio>

#include "core/common/error.h"
#include "core/common/hash.h"
#include "core/demo/gap_repair.h"
#include "core/demo/text.h"

namespace synergos::demo {

namespace {

constexpr int kColumns = 18;
// Column of the X value of each point, per the source's README.
constexpr int kLeftWrist = 0, kRightWrist = 3, kLeftElbow = 6, kRightElbow = 9, kLeftShoulder = 12,
              kRightShoulder = 15;

std::string Metres(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3f m", v);
  return buffer;
}

std::vector<std::string> PathParts(const std::string& path) {
  std::vector<std::string> parts;
  for (std::string_view p : text::SplitFields(path, '/')) {
    if (!p.empty()) parts.emplace_back(p);
  }
  return parts;
}

std::string Stem(const std::string& name) {
  const std::size_t dot = name.rfind('.');
  return dot == std::string::npos ? name : name.substr(0, dot);
}

struct ShoulderMean {
  bool found = false;
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
};

// A shoulder at exactly (0,0,0) is the tracker's "not detected" output, never a measurement.
bool IsZero(const Eigen::Vector3d& p) {
  return p.x() == 0.0 && p.y() == 0.0 && p.z() == 0.0;
}

ShoulderMean MeanShoulder(const std::vector<Eigen::Matrix<double, kColumns, 1>>& raw, int col) {
  ShoulderMean m;
  int count = 0;
  for (const auto& row : raw) {
    const Eigen::Vector3d p = row.segment<3>(col);
    if (!p.allFinite() || IsZero(p)) continue;
    m.value += p;
    ++count;
  }
  if (count > 0) {
    m.found = true;
    m.value /= count;
  }
  return m;
}

}  // namespace

Recording ParseAssembly(std::string_view text, const std::string& source, const AssemblyParams& params) {
  if (!(params.assumed_rate_hz > 0.0) || !std::isfinite(params.assumed_rate_hz)) {
    throw InvalidArgument("assumed_rate_hz",
                          "expected a finite rate > 0, got " + std::to_string(params.assumed_rate_hz));
  }
  std::vector<std::string_view> lines = text::SplitLines(text);
  while (!lines.empty() && text::Trim(lines.back()).empty()) lines.pop_back();
  if (lines.empty()) {
    throw InvalidArgument(text::Where(source, 1), "empty file, expected one line of 18 values per frame");
  }
  const std::size_t n = lines.size();
  std::vector<Eigen::Matrix<double, kColumns, 1>> raw(n);
  std::vector<bool> wrong_count(n, false);
  std::vector<std::string> count_detail(n);
  int first_wrong = 0, wrong_lines = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const int line = static_cast<int>(k) + 1;
    const std::vector<std::string_view> fields = text::SplitWhitespace(lines[k]);
    raw[k].setConstant(std::nan(""));
    if (fields.size() != kColumns) {
      wrong_count[k] = true;
      count_detail[k] = "expected 18 values, got " + std::to_string(fields.size());
      if (wrong_lines++ == 0) first_wrong = line;
      continue;
    }
    for (int c = 0; c < kColumns; ++c) {
      if (!text::ParseDouble(fields[c], &raw[k](c))) {
        throw InvalidArgument(text::Where(source, line, c + 1),
                              "expected a number, got '" + std::string(fields[c]) + "'");
      }
    }
  }
  if (2 * static_cast<std::size_t>(wrong_lines) > n) {
    throw InvalidArgument(text::Where(source, first_wrong),
                          count_detail[first_wrong - 1] + " (and " + std::to_string(wrong_lines - 1) +
                              " more of " + std::to_string(n) + " lines): not a human_assembly file");
  }

  Recording rec;
  rec.source = source;
  rec.rate_hz = params.assumed_rate_hz;
  rec.time.resize(n);
  rec.source_line.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    rec.time[k] = static_cast<double>(k) / params.assumed_rate_hz;
    rec.source_line[k] = static_cast<int>(k) + 1;
  }
  const std::vector<std::string> parts = PathParts(source);
  if (!parts.empty()) rec.trial = Stem(parts.back());
  if (parts.size() >= 2) rec.subject = parts[parts.size() - 2];
  if (parts.size() >= 3) rec.task = parts[parts.size() - 3];

  // Camera optical frame -> canonical frame, from the data's own geometry (docs/recordings.md).
  const Eigen::Vector3d cam_x = Eigen::Vector3d::UnitX(), cam_down = Eigen::Vector3d::UnitY();
  const ShoulderMean left_sh = MeanShoulder(raw, kLeftShoulder);
  const ShoulderMean right_sh = MeanShoulder(raw, kRightShoulder);
  Eigen::Vector3d y, z, origin;
  if (left_sh.found && right_sh.found) {
    y = (left_sh.value - right_sh.value).normalized();
    z = -cam_down - (-cam_down).dot(y) * y;
    z.normalize();
    origin = 0.5 * (left_sh.value + right_sh.value);
    rec.frame.rule =
        "y along the shoulder line (right to left shoulder), z = camera -Y made orthogonal to y, "
        "x = y x z, origin at the shoulder midpoint";
  } else {
    y = cam_x;
    z = -cam_down;
    if (left_sh.found || right_sh.found) {
      origin = left_sh.found ? Eigen::Vector3d(left_sh.value - params.half_shoulder_width_m * y)
                             : Eigen::Vector3d(right_sh.value + params.half_shoulder_width_m * y);
      rec.frame.rule = std::string("only the ") + (left_sh.found ? "left" : "right") +
                       " shoulder is valid: axes from the camera (y = +X, z = -Y, x = -Z), "
                       "origin " +
                       Metres(params.half_shoulder_width_m) + " from that shoulder along y";
    } else {
      origin.setZero();
      rec.frame.rule =
          "no valid shoulder: axes from the camera (y = +X, z = -Y, x = -Z), origin at "
          "the camera";
    }
    rec.notes.push_back("canonical frame: " + rec.frame.rule);
  }
  const Eigen::Vector3d x = y.cross(z);
  Eigen::Matrix3d r;
  r.row(0) = x.transpose();
  r.row(1) = y.transpose();
  r.row(2) = z.transpose();
  rec.frame.source_frame =
      "camera optical frame (inferred from the data): +X image right (the subject's left), +Y "
      "down, +Z away from the camera (depth); metres; the subject faces the camera";
  rec.frame.canonical_from_source.linear() = r;
  rec.frame.canonical_from_source.translation() = -r * origin;
  rec.frame.source_units_to_metres = 1.0;
  const Eigen::Isometry3d& tf = rec.frame.canonical_from_source;

  GapRepairParams repair;
  repair.max_gap_frames = params.max_gap_frames;
  repair.max_bridge_m = params.jump_threshold_m;
  repair.bridge_slack_m_per_frame = params.jump_slack_m_per_frame;

  for (Side side : {Side::kLeft, Side::kRight}) {
    const bool left = side == Side::kLeft;
    const int cols[3] = {left ? kLeftShoulder : kRightShoulder, left ? kLeftElbow : kRightElbow,
                         left ? kLeftWrist : kRightWrist};
    ArmTracks& arm = rec.arm(side);
    PointTrack* tracks[3] = {&arm.shoulder, &arm.elbow, &arm.wrist};
    for (PointTrack* t : tracks) ResetPointTrack(*t, n);
    std::vector<FrameFault> faults(n);
    for (std::size_t k = 0; k < n; ++k) {
      if (wrong_count[k]) {
        faults[k] = {"wrong column count", count_detail[k]};
        continue;
      }
      bool finite = true;
      for (int p = 0; p < 3; ++p) {
        const Eigen::Vector3d v = raw[k].segment<3>(cols[p]);
        finite = finite && v.allFinite();
        tracks[p]->values[k] = tf * v;
      }
      if (!finite) {
        faults[k] = {"not finite", ""};
      } else if (IsZero(raw[k].segment<3>(cols[0]))) {
        faults[k] = {"shoulder at (0,0,0), i.e. not detected", ""};
      } else if (k > 0 && !wrong_count[k - 1] && raw[k].head<12>() == raw[k - 1].head<12>()) {
        faults[k] = {"duplicate of the previous frame", ""};
      }
    }
    // Jumps: compare with the last accepted frame; a step that persists for more than
    // max_gap_frames rejected frames becomes the new reference (the bridge check then drops the
    // rejected run instead of interpolating across the step).
    int anchor = -1, rejected = 0;
    for (std::size_t k = 0; k < n; ++k) {
      if (!faults[k].kind.empty()) continue;
      if (anchor < 0) {
        anchor = static_cast<int>(k);
        continue;
      }
      double d = 0.0;
      for (PointTrack* t : tracks) d = std::max(d, (t->values[k] - t->values[anchor]).norm());
      const double allowed =
          params.jump_threshold_m + params.jump_slack_m_per_frame * (static_cast<double>(k) - anchor - 1);
      if (d <= allowed || rejected >= params.max_gap_frames) {
        anchor = static_cast<int>(k);
        rejected = 0;
      } else {
        faults[k] = {"jump", "moves " + Metres(d) + " from line " + std::to_string(anchor + 1) +
                                 ", threshold " + Metres(allowed)};
        ++rejected;
      }
    }
    TrackGroup group;
    group.label = std::string(SideName(side)) + " arm";
    group.points = {&arm.shoulder, &arm.elbow, &arm.wrist};
    RepairGroup(group, faults, rec.source_line, source, repair, &rec.issues);
  }
  char rate[64];
  std::snprintf(rate, sizeof(rate), "no frame rate stated: assumed %g Hz", params.assumed_rate_hz);
  rec.notes.push_back(rate);
  rec.notes.push_back("no wrist orientation");
  rec.notes.push_back("no hand joint angles");
  rec.notes.push_back("no pelvis or base pose");
  rec.notes.push_back(
      "shoulder, elbow and wrist points come from a fitted two-arm model "
      "(constant shoulders and segment lengths within a trial)");
  return rec;
}

Recording ReadAssembly(const std::string& data_root, const std::string& relative_path,
                       const AssemblyParams& params) {
  const std::string path = data_root.empty() ? relative_path : data_root + "/" + relative_path;
  const std::string bytes = ReadFile(path);
  Recording rec = ParseAssembly(bytes, relative_path, params);
  rec.source_sha256 = Sha256Hex(bytes);
  return rec;
}

}  // namespace synergos::demo
