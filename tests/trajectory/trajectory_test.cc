#include "core/trajectory/trajectory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/collision/collision_checker.h"
#include "core/collision/collision_world.h"
#include "core/common/error.h"
#include "core/robot/robot_model.h"
#include "core/scene/scene.h"
#include "core/trajectory/double_s.h"
#include "core/trajectory/path.h"
#include "core/trajectory/sampling.h"
#include "core/trajectory/validate.h"

namespace synergos::trajectory {
namespace {

using Eigen::VectorXd;

std::string RobotsDir() {
  return SYNERGOS_TEST_ROBOTS_DIR;
}

const robot::RobotModelPtr& Madar() {
  static const robot::RobotModelPtr model =
      robot::RobotModel::Load(RobotsDir() + "/madar/madar.urdf", RobotsDir() + "/madar/madar.groups.xml");
  return model;
}

VectorXd Vec(std::initializer_list<double> v) {
  VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

// Distance from p to the segment [a, b].
double SegmentDistance(const VectorXd& p, const VectorXd& a, const VectorXd& b) {
  const VectorXd d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

double PolylineDistance(const VectorXd& p, const std::vector<VectorXd>& w) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < w.size(); ++i) best = std::min(best, SegmentDistance(p, w[i - 1], w[i]));
  if (w.size() == 1) best = (p - w[0]).norm();
  return best;
}

std::vector<TrajectoryJoint> RandomLimits(const std::vector<TrajectoryJoint>& base, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> vel(0.5, 3.15), acc(1.0, 25.0), jerk(5.0, 400.0);
  std::vector<TrajectoryJoint> out = base;
  for (TrajectoryJoint& j : out) {
    j.max_velocity = vel(rng);
    j.max_acceleration = acc(rng);
    j.max_jerk = jerk(rng);
  }
  return out;
}

std::vector<VectorXd> RandomWaypoints(const std::vector<TrajectoryJoint>& joints, int count,
                                      std::mt19937_64& rng) {
  std::vector<VectorXd> w;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < count; ++i) {
    VectorXd q(static_cast<Eigen::Index>(joints.size()));
    for (std::size_t j = 0; j < joints.size(); ++j) {
      q[static_cast<Eigen::Index>(j)] = joints[j].lower + unit(rng) * (joints[j].upper - joints[j].lower);
    }
    w.push_back(q);
  }
  return w;
}

// ---- the 1,000 random paths -----------------------------------------------------------------------

// The limits checked on a stream by finite differences, independently of the gate: sampled
// velocities and accelerations, first differences of positions (|Δq/Δt| <= v) and second divided
// differences (2·q[t0, t1, t2] <= a, a weighted mean of q̈). Allowance: 1e-6 relative plus the
// propagated rounding of positions (1e-13·(1 + |q|) each). Returns the worst ratio to the limit (with
// the rounding allowance subtracted) and a description of the worst point.
struct StreamExcess {
  double worst = 0.0;
  std::string where;
};
StreamExcess CheckStreamByDifferences(const SampledTrajectory& s,
                                      const std::vector<TrajectoryJoint>& joints) {
  StreamExcess out;
  const std::size_t n = s.points.size();
  auto note = [&](double ratio, std::size_t i, std::size_t j, const char* what) {
    if (ratio > out.worst) {
      out.worst = ratio;
      out.where = std::string(what) + " at point " + std::to_string(i) + " joint " + joints[j].name;
    }
  };
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Eigen::Index k = static_cast<Eigen::Index>(j);
    const double v = joints[j].max_velocity, a = joints[j].max_acceleration;
    for (std::size_t i = 0; i < n; ++i) {
      note(std::abs(s.points[i].velocity[k]) / v, i, j, "sampled velocity");
      note(std::abs(s.points[i].acceleration[k]) / a, i, j, "sampled acceleration");
    }
    std::vector<double> d(n > 0 ? n - 1 : 0), e(d.size());
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const double dt = s.points[i + 1].time - s.points[i].time;
      const double q0 = s.points[i].position[k], q1 = s.points[i + 1].position[k];
      d[i] = (q1 - q0) / dt;
      e[i] = 2e-13 * (1.0 + std::max(std::abs(q0), std::abs(q1))) / dt;
      note((std::abs(d[i]) - e[i]) / v, i, j, "first difference");
    }
    for (std::size_t i = 0; i + 2 < n; ++i) {
      const double span = s.points[i + 2].time - s.points[i].time;
      const double dd = 2.0 * (d[i + 1] - d[i]) / span;
      note((std::abs(dd) - 2.0 * (e[i] + e[i + 1]) / span) / a, i + 1, j, "second divided difference");
    }
  }
  return out;
}

// Waypoints of the kinds a planner produces and the corner cases of blending.
enum class PathKind { kUniform, kWalk, kNearCollinear, kSharpCorners };

std::vector<VectorXd> MakeWaypoints(const std::vector<TrajectoryJoint>& joints, PathKind kind, int count,
                                    std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Eigen::Index n = static_cast<Eigen::Index>(joints.size());
  auto clamp = [&](VectorXd q) {
    for (Eigen::Index j = 0; j < n; ++j) {
      const auto& jt = joints[static_cast<std::size_t>(j)];
      q[j] = std::clamp(q[j], std::max(jt.lower, -M_PI), std::min(jt.upper, M_PI));
    }
    return q;
  };
  auto random_point = [&] {
    VectorXd q(n);
    for (Eigen::Index j = 0; j < n; ++j) q[j] = -0.5 * M_PI + M_PI * unit(rng);
    return clamp(q);
  };
  std::vector<VectorXd> w{random_point()};
  int stalled = 0;  // a straight run into the box's corner: take a random step instead
  while (static_cast<int>(w.size()) < count) {
    const VectorXd& last = w.back();
    VectorXd q(n);
    if (kind == PathKind::kUniform) {
      q = random_point();
    } else if (kind == PathKind::kWalk || w.size() < 2 || stalled > 3) {
      q = last;
      for (Eigen::Index j = 0; j < n; ++j) q[j] += unit(rng) - 0.5;
    } else {
      const VectorXd dir = (last - w[w.size() - 2]).normalized();
      VectorXd noise(n);
      for (Eigen::Index j = 0; j < n; ++j) noise[j] = unit(rng) - 0.5;
      // Turn angles from 1e-9 to 1e-2 rad off straight ahead (near-collinear) or off straight back
      // (sharp corners, including reversals that split the path).
      const double off = std::pow(10.0, -9.0 + 7.0 * unit(rng));
      const double len = 0.05 + 0.6 * unit(rng);
      const double sign = kind == PathKind::kNearCollinear ? 1.0 : -1.0;
      q = last + len * (sign * dir + off * noise.normalized());
    }
    q = clamp(q);
    if ((q - last).norm() > 1e-6) {
      w.push_back(q);
      stalled = 0;
    } else {
      ++stalled;
    }
  }
  return w;
}

// One shard of the 1,000 random paths: 12-joint arms with random limits, 2-50 waypoints (most short),
// uniform, random-walk, near-collinear and sharp-corner paths, streamed at 125, 250 or 500 Hz. Each
// stream is within the limits by finite differences and passes the gate, every streamed point is
// within the deviation tolerance of the piecewise-linear path, each blended waypoint is passed within
// it, the end is reached at rest, and no time stretch is used.
void RunRandomPaths(int shard, int paths) {
  const auto arms = JointsOfGroup(*Madar(), "arms");
  ASSERT_EQ(arms.size(), 12u);
  std::mt19937_64 rng(20120709 + static_cast<unsigned>(shard));
  std::uniform_int_distribution<int> few(2, 10), many(11, 50);
  const double rates[] = {125.0, 250.0, 125.0, 500.0};
  TimeParameterizationParams params;
  const double dev = params.max_deviation;
  double worst_excess = 0.0, worst_deviation = 0.0, worst_waypoint = 0.0;
  std::size_t points = 0;
  int lowered = 0, switching = 0;
  for (int run = 0; run < paths; ++run) {
    const auto joints = RandomLimits(arms, rng);
    const PathKind kind = static_cast<PathKind>(run % 4);
    const int count = (run / 4) % 8 == 7 ? many(rng) : few(rng);
    const auto waypoints = MakeWaypoints(joints, kind, count, rng);
    const double rate = rates[(run / 4) % 4];
    const Trajectory tr = Parameterize(waypoints, joints, params);
    const SampledTrajectory s = Sample(tr, rate);
    points += s.points.size();
    EXPECT_EQ(tr.stats().limit_stretch, 1.0);
    lowered += tr.stats().lowered_switching_points;
    switching += tr.stats().switching_points;

    const StreamExcess fd = CheckStreamByDifferences(s, joints);
    worst_excess = std::max(worst_excess, fd.worst);
    ASSERT_LE(fd.worst, 1.0 + 1e-6) << "shard " << shard << " run " << run << ": " << fd.where;
    const ValidationReport report = ValidateTrajectory(s, joints, waypoints.front());
    ASSERT_TRUE(report.ok()) << "shard " << shard << " run " << run << ": " << report.Summary();

    // Distance to the path: to the current segment (tracked as the stream advances), and to the whole
    // polyline only where that is not already within the tolerance.
    std::size_t current = 1;
    for (const TrajectoryPoint& p : s.points) {
      while (current + 1 < waypoints.size() &&
             SegmentDistance(p.position, waypoints[current], waypoints[current + 1]) <
                 SegmentDistance(p.position, waypoints[current - 1], waypoints[current])) {
        ++current;
      }
      double d = SegmentDistance(p.position, waypoints[current - 1], waypoints[current]);
      if (d > dev) d = PolylineDistance(p.position, waypoints);
      worst_deviation = std::max(worst_deviation, d);
      ASSERT_LE(d, dev + 1e-9) << "shard " << shard << " run " << run << " t " << p.time;
    }
    // Each interior waypoint: the trajectory passes within the tolerance. Its closest approach is found
    // around the closest sample, at 1/200 of the sample period, then by a ternary search (the chords
    // between 125 Hz samples on a fast blend cut the corner by their sagitta, so the stream's polyline
    // is not the measure: a controller interpolates with the velocities too).
    VectorXd q, qd, qdd;
    for (std::size_t w = 1; w + 1 < waypoints.size(); ++w) {
      std::size_t nearest = 0;
      for (std::size_t i = 1; i < s.points.size(); ++i) {
        if ((s.points[i].position - waypoints[w]).norm() < (s.points[nearest].position - waypoints[w]).norm())
          nearest = i;
      }
      auto distance_at = [&](double t) {
        tr.Evaluate(t, q, qd, qdd);
        return (q - waypoints[w]).norm();
      };
      const double period = 1.0 / rate;
      double best_t = s.points[nearest].time;
      for (int k = -200; k <= 200; ++k) {
        const double t = s.points[nearest].time + k * period / 200.0;
        if (distance_at(t) < distance_at(best_t)) best_t = t;
      }
      double lo = best_t - period / 200.0, hi = best_t + period / 200.0;
      for (int it = 0; it < 80; ++it) {
        const double m1 = lo + (hi - lo) / 3.0, m2 = hi - (hi - lo) / 3.0;
        (distance_at(m1) < distance_at(m2) ? hi : lo) = distance_at(m1) < distance_at(m2) ? m2 : m1;
      }
      const double best = std::min(distance_at(0.5 * (lo + hi)), distance_at(best_t));
      worst_waypoint = std::max(worst_waypoint, best);
      ASSERT_LE(best, dev + 1e-9) << "shard " << shard << " run " << run << " waypoint " << w;
    }
    EXPECT_LE((s.points.back().position - waypoints.back()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(s.points.back().velocity.cwiseAbs().maxCoeff(), 0.0);
    EXPECT_NEAR(s.points.back().time, tr.duration(), 1e-9);
  }
  std::printf(
      "random paths shard %d: %d paths, %zu points, worst limit ratio %.12f, %d switching points, %d "
      "lowered, "
      "worst deviation %.3g, worst waypoint %.3g\n",
      shard, paths, points, worst_excess, switching, lowered, worst_deviation, worst_waypoint);
  // The local fallback (docs/trajectory.md) is for switching points the search misses; on these paths
  // it is never needed.
  EXPECT_EQ(lowered, 0);
}

TEST(RandomPaths, Shard0) {
  RunRandomPaths(0, 250);
}
TEST(RandomPaths, Shard1) {
  RunRandomPaths(1, 250);
}
TEST(RandomPaths, Shard2) {
  RunRandomPaths(2, 250);
}
TEST(RandomPaths, Shard3) {
  RunRandomPaths(3, 250);
}

// An independent reference for the time-optimal duration: reachability on a fine grid of the blended
// path (the maximal ṡ² at each grid point from which the end can still be reached, then the greedy
// forward pass), with the joint constraints imposed at the grid points only. It is slightly optimistic
// (nothing is checked between grid points); the profile under test is feasible everywhere. A
// parameterisation that stretched time or stopped early at switching points would be far slower.
double ReferenceDuration(const BlendedPath& path, const VectorXd& vmax, const VectorXd& amax) {
  struct GridPoint {
    VectorXd fp, fpp;
    double ds = 0.0;  // to the next point
  };
  std::vector<GridPoint> grid;
  VectorXd fp, fpp;
  for (const PathSegment& seg : path.segments) {
    const bool line = seg.kind == PathSegment::Kind::kLinear;
    const int steps = line ? 400 : std::max(20, static_cast<int>(seg.length / seg.radius / 5e-4));
    for (int k = 0; k < steps; ++k) {
      seg.Derivatives(seg.length * k / steps, fp, fpp);
      grid.push_back(GridPoint{fp, fpp, seg.length / steps});
    }
  }
  path.segments.back().Derivatives(path.segments.back().length, fp, fpp);
  grid.push_back(GridPoint{fp, fpp, 0.0});
  auto window = [&](const GridPoint& g, double w, double& lo, double& hi) {
    lo = -1e300;
    hi = 1e300;
    for (Eigen::Index j = 0; j < vmax.size(); ++j) {
      if (g.fp[j] * g.fp[j] * w > vmax[j] * vmax[j]) return false;
      const double a = g.fp[j], b = g.fpp[j] * w;
      if (a == 0.0) {
        if (std::abs(b) > amax[j]) return false;
        continue;
      }
      const double u1 = (-amax[j] - b) / a, u2 = (amax[j] - b) / a;
      lo = std::max(lo, std::min(u1, u2));
      hi = std::min(hi, std::max(u1, u2));
    }
    return lo <= hi;
  };
  const std::size_t n = grid.size();
  std::vector<double> k(n, 0.0);
  for (std::size_t i = n - 1; i-- > 0;) {
    const double d = grid[i].ds;
    auto ok = [&](double w) {
      double lo, hi;
      if (!window(grid[i], w, lo, hi)) return false;
      return w + 2.0 * d * lo <= k[i + 1] && w + 2.0 * d * hi >= 0.0;
    };
    double a = 0.0, b = 1.0;
    while (ok(b) && b < 1e12) b *= 2.0;
    for (int it = 0; it < 60; ++it) (ok(0.5 * (a + b)) ? a : b) = 0.5 * (a + b);
    k[i] = a;
  }
  double t = 0.0, w = 0.0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    double lo, hi;
    window(grid[i], w, lo, hi);
    const double next = std::max(0.0, std::min(k[i + 1], w + 2.0 * grid[i].ds * hi));
    t += 2.0 * grid[i].ds / (std::sqrt(w) + std::sqrt(next));
    w = next;
  }
  return t;
}

TEST(TimeOptimal, NearTheFineGridReference) {
  const auto arms = JointsOfGroup(*Madar(), "arms");
  std::mt19937_64 rng(99);
  double worst = 0.0;
  for (int run = 0; run < 12; ++run) {
    const auto joints = RandomLimits(arms, rng);
    const auto w = MakeWaypoints(joints, run % 2 == 0 ? PathKind::kUniform : PathKind::kWalk, 4, rng);
    TimeParameterizationParams p;
    p.max_deviation = run % 3 == 0 ? 1e-3 : 0.05;  // small and large blends
    VectorXd vmax(12), amax(12);
    for (Eigen::Index j = 0; j < 12; ++j) {
      vmax[j] = joints[static_cast<std::size_t>(j)].max_velocity;
      amax[j] = joints[static_cast<std::size_t>(j)].max_acceleration;
    }
    double reference = 0.0;
    for (const BlendedPath& path : BuildBlendedPaths(w, p.max_deviation))
      reference += ReferenceDuration(path, vmax, amax);
    const double duration = Parameterize(w, joints, p).duration();
    worst = std::max(worst, std::abs(duration / reference - 1.0));
    // Measured: within 6e-4. The old global stretch (median 1.008, p99 1.09) would not pass.
    EXPECT_NEAR(duration / reference, 1.0, 2e-3) << "run " << run;
  }
  std::printf("time-optimal vs fine-grid reference: worst relative difference %.2e\n", worst);
}

TEST(RandomPaths, JerkLimitedStreamsRespectJerk) {
  const auto left = JointsOfGroup(*Madar(), "left_arm");
  const auto arms = JointsOfGroup(*Madar(), "arms");
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> waypoint_count(2, 6);
  TimeParameterizationParams params;
  params.profile = Profile::kJerkLimited;
  ValidationParams gate;
  gate.check_jerk = true;
  for (int run = 0; run < 200; ++run) {
    const auto joints = RandomLimits(run % 2 == 0 ? left : arms, rng);
    const auto waypoints = RandomWaypoints(joints, waypoint_count(rng), rng);
    const Trajectory tr = Parameterize(waypoints, joints, params);
    const SampledTrajectory s = Sample(tr, run % 2 == 0 ? 500.0 : 125.0);
    const ValidationReport report = ValidateTrajectory(s, joints, waypoints.front(), gate);
    ASSERT_TRUE(report.ok()) << "run " << run << ": " << report.Summary();
    EXPECT_LE((s.points.back().position - waypoints.back()).cwiseAbs().maxCoeff(), 1e-12);
    // It stops at every waypoint: evaluate at each segment end.
    for (const TrajectoryPoint& p : s.points) EXPECT_LE(PolylineDistance(p.position, waypoints), 1e-9);
  }
}

// ---- closed forms ---------------------------------------------------------------------------------

std::vector<TrajectoryJoint> TwoJoints(double v0, double a0, double v1, double a1) {
  TrajectoryJoint j0{"j0", robot::Topology::kBounded, -10, 10, v0, a0, 100.0};
  TrajectoryJoint j1{"j1", robot::Topology::kBounded, -10, 10, v1, a1, 100.0};
  return {j0, j1};
}

// A single straight segment is the bang-bang (triangle) or trapezoid law of its tightest joint.
TEST(TimeOptimal, StraightSegmentIsTheTrapezoid) {
  const auto joints = TwoJoints(1.0, 2.0, 0.5, 4.0);
  // Along u = (3, 4)/5: V = min(1/0.6, 0.5/0.8) = 0.625, A = min(2/0.6, 4/0.8) = 3.333.
  const double v = 0.625, a = 2.0 / 0.6;
  for (double scale : {0.05, 0.5, 5.0}) {
    const VectorXd q0 = Vec({0.0, 0.0});
    const VectorXd q1 = Vec({0.6 * scale, 0.8 * scale});
    const double d = scale;
    const double expected = d >= v * v / a ? d / v + v / a : 2.0 * std::sqrt(d / a);
    const Trajectory tr = Parameterize({q0, q1}, joints);
    EXPECT_NEAR(tr.duration(), expected, 1e-12 * expected) << "distance " << d;
    EXPECT_EQ(tr.stats().limit_stretch, 1.0);
    // Halfway in time is halfway along (symmetric law).
    VectorXd q, qd, qdd;
    tr.Evaluate(0.5 * tr.duration(), q, qd, qdd);
    EXPECT_NEAR(q[1], 0.4 * scale, 1e-12);
  }
}

TEST(TimeOptimal, ScalingScalesTheDuration) {
  const auto joints = TwoJoints(1.0, 2.0, 0.5, 4.0);
  const std::vector<VectorXd> line = {Vec({0.0, 0.0}), Vec({0.6, 0.8})};
  const double t1 = Parameterize(line, joints).duration();
  // Velocity by k and acceleration by k²: time by exactly 1/k.
  for (double k : {0.5, 0.1, 0.9}) {
    TimeParameterizationParams p;
    p.velocity_scaling = k;
    p.acceleration_scaling = k * k;
    EXPECT_NEAR(Parameterize(line, joints, p).duration(), t1 / k, 1e-12 * t1 / k);
  }
  // Velocity scaling alone on a long segment: D/(kV) + kV/A.
  const std::vector<VectorXd> far = {Vec({0.0, 0.0}), Vec({6.0, 8.0})};
  TimeParameterizationParams p;
  p.velocity_scaling = 0.4;
  const double v = 0.625 * 0.4, a = 2.0 / 0.6;
  EXPECT_NEAR(Parameterize(far, joints, p).duration(), 10.0 / v + v / a, 1e-10);
  // With blends the law scales too, up to the integration step.
  std::mt19937_64 rng(3);
  const auto arm = JointsOfGroup(*Madar(), "left_arm");
  const auto w = RandomWaypoints(arm, 6, rng);
  const double full = Parameterize(w, arm).duration();
  TimeParameterizationParams half;
  half.velocity_scaling = 0.5;
  half.acceleration_scaling = 0.25;
  EXPECT_NEAR(Parameterize(w, arm, half).duration(), 2.0 * full, 2e-3 * full);
  // Each factor alone never shortens the trajectory.
  TimeParameterizationParams slow_acc;
  slow_acc.acceleration_scaling = 0.3;
  EXPECT_GT(Parameterize(w, arm, slow_acc).duration(), full);
}

TEST(TimeOptimal, BlendsBeatStoppingAtEveryWaypoint) {
  // Stopping at the corner: two trapezoids. Blending: never slower, and strictly faster on a turn.
  const auto joints = TwoJoints(1.0, 2.0, 1.0, 2.0);
  const std::vector<VectorXd> corner = {Vec({0.0, 0.0}), Vec({2.0, 0.0}), Vec({2.0, 2.0})};
  const double stop = Parameterize({corner[0], corner[1]}, joints).duration() +
                      Parameterize({corner[1], corner[2]}, joints).duration();
  const Trajectory blended = Parameterize(corner, joints);
  EXPECT_EQ(blended.stats().blends, 1);
  // At 1 mrad of deviation a right angle is nearly a stop (the blend radius is 2.4 mrad).
  EXPECT_LT(blended.duration(), stop);
  // A larger deviation allows a larger blend radius: faster again.
  TimeParameterizationParams wide;
  wide.max_deviation = 0.1;
  EXPECT_LT(Parameterize(corner, joints, wide).duration(), stop - 0.3);
  EXPECT_LT(Parameterize(corner, joints, wide).duration(), blended.duration());
}

TEST(JerkLimited, DoubleSMatchesItsClosedForms) {
  // Large distance: all limits reached. T = D/V + A/J + V/A.
  const DoubleS full = MakeDoubleS(10.0, 1.0, 2.0, 10.0);
  EXPECT_NEAR(full.duration, 10.0 + 0.2 + 0.5, 1e-12);
  double s, v, a;
  full.Evaluate(full.duration * 0.5, s, v, a);
  EXPECT_NEAR(s, 5.0, 1e-12);
  EXPECT_NEAR(v, 1.0, 1e-12);
  // Tiny distance: pure jerk law, T = 4·cbrt(D/(2J)).
  const DoubleS tiny = MakeDoubleS(1e-3, 1.0, 2.0, 10.0);
  EXPECT_NEAR(tiny.duration, 4.0 * std::cbrt(1e-3 / 20.0), 1e-12);
  tiny.Evaluate(tiny.duration, s, v, a);
  EXPECT_EQ(s, 1e-3);
  // As the jerk limit grows the law tends to the trapezoid.
  const auto joints = TwoJoints(1.0, 2.0, 0.5, 4.0);
  const std::vector<VectorXd> line = {Vec({0.0, 0.0}), Vec({0.6, 0.8})};
  const double trapezoid = Parameterize(line, joints).duration();
  TimeParameterizationParams p;
  p.profile = Profile::kJerkLimited;
  auto stiff = joints;
  for (auto& j : stiff) j.max_jerk = 1e6;
  EXPECT_NEAR(Parameterize(line, stiff, p).duration(), trapezoid, 1e-3);
  EXPECT_GT(Parameterize(line, joints, p).duration(), trapezoid);
  // Scaling velocity k, acceleration k², jerk k³: time 1/k.
  p.velocity_scaling = 0.5;
  p.acceleration_scaling = 0.25;
  p.jerk_scaling = 0.125;
  TimeParameterizationParams unscaled;
  unscaled.profile = Profile::kJerkLimited;
  EXPECT_NEAR(Parameterize(line, joints, p).duration(), 2.0 * Parameterize(line, joints, unscaled).duration(),
              1e-12);
}

// ---- degenerate paths, topology, subsets -----------------------------------------------------------

TEST(Degenerate, OneWaypointRepeatedAndCollinear) {
  const auto joints = TwoJoints(1.0, 2.0, 1.0, 2.0);
  const VectorXd a = Vec({0.1, 0.2}), b = Vec({1.1, 0.7}), c = Vec({1.5, 2.0});
  for (Profile profile : {Profile::kTimeOptimal, Profile::kJerkLimited}) {
    TimeParameterizationParams p;
    p.profile = profile;
    const Trajectory one = Parameterize({a}, joints, p);
    EXPECT_EQ(one.duration(), 0.0);
    const SampledTrajectory s = Sample(one, 500.0);
    ASSERT_EQ(s.points.size(), 1u);
    EXPECT_TRUE(ValidateTrajectory(s, joints, a).ok());
    EXPECT_EQ(Parameterize({a, a, a}, joints, p).duration(), 0.0);
    // Repeated waypoints change nothing.
    EXPECT_NEAR(Parameterize({a, a, b, b, b, c, c}, joints, p).duration(),
                Parameterize({a, b, c}, joints, p).duration(), 1e-12);
    const SampledTrajectory rep = Sample(Parameterize({a, a, b, b, c}, joints, p), 500.0);
    EXPECT_TRUE(ValidateTrajectory(rep, joints, a).ok()) << ValidateTrajectory(rep, joints, a).Summary();
  }
  // Collinear waypoints: the time-optimal law runs straight through them.
  const VectorXd mid = 0.5 * (a + b);
  const Trajectory straight = Parameterize({a, b}, joints);
  const Trajectory through = Parameterize({a, mid, VectorXd(a + 0.75 * (b - a)), b}, joints);
  EXPECT_EQ(through.stats().blends, 0);
  EXPECT_NEAR(through.duration(), straight.duration(), 1e-12);
  // A reversal is a stop: the law splits there.
  const Trajectory back = Parameterize({a, b, a}, joints);
  EXPECT_EQ(back.stats().pieces, 2);
  EXPECT_NEAR(back.duration(), 2.0 * straight.duration(), 1e-12);
  const SampledTrajectory s = Sample(back, 500.0);
  EXPECT_TRUE(ValidateTrajectory(s, joints, a).ok()) << ValidateTrajectory(s, joints, a).Summary();
}

TEST(Topology, ContinuousYawTakesTheShortWay) {
  const auto base = JointsOfGroup(*Madar(), "base");
  ASSERT_EQ(base.size(), 3u);
  std::size_t yaw = 0;
  for (std::size_t j = 0; j < base.size(); ++j) {
    if (base[j].topology == robot::Topology::kContinuous) yaw = j;
  }
  VectorXd q0 = VectorXd::Zero(3), q1 = VectorXd::Zero(3);
  q0[static_cast<Eigen::Index>(yaw)] = 3.0;
  q1[static_cast<Eigen::Index>(yaw)] = -3.0;  // 0.283 rad ahead, not 6 behind
  const Trajectory tr = Parameterize({q0, q1}, base);
  EXPECT_NEAR(tr.goal()[static_cast<Eigen::Index>(yaw)], 2.0 * M_PI - 3.0, 1e-12);
  const SampledTrajectory s = Sample(tr, 125.0);
  for (const auto& p : s.points) EXPECT_GE(p.position[static_cast<Eigen::Index>(yaw)], 3.0 - 1e-12);
  // The gate compares the wrapped state: a controller reporting -3.0 rad at the start is fine, and the
  // differences across ±π are wrapped.
  VectorXd reported = q0;
  reported[static_cast<Eigen::Index>(yaw)] = 3.0 - 2.0 * M_PI;
  EXPECT_TRUE(ValidateTrajectory(s, base, reported).ok());
}

TEST(Sampling, SubsetsRatesAndBatches) {
  const auto& model = *Madar();
  const auto all = JointsOfGroup(model, "whole_body");
  ASSERT_EQ(all.size(), 47u);
  std::mt19937_64 rng(11);
  auto bounded = all;
  for (auto& j : bounded) {
    if (j.topology == robot::Topology::kContinuous) {
      j.lower = -M_PI;
      j.upper = M_PI;
    }
  }
  const auto w = RandomWaypoints(bounded, 4, rng);
  const Trajectory tr = Parameterize(w, all);
  // Separate controllers, each with its joints, its order and its rate.
  struct Controller {
    const char* group;
    double rate;
  };
  for (const Controller& c :
       {Controller{"base", 50.0}, Controller{"left_arm", 125.0}, Controller{"right_arm", 500.0},
        Controller{"left_hand", 333.0}, Controller{"right_hand", 100.0}}) {
    const auto joints = JointsOfGroup(model, c.group);
    std::vector<std::string> names;
    for (const auto& j : joints) names.push_back(j.name);
    const SampledTrajectory s = Sample(tr, c.rate, names);
    EXPECT_EQ(s.joint_names, names);
    EXPECT_NEAR(s.points[1].time, 1.0 / c.rate, 1e-15);
    VectorXd start(static_cast<Eigen::Index>(names.size()));
    for (std::size_t k = 0; k < names.size(); ++k)
      start[static_cast<Eigen::Index>(k)] = s.points[0].position[static_cast<Eigen::Index>(k)];
    const ValidationReport r = ValidateTrajectory(s, joints, start);
    EXPECT_TRUE(r.ok()) << c.group << ": " << r.Summary();
  }
  // Incremental batches give the same points as sampling at once.
  const SampledTrajectory once = Sample(tr, 500.0, {"left_elbow_joint", "base_x_joint"});
  TrajectorySampler sampler(tr, 500.0, {"left_elbow_joint", "base_x_joint"});
  std::vector<TrajectoryPoint> streamed;
  while (!sampler.done()) sampler.NextBatch(37, streamed);
  ASSERT_EQ(streamed.size(), once.points.size());
  for (std::size_t i = 0; i < streamed.size(); ++i) {
    EXPECT_EQ(streamed[i].time, once.points[i].time);
    EXPECT_EQ(streamed[i].position, once.points[i].position);
  }
  EXPECT_EQ(streamed.back().time, tr.duration());
  EXPECT_THROW(TrajectorySampler(tr, 0.0), InvalidArgument);
  EXPECT_THROW(TrajectorySampler(tr, 500.0, {"no_such_joint"}), NotFound);
}

TEST(Inputs, BadInputsAreNamed) {
  const auto joints = TwoJoints(1.0, 2.0, 1.0, 2.0);
  const VectorXd a = Vec({0.0, 0.0});
  auto message = [&](auto&& f) {
    try {
      f();
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([&] {
              Parameterize({a, Vec({NAN, 0.0})}, joints);
            }).find("waypoints[1]: joint 'j0'"),
            std::string::npos);
  EXPECT_NE(message([&] {
              Parameterize({a, Vec({11.0, 0.0})}, joints);
            }).find("expected a value in [-10, 10], got 11"),
            std::string::npos);
  EXPECT_NE(message([&] {
              Parameterize({a, Vec({1.0})}, joints);
            }).find("expected 2 joint values, got 1"),
            std::string::npos);
  auto zero = joints;
  zero[1].max_velocity = 0.0;
  EXPECT_NE(message([&] { Parameterize({a}, zero); }).find("joints[1].max_velocity"), std::string::npos);
  TimeParameterizationParams p;
  p.velocity_scaling = 0.0;
  EXPECT_NE(message([&] {
              Parameterize({a}, joints, p);
            }).find("velocity_scaling: expected a value in (0, 1], got 0"),
            std::string::npos);
  p = {};
  p.max_deviation = -1.0;
  EXPECT_NE(message([&] { Parameterize({a}, joints, p); }).find("max_deviation"), std::string::npos);
  EXPECT_NE(message([&] { Parameterize({}, joints); }).find("waypoints"), std::string::npos);
}

// ---- the gate rejects each fault ------------------------------------------------------------------

class GateTest : public ::testing::Test {
 protected:
  void SetUp() override {
    joints_ = JointsOfGroup(*Madar(), "left_arm");
    const VectorXd home = Madar()->GetGroupValues(Madar()->FindGroup("left_arm"), Madar()->HomeState());
    VectorXd mid = home, end = home;
    mid[0] += 0.4;
    mid[1] -= 0.3;
    end[0] += 0.8;
    end[2] += 0.5;
    waypoints_ = {home, mid, end};
    good_ = Sample(Parameterize(waypoints_, joints_), 500.0);
    ASSERT_GT(good_.points.size(), 100u);
  }
  ValidationReport Gate(const SampledTrajectory& s) const {
    return ValidateTrajectory(s, joints_, waypoints_[0]);
  }
  static bool Says(const ValidationReport& r, trajectory::Check c, const std::vector<std::string>& words) {
    for (const Violation& v : r.violations) {
      if (v.check != c) continue;
      for (const auto& w : words) {
        if (v.message.find(w) == std::string::npos) return false;
      }
      return true;
    }
    return false;
  }
  std::vector<TrajectoryJoint> joints_;
  std::vector<VectorXd> waypoints_;
  SampledTrajectory good_;
};

TEST_F(GateTest, AcceptsTheGoodTrajectory) {
  const ValidationReport r = Gate(good_);
  EXPECT_TRUE(r.ok()) << r.Summary();
  EXPECT_NO_THROW(ThrowIfRefused(r));
}

TEST_F(GateTest, RejectsNonFiniteValues) {
  SampledTrajectory s = good_;
  s.points[5].velocity[2] = NAN;
  const ValidationReport r = Gate(s);
  EXPECT_TRUE(
      Says(r, Check::kFinite, {"finite: point 5", "joint '" + joints_[2].name + "'", "velocity", "nan"}))
      << r.Summary();
  EXPECT_THROW(ThrowIfRefused(r), InvalidArgument);
}

TEST_F(GateTest, RejectsWrongJointNamesAndOrder) {
  SampledTrajectory s = good_;
  std::swap(s.joint_names[1], s.joint_names[2]);
  ValidationReport r = Gate(s);
  EXPECT_TRUE(Says(r, Check::kJointNames,
                   {"joint 1 expected '" + joints_[1].name + "', got '" + joints_[2].name + "'"}))
      << r.Summary();
  s = good_;
  s.joint_names.pop_back();
  r = Gate(s);
  EXPECT_TRUE(Says(r, Check::kJointNames, {"expected 6 joints, got 5"})) << r.Summary();
  EXPECT_THROW(ThrowIfRefused(r), InvalidArgument);
}

TEST_F(GateTest, RejectsNonIncreasingTimes) {
  SampledTrajectory s = good_;
  s.points[7].time = s.points[6].time;
  const ValidationReport r = Gate(s);
  EXPECT_TRUE(Says(r, Check::kTimes, {"point 7", "expected a time after"})) << r.Summary();
}

TEST_F(GateTest, RejectsLimitExcessOnSamplesAndOnTheStream) {
  // A sampled velocity above the limit.
  SampledTrajectory s = good_;
  s.points[40].velocity[3] = 1.01 * joints_[3].max_velocity;
  ValidationReport r = Gate(s);
  EXPECT_TRUE(
      Says(r, Check::kVelocity, {"point 40", joints_[3].name, "sampled |velocity|", "exceeds the limit"}))
      << r.Summary();
  // A sampled acceleration above the limit.
  s = good_;
  s.points[41].acceleration[0] = -2.0 * joints_[0].max_acceleration;
  r = Gate(s);
  EXPECT_TRUE(Says(r, Check::kAcceleration, {"point 41", joints_[0].name, "sampled |acceleration|"}))
      << r.Summary();
  // Positions whose differences break the limits although every sampled derivative is fine: a 1 mrad
  // jump is 0.5 rad/s over one 2 ms step plus 250 rad/s².
  s = good_;
  for (std::size_t i = 60; i < s.points.size(); ++i) s.points[i].position[1] += 1e-3;
  r = Gate(s);
  EXPECT_TRUE(Says(r, Check::kAcceleration, {"point 59", joints_[1].name, "second divided difference"}))
      << r.Summary();
  // The same stream played twice as fast: velocities by 2, accelerations by 4.
  s = good_;
  for (auto& p : s.points) p.time *= 0.5;
  r = Gate(s);
  EXPECT_TRUE(Says(r, Check::kVelocity, {"position difference"})) << r.Summary();
  EXPECT_TRUE(Says(r, Check::kAcceleration, {"second divided difference"})) << r.Summary();
  // A position limit.
  s = good_;
  s.points[10].position[4] = joints_[4].upper + 0.01;
  r = Gate(s);
  EXPECT_TRUE(Says(r, Check::kPosition, {"point 10", joints_[4].name, "outside"})) << r.Summary();
  EXPECT_THROW(ThrowIfRefused(r), InvalidArgument);
}

TEST_F(GateTest, ChecksJerkOnlyWhenAsked) {
  // The time-optimal stream switches acceleration instantly: its jerk is unbounded.
  ValidationParams p;
  p.check_jerk = true;
  const ValidationReport r = ValidateTrajectory(good_, joints_, waypoints_[0], p);
  EXPECT_TRUE(Says(r, Check::kJerk, {"jerk", "exceeds the limit"})) << r.Summary();
  // The jerk-limited one passes.
  TimeParameterizationParams jp;
  jp.profile = Profile::kJerkLimited;
  const SampledTrajectory smooth = Sample(Parameterize(waypoints_, joints_, jp), 500.0);
  const ValidationReport ok = ValidateTrajectory(smooth, joints_, waypoints_[0], p);
  EXPECT_TRUE(ok.ok()) << ok.Summary();
}

TEST_F(GateTest, RejectsAStartFarFromTheControllerState) {
  VectorXd state = waypoints_[0];
  state[5] += 0.05;
  const ValidationReport r = ValidateTrajectory(good_, joints_, state);
  EXPECT_TRUE(Says(r, Check::kStartState, {"point 0", joints_[5].name, "from the controller's state"}))
      << r.Summary();
  EXPECT_THROW(ThrowIfRefused(r), FailedPrecondition);
}

TEST_F(GateTest, RejectsANonZeroFinalVelocity) {
  SampledTrajectory s = good_;
  s.points.resize(s.points.size() / 2);  // cut in full motion
  const ValidationReport r = Gate(s);
  EXPECT_TRUE(
      Says(r, Check::kFinalVelocity, {"point " + std::to_string(s.points.size() - 1), "final |velocity|"}))
      << r.Summary();
}

TEST_F(GateTest, RejectsACollisionAfterASceneChange) {
  const auto& model = Madar();
  const VectorXd full = model->HomeState();
  auto empty = collision::CollisionWorld::Build(model, scene::Scene::Empty());
  CollisionRecheck recheck;
  recheck.world = empty;
  recheck.full_state = full;
  ValidationReport r = ValidateTrajectory(good_, joints_, waypoints_[0], {}, &recheck);
  ASSERT_TRUE(r.ok()) << r.Summary();
  EXPECT_EQ(r.scene_version, 1u);
  EXPECT_GT(r.collision_states_checked, 10u);

  // A new scene version puts a ball where the left wrist passes two thirds of the way.
  const std::size_t at = 2 * good_.points.size() / 3;
  VectorXd state = full;
  const auto& group = model->FindGroup("left_arm");
  model->SetGroupValues(group, good_.points[at].position, state);
  collision::CollisionChecker probe(empty);
  const Eigen::Vector3d wrist =
      probe.LinkPoses(state)[static_cast<std::size_t>(model->FindLink("left_wrist_3_link"))].translation();
  auto ball = std::make_shared<scene::Object>();
  ball->name = "ball";
  ball->pose.translation() = wrist;
  ball->shapes.push_back(scene::ObjectShape{scene::Geometry::Sphere(0.03), Eigen::Isometry3d::Identity()});
  const scene::ScenePtr changed = scene::Scene::Empty()->Apply({scene::SceneChange::Add(ball)});
  recheck.world = collision::CollisionWorld::Build(model, changed);
  r = ValidateTrajectory(good_, joints_, waypoints_[0], {}, &recheck);
  EXPECT_EQ(r.scene_version, 2u);
  ASSERT_TRUE(Says(r, Check::kCollision, {"collision: point", "version 2", "ball"})) << r.Summary();
  const long hit = r.violations.back().point;
  EXPECT_LE(hit, static_cast<long>(at));
  EXPECT_GT(hit, 0);
  EXPECT_THROW(ThrowIfRefused(r), FailedPrecondition);
  // The remaining path after the ball is free (the final state).
  recheck.from_point = good_.points.size() - 1;
  EXPECT_TRUE(ValidateTrajectory(good_, joints_, waypoints_[0], {}, &recheck).ok());

  // A running execution re-checks its remaining path from a time against the new scene snapshot.
  const double t_before = good_.points[at / 2].time, t_after = good_.points.back().time;
  recheck.from_point = 0;
  ValidationReport rem = RecheckRemainingPath(good_, t_before, 1, recheck);
  EXPECT_EQ(rem.scene_version, 2u);
  ASSERT_TRUE(
      Says(rem, Check::kCollision, {"collision: point", "version 2", "ball", "remaining path from t ="}))
      << rem.Summary();
  EXPECT_GE(rem.violations.front().point, static_cast<long>(at / 2));
  EXPECT_THROW(ThrowIfRefused(rem), FailedPrecondition);
  // Past the ball: accepted, and it checked only what remains.
  rem = RecheckRemainingPath(good_, t_after, 1, recheck);
  EXPECT_TRUE(rem.ok()) << rem.Summary();
  EXPECT_GT(rem.collision_states_checked, 0u);
  // Same scene version as validated: nothing changed, nothing to re-check.
  rem = RecheckRemainingPath(good_, t_before, 2, recheck);
  EXPECT_TRUE(rem.ok());
  EXPECT_EQ(rem.collision_states_checked, 0u);
  EXPECT_THROW(RecheckRemainingPath(good_, NAN, 1, recheck), InvalidArgument);
  // Contact with the ball allowed (as a plan's allowed contacts): the whole path passes.
  recheck.from_point = 0;
  collision::AllowedCollisions allowed(*recheck.world);
  allowed.Allow("ball", "*");
  recheck.allowed = &allowed;
  r = ValidateTrajectory(good_, joints_, waypoints_[0], {}, &recheck);
  EXPECT_TRUE(r.ok()) << r.Summary();
}

// Every rejection names the problem: the check, the point and its time, the joint, the value and the
// limit.
TEST_F(GateTest, RejectionsNameJointPointValueAndLimit) {
  SampledTrajectory s = good_;
  const std::size_t i = 50;
  s.points[i].velocity[2] = 2.0 * joints_[2].max_velocity;
  s.points[i + 10].acceleration[4] = -3.0 * joints_[4].max_acceleration;
  s.points[i + 20].position[1] = joints_[1].lower - 0.5;
  const ValidationReport r = Gate(s);
  ASSERT_FALSE(r.ok());
  for (const Violation& v : r.violations) {
    if (v.check == Check::kVelocity && v.point == static_cast<long>(i) &&
        v.message.find("sampled") != std::string::npos) {
      EXPECT_EQ(v.joint, joints_[2].name);
    }
    EXPECT_GE(v.point, 0) << v.message;
    EXPECT_NE(v.message.find("point " + std::to_string(v.point) + " (t = "), std::string::npos) << v.message;
    if (!v.joint.empty()) {
      EXPECT_NE(v.message.find("'" + v.joint + "'"), std::string::npos) << v.message;
    }
    if (v.check != Check::kPosition) {
      EXPECT_GT(v.limit, 0.0) << v.message;
    }
  }
  bool velocity = false, acceleration = false, position = false;
  for (const Violation& v : r.violations) {
    std::ostringstream value, limit;
    value.precision(9);
    limit.precision(9);
    value << v.value;
    limit << v.limit;
    EXPECT_NE(v.message.find(value.str()), std::string::npos) << v.message;
    EXPECT_NE(v.message.find(limit.str()), std::string::npos) << v.message;
    velocity |= v.check == Check::kVelocity && v.joint == joints_[2].name;
    acceleration |= v.check == Check::kAcceleration && v.joint == joints_[4].name;
    position |= v.check == Check::kPosition && v.joint == joints_[1].name;
  }
  EXPECT_TRUE(velocity && acceleration && position) << r.Summary();
}

}  // namespace
}  // namespace synergos::trajectory
