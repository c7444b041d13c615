#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "tests/bench/bench.h"

namespace synergos::bench {
namespace {
struct Suite {
  std::string summary;
  SuiteFn fn;
};
std::map<std::string, Suite>& Suites() {
  static std::map<std::string, Suite> suites;
  return suites;
}
}  // namespace

bool RegisterSuite(const std::string& name, const std::string& summary, SuiteFn fn) {
  Suites()[name] = Suite{summary, std::move(fn)};
  return true;
}

void Metric(const std::string& name, double value, const std::string& unit) {
  if (unit.empty()) {
    std::printf("%s: %.6g\n", name.c_str(), value);
  } else {
    std::printf("%s: %.6g %s\n", name.c_str(), value, unit.c_str());
  }
  std::fflush(stdout);
}

double MedianSecondsPerCall(const std::function<void()>& fn, int calls, int repeats) {
  std::vector<double> times;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < calls; ++i) fn();
    const auto t1 = std::chrono::steady_clock::now();
    times.push_back(std::chrono::duration<double>(t1 - t0).count() / calls);
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

}  // namespace synergos::bench

int main(int argc, char** argv) {
  using synergos::bench::Suites;
  auto usage = [] {
    std::printf("usage: synergos-bench SUITE [ARGS...]\n\nsuites:\n");
    for (const auto& [name, suite] : Suites()) std::printf("  %-12s %s\n", name.c_str(), suite.summary.c_str());
  };
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    usage();
    return argc < 2 ? 2 : 0;
  }
  const auto it = Suites().find(argv[1]);
  if (it == Suites().end()) {
    std::fprintf(stderr, "synergos-bench: unknown suite '%s'\n", argv[1]);
    usage();
    return 2;
  }
  return it->second.fn(std::vector<std::string>(argv + 2, argv + argc));
}
