#include "core/demo/resample.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/common/error.h"

namespace synergos::demo {

namespace {

constexpr double kTimeTolerance = 1e-9;

// Where t falls in the source: frames a <= b with weight s of b; a == b for an exact hit.
struct Bracket {
  std::size_t a = 0, b = 0;
  double s = 0.0;
};

Bracket Locate(const std::vector<double>& time, double t) {
  const auto it = std::lower_bound(time.begin(), time.end(), t - kTimeTolerance);
  Bracket out;
  const std::size_t i = static_cast<std::size_t>(it - time.begin());
  if (i < time.size() && std::abs(time[i] - t) <= kTimeTolerance) {
    out.a = out.b = i;
    return out;
  }
  out.a = i - 1;  // i > 0: t lies after the first frame
  out.b = std::min(i, time.size() - 1);
  out.s = out.a == out.b ? 0.0 : (t - time[out.a]) / (time[out.b] - time[out.a]);
  return out;
}

bool Valid(const std::vector<bool>& mask, const Bracket& b) {
  return mask[b.a] && mask[b.b];
}

void ResamplePoint(const PointTrack& in, const std::vector<Bracket>& at, PointTrack* out) {
  if (!in.present) return;
  ResetPointTrack(*out, at.size());
  for (std::size_t k = 0; k < at.size(); ++k) {
    if (!Valid(in.valid, at[k])) continue;
    out->values[k] = (1.0 - at[k].s) * in.values[at[k].a] + at[k].s * in.values[at[k].b];
    out->valid[k] = true;
  }
}

Eigen::Quaterniond Slerp(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double s) {
  return s == 0.0 ? a : a.slerp(s, b).normalized();
}

void ResampleOrientation(const OrientationTrack& in, const std::vector<Bracket>& at, OrientationTrack* out) {
  if (!in.present) return;
  ResetOrientationTrack(*out, at.size());
  for (std::size_t k = 0; k < at.size(); ++k) {
    if (!Valid(in.valid, at[k])) continue;
    out->values[k] = Slerp(in.values[at[k].a], in.values[at[k].b], at[k].s);
    out->valid[k] = true;
  }
}

void ResampleJoints(const JointTrack& in, const std::vector<Bracket>& at, JointTrack* out) {
  if (!in.present) return;
  out->present = true;
  out->joint_names = in.joint_names;
  out->angles.setConstant(static_cast<Eigen::Index>(at.size()), in.angles.cols(), std::nan(""));
  out->valid.assign(at.size(), false);
  for (std::size_t k = 0; k < at.size(); ++k) {
    if (!Valid(in.valid, at[k])) continue;
    out->angles.row(k) = (1.0 - at[k].s) * in.angles.row(at[k].a) + at[k].s * in.angles.row(at[k].b);
    out->valid[k] = true;
  }
}

}  // namespace

Recording Resample(const Recording& in, double rate_hz) {
  if (!std::isfinite(rate_hz) || !(rate_hz > 0.0)) {
    throw InvalidArgument("rate_hz", "expected a finite rate > 0, got " + std::to_string(rate_hz));
  }
  if (in.frame_count() == 0) throw InvalidArgument("recording", "expected frames, got none");
  const double t0 = in.time.front();
  const double span = in.time.back() - t0;
  const std::size_t n = static_cast<std::size_t>(std::floor(span * rate_hz + 1e-9)) + 1;

  Recording out;
  out.task = in.task;
  out.subject = in.subject;
  out.trial = in.trial;
  out.source = in.source;
  out.source_sha256 = in.source_sha256;
  out.frame = in.frame;
  out.issues = in.issues;
  out.notes = in.notes;
  out.rate_hz = rate_hz;
  out.time.resize(n);
  out.source_line.assign(n, 0);
  std::vector<Bracket> at(n);
  for (std::size_t k = 0; k < n; ++k) {
    out.time[k] = t0 + static_cast<double>(k) / rate_hz;
    at[k] = Locate(in.time, out.time[k]);
  }
  for (Side side : {Side::kLeft, Side::kRight}) {
    const ArmTracks& a = in.arm(side);
    ArmTracks& b = out.arm(side);
    ResamplePoint(a.shoulder, at, &b.shoulder);
    ResamplePoint(a.elbow, at, &b.elbow);
    ResamplePoint(a.wrist, at, &b.wrist);
    ResampleOrientation(a.wrist_orientation, at, &b.wrist_orientation);
    ResampleJoints(a.hand, at, &b.hand);
  }
  if (in.pelvis.present) {
    PoseTrack& p = out.pelvis;
    p.present = true;
    p.positions.assign(n, NanVector());
    p.orientations.assign(n, NanQuaternion());
    p.valid.assign(n, false);
    for (std::size_t k = 0; k < n; ++k) {
      if (!Valid(in.pelvis.valid, at[k])) continue;
      p.positions[k] =
          (1.0 - at[k].s) * in.pelvis.positions[at[k].a] + at[k].s * in.pelvis.positions[at[k].b];
      p.orientations[k] = Slerp(in.pelvis.orientations[at[k].a], in.pelvis.orientations[at[k].b], at[k].s);
      p.valid[k] = true;
    }
  }
  char note[256];
  std::snprintf(note, sizeof(note),
                "resampled from %g Hz to %g Hz (linear for positions and angles, slerp for "
                "quaternions); source_line no longer applies",
                in.rate_hz, rate_hz);
  out.notes.push_back(note);
  return out;
}

}  // namespace synergos::demo
