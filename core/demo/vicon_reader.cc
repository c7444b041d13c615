#include "core/demo/vicon_reader.h"

#include <cctype>
#include <cmath>
#include <cstdio>

#include "core/common/error.h"
#include "core/common/hash.h"
#include "core/demo/gap_repair.h"
#include "core/demo/rigid_fit.h"
#include "core/demo/text.h"

namespace synergos::demo {

namespace {

std::string BaseStem(const std::string& path) {
  std::string name = path;
  const std::size_t slash = name.rfind('/');
  if (slash != std::string::npos) name = name.substr(slash + 1);
  const std::size_t dot = name.rfind('.');
  return dot == std::string::npos ? name : name.substr(0, dot);
}

std::string Fixed(double v, int digits) {
  char buffer[48];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, v);
  return buffer;
}

// Lab frame (+X right, +Y forward, +Z up) to canonical axes (x forward, y left, z up).
Eigen::Matrix3d CanonicalFromLabAxes() {
  Eigen::Matrix3d r;
  r << 0, 1, 0,  //
      -1, 0, 0,  //
      0, 0, 1;
  return r;
}

const char* SidePrefix(Side side) {
  return side == Side::kLeft ? "L" : "R";
}

Eigen::Vector3d MeanMarker(const ViconTrajectories& t, const std::string& name, bool* ok) {
  const int m = t.Find(name);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int count = 0;
  if (m >= 0) {
    for (Eigen::Index k = 0; k < t.markers[m].cols(); ++k) {
      if (t.markers[m].col(k).allFinite()) {
        sum += t.markers[m].col(k);
        ++count;
      }
    }
  }
  *ok = count > 0;
  return count > 0 ? Eigen::Vector3d(sum / count) : Eigen::Vector3d::Zero();
}

// Static reference of one cluster ("RLAR" -> RLAR1..RLAR4).
bool MakeCluster(const ViconTrajectories& t, const std::string& cluster, ClusterCalibration* out,
                 std::string* missing) {
  out->markers.clear();
  out->reference.resize(3, 4);
  for (int i = 0; i < 4; ++i) {
    const std::string name = cluster + std::to_string(i + 1);
    bool ok = false;
    out->reference.col(i) = MeanMarker(t, name, &ok);
    if (!ok) {
      *missing = name;
      return false;
    }
    out->markers.push_back(name);
  }
  return true;
}

// Result of following one cluster through a trial: fit per frame (lab, mm) and faults.
struct ClusterTrack {
  std::vector<Eigen::Isometry3d> pose;
  std::vector<FrameFault> faults;
};

ClusterTrack FollowCluster(const ViconTrajectories& trial, const ClusterCalibration& cal,
                           const ViconParams& params) {
  std::vector<int> index;
  for (const std::string& name : cal.markers) {
    const int m = trial.Find(name);
    if (m < 0) {
      throw InvalidArgument(text::Where(trial.source, 3),
                            "expected marker '" + name + "' in the marker names");
    }
    index.push_back(m);
  }
  const std::size_t n = trial.frame_numbers.size();
  ClusterTrack out;
  out.pose.assign(n, Eigen::Isometry3d::Identity());
  out.faults.resize(n);
  const std::string cluster = cal.markers.front().substr(0, cal.markers.front().size() - 1);
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<int> seen;
    for (int i = 0; i < 4; ++i) {
      if (trial.markers[index[i]].col(k).allFinite()) seen.push_back(i);
    }
    if (seen.size() < 3) {
      out.faults[k] = {"cluster " + cluster + " has fewer than 3 of its 4 markers",
                       std::to_string(seen.size()) + " seen"};
      continue;
    }
    Eigen::Matrix3Xd ref(3, seen.size()), cur(3, seen.size());
    for (std::size_t j = 0; j < seen.size(); ++j) {
      ref.col(j) = cal.reference.col(seen[j]);
      cur.col(j) = trial.markers[index[seen[j]]].col(k);
    }
    const RigidFit fit = FitRigid(ref, cur);
    if (!fit.ok) {
      out.faults[k] = {"cluster " + cluster + " markers are collinear", ""};
    } else if (fit.rms_residual > params.max_fit_residual_mm) {
      out.faults[k] = {"cluster " + cluster + " does not fit its static shape",
                       "RMS residual " + Fixed(fit.rms_residual, 1) + " mm > " +
                           Fixed(params.max_fit_residual_mm, 1) + " mm"};
    } else {
      out.pose[k] = fit.transform;
    }
  }
  return out;
}

}  // namespace

int ViconTrajectories::Find(const std::string& name) const {
  for (std::size_t i = 0; i < marker_names.size(); ++i) {
    if (marker_names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

ViconTrajectories ParseViconTrajectories(std::string_view text_in, const std::string& source) {
  const std::vector<std::string_view> lines = text::SplitLines(text_in);
  ViconTrajectories t;
  t.source = source;
  auto need = [&](std::size_t line, const char* what) {
    if (lines.size() < line) {
      throw InvalidArgument(text::Where(source, static_cast<int>(line)),
                            std::string("expected ") + what + ", got the end of the file");
    }
    return text::SplitFields(lines[line - 1], ',');
  };
  std::vector<std::string_view> f = need(1, "'Trajectories'");
  if (text::Trim(f[0]) != "Trajectories") {
    throw InvalidArgument(text::Where(source, 1, 1),
                          "expected 'Trajectories', got '" + std::string(f[0]) + "'");
  }
  f = need(2, "the sampling rate");
  if (!text::ParseDouble(f[0], &t.rate_hz) || !std::isfinite(t.rate_hz) || !(t.rate_hz > 0.0)) {
    throw InvalidArgument(text::Where(source, 2, 1),
                          "expected a sampling rate in Hz > 0, got '" + std::string(f[0]) + "'");
  }
  f = need(3, "the marker names");
  // Names sit at columns 3, 6, 9, ...; trailing empty fields are allowed.
  std::size_t last = f.size();
  while (last > 0 && text::Trim(f[last - 1]).empty()) --last;
  for (std::size_t c = 0; c < last; ++c) {
    const bool name_column = c >= 2 && (c - 2) % 3 == 0;
    const std::string_view v = text::Trim(f[c]);
    if (name_column != !v.empty()) {
      throw InvalidArgument(text::Where(source, 3, static_cast<int>(c) + 1),
                            name_column ? "expected a marker name, got an empty field"
                                        : "expected an empty field, got '" + std::string(v) + "'");
    }
    if (name_column) {
      const std::size_t colon = v.rfind(':');
      t.marker_names.emplace_back(colon == std::string_view::npos ? v : v.substr(colon + 1));
    }
  }
  if (t.marker_names.empty()) {
    throw InvalidArgument(text::Where(source, 3), "expected at least one marker name");
  }
  const std::size_t markers = t.marker_names.size();
  const std::size_t fields = 2 + 3 * markers;
  f = need(4, "'Frame,Sub Frame,X,Y,Z,...'");
  for (std::size_t c = 0; c < fields; ++c) {
    const std::string want = c == 0 ? "Frame" : c == 1 ? "Sub Frame" : std::string(1, "XYZ"[(c - 2) % 3]);
    if (c >= f.size() || text::Trim(f[c]) != want) {
      throw InvalidArgument(
          text::Where(source, 4, static_cast<int>(c) + 1),
          "expected '" + want + "', got '" + (c < f.size() ? std::string(f[c]) : std::string()) + "'");
    }
  }
  f = need(5, "the units line");
  for (std::size_t c = 2; c < fields; ++c) {
    if (c >= f.size() || text::Trim(f[c]) != "mm") {
      throw InvalidArgument(
          text::Where(source, 5, static_cast<int>(c) + 1),
          "expected units 'mm', got '" + (c < f.size() ? std::string(f[c]) : std::string()) + "'");
    }
  }
  std::vector<std::vector<double>> columns(3 * markers);
  std::size_t line = 6;
  for (; line <= lines.size(); ++line) {
    const std::string_view l = lines[line - 1];
    if (text::Trim(l).empty()) break;
    const std::vector<std::string_view> cells = text::SplitFields(l, ',');
    if (cells.size() != fields) {
      throw InvalidArgument(text::Where(source, static_cast<int>(line)),
                            "expected " + std::to_string(fields) + " fields (2 + 3 x " +
                                std::to_string(markers) + " markers), got " + std::to_string(cells.size()));
    }
    double frame = 0.0;
    if (!text::ParseDouble(cells[0], &frame) || frame != std::floor(frame) ||
        (!t.frame_numbers.empty() && frame <= t.frame_numbers.back())) {
      throw InvalidArgument(text::Where(source, static_cast<int>(line), 1),
                            "expected an integer frame number greater than the previous one, got '" +
                                std::string(cells[0]) + "'");
    }
    t.frame_numbers.push_back(static_cast<int>(frame));
    t.lines.push_back(static_cast<int>(line));
    for (std::size_t m = 0; m < markers; ++m) {
      double v[3];
      int empty = 0;
      bool finite = true;
      for (int a = 0; a < 3; ++a) {
        const std::size_t c = 2 + 3 * m + a;
        if (text::Trim(cells[c]).empty()) {
          ++empty;
          v[a] = std::nan("");
          continue;
        }
        if (!text::ParseDouble(cells[c], &v[a])) {
          throw InvalidArgument(text::Where(source, static_cast<int>(line), static_cast<int>(c) + 1),
                                "expected a number or an empty cell, got '" + std::string(cells[c]) + "'");
        }
        finite = finite && std::isfinite(v[a]);
      }
      if (empty == 0 && !finite) {
        t.issues.push_back({source, static_cast<int>(line), static_cast<int>(line),
                            "marker " + t.marker_names[m] +
                                ": non-finite coordinate, treated as "
                                "missing",
                            IssueAction::kDropped});
      } else if (empty != 0 && empty != 3) {
        t.issues.push_back({source, static_cast<int>(line), static_cast<int>(line),
                            "marker " + t.marker_names[m] + ": " + std::to_string(3 - empty) +
                                " of 3 coordinates, treated as missing",
                            IssueAction::kDropped});
      }
      const bool use = empty == 0 && finite;
      for (int a = 0; a < 3; ++a) columns[3 * m + a].push_back(use ? v[a] : std::nan(""));
    }
  }
  for (std::size_t rest = line; rest <= lines.size(); ++rest) {
    if (!text::Trim(lines[rest - 1]).empty()) {
      t.notes.push_back("content after the Trajectories section (from line " + std::to_string(rest) +
                        ") ignored");
      break;
    }
  }
  if (t.frame_numbers.empty()) {
    throw InvalidArgument(text::Where(source, 6), "expected at least one frame, got none");
  }
  const Eigen::Index n = static_cast<Eigen::Index>(t.frame_numbers.size());
  t.markers.assign(markers, Eigen::Matrix3Xd(3, n));
  for (std::size_t m = 0; m < markers; ++m) {
    for (int a = 0; a < 3; ++a) {
      t.markers[m].row(a) = Eigen::Map<const Eigen::RowVectorXd>(columns[3 * m + a].data(), n);
    }
  }
  return t;
}

ViconCalibration CalibrateVicon(const ViconTrajectories& st) {
  ViconCalibration cal;
  cal.source = st.source;
  cal.sha256 = st.sha256;
  const std::string stem = BaseStem(st.source);
  cal.subject = stem.substr(0, stem.find('_'));
  for (Side side : {Side::kLeft, Side::kRight}) {
    const std::string p = SidePrefix(side);
    ViconSideCalibration s;
    std::string missing;
    bool ok = MakeCluster(st, p + "SHO", &s.shoulder, &missing) &&
              MakeCluster(st, p + "UAR", &s.elbow, &missing) &&
              MakeCluster(st, p + "LAR", &s.wrist, &missing) && MakeCluster(st, p + "HAN", &s.hand, &missing);
    Eigen::Vector3d lm[6];
    const char* names[6] = {"GTH", "LEP", "MEP", "SPR", "SPU", "FB"};
    for (int i = 0; ok && i < 6; ++i) {
      lm[i] = MeanMarker(st, p + names[i], &ok);
      if (!ok) missing = p + names[i];
    }
    if (!ok) {
      cal.notes.push_back(std::string(SideName(side)) + " side not calibrated: marker " + missing +
                          " never seen in the static trial");
      continue;
    }
    const Eigen::Vector3d shoulder = lm[0], elbow = 0.5 * (lm[1] + lm[2]), wrist = 0.5 * (lm[3] + lm[4]);
    s.shoulder.landmark_names = {"shoulder"};
    s.shoulder.landmarks = shoulder;
    s.elbow.landmark_names = {"elbow"};
    s.elbow.landmarks = elbow;
    s.wrist.landmark_names = {"wrist"};
    s.wrist.landmarks = wrist;
    // Hand frame: x distal (wrist centre to finger base), z dorsal, y = z x x. The radial axis
    // (SPU to SPR) points the other way relative to x on the left hand, hence the sign.
    const Eigen::Vector3d x = (lm[5] - wrist).normalized();
    const Eigen::Vector3d radial = lm[3] - lm[4];
    const double sign = side == Side::kRight ? 1.0 : -1.0;
    const Eigen::Vector3d z = (sign * x.cross(radial)).normalized();
    s.hand_rotation.col(0) = x;
    s.hand_rotation.col(1) = z.cross(x);
    s.hand_rotation.col(2) = z;
    s.upper_arm_m = 1e-3 * (shoulder - elbow).norm();
    s.forearm_m = 1e-3 * (elbow - wrist).norm();
    cal.sides[side] = s;
  }
  if (cal.sides.empty()) {
    throw InvalidArgument(st.source,
                          "static trial: neither side has all its cluster markers and "
                          "landmarks (GTH, LEP, MEP, SPR, SPU, FB)");
  }
  return cal;
}

Recording BuildViconRecording(const ViconTrajectories& trial, const ViconCalibration& calibration,
                              const ViconParams& params) {
  const std::string stem = BaseStem(trial.source);
  std::size_t end = stem.size();
  while (end > 0 && std::isdigit(static_cast<unsigned char>(stem[end - 1]))) --end;
  if (end < 2 || end == stem.size() || (stem[end - 1] != 'L' && stem[end - 1] != 'R')) {
    throw InvalidArgument(trial.source,
                          "expected a file name ADLnnn<task><side><repetition> with "
                          "side L or R, got '" +
                              stem + "'");
  }
  const Side side = stem[end - 1] == 'L' ? Side::kLeft : Side::kRight;
  const Side other = side == Side::kLeft ? Side::kRight : Side::kLeft;
  const auto found = calibration.sides.find(side);
  if (found == calibration.sides.end()) {
    throw InvalidArgument(trial.source, std::string("the ") + SideName(side) +
                                            " arm is recorded but the calibration (" + calibration.source +
                                            ") lacks that side");
  }
  const ViconSideCalibration& cal = found->second;
  const std::size_t n = trial.frame_numbers.size();

  Recording rec;
  rec.source = trial.source;
  rec.source_sha256 = trial.sha256;
  rec.subject = stem.substr(0, end - 2);
  rec.trial = stem;
  switch (stem[end - 2]) {
    case 'F':
      rec.task = "forward_reach";
      break;
    case 'A':
      rec.task = "reach_across";
      break;
    case 'D':
      rec.task = "drinking";
      break;
    case 'C':
      rec.task = "comb_hair";
      break;
    default:
      rec.task = std::string(1, stem[end - 2]);
  }
  rec.rate_hz = trial.rate_hz;
  rec.source_line = trial.lines;
  rec.time.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    rec.time[k] = (trial.frame_numbers[k] - trial.frame_numbers[0]) / trial.rate_hz;
  }
  rec.issues = trial.issues;
  rec.notes = trial.notes;

  const ClusterTrack sho = FollowCluster(trial, cal.shoulder, params);
  const ClusterTrack uar = FollowCluster(trial, cal.elbow, params);
  const ClusterTrack lar = FollowCluster(trial, cal.wrist, params);
  const ClusterTrack han = FollowCluster(trial, cal.hand, params);

  // Origin: the mean midpoint of both shoulder points over the frames where both clusters fit.
  const Eigen::Vector3d static_shoulder = cal.shoulder.landmarks.col(0);
  Eigen::Vector3d origin_mm = Eigen::Vector3d::Zero();
  const auto other_cal = calibration.sides.find(other);
  int both = 0;
  if (other_cal != calibration.sides.end()) {
    const ClusterTrack osho = FollowCluster(trial, other_cal->second.shoulder, params);
    const Eigen::Vector3d other_static = other_cal->second.shoulder.landmarks.col(0);
    for (std::size_t k = 0; k < n; ++k) {
      if (!sho.faults[k].kind.empty() || !osho.faults[k].kind.empty()) continue;
      origin_mm += 0.5 * (sho.pose[k] * static_shoulder + osho.pose[k] * other_static);
      ++both;
    }
    if (both > 0) {
      origin_mm /= both;
      rec.frame.rule =
          "lab axes rotated to canonical (x = lab +Y, y = lab -X, z = lab +Z); origin "
          "at the mean midpoint of the two shoulder points over " +
          std::to_string(both) + " frames";
    } else {
      origin_mm = 0.5 * (static_shoulder + other_static);
      rec.frame.rule =
          "lab axes rotated to canonical (x = lab +Y, y = lab -X, z = lab +Z); origin "
          "at the static trial's shoulder midpoint (no frame of this trial shows "
          "both shoulder clusters)";
      rec.notes.push_back("canonical origin taken from the static trial");
    }
  } else {
    const double half_width_mm = 160.0;
    origin_mm =
        static_shoulder + Eigen::Vector3d(side == Side::kLeft ? half_width_mm : -half_width_mm, 0.0, 0.0);
    rec.frame.rule = "lab axes rotated to canonical; origin 0.16 m from the static trial's " +
                     std::string(SideName(side)) +
                     " shoulder point along lab X (other side not "
                     "calibrated)";
    rec.notes.push_back("canonical origin estimated from one shoulder");
  }
  const Eigen::Matrix3d r = CanonicalFromLabAxes();
  rec.frame.source_frame =
      "Vicon lab frame (inferred from the data): +X the subject's right, +Y "
      "forward toward the targets, +Z up, origin near table height; mm";
  rec.frame.source_units_to_metres = 1e-3;
  rec.frame.canonical_from_source.linear() = r;
  rec.frame.canonical_from_source.translation() = -r * (1e-3 * origin_mm);
  const Eigen::Isometry3d& tf = rec.frame.canonical_from_source;

  ArmTracks& arm = rec.arm(side);
  struct Part {
    const ClusterTrack* track;
    const ClusterCalibration* cal;
    PointTrack* point;
    const char* name;
  };
  const Part parts[3] = {{&sho, &cal.shoulder, &arm.shoulder, "shoulder"},
                         {&uar, &cal.elbow, &arm.elbow, "elbow"},
                         {&lar, &cal.wrist, &arm.wrist, "wrist"}};
  GapRepairParams repair;
  repair.max_gap_frames = params.max_gap_frames;
  for (const Part& part : parts) {
    ResetPointTrack(*part.point, n);
    for (std::size_t k = 0; k < n; ++k) {
      if (part.track->faults[k].kind.empty()) {
        part.point->values[k] = tf * (1e-3 * (part.track->pose[k] * part.cal->landmarks.col(0)));
      }
    }
    TrackGroup group;
    group.label = std::string(SideName(side)) + " " + part.name;
    group.points = {part.point};
    RepairGroup(group, part.track->faults, rec.source_line, rec.source, repair, &rec.issues);
  }
  ResetOrientationTrack(arm.wrist_orientation, n);
  for (std::size_t k = 0; k < n; ++k) {
    if (!han.faults[k].kind.empty()) continue;
    arm.wrist_orientation.values[k] =
        Eigen::Quaterniond(r * han.pose[k].linear() * cal.hand_rotation).normalized();
  }
  TrackGroup hand_group;
  hand_group.label = std::string(SideName(side)) + " wrist orientation";
  hand_group.orientations = {&arm.wrist_orientation};
  RepairGroup(hand_group, han.faults, rec.source_line, rec.source, repair, &rec.issues);

  char rate[64];
  std::snprintf(rate, sizeof(rate), "frame rate stated by the file: %g Hz", trial.rate_hz);
  rec.notes.push_back(rate);
  rec.notes.push_back("calibration: static trial " + calibration.source);
  rec.notes.push_back(std::string("single-arm trial: only the ") + SideName(side) + " arm is filled; the " +
                      SideName(other) + " arm is absent");
  rec.notes.push_back(
      "shoulder point: the static-trial GTH landmark carried by the SHO cluster "
      "(lateral of the glenohumeral centre by a few cm)");
  rec.notes.push_back("no hand joint angles (FTP, FB, THUM markers are not mapped)");
  rec.notes.push_back("no pelvis or base pose");
  return rec;
}

ViconCalibration ReadViconCalibration(const std::string& data_root, const std::string& static_relative_path) {
  const std::string path = data_root.empty() ? static_relative_path : data_root + "/" + static_relative_path;
  const std::string bytes = ReadFile(path);
  ViconTrajectories t = ParseViconTrajectories(bytes, static_relative_path);
  t.sha256 = Sha256Hex(bytes);
  return CalibrateVicon(t);
}

Recording ReadViconTrial(const std::string& data_root, const std::string& relative_path,
                         const ViconCalibration& calibration, const ViconParams& params) {
  const std::string path = data_root.empty() ? relative_path : data_root + "/" + relative_path;
  const std::string bytes = ReadFile(path);
  ViconTrajectories t = ParseViconTrajectories(bytes, relative_path);
  t.sha256 = Sha256Hex(bytes);
  return BuildViconRecording(t, calibration, params);
}

}  // namespace synergos::demo
