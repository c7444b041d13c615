#include "core/demo/gap_repair.h"

#include <algorithm>

namespace synergos::demo {

namespace {

bool Bridgeable(const TrackGroup& group, std::size_t before, std::size_t after, int run,
                const GapRepairParams& params) {
  if (run > params.max_gap_frames) return false;
  const double limit = params.max_bridge_m + params.bridge_slack_m_per_frame * run;
  for (const PointTrack* t : group.points) {
    if ((t->values[after] - t->values[before]).norm() > limit) return false;
  }
  for (const PoseTrack* t : group.poses) {
    if ((t->positions[after] - t->positions[before]).norm() > limit) return false;
  }
  return true;
}

void ReportRun(const TrackGroup& group, const std::vector<FrameFault>& faults,
               const std::vector<int>& source_line, const std::string& file, std::size_t first,
               std::size_t last, IssueAction action, std::vector<Issue>* issues) {
  std::size_t start = first;
  while (start <= last) {
    std::size_t end = start;
    while (end < last && faults[end + 1].kind == faults[start].kind) ++end;
    if (!faults[start].report) {
      start = end + 1;
      continue;
    }
    Issue issue;
    issue.file = file;
    issue.line = source_line[start];
    issue.end_line = source_line[end];
    issue.what = group.label + ": " + faults[start].kind;
    if (!faults[start].detail.empty()) issue.what += " (" + faults[start].detail + ")";
    if (end > start) issue.what += ", " + std::to_string(end - start + 1) + " frames";
    issue.action = action;
    issues->push_back(std::move(issue));
    start = end + 1;
  }
}

}  // namespace

void RepairGroup(const TrackGroup& group, const std::vector<FrameFault>& faults,
                 const std::vector<int>& source_line, const std::string& file, const GapRepairParams& params,
                 std::vector<Issue>* issues) {
  const std::size_t n = faults.size();
  for (std::size_t k = 0; k < n; ++k) {
    const bool ok = faults[k].kind.empty();
    for (PointTrack* t : group.points) {
      t->valid[k] = ok;
      if (!ok) t->values[k] = NanVector();
    }
    for (OrientationTrack* t : group.orientations) {
      t->valid[k] = ok;
      if (!ok) t->values[k] = NanQuaternion();
    }
    for (JointTrack* t : group.joints) {
      t->valid[k] = ok;
      if (!ok) t->angles.row(k).setConstant(NanVector()(0));
    }
    for (PoseTrack* t : group.poses) {
      t->valid[k] = ok;
      if (!ok) {
        t->positions[k] = NanVector();
        t->orientations[k] = NanQuaternion();
      }
    }
  }
  std::size_t i = 0;
  while (i < n) {
    if (faults[i].kind.empty()) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < n && !faults[j + 1].kind.empty()) ++j;
    const int run = static_cast<int>(j - i + 1);
    const bool repair = i > 0 && j + 1 < n && Bridgeable(group, i - 1, j + 1, run, params);
    if (repair) {
      const std::size_t a = i - 1;
      const std::size_t b = j + 1;
      for (std::size_t k = i; k <= j; ++k) {
        const double s = static_cast<double>(k - a) / static_cast<double>(b - a);
        for (PointTrack* t : group.points) {
          t->values[k] = (1.0 - s) * t->values[a] + s * t->values[b];
          t->valid[k] = true;
        }
        for (OrientationTrack* t : group.orientations) {
          t->values[k] = t->values[a].slerp(s, t->values[b]).normalized();
          t->valid[k] = true;
        }
        for (JointTrack* t : group.joints) {
          t->angles.row(k) = (1.0 - s) * t->angles.row(a) + s * t->angles.row(b);
          t->valid[k] = true;
        }
        for (PoseTrack* t : group.poses) {
          t->positions[k] = (1.0 - s) * t->positions[a] + s * t->positions[b];
          t->orientations[k] = t->orientations[a].slerp(s, t->orientations[b]).normalized();
          t->valid[k] = true;
        }
      }
    }
    ReportRun(group, faults, source_line, file, i, j, repair ? IssueAction::kRepaired : IssueAction::kDropped,
              issues);
    i = j + 1;
  }
}

}  // namespace synergos::demo
