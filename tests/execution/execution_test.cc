// core/execution: the state machine, the stop profile (limits by finite differences), timed
// trajectories, supervision and start-time coordination.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/common/error.h"
#include "core/execution/execution_state.h"
#include "core/execution/start_sync.h"
#include "core/execution/stop_profile.h"
#include "core/execution/supervision.h"
#include "core/execution/timed_trajectory.h"

namespace synergos::execution {
namespace {

using trajectory::TrajectoryJoint;
using trajectory::TrajectoryPoint;

std::vector<TrajectoryJoint> Joints(int n, double v = 3.15, double a = 10.0) {
  std::vector<TrajectoryJoint> joints;
  for (int i = 0; i < n; ++i) {
    TrajectoryJoint j;
    j.name = "j" + std::to_string(i);
    j.lower = -6.28;
    j.upper = 6.28;
    j.max_velocity = v + 0.5 * i;
    j.max_acceleration = a + i;
    joints.push_back(j);
  }
  return joints;
}

TEST(ExecutionState, TransitionsAndFirstFaultWins) {
  ExecutionStateMachine m;
  EXPECT_EQ(m.state(), ExecutionState::kQueued);
  EXPECT_FALSE(m.Succeed(1.0));  // not running yet
  EXPECT_TRUE(m.Start());
  EXPECT_FALSE(m.Start());
  EXPECT_TRUE(m.Abort(2.0, "heartbeat", 2.5));
  EXPECT_EQ(m.state(), ExecutionState::kAborted);
  EXPECT_FALSE(m.Stop(2.1, "stop requested", 3.0));
  EXPECT_EQ(m.reason(), "heartbeat");
  EXPECT_DOUBLE_EQ(m.end_time(), 2.0);
  EXPECT_FALSE(m.Settled(2.4));
  EXPECT_TRUE(m.Settled(2.5));
  EXPECT_STREQ(StateName(m.state()), "ABORTED");

  ExecutionStateMachine queued;
  EXPECT_TRUE(queued.Stop(1.0, "stop requested", 0.5));  // settle never before the end
  EXPECT_DOUBLE_EQ(queued.settle_time(), 1.0);
  EXPECT_FALSE(queued.Start());

  ExecutionStateMachine ok;
  ok.Start();
  EXPECT_TRUE(ok.Succeed(4.0));
  EXPECT_TRUE(ok.Settled(4.0));
  EXPECT_TRUE(ok.reason().empty());
}

TEST(StopProfile, EveryJointRestsTogetherWithinLimitsByFiniteDifferences) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 12;
    const auto joints = Joints(n);
    Eigen::VectorXd q(n), v(n);
    for (int j = 0; j < n; ++j) {
      q[j] = 2.0 * u(rng);
      v[j] = joints[j].max_velocity * u(rng);
    }
    const double scaling = trial % 3 == 0 ? 0.5 : 1.0;
    const double t0 = 100.0 + 0.0013 * trial;
    const StopProfile stop = MakeStopProfile(t0, q, v, joints, scaling);
    std::vector<Eigen::Index> columns;
    for (int j = 0; j < n; ++j) columns.push_back(j);
    const double rate = trial % 2 ? 500.0 : 125.0;
    const auto points = SampleStop(stop, 99.9, rate, columns);
    ASSERT_GE(points.size(), 1u);
    EXPECT_GE(points.front().time, t0 - 1e-9);
    EXPECT_LE(points.front().time, t0 + 1.0 / rate + 1e-9);
    EXPECT_NEAR(points.back().time, stop.end_time(), 1e-9);
    EXPECT_LT(points.back().velocity.cwiseAbs().maxCoeff(), 1e-12);
    // Finite differences of the samples, prefixed by the commanded state at the start.
    std::vector<double> times{t0};
    std::vector<Eigen::VectorXd> pos{q};
    for (const auto& p : points) {
      if (p.time > times.back() + 1e-12) {
        times.push_back(p.time);
        pos.push_back(p.position);
      }
    }
    for (std::size_t k = 1; k < pos.size(); ++k) {
      const double dt = times[k] - times[k - 1];
      for (int j = 0; j < n; ++j) {
        const double vel = (pos[k][j] - pos[k - 1][j]) / dt;
        EXPECT_LE(std::abs(vel), std::abs(v[j]) * (1 + 1e-9) + 1e-9) << "trial " << trial << " joint " << j;
        if (k >= 2) {
          const double dt0 = times[k - 1] - times[k - 2];
          const double acc =
              2.0 * ((pos[k][j] - pos[k - 1][j]) / dt - (pos[k - 1][j] - pos[k - 2][j]) / dt0) / (dt + dt0);
          EXPECT_LE(std::abs(acc), joints[j].max_acceleration * scaling * (1 + 1e-6) + 1e-6)
              << "trial " << trial << " joint " << j;
        }
      }
    }
    // The tightest joint decelerates at exactly its (scaled) limit: the stop is as short as allowed.
    double tightest = 0.0;
    for (int j = 0; j < n; ++j)
      tightest = std::max(tightest, std::abs(v[j]) / (joints[j].max_acceleration * scaling));
    EXPECT_NEAR(stop.duration, tightest, 1e-12);
    // Stopping distance |v| T / 2 along the tangent.
    for (int j = 0; j < n; ++j)
      EXPECT_NEAR(points.back().position[j] - q[j], 0.5 * v[j] * stop.duration, 1e-9);
  }
}

TEST(StopProfile, AtRestIsOnePointAndBadInputNamesTheField) {
  const auto joints = Joints(2);
  const StopProfile stop = MakeStopProfile(5.0, Eigen::Vector2d(0.1, 0.2), Eigen::Vector2d::Zero(), joints);
  EXPECT_EQ(stop.duration, 0.0);
  const auto points = SampleStop(stop, 0.0, 500.0, {0, 1});
  ASSERT_EQ(points.size(), 1u);
  EXPECT_DOUBLE_EQ(points[0].position[1], 0.2);
  try {
    MakeStopProfile(0.0, Eigen::Vector2d(0.0, NAN), Eigen::Vector2d::Zero(), joints);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), "position");
  }
  EXPECT_THROW(MakeStopProfile(0.0, Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero(), joints),
               InvalidArgument);
  EXPECT_THROW(MakeStopProfile(0.0, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), joints, 1.5),
               InvalidArgument);
}

TEST(TimedTrajectory, HermiteReproducesACubicAndSamplesOnTheGrid) {
  // q(t) = t^3 - t on [0, 2], given at 3 points with exact velocities: Hermite is exact for cubics.
  std::vector<TrajectoryPoint> pts;
  for (double t : {0.0, 0.7, 2.0}) {
    TrajectoryPoint p;
    p.time = t;
    p.position = Eigen::VectorXd::Constant(1, t * t * t - t);
    p.velocity = Eigen::VectorXd::Constant(1, 3 * t * t - 1);
    pts.push_back(p);
  }
  TimedTrajectory tt({"a"}, pts);
  const auto s = tt.Sample(125.0);
  ASSERT_EQ(s.points.size(), 251u);  // 0, 1/125, ..., 2.0
  for (const auto& p : s.points) {
    EXPECT_NEAR(p.position[0], p.time * p.time * p.time - p.time, 1e-12);
    if (p.time < 2.0) {
      EXPECT_NEAR(p.velocity[0], 3 * p.time * p.time - 1, 1e-9);
      EXPECT_NEAR(p.acceleration[0], 6 * p.time, 1e-8);
    }
  }
  EXPECT_DOUBLE_EQ(s.points.back().time, 2.0);
  const auto sub = TimedTrajectory({"a", "b"}, {[] {
                                                  TrajectoryPoint p;
                                                  p.position = Eigen::Vector2d(0, 1);
                                                  p.velocity = Eigen::Vector2d::Zero();
                                                  return p;
                                                }(),
                                                [] {
                                                  TrajectoryPoint p;
                                                  p.time = 0.3;
                                                  p.position = Eigen::Vector2d(1, 2);
                                                  p.velocity = Eigen::Vector2d::Zero();
                                                  return p;
                                                }()})
                       .Sample(100.0, {"b"});
  EXPECT_EQ(sub.joint_names, std::vector<std::string>{"b"});
  EXPECT_DOUBLE_EQ(sub.points.back().position[0], 2.0);
  EXPECT_NEAR(sub.points.back().time, 0.3, 1e-12);
}

TEST(TimedTrajectory, RefusesBadPointsNamingTheField) {
  auto point = [](double t, double q) {
    TrajectoryPoint p;
    p.time = t;
    p.position = Eigen::VectorXd::Constant(1, q);
    p.velocity = Eigen::VectorXd::Zero(1);
    return p;
  };
  auto field = [&](std::vector<std::string> names, std::vector<TrajectoryPoint> pts) {
    try {
      TimedTrajectory t(std::move(names), std::move(pts));
    } catch (const InvalidArgument& e) {
      return e.field();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(field({"a"}, {point(0, 0), point(0, 1)}), "trajectory.points[1].time_from_start_s");
  EXPECT_EQ(field({"a"}, {point(0.1, 0), point(1, 1)}), "trajectory.points[0].time_from_start_s");
  EXPECT_EQ(field({"a"}, {point(0, 0), point(1, NAN)}), "trajectory.points[1].positions");
  EXPECT_EQ(field({"a", "a"}, {point(0, 0), point(1, 1)}), "trajectory.joint_names");
  EXPECT_EQ(field({"a"}, {point(0, 0)}), "trajectory.points");
  EXPECT_EQ(field({"a"}, {point(0, 0), point(1, 1)}), "accepted");
}

TEST(Supervision, HeartbeatExpiresAfterTheTimeout) {
  HeartbeatMonitor hb(0.2);
  EXPECT_TRUE(hb.Expired(0.0));  // never beat
  hb.Beat(10.0);
  EXPECT_FALSE(hb.Expired(10.2));
  EXPECT_TRUE(hb.Expired(10.2001));
  EXPECT_NEAR(hb.Age(10.15), 0.15, 1e-12);
  EXPECT_THROW(HeartbeatMonitor(0.0), InvalidArgument);
}

TEST(Supervision, DeviationAgainstInterpolatedSetpointsWrapsContinuousJoints) {
  auto joints = Joints(2);
  joints[1].topology = robot::Topology::kContinuous;
  std::vector<TrajectoryPoint> pts(2);
  pts[0].time = 0.0;
  pts[0].position = Eigen::Vector2d(0.0, 3.1);
  pts[0].velocity = Eigen::Vector2d(1.0, 0.0);
  pts[1].time = 1.0;
  pts[1].position = Eigen::Vector2d(1.0, 3.1);
  pts[1].velocity = Eigen::Vector2d(1.0, 0.0);
  // Linear motion: Hermite with matching velocities is the line.
  Deviation d = MeasureDeviation(pts, joints, 0.5, Eigen::Vector2d(0.5004, 3.1 - 2 * M_PI));
  EXPECT_EQ(d.joint, 0);
  EXPECT_NEAR(d.value, 4e-4, 1e-9);
  EXPECT_FALSE(DeviationFault(d, joints, 0.5, 1e-3).has_value());
  d = MeasureDeviation(pts, joints, 0.5, Eigen::Vector2d(0.5, 3.1 + 0.01));
  EXPECT_EQ(d.joint, 1);
  const auto fault = DeviationFault(d, joints, 0.5, 1e-3);
  ASSERT_TRUE(fault.has_value());
  EXPECT_NE(fault->find("joint 'j1' deviates 0.01"), std::string::npos) << *fault;
  EXPECT_NE(fault->find("path tolerance 0.001"), std::string::npos) << *fault;
  d = MeasureDeviation(pts, joints, 0.5, Eigen::Vector2d(NAN, 3.1));
  EXPECT_TRUE(std::isinf(d.value));
  EXPECT_THROW(MeasureDeviation(pts, joints, 0.5, Eigen::Vector3d::Zero()), InvalidArgument);

  // On the path 5 ms later (1 rad/s): a timed deviation of 5e-3 without a window, none with a 6 ms
  // window; a position off the path stays a deviation whatever the window; the window is clamped.
  const Eigen::Vector2d late(0.505, 3.1);
  EXPECT_NEAR(MeasurePathDeviation(pts, joints, 0.5, 0.0, late).value, 5e-3, 1e-9);
  EXPECT_NEAR(MeasurePathDeviation(pts, joints, 0.5, 0.006, late).value, 0.0, 1e-6);
  EXPECT_NEAR(MeasurePathDeviation(pts, joints, 0.5, 0.006, Eigen::Vector2d(0.505, 3.11)).value, 0.01, 1e-6);
  EXPECT_NEAR(MeasurePathDeviation(pts, joints, 0.5, 1.0, Eigen::Vector2d(0.6, 3.1)).value,
              0.1 - kMaxDeviationWindow, 1e-9);
  EXPECT_THROW(MeasurePathDeviation(pts, joints, 0.5, 0.01, Eigen::Vector3d::Zero()), InvalidArgument);
  // Within the caller's tolerance at t already: the window is not searched (the timed deviation).
  EXPECT_NEAR(MeasurePathDeviation(pts, joints, 0.5, 0.006, late, nullptr, 0.01).value, 5e-3, 1e-9);
  EXPECT_NEAR(MeasurePathDeviation(pts, joints, 0.5, 0.006, late, nullptr, 1e-3).value, 0.0, 1e-6);
}

TEST(StartSync, StartTimesOffsetsAndGrids) {
  EXPECT_DOUBLE_EQ(ResolveStartTime(100.0, 0.0, 0.0), 100.0 + kDefaultStartDelay);
  EXPECT_DOUBLE_EQ(ResolveStartTime(100.0, 0.0, 1.5), 101.5);
  EXPECT_DOUBLE_EQ(ResolveStartTime(100.0, 100.5, 0.0), 100.5);
  auto field = [](double start, double delay) {
    try {
      ResolveStartTime(100.0, start, delay);
    } catch (const InvalidArgument& e) {
      return e.field();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(field(100.01, 0.0), "start_time_s");  // too soon
  EXPECT_EQ(field(200.0, 0.0), "start_time_s");   // too far
  EXPECT_EQ(field(NAN, 0.0), "start_time_s");
  EXPECT_EQ(field(0.0, 0.01), "start_delay_s");
  EXPECT_EQ(field(100.5, 0.5), "start_delay_s");
  // A controller 1000 s ahead with a symmetric 2 ms round trip.
  const OffsetEstimate e = EstimateOffset(1000.0 + 5.000, 5.001, 1000.0 + 5.002);
  EXPECT_NEAR(e.offset, 1000.0, 1e-9);
  EXPECT_NEAR(e.round_trip, 0.002, 1e-9);
  EXPECT_DOUBLE_EQ(ToServerClock(ToControllerClock(3.0, e.offset), e.offset), 3.0);
  EXPECT_EQ(FirstGridIndexAtOrAfter(10.0, 125.0, 10.0), 0);
  EXPECT_EQ(FirstGridIndexAtOrAfter(10.0, 125.0, 10.001), 1);
  EXPECT_EQ(FirstGridIndexAtOrAfter(10.0, 500.0, 10.1), 50);
  EXPECT_EQ(FirstGridIndexAtOrAfter(10.0, 500.0, 9.0), 0);
}

}  // namespace
}  // namespace synergos::execution
