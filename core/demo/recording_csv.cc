#include "core/demo/recording_csv.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "core/common/error.h"
#include "core/common/hash.h"
#include "core/demo/gap_repair.h"
#include "core/demo/text.h"

namespace synergos::demo {

namespace {

constexpr const char* kPoints[3] = {"shoulder", "elbow", "wrist"};
constexpr const char* kAxes[3] = {"x", "y", "z"};
constexpr const char* kQuat[4] = {"qw", "qx", "qy", "qz"};
constexpr const char* kPelvis[7] = {"x", "y", "z", "qw", "qx", "qy", "qz"};
constexpr const char* kExpected =
    "expected t, source_line, <left|right>_<shoulder|elbow|wrist>_<x|y|z>, "
    "<left|right>_wrist_<qw|qx|qy|qz>, <left|right>_hand_<joint>, pelvis_<x|y|z|qw|qx|qy|qz>";

enum class GroupType { kPoint, kQuaternion, kHand, kPelvis };

struct Group {
  GroupType type;
  std::string name;
  Side side = Side::kLeft;
  int point = 0;             // kPoint: index into kPoints
  std::vector<int> columns;  // -1 until the header names the component
  std::vector<std::string> joint_names;
};

PointTrack& PointOf(Recording& rec, Side side, int point) {
  ArmTracks& arm = rec.arm(side);
  return point == 0 ? arm.shoulder : point == 1 ? arm.elbow : arm.wrist;
}

std::string OneLine(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

int FindOrAdd(std::vector<Group>& groups, GroupType type, const std::string& name, Side side, int point,
              std::size_t components) {
  for (std::size_t i = 0; i < groups.size(); ++i) {
    if (groups[i].name == name) return static_cast<int>(i);
  }
  Group g{type, name, side, point, std::vector<int>(components, -1), {}};
  groups.push_back(std::move(g));
  return static_cast<int>(groups.size()) - 1;
}

void ParseMetadata(std::string_view line, int number, const std::string& source, Recording* rec) {
  std::string_view body = text::Trim(line.substr(1));
  const std::size_t colon = body.find(':');
  if (colon == std::string_view::npos) return;  // a plain comment
  const std::string key(text::Trim(body.substr(0, colon)));
  const std::string value(text::Trim(body.substr(colon + 1)));
  auto number_of = [&](const std::string& v) {
    double d = 0.0;
    if (!text::ParseDouble(v, &d)) {
      throw InvalidArgument(text::Where(source, number),
                            "metadata '" + key + "': expected a number, got '" + v + "'");
    }
    return d;
  };
  if (key == "task")
    rec->task = value;
  else if (key == "subject")
    rec->subject = value;
  else if (key == "trial")
    rec->trial = value;
  else if (key == "source")
    rec->source = value;
  else if (key == "source_sha256")
    rec->source_sha256 = value;
  else if (key == "rate_hz")
    rec->rate_hz = number_of(value);
  else if (key == "source_frame")
    rec->frame.source_frame = value;
  else if (key == "canonical_frame")
    rec->frame.canonical_frame = value;
  else if (key == "frame_rule")
    rec->frame.rule = value;
  else if (key == "source_units_to_metres")
    rec->frame.source_units_to_metres = number_of(value);
  else if (key == "note")
    rec->notes.push_back(value);
  else if (key == "canonical_from_source") {
    const std::vector<std::string_view> f = text::SplitWhitespace(value);
    if (f.size() != 12) {
      throw InvalidArgument(
          text::Where(source, number),
          "canonical_from_source: expected 12 numbers (3 x 4 row-major), got " + std::to_string(f.size()));
    }
    Eigen::Matrix<double, 3, 4> m;
    for (int i = 0; i < 12; ++i) m(i / 4, i % 4) = number_of(std::string(f[i]));
    rec->frame.canonical_from_source.matrix().topRows<3>() = m;
  } else if (key == "issue") {
    const std::vector<std::string_view> f = text::SplitFields(value, '\t');
    double line = 0.0, end = 0.0;
    if (f.size() != 5 || !text::ParseDouble(f[1], &line) || !text::ParseDouble(f[2], &end) ||
        (f[3] != "repaired" && f[3] != "dropped")) {
      throw InvalidArgument(text::Where(source, number),
                            "issue: expected file, line, end line, repaired|dropped, text "
                            "separated by tabs");
    }
    rec->issues.push_back({std::string(f[0]), static_cast<int>(line), static_cast<int>(end),
                           std::string(f[4]),
                           f[3] == "repaired" ? IssueAction::kRepaired : IssueAction::kDropped});
  } else {
    rec->notes.push_back("metadata key '" + key + "' ignored");
  }
}

}  // namespace

Recording ParseRecordingCsv(std::string_view text_in, const std::string& source) {
  const std::vector<std::string_view> lines = text::SplitLines(text_in);
  Recording rec;
  std::size_t header = 0;
  for (; header < lines.size(); ++header) {
    const std::string_view l = text::Trim(lines[header]);
    if (l.empty()) continue;
    if (l.front() != '#') break;
    ParseMetadata(l, static_cast<int>(header) + 1, source, &rec);
  }
  if (header >= lines.size()) {
    throw InvalidArgument(text::Where(source, std::max<int>(1, static_cast<int>(lines.size()))),
                          lines.empty() ? "empty file: expected a header row of column names"
                                        : "expected a header row of column names, got none");
  }
  const int header_line = static_cast<int>(header) + 1;
  const std::vector<std::string_view> names = text::SplitFields(lines[header], ',');
  int time_col = -1, line_col = -1;
  std::vector<Group> groups;
  std::map<std::string, int> seen;
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::string name(text::Trim(names[c]));
    const int column = static_cast<int>(c) + 1;
    if (!seen.emplace(name, column).second) {
      throw InvalidArgument(text::Where(source, header_line, column),
                            "column '" + name + "' repeats column " + std::to_string(seen[name]));
    }
    if (name == "t") {
      time_col = static_cast<int>(c);
      continue;
    }
    if (name == "source_line") {
      line_col = static_cast<int>(c);
      continue;
    }
    bool known = false;
    if (name.rfind("pelvis_", 0) == 0) {
      const std::string rest = name.substr(7);
      for (int i = 0; i < 7; ++i) {
        if (rest == kPelvis[i]) {
          groups[FindOrAdd(groups, GroupType::kPelvis, "pelvis", Side::kLeft, 0, 7)].columns[i] =
              static_cast<int>(c);
          known = true;
        }
      }
    }
    for (Side side : {Side::kLeft, Side::kRight}) {
      const std::string prefix = std::string(SideName(side)) + "_";
      if (known || name.rfind(prefix, 0) != 0) continue;
      const std::string rest = name.substr(prefix.size());
      if (rest.rfind("hand_", 0) == 0 && rest.size() > 5) {
        Group& g = groups[FindOrAdd(groups, GroupType::kHand, prefix + "hand", side, 0, 0)];
        g.columns.push_back(static_cast<int>(c));
        g.joint_names.push_back(rest.substr(5));
        known = true;
      }
      for (int q = 0; q < 4 && !known; ++q) {
        if (rest == std::string("wrist_") + kQuat[q]) {
          groups[FindOrAdd(groups, GroupType::kQuaternion, prefix + "wrist_q", side, 2, 4)].columns[q] =
              static_cast<int>(c);
          known = true;
        }
      }
      for (int p = 0; p < 3 && !known; ++p) {
        for (int a = 0; a < 3 && !known; ++a) {
          if (rest == std::string(kPoints[p]) + "_" + kAxes[a]) {
            groups[FindOrAdd(groups, GroupType::kPoint, prefix + kPoints[p], side, p, 3)].columns[a] =
                static_cast<int>(c);
            known = true;
          }
        }
      }
    }
    if (!known) {
      throw InvalidArgument(text::Where(source, header_line, column),
                            "unknown column '" + name + "'; " + kExpected);
    }
  }
  if (time_col < 0) {
    throw InvalidArgument(text::Where(source, header_line), "expected a column 't' (seconds)");
  }
  for (const Group& g : groups) {
    for (std::size_t i = 0; i < g.columns.size(); ++i) {
      if (g.columns[i] >= 0) continue;
      const std::string component = g.type == GroupType::kPoint        ? kAxes[i]
                                    : g.type == GroupType::kQuaternion ? kQuat[i]
                                                                       : kPelvis[i];
      throw InvalidArgument(text::Where(source, header_line),
                            "column group '" + g.name + "' lacks its component '" + component + "'");
    }
  }

  // Rows: cells as numbers, NaN for empty cells (kept apart in `empty`).
  const std::size_t width = names.size();
  std::vector<std::vector<double>> cells;
  std::vector<std::vector<bool>> empty;
  std::vector<int> csv_lines;
  for (std::size_t i = header + 1; i < lines.size(); ++i) {
    const int line = static_cast<int>(i) + 1;
    if (text::Trim(lines[i]).empty()) continue;
    const std::vector<std::string_view> f = text::SplitFields(lines[i], ',');
    if (f.size() != width) {
      throw InvalidArgument(
          text::Where(source, line),
          "expected " + std::to_string(width) + " fields (as the header), got " + std::to_string(f.size()));
    }
    std::vector<double> row(width, std::nan(""));
    std::vector<bool> blank(width, false);
    for (std::size_t c = 0; c < width; ++c) {
      if (text::Trim(f[c]).empty()) {
        blank[c] = true;
      } else if (!text::ParseDouble(f[c], &row[c])) {
        throw InvalidArgument(text::Where(source, line, static_cast<int>(c) + 1),
                              "column '" + std::string(text::Trim(names[c])) + "': expected a number, got '" +
                                  std::string(f[c]) + "'");
      }
    }
    const double t = row[time_col];
    if (!std::isfinite(t) || (!rec.time.empty() && !(t > rec.time.back()))) {
      throw InvalidArgument(text::Where(source, line, time_col + 1),
                            "expected a finite time stamp greater than the previous one, got '" +
                                std::string(f[time_col]) + "'");
    }
    if (line_col >= 0) {
      const double s = row[line_col];
      if (!std::isfinite(s) || s != std::floor(s) || s < 0) {
        throw InvalidArgument(
            text::Where(source, line, line_col + 1),
            "source_line: expected an integer >= 0, got '" + std::string(f[line_col]) + "'");
      }
      rec.source_line.push_back(static_cast<int>(s));
    } else {
      rec.source_line.push_back(line);
    }
    rec.time.push_back(t);
    csv_lines.push_back(line);
    cells.push_back(std::move(row));
    empty.push_back(std::move(blank));
  }
  if (rec.time.empty()) {
    throw InvalidArgument(text::Where(source, header_line + 1),
                          "expected at least one row after the header, got none");
  }
  if (rec.source.empty()) rec.source = source;
  const std::size_t n = rec.time.size();

  for (const Group& g : groups) {
    std::vector<FrameFault> faults(n);
    for (std::size_t k = 0; k < n; ++k) {
      int blanks = 0;
      bool finite = true;
      for (int c : g.columns) {
        blanks += empty[k][c] ? 1 : 0;
        finite = finite && (empty[k][c] || std::isfinite(cells[k][c]));
      }
      const int size = static_cast<int>(g.columns.size());
      if (blanks == size) {
        faults[k] = {"missing", "", false};
      } else if (blanks > 0) {
        faults[k] = {"incomplete", std::to_string(size - blanks) + " of " + std::to_string(size) + " values"};
      } else if (!finite) {
        faults[k] = {"not finite", ""};
      }
    }
    TrackGroup tg;
    tg.label = g.name;
    auto quaternion = [&](std::size_t k, int first, std::vector<FrameFault>* fs) {
      Eigen::Quaterniond q(cells[k][g.columns[first]], cells[k][g.columns[first + 1]],
                           cells[k][g.columns[first + 2]], cells[k][g.columns[first + 3]]);
      if (!(*fs)[k].kind.empty()) return q;
      const double norm = q.norm();
      if (!(norm > 1e-6)) {
        (*fs)[k] = {"zero quaternion", ""};
      } else if (std::abs(norm - 1.0) > 1e-12) {
        q.coeffs() /= norm;  // normalised on input (DESIGN conventions)
      }
      return q;
    };
    switch (g.type) {
      case GroupType::kPoint: {
        PointTrack& t = PointOf(rec, g.side, g.point);
        ResetPointTrack(t, n);
        for (std::size_t k = 0; k < n; ++k) {
          t.values[k] = {cells[k][g.columns[0]], cells[k][g.columns[1]], cells[k][g.columns[2]]};
        }
        tg.points = {&t};
        break;
      }
      case GroupType::kQuaternion: {
        OrientationTrack& t = rec.arm(g.side).wrist_orientation;
        ResetOrientationTrack(t, n);
        for (std::size_t k = 0; k < n; ++k) t.values[k] = quaternion(k, 0, &faults);
        tg.orientations = {&t};
        break;
      }
      case GroupType::kHand: {
        JointTrack& t = rec.arm(g.side).hand;
        t.present = true;
        t.joint_names = g.joint_names;
        t.angles.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(g.columns.size()));
        t.valid.assign(n, false);
        for (std::size_t k = 0; k < n; ++k) {
          for (std::size_t j = 0; j < g.columns.size(); ++j) t.angles(k, j) = cells[k][g.columns[j]];
        }
        tg.joints = {&t};
        break;
      }
      case GroupType::kPelvis: {
        PoseTrack& t = rec.pelvis;
        t.present = true;
        t.positions.resize(n);
        t.orientations.resize(n);
        t.valid.assign(n, false);
        for (std::size_t k = 0; k < n; ++k) {
          t.positions[k] = {cells[k][g.columns[0]], cells[k][g.columns[1]], cells[k][g.columns[2]]};
          t.orientations[k] = quaternion(k, 3, &faults);
        }
        tg.poses = {&t};
        break;
      }
    }
    RepairGroup(tg, faults, csv_lines, source, GapRepairParams{}, &rec.issues);
  }
  rec.Validate();
  return rec;
}

Recording ReadRecordingCsv(const std::string& data_root, const std::string& relative_path) {
  const std::string path = data_root.empty() ? relative_path : data_root + "/" + relative_path;
  const std::string bytes = ReadFile(path);
  Recording rec = ParseRecordingCsv(bytes, relative_path);
  if (rec.source_sha256.empty()) rec.source_sha256 = Sha256Hex(bytes);
  return rec;
}

void WriteRecordingCsv(const Recording& rec, std::ostream& out) {
  rec.Validate();
  out << "# synergos recording v1 (docs/recordings.md)\n";
  out << "# task: " << OneLine(rec.task) << "\n";
  out << "# subject: " << OneLine(rec.subject) << "\n";
  out << "# trial: " << OneLine(rec.trial) << "\n";
  out << "# source: " << OneLine(rec.source) << "\n";
  out << "# source_sha256: " << OneLine(rec.source_sha256) << "\n";
  out << "# rate_hz: " << text::Exact(rec.rate_hz) << "\n";
  out << "# source_frame: " << OneLine(rec.frame.source_frame) << "\n";
  out << "# canonical_frame: " << OneLine(rec.frame.canonical_frame) << "\n";
  out << "# frame_rule: " << OneLine(rec.frame.rule) << "\n";
  out << "# source_units_to_metres: " << text::Exact(rec.frame.source_units_to_metres) << "\n";
  out << "# canonical_from_source:";
  for (int i = 0; i < 12; ++i) {
    out << " " << text::Exact(rec.frame.canonical_from_source.matrix()(i / 4, i % 4));
  }
  out << "\n";
  for (const std::string& note : rec.notes) out << "# note: " << OneLine(note) << "\n";
  for (const Issue& i : rec.issues) {
    out << "# issue: " << OneLine(i.file) << "\t" << i.line << "\t" << i.end_line << "\t"
        << IssueActionName(i.action) << "\t" << OneLine(i.what) << "\n";
  }
  // Columns: a writer per column, so header and rows cannot disagree.
  std::vector<std::string> header = {"t", "source_line"};
  std::vector<std::function<std::string(std::size_t)>> cell = {
      [&](std::size_t k) { return text::Exact(rec.time[k]); },
      [&](std::size_t k) { return std::to_string(rec.source_line[k]); }};
  auto value = [](bool valid, double v) { return valid ? text::Exact(v) : std::string(); };
  for (Side side : {Side::kLeft, Side::kRight}) {
    const ArmTracks& arm = rec.arm(side);
    const std::string prefix = std::string(SideName(side)) + "_";
    const PointTrack* points[3] = {&arm.shoulder, &arm.elbow, &arm.wrist};
    for (int p = 0; p < 3; ++p) {
      if (!points[p]->present) continue;
      for (int a = 0; a < 3; ++a) {
        header.push_back(prefix + kPoints[p] + "_" + kAxes[a]);
        const PointTrack* t = points[p];
        cell.push_back([t, a, value](std::size_t k) { return value(t->valid[k], t->values[k](a)); });
      }
    }
    if (arm.wrist_orientation.present) {
      const OrientationTrack* t = &arm.wrist_orientation;
      for (int q = 0; q < 4; ++q) {
        header.push_back(prefix + "wrist_" + kQuat[q]);
        cell.push_back([t, q, value](std::size_t k) {
          const Eigen::Quaterniond& v = t->values[k];
          const double c[4] = {v.w(), v.x(), v.y(), v.z()};
          return value(t->valid[k], c[q]);
        });
      }
    }
    if (arm.hand.present) {
      const JointTrack* t = &arm.hand;
      for (std::size_t j = 0; j < t->joint_names.size(); ++j) {
        header.push_back(prefix + "hand_" + t->joint_names[j]);
        cell.push_back([t, j, value](std::size_t k) {
          return value(t->valid[k], t->angles(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j)));
        });
      }
    }
  }
  if (rec.pelvis.present) {
    const PoseTrack* t = &rec.pelvis;
    for (int i = 0; i < 7; ++i) {
      header.push_back(std::string("pelvis_") + kPelvis[i]);
      cell.push_back([t, i, value](std::size_t k) {
        const Eigen::Vector3d& p = t->positions[k];
        const Eigen::Quaterniond& q = t->orientations[k];
        const double c[7] = {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()};
        return value(t->valid[k], c[i]);
      });
    }
  }
  for (std::size_t c = 0; c < header.size(); ++c) out << (c ? "," : "") << header[c];
  out << "\n";
  for (std::size_t k = 0; k < rec.frame_count(); ++k) {
    for (std::size_t c = 0; c < cell.size(); ++c) out << (c ? "," : "") << cell[c](k);
    out << "\n";
  }
}

void WriteRecordingCsvFile(const Recording& recording, const std::string& path) {
  std::ostringstream text;
  WriteRecordingCsv(recording, text);
  const std::string temp = path + ".tmp";
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out << text.str();
    out.flush();
    if (!out) throw InvalidArgument(path, "cannot write the temporary file '" + temp + "'");
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    std::remove(temp.c_str());
    throw InvalidArgument(path, "cannot rename '" + temp + "' into place");
  }
}

}  // namespace synergos::demo
