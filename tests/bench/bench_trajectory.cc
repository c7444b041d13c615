// synergos-bench trajectory: time parameterisation of 12-joint paths (the `arms` group, MADAR limits)
// of 5, 50 and 500 waypoints with the time-optimal profile (Kunz & Stilman), the jerk-limited profile
// and a trivial baseline measured in this process: a rest-to-rest trapezoid on every straight segment
// (the per-segment closed form, no blending). Also sampling at 500 Hz and the validation gate on the
// 50-waypoint stream, and the duration ratios that show what blending buys. Argument: the robots folder
// (default $SYNERGOS_ROBOTS_DIR, else ./robots).

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "core/robot/robot_model.h"
#include "core/trajectory/sampling.h"
#include "core/trajectory/trajectory.h"
#include "core/trajectory/validate.h"
#include "tests/bench/bench.h"

namespace synergos::bench {
/// The streaming part of the suite (bench_trajectory_stream.cc).
int RunStreamJitterBench(const std::vector<std::string>& args);
}  // namespace synergos::bench

namespace {

using synergos::trajectory::Profile;
using synergos::trajectory::TrajectoryJoint;

// Duration of the baseline: a trapezoid (or triangle) from rest to rest along each straight segment,
// limited by the tightest joint along its direction.
double TrapezoidBaselineDuration(const std::vector<Eigen::VectorXd>& w,
                                 const std::vector<TrajectoryJoint>& joints) {
  double total = 0.0;
  for (std::size_t i = 1; i < w.size(); ++i) {
    const Eigen::VectorXd d = w[i] - w[i - 1];
    const double len = d.norm();
    if (len <= 0.0) continue;
    double v = 1e300, a = 1e300;
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const double u = std::abs(d[static_cast<Eigen::Index>(j)]) / len;
      if (u < 1e-15) continue;
      v = std::min(v, joints[j].max_velocity / u);
      a = std::min(a, joints[j].max_acceleration / u);
    }
    total += len >= v * v / a ? len / v + v / a : 2.0 * std::sqrt(len / a);
  }
  return total;
}

std::vector<Eigen::VectorXd> Waypoints(const std::vector<TrajectoryJoint>& joints, int count,
                                       std::mt19937_64& rng) {
  // A random walk with steps of up to ±0.5 rad per joint: a planner's shortcut path rather than
  // uniformly random configurations.
  std::uniform_real_distribution<double> step(-0.5, 0.5);
  std::vector<Eigen::VectorXd> w;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(joints.size()));
  for (int i = 0; i < count; ++i) {
    for (Eigen::Index j = 0; j < q.size(); ++j) {
      const TrajectoryJoint& jt = joints[static_cast<std::size_t>(j)];
      q[j] = std::clamp(q[j] + step(rng), jt.lower, jt.upper);
    }
    w.push_back(q);
  }
  return w;
}

struct BenchSetup {
  synergos::robot::RobotModelPtr model;
  std::vector<TrajectoryJoint> joints;  // the 12-joint `arms` group
};

BenchSetup LoadSetup(const std::vector<std::string>& args) {
  std::string robots = "robots";
  if (const char* env = std::getenv("SYNERGOS_ROBOTS_DIR")) robots = env;
  if (!args.empty()) robots = args[0];
  BenchSetup setup;
  setup.model =
      synergos::robot::RobotModel::Load(robots + "/madar/madar.urdf", robots + "/madar/madar.groups.xml");
  setup.joints = synergos::trajectory::JointsOfGroup(*setup.model, "arms");
  return setup;
}

// Parameterisation time of 12-joint paths of 5, 50 and 500 waypoints: the time-optimal profile (1 ms
// phase-plane step, 1 mrad deviation), the jerk-limited one, and the per-segment trapezoid baseline in
// this process; with the durations and the time-optimal profile's switching points. The 50-waypoint
// trajectory is handed to BenchSamplingAndGate.
synergos::trajectory::Trajectory BenchParameterization(const BenchSetup& setup,
                                                       std::vector<Eigen::VectorXd>* w50) {
  const auto& joints = setup.joints;
  std::mt19937_64 rng(5);
  synergos::trajectory::TimeParameterizationParams optimal;
  synergos::trajectory::TimeParameterizationParams jerk;
  jerk.profile = Profile::kJerkLimited;
  synergos::trajectory::Trajectory traj50;
  for (int count : {5, 50, 500}) {
    const auto w = Waypoints(joints, count, rng);
    const int calls = count >= 500 ? 3 : (count >= 50 ? 20 : 200);
    synergos::trajectory::Trajectory last;
    const double t_opt = synergos::bench::MedianSecondsPerCall(
        [&] {
          last = synergos::trajectory::Parameterize(w, joints, optimal);
          synergos::bench::DoNotOptimize(last.duration());
        },
        calls);
    const synergos::trajectory::Trajectory opt = last;
    const double t_jerk = synergos::bench::MedianSecondsPerCall(
        [&] {
          last = synergos::trajectory::Parameterize(w, joints, jerk);
          synergos::bench::DoNotOptimize(last.duration());
        },
        calls);
    const synergos::trajectory::Trajectory smooth = last;
    double base_duration = 0.0;
    const double t_base = synergos::bench::MedianSecondsPerCall(
        [&] {
          base_duration = TrapezoidBaselineDuration(w, joints);
          synergos::bench::DoNotOptimize(base_duration);
        },
        calls * 50);
    const std::string p = "arms_" + std::to_string(count) + "wp_";
    synergos::bench::Metric(p + "time_optimal_ms", t_opt * 1e3, "ms");
    synergos::bench::Metric(p + "time_optimal_ms_per_trajectory_s", t_opt * 1e3 / opt.duration(), "ms/s");
    synergos::bench::Metric(p + "jerk_limited_ms", t_jerk * 1e3, "ms");
    synergos::bench::Metric(p + "trapezoid_baseline_ms", t_base * 1e3, "ms");
    synergos::bench::Metric(p + "time_optimal_over_jerk_limited_time_ratio", t_opt / t_jerk);
    synergos::bench::Metric(p + "time_optimal_over_baseline_time_ratio", t_opt / t_base);
    synergos::bench::Metric(p + "time_optimal_duration_s", opt.duration(), "s");
    synergos::bench::Metric(p + "intervals", static_cast<double>(opt.stats().intervals));
    synergos::bench::Metric(p + "switching_points", opt.stats().switching_points);
    synergos::bench::Metric(p + "lowered_switching_points", opt.stats().lowered_switching_points);
    synergos::bench::Metric(p + "limit_stretch", opt.stats().limit_stretch);
    synergos::bench::Metric(p + "time_optimal_over_baseline_duration_ratio", opt.duration() / base_duration);
    synergos::bench::Metric(p + "jerk_limited_over_baseline_duration_ratio",
                            smooth.duration() / base_duration);
    if (count == 50) {
      traj50 = opt;
      *w50 = w;
    }
  }
  return traj50;
}

// Sampling at 500 Hz (what one e-Series controller receives) and the validation gate on that stream,
// with the parameterisation time of the same path as a ratio.
void BenchSamplingAndGate(const BenchSetup& setup, const synergos::trajectory::Trajectory& opt,
                          const std::vector<Eigen::VectorXd>& w) {
  const std::string p = "arms_50wp_";
  synergos::trajectory::SampledTrajectory s;
  const double t_sample = synergos::bench::MedianSecondsPerCall(
      [&] {
        s = synergos::trajectory::Sample(opt, 500.0);
        synergos::bench::DoNotOptimize(s.points.size());
      },
      5);
  synergos::trajectory::ValidationReport report;
  const double t_gate = synergos::bench::MedianSecondsPerCall(
      [&] {
        report = synergos::trajectory::ValidateTrajectory(s, setup.joints, w.front());
        synergos::bench::DoNotOptimize(report.violations.size());
      },
      5);
  const double t_opt = synergos::bench::MedianSecondsPerCall(
      [&] {
        const auto again = synergos::trajectory::Parameterize(w, setup.joints);
        synergos::bench::DoNotOptimize(again.duration());
      },
      5);
  synergos::bench::Metric(p + "sample_500hz_points", static_cast<double>(s.points.size()));
  synergos::bench::Metric(p + "sample_500hz_ms", t_sample * 1e3, "ms");
  synergos::bench::Metric(p + "sample_500hz_ns_per_point",
                          t_sample * 1e9 / static_cast<double>(s.points.size()), "ns");
  synergos::bench::Metric(p + "gate_ms", t_gate * 1e3, "ms");
  synergos::bench::Metric(p + "gate_ok", report.ok() ? 1.0 : 0.0);
  synergos::bench::Metric(p + "parameterize_over_sample_time_ratio", t_opt / t_sample);
}

int RunTrajectoryBench(const std::vector<std::string>& args) {
  const BenchSetup setup = LoadSetup(args);
  std::vector<Eigen::VectorXd> w50;
  const synergos::trajectory::Trajectory traj50 = BenchParameterization(setup, &w50);
  BenchSamplingAndGate(setup, traj50, w50);
  // Stream jitter of the Execution service at 500 Hz (bench_trajectory_stream.cc).
  return synergos::bench::RunStreamJitterBench(args);
}

}  // namespace

SYNERGOS_BENCH_SUITE("trajectory",
                     "time parameterisation (time-optimal, jerk-limited, trapezoid baseline), "
                     "500 Hz sampling and the gate, 12 joints",
                     RunTrajectoryBench);
