#pragma once
// Experiment records of `synergos-bench thesis` (docs/experiments.md): one Experiment per thesis
// table cell group, one PlannerRecord per planner configuration (a column of the thesis's table),
// one run per row. Written as
//  - an OMPL benchmark log (the text format of ompl::tools::Benchmark::saveResultsToStream, which
//    Debian's `ompl_benchmark_statistics` turns into its SQLite database), and
//  - a markdown section: the thesis's columns (success rate, planning time, ...), our figures
//    beside the thesis's, and ratios to the baseline configuration.

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace synergos::bench {

inline constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

/// Run properties, in log column order. Units: seconds, rad, fractions in [0, 1]. A value that does
/// not apply to a planner is kMissing (written `nan`, read as NULL).
enum class Prop {
  kTime,               ///< planning time as the caller waits: sampling + query procedure + race, s
  kSolved,             ///< 1 when a path was returned
  kStatus,             ///< PlanningStatus (enum `planning_status`)
  kSamplingTime,       ///< task-set sampling (IK of the sampled object poses), s
  kQueryTime,          ///< the query procedure (PlanningResult::query_seconds), s
  kSearchTime,         ///< the race (PlanningResult::search_seconds), s
  kFirstSolutionTime,  ///< anytime planners: the winner's first solution, s
  kIterations,         ///< of the winner
  kTreeNodes,          ///< of the winner
  kCollisionChecks,    ///< all instances and the query procedure
  kLength,             ///< Σ over segments of Σ |Δq_j|, rad (the thesis's solution length)
  kFractionInBox,      ///< share of the path in B_k (sampled at the motion resolution)
  kHumanLikeness,      ///< H (Eq 3.34) against the reference first-order field
  kUpstream,           ///< U (Eq 4.13) against the reference vector field
  kValidMotionRate,    ///< winner: valid / checked motions
  kCost,               ///< anytime planners: the objective's cost of the path
  kUnitCost,           ///< cost / length
  kDemoDistance,       ///< HD-RRT*: mean distance to the nearest demonstration, rad
  kValidQueries,       ///< queries collected by the query procedure (<= N_c)
  kCount
};

struct PropInfo {
  const char* name;  ///< log column (no spaces)
  const char* type;  ///< REAL, INTEGER, BOOLEAN, ENUM
};
const PropInfo& Info(Prop p);

/// The `planning_status` enum of the log (PlanningStatus order).
const std::vector<std::string>& StatusNames();

struct RunRecord {
  double values[static_cast<int>(Prop::kCount)];
  RunRecord() {
    for (double& v : values) v = kMissing;
  }
  double& operator[](Prop p) { return values[static_cast<int>(p)]; }
  double operator[](Prop p) const { return values[static_cast<int>(p)]; }
};

/// Thesis figures of one configuration (averages over 100 runs), where the thesis gives them.
using ThesisFigures = std::map<Prop, double>;

struct PlannerRecord {
  std::string name;   ///< log planner name, e.g. "geometric_ZOS-RRTConnect_assembly"
  std::string label;  ///< table label, e.g. "Assembly synergies (ZOS, k = 7)"
  std::vector<std::pair<std::string, std::string>> settings;  ///< planner properties of the log
  std::vector<RunRecord> runs;
  ThesisFigures thesis;
  std::string note;  ///< shown under the table when not empty
};

struct Experiment {
  std::string name;   ///< log experiment name and file stem, e.g. "table4_2_assembly"
  std::string title;  ///< markdown heading
  std::string setup;  ///< multi-line description (log setup block and report text)
  double time_limit_s = 0.0;
  int runs_per_planner = 0;
  std::uint64_t seed = 0;
  double total_seconds = 0.0;
  std::string date;           ///< "YYYY-MM-DD HH:MM:SS UTC" of the start
  std::vector<Prop> columns;  ///< report columns (the log always has every property)
  int baseline = 0;           ///< index of the configuration the ratios refer to; -1 = none
  std::vector<PlannerRecord> planners;
  std::vector<std::string> findings;  ///< report bullet points (direction checks, known limits)
};

/// Writes `e` in the OMPL benchmark log format.
void WriteOmplLog(const Experiment& e, std::ostream& out);

/// Writes `e` as a markdown section.
void WriteMarkdown(const Experiment& e, std::ostream& out);

/// Summary statistics of one property over the runs of a configuration.
struct Summary {
  int count = 0;  ///< runs with a value
  double mean = kMissing, median = kMissing, p10 = kMissing, p90 = kMissing;
};
/// Over every run (`solved_only` false) or the solved runs only.
Summary Summarise(const PlannerRecord& p, Prop prop, bool solved_only);
double SuccessRate(const PlannerRecord& p);

/// Quantile q in [0, 1] (linear interpolation) of a non-empty vector.
double Quantile(std::vector<double> v, double q);

/// "2026-01-31 12:00:00 UTC".
std::string UtcNow();
/// Host name and the CPU model line of /proc/cpuinfo (empty when unknown).
std::string HostName();
std::string CpuInfo();

}  // namespace synergos::bench
