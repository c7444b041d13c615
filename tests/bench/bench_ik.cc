// synergos-bench ik: time per call of the UR5 DH forward kinematics and of the closed-form inverse
// kinematics, and their ratio (both measured in this process).

#include <random>
#include <string>
#include <vector>

#include "core/common/angles.h"
#include "core/ik/ur5.h"
#include "tests/bench/bench.h"

namespace {

using synergos::ik::Vector6d;

int RunIkBench(const std::vector<std::string>& args) {
  constexpr int kPoses = 1024;  // Power of two: cycled with a mask.
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> angle(-synergos::kPi, synergos::kPi);
  std::vector<Vector6d> configurations(kPoses);
  std::vector<Eigen::Isometry3d> poses(kPoses);
  for (int i = 0; i < kPoses; ++i) {
    for (int j = 0; j < 6; ++j) configurations[i][j] = angle(rng);
    poses[i] = synergos::ik::Ur5ForwardKinematics(configurations[i]);
  }

  size_t next = 0;
  const double fk = synergos::bench::MedianSecondsPerCall(
      [&] {
        const Eigen::Isometry3d t = synergos::ik::Ur5ForwardKinematics(configurations[next++ & (kPoses - 1)]);
        synergos::bench::DoNotOptimize(t.translation().x());
      },
      200000);
  size_t solutions = 0;
  const double ik = synergos::bench::MedianSecondsPerCall(
      [&] {
        const synergos::ik::Ur5IkResult r = synergos::ik::SolveUr5Ik(poses[next++ & (kPoses - 1)]);
        solutions += r.solutions.size();
        synergos::bench::DoNotOptimize(solutions);
      },
      50000);
  synergos::bench::Metric("ur5_dh_fk_ns_per_call", fk * 1e9);
  synergos::bench::Metric("ur5_ik_ns_per_call", ik * 1e9);
  synergos::bench::Metric("ur5_ik_over_fk_ratio", ik / fk);
  return 0;
}

}  // namespace

SYNERGOS_BENCH_SUITE("ik", "UR5 FK/IK time per call", RunIkBench);
