#include "tests/bench/experiment_log.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>

namespace synergos::bench {

namespace {

constexpr PropInfo kInfo[] = {
    {"time", "REAL"},
    {"solved", "BOOLEAN"},
    {"planning_status", "ENUM"},
    {"sampling_time", "REAL"},
    {"query_time", "REAL"},
    {"search_time", "REAL"},
    {"time_first_solution", "REAL"},
    {"iterations", "INTEGER"},
    {"graph_states", "INTEGER"},
    {"collision_checks", "INTEGER"},
    {"solution_length", "REAL"},
    {"fraction_in_box", "REAL"},
    {"human_likeness", "REAL"},
    {"upstream_criterion", "REAL"},
    {"valid_motion_rate", "REAL"},
    {"cost", "REAL"},
    {"unit_cost", "REAL"},
    {"demonstration_distance", "REAL"},
    {"valid_queries", "INTEGER"},
};
static_assert(sizeof(kInfo) / sizeof(kInfo[0]) == static_cast<int>(Prop::kCount), "one entry per Prop");

// Report column headers and how a value is printed.
struct Column {
  const char* header;
  double scale;
  const char* unit;
  int digits;
};
Column ColumnOf(Prop p) {
  switch (p) {
    case Prop::kTime:
      return {"time", 1e3, "ms", 3};
    case Prop::kSamplingTime:
      return {"sampling", 1e3, "ms", 3};
    case Prop::kQueryTime:
      return {"query proc.", 1e3, "ms", 3};
    case Prop::kSearchTime:
      return {"search", 1e3, "ms", 3};
    case Prop::kFirstSolutionTime:
      return {"first solution", 1e3, "ms", 3};
    case Prop::kIterations:
      return {"iterations", 1, "", 4};
    case Prop::kTreeNodes:
      return {"tree nodes", 1, "", 4};
    case Prop::kCollisionChecks:
      return {"collision checks", 1, "", 4};
    case Prop::kLength:
      return {"length", 1, "rad", 4};
    case Prop::kFractionInBox:
      return {"in B_k", 100, "%", 3};
    case Prop::kHumanLikeness:
      return {"H", 1, "", 3};
    case Prop::kUpstream:
      return {"U", 1, "", 3};
    case Prop::kValidMotionRate:
      return {"valid motions", 100, "%", 3};
    case Prop::kCost:
      return {"cost", 1, "", 4};
    case Prop::kUnitCost:
      return {"unit cost", 1, "", 3};
    case Prop::kDemoDistance:
      return {"dist. to demos", 1, "rad", 3};
    case Prop::kValidQueries:
      return {"valid queries", 1, "", 3};
    default:
      return {kInfo[static_cast<int>(p)].name, 1, "", 4};
  }
}

std::string Num(double v, int digits) {
  if (std::isnan(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string LogValue(Prop p, double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return "inf";
  const std::string type = kInfo[static_cast<int>(p)].type;
  char buf[64];
  if (type == "REAL") {
    std::snprintf(buf, sizeof buf, "%.9g", v);
  } else {
    std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(std::llround(v)));
  }
  return buf;
}

std::string OneLine(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

}  // namespace

const PropInfo& Info(Prop p) {
  return kInfo[static_cast<int>(p)];
}

const std::vector<std::string>& StatusNames() {
  static const std::vector<std::string> names = {
      "solved", "timeout", "cancelled", "invalid start", "invalid goal", "no valid query", "not solved"};
  return names;
}

double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double x = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(x));
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (x - static_cast<double>(i)) * (v[i + 1] - v[i]);
}

Summary Summarise(const PlannerRecord& p, Prop prop, bool solved_only) {
  std::vector<double> v;
  for (const RunRecord& r : p.runs) {
    if (solved_only && !(r[Prop::kSolved] > 0.5)) continue;
    if (!std::isnan(r[prop])) v.push_back(r[prop]);
  }
  Summary s;
  s.count = static_cast<int>(v.size());
  if (v.empty()) return s;
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  s.median = Quantile(v, 0.5);
  s.p10 = Quantile(v, 0.1);
  s.p90 = Quantile(v, 0.9);
  return s;
}

double SuccessRate(const PlannerRecord& p) {
  if (p.runs.empty()) return kMissing;
  int solved = 0;
  for (const RunRecord& r : p.runs) solved += r[Prop::kSolved] > 0.5 ? 1 : 0;
  return static_cast<double>(solved) / static_cast<double>(p.runs.size());
}

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

std::string HostName() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string CpuInfo() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model;
  int cores = 0;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      ++cores;
      if (model.empty()) model = line.substr(line.find(':') + 2);
    }
  }
  if (model.empty()) return "";
  return model + ", " + std::to_string(cores) + " logical cores";
}

void WriteOmplLog(const Experiment& e, std::ostream& out) {
  // ompl::tools::Benchmark::saveResultsToStream (OMPL 1.5), read by ompl_benchmark_statistics.
  out << "synergos version 1\n";
  out << "Experiment " << e.name << "\n";
  out << "0 experiment properties\n";
  out << "Running on " << HostName() << "\n";
  out << "Starting at " << e.date << "\n";
  out << "<<<|\n" << e.setup << (e.setup.empty() || e.setup.back() != '\n' ? "\n" : "") << "|>>>\n";
  out << "<<<|\n" << CpuInfo() << "\n|>>>\n";
  out << e.seed << " is the random seed\n";
  out << e.time_limit_s << " seconds per run\n";
  out << "0 MB per run\n";
  out << e.runs_per_planner << " runs per planner\n";
  out << e.total_seconds << " seconds spent to collect the data\n";
  out << "1 enum type\n";
  out << Info(Prop::kStatus).name;
  for (const std::string& s : StatusNames()) out << "|" << s;
  out << "\n";
  out << e.planners.size() << " planners\n";
  for (const PlannerRecord& p : e.planners) {
    out << p.name << "\n";
    out << p.settings.size() << " common properties\n";
    for (const auto& [k, v] : p.settings) out << k << " = " << OneLine(v) << "\n";
    out << static_cast<int>(Prop::kCount) << " properties for each run\n";
    for (int i = 0; i < static_cast<int>(Prop::kCount); ++i)
      out << kInfo[i].name << " " << kInfo[i].type << "\n";
    out << p.runs.size() << " runs\n";
    for (const RunRecord& r : p.runs) {
      for (int i = 0; i < static_cast<int>(Prop::kCount); ++i)
        out << LogValue(static_cast<Prop>(i), r.values[i]) << "; ";
      out << "\n";
    }
    out << ".\n";
  }
}

void WriteMarkdown(const Experiment& e, std::ostream& out) {
  out << "## " << e.title << "\n\n";
  out << e.setup << (e.setup.empty() || e.setup.back() != '\n' ? "\n" : "") << "\n";
  out << "Runs per configuration: " << e.runs_per_planner << "; time limit " << Num(e.time_limit_s, 4)
      << " s per run; log `" << e.name << ".log`; " << Num(e.total_seconds, 4) << " s to collect.\n\n";
  // Header.
  out << "| configuration | | success | time median [p10, p90] | time mean |";
  for (Prop c : e.columns) {
    const Column col = ColumnOf(c);
    out << " " << col.header << (col.unit[0] ? std::string(" [") + col.unit + "]" : "") << " |";
  }
  if (e.baseline >= 0) out << " time ratio to baseline | checks ratio to baseline |";
  out << "\n| --- | --- | --- | --- | --- |";
  for (std::size_t i = 0; i < e.columns.size(); ++i) out << " --- |";
  if (e.baseline >= 0) out << " --- | --- |";
  out << "\n";
  const PlannerRecord* base = e.baseline >= 0 && e.baseline < static_cast<int>(e.planners.size())
                                  ? &e.planners[static_cast<std::size_t>(e.baseline)]
                                  : nullptr;
  const Column tcol = ColumnOf(Prop::kTime);
  for (const PlannerRecord& p : e.planners) {
    const Summary t = Summarise(p, Prop::kTime, false);
    out << "| " << p.label << " | ours | " << Num(100 * SuccessRate(p), 3) << " % | "
        << Num(t.median * 1e3, 3) << " [" << Num(t.p10 * 1e3, 3) << ", " << Num(t.p90 * 1e3, 3) << "] ms | "
        << Num(t.mean * 1e3, 3) << " ms |";
    for (Prop c : e.columns) {
      const Column col = ColumnOf(c);
      const Summary s = Summarise(p, c, true);
      out << " " << Num(s.mean * col.scale, col.digits) << " |";
    }
    if (base != nullptr) {
      const double bt = Summarise(*base, Prop::kTime, false).median;
      const double bc = Summarise(*base, Prop::kCollisionChecks, false).median;
      const double pc = Summarise(p, Prop::kCollisionChecks, false).median;
      out << " " << Num(t.median > 0 ? bt / t.median : kMissing, 3) << " | "
          << Num(pc > 0 ? bc / pc : kMissing, 3) << " |";
    }
    out << "\n";
    if (!p.thesis.empty()) {
      auto get = [&](Prop q) {
        const auto it = p.thesis.find(q);
        return it == p.thesis.end() ? kMissing : it->second;
      };
      out << "| | thesis | " << Num(100 * get(Prop::kSolved), 3) << " % | – | "
          << Num(get(Prop::kTime) * 1e3, 4) << " ms |";
      for (Prop c : e.columns) {
        const Column col = ColumnOf(c);
        out << " " << Num(get(c) * col.scale, col.digits) << " |";
      }
      if (base != nullptr) {
        const auto bt = base->thesis.find(Prop::kTime);
        const auto bc = base->thesis.find(Prop::kCollisionChecks);
        const double pt = get(Prop::kTime), pc = get(Prop::kCollisionChecks);
        out << " " << Num(bt != base->thesis.end() && pt > 0 ? bt->second / pt : kMissing, 3) << " (mean) | "
            << Num(bc != base->thesis.end() && pc > 0 ? bc->second / pc : kMissing, 3) << " (mean) |";
      }
      out << "\n";
    }
  }
  (void)tcol;
  out << "\nTime: over every run (failures count with the time they took); the other columns: mean over the "
         "solved runs. Ratios: baseline median / this median.\n";
  bool any_note = false;
  for (const PlannerRecord& p : e.planners) {
    if (p.note.empty()) continue;
    if (!any_note) out << "\n";
    any_note = true;
    out << "- " << p.label << ": " << p.note << "\n";
  }
  if (!e.findings.empty()) {
    out << "\n";
    for (const std::string& f : e.findings) out << "- " << f << "\n";
  }
  // Statuses of unsolved runs.
  std::ostringstream st;
  for (const PlannerRecord& p : e.planners) {
    std::map<int, int> counts;
    for (const RunRecord& r : p.runs) {
      if (r[Prop::kSolved] > 0.5 || std::isnan(r[Prop::kStatus])) continue;
      ++counts[static_cast<int>(r[Prop::kStatus])];
    }
    if (counts.empty()) continue;
    st << "- " << p.label << ":";
    for (const auto& [k, n] : counts) {
      st << " " << n << " × "
         << (k >= 0 && k < static_cast<int>(StatusNames().size()) ? StatusNames()[k] : "?");
    }
    st << "\n";
  }
  if (!st.str().empty()) out << "\nUnsolved runs by status:\n\n" << st.str();
  out << "\n";
}

}  // namespace synergos::bench
