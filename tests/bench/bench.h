#pragma once
// synergos-bench: one binary, one suite per area (`synergos-bench collision`, `... synergy`).
// Each suite prints `metric: value` lines; where a figure is compared it prints the ratio to a
// baseline measured in the same process, because these machines are noisy.

#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace synergos::bench {

using SuiteFn = std::function<int(const std::vector<std::string>& args)>;

/// Registers a suite at static-initialisation time; see SYNERGOS_BENCH_SUITE.
bool RegisterSuite(const std::string& name, const std::string& summary, SuiteFn fn);

/// Prints `name: value unit`.
void Metric(const std::string& name, double value, const std::string& unit = "");

/// Median wall time in seconds of one call of `fn`, over `repeats` batches of `calls` calls each.
double MedianSecondsPerCall(const std::function<void()>& fn, int calls, int repeats = 5);

/// Keeps the optimiser from removing a computation.
template <typename T>
inline void DoNotOptimize(const T& value) {
  asm volatile("" : : "r,m"(value) : "memory");
}

}  // namespace synergos::bench

#define SYNERGOS_BENCH_SUITE(name, summary, fn) \
  static const bool synergos_bench_registered_##fn = ::synergos::bench::RegisterSuite(name, summary, fn)
