#include "core/trajectory/trajectory.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <unordered_set>

#include "core/common/angles.h"
#include "core/common/error.h"
#include "core/trajectory/double_s.h"
#include "core/trajectory/path.h"
#include "core/trajectory/time_optimal.h"

namespace synergos::trajectory {

struct Trajectory::Impl {
  std::vector<TrajectoryJoint> joints;
  Profile profile = Profile::kTimeOptimal;
  TrajectoryStats stats;
  Eigen::VectorXd start, goal;
  double duration = 0.0;

  // kTimeOptimal: the blended paths and, flattened over them, their intervals on one time axis.
  std::vector<BlendedPath> paths;
  struct Interval {
    int path = 0;
    PhaseInterval phase;  ///< phase.t0 is on the trajectory's time axis
  };
  std::vector<Interval> intervals;

  // kJerkLimited: one double-S law per straight segment.
  struct Segment {
    Eigen::VectorXd from;
    Eigen::VectorXd direction;  ///< unit
    DoubleS law;
    double t0 = 0.0;
  };
  std::vector<Segment> segments;
};

namespace {

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

void RequireInRange(double v, double lo, double hi, const std::string& field, bool lo_open) {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  if (!ok) {
    throw InvalidArgument(field, std::string("expected a value in ") + (lo_open ? "(" : "[") + Num(lo) + ", " +
                                     Num(hi) + "], got " + Num(v));
  }
}

void CheckInputs(const std::vector<Eigen::VectorXd>& waypoints, const std::vector<TrajectoryJoint>& joints,
                 const TimeParameterizationParams& p) {
  RequireInRange(p.max_deviation, 0.0, 0.1, "max_deviation", true);
  RequireInRange(p.velocity_scaling, 0.0, 1.0, "velocity_scaling", true);
  RequireInRange(p.acceleration_scaling, 0.0, 1.0, "acceleration_scaling", true);
  RequireInRange(p.jerk_scaling, 0.0, 1.0, "jerk_scaling", true);
  RequireInRange(p.time_step, 1e-5, 0.01, "time_step", false);
  if (joints.empty()) throw InvalidArgument("joints", "expected at least one joint, got none");
  std::unordered_set<std::string> names;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const TrajectoryJoint& jt = joints[j];
    const std::string field = "joints[" + std::to_string(j) + "]";
    if (jt.name.empty()) throw InvalidArgument(field + ".name", "expected a joint name, got an empty one");
    if (!names.insert(jt.name).second) {
      throw InvalidArgument(field + ".name", "expected unique joint names, got '" + jt.name + "' twice");
    }
    auto positive = [&](double v, const char* what) {
      if (!(std::isfinite(v) && v > 0.0)) {
        throw InvalidArgument(field + "." + what, "joint '" + jt.name + "' expected a finite limit > 0, got " + Num(v));
      }
    };
    positive(jt.max_velocity, "max_velocity");
    positive(jt.max_acceleration, "max_acceleration");
    if (p.profile == Profile::kJerkLimited) positive(jt.max_jerk, "max_jerk");
    if (jt.topology == robot::Topology::kBounded &&
        !(std::isfinite(jt.lower) && std::isfinite(jt.upper) && jt.lower <= jt.upper)) {
      throw InvalidArgument(field, "joint '" + jt.name + "' expected finite position limits lower <= upper, got [" +
                                       Num(jt.lower) + ", " + Num(jt.upper) + "]");
    }
  }
  if (waypoints.empty()) throw InvalidArgument("waypoints", "expected at least one waypoint, got none");
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const std::string field = "waypoints[" + std::to_string(i) + "]";
    const Eigen::VectorXd& q = waypoints[i];
    if (q.size() != static_cast<Eigen::Index>(joints.size())) {
      throw InvalidArgument(field, "expected " + std::to_string(joints.size()) + " joint values, got " +
                                       std::to_string(q.size()));
    }
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const double v = q[static_cast<Eigen::Index>(j)];
      const TrajectoryJoint& jt = joints[j];
      if (!std::isfinite(v)) {
        throw InvalidArgument(field, "joint '" + jt.name + "' expected a finite value, got " + Num(v));
      }
      if (jt.topology == robot::Topology::kBounded && (v < jt.lower - 1e-9 || v > jt.upper + 1e-9)) {
        throw InvalidArgument(field, "joint '" + jt.name + "' expected a value in [" + Num(jt.lower) + ", " +
                                         Num(jt.upper) + "], got " + Num(v));
      }
    }
  }
}

}  // namespace

std::vector<TrajectoryJoint> JointsFromModel(const robot::RobotModel& model, const std::vector<std::string>& names,
                                             double jerk_per_acceleration) {
  if (!(std::isfinite(jerk_per_acceleration) && jerk_per_acceleration > 0.0)) {
    throw InvalidArgument("jerk_per_acceleration", "expected a finite value > 0, got " + Num(jerk_per_acceleration));
  }
  std::vector<TrajectoryJoint> out;
  out.reserve(names.size());
  for (const std::string& name : names) {
    const robot::Variable& var = model.variables()[static_cast<std::size_t>(model.FindVariable(name))];
    TrajectoryJoint j;
    j.name = name;
    j.topology = var.topology;
    j.lower = var.limits.lower;
    j.upper = var.limits.upper;
    j.max_velocity = var.limits.max_velocity;
    j.max_acceleration = var.limits.max_acceleration;
    j.max_jerk = jerk_per_acceleration * var.limits.max_acceleration;
    out.push_back(std::move(j));
  }
  return out;
}

std::vector<TrajectoryJoint> JointsOfGroup(const robot::RobotModel& model, const std::string& group,
                                           double jerk_per_acceleration) {
  const robot::Group& g = model.FindGroup(group);
  std::vector<std::string> names;
  for (int v : g.variables) names.push_back(model.variables()[static_cast<std::size_t>(v)].name);
  return JointsFromModel(model, names, jerk_per_acceleration);
}

Trajectory::Trajectory() : impl_(std::make_shared<Impl>()) {}
Trajectory::Trajectory(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

const std::vector<TrajectoryJoint>& Trajectory::joints() const { return impl_->joints; }
std::vector<std::string> Trajectory::joint_names() const {
  std::vector<std::string> names;
  for (const auto& j : impl_->joints) names.push_back(j.name);
  return names;
}
int Trajectory::num_joints() const { return static_cast<int>(impl_->joints.size()); }
Profile Trajectory::profile() const { return impl_->profile; }
double Trajectory::duration() const { return impl_->duration; }
const TrajectoryStats& Trajectory::stats() const { return impl_->stats; }
const Eigen::VectorXd& Trajectory::start() const { return impl_->start; }
const Eigen::VectorXd& Trajectory::goal() const { return impl_->goal; }

void Trajectory::Evaluate(double t, Eigen::VectorXd& position, Eigen::VectorXd& velocity,
                          Eigen::VectorXd& acceleration, std::size_t* hint) const {
  const Impl& m = *impl_;
  const Eigen::Index n = static_cast<Eigen::Index>(m.joints.size());
  position.resize(n);
  velocity.resize(n);
  acceleration.resize(n);
  if (!(t < m.duration)) {
    position = m.goal;
    velocity.setZero();
    acceleration.setZero();
    return;
  }
  if (t < 0.0) t = 0.0;
  std::size_t idx = hint != nullptr ? *hint : 0;
  if (m.profile == Profile::kTimeOptimal) {
    const auto& ivs = m.intervals;
    auto start_of = [&](std::size_t i) { return ivs[i].phase.t0; };
    if (idx >= ivs.size() || start_of(idx) > t) idx = 0;
    std::size_t steps = 0;
    while (idx + 1 < ivs.size() && start_of(idx + 1) <= t && ++steps < 16) ++idx;
    if (idx + 1 < ivs.size() && start_of(idx + 1) <= t) {
      const auto it = std::upper_bound(ivs.begin() + static_cast<std::ptrdiff_t>(idx), ivs.end(), t,
                                       [](double tt, const Impl::Interval& iv) { return tt < iv.phase.t0; });
      idx = static_cast<std::size_t>(it - ivs.begin()) - 1;
    }
    const Impl::Interval& iv = ivs[idx];
    double s, sd, sdd;
    EvaluateInterval(iv.phase, t - iv.phase.t0, s, sd, sdd);
    const PathSegment& seg = m.paths[static_cast<std::size_t>(iv.path)].segments[static_cast<std::size_t>(iv.phase.segment)];
    seg.Position(s, position);
    seg.Derivatives(s, velocity, acceleration);  // f', f''
    acceleration = acceleration * (sd * sd) + velocity * sdd;
    velocity *= sd;
  } else {
    const auto& segs = m.segments;
    if (idx >= segs.size() || segs[idx].t0 > t) idx = 0;
    while (idx + 1 < segs.size() && segs[idx + 1].t0 <= t) ++idx;
    const Impl::Segment& seg = segs[idx];
    double s, v, a;
    seg.law.Evaluate(t - seg.t0, s, v, a);
    position = seg.from + s * seg.direction;
    velocity = v * seg.direction;
    acceleration = a * seg.direction;
  }
  if (hint != nullptr) *hint = idx;
}

Trajectory Parameterize(const std::vector<Eigen::VectorXd>& waypoints, const std::vector<TrajectoryJoint>& joints,
                        const TimeParameterizationParams& params) {
  CheckInputs(waypoints, joints, params);
  auto impl = std::make_shared<Trajectory::Impl>();
  impl->joints = joints;
  impl->profile = params.profile;
  const Eigen::Index n = static_cast<Eigen::Index>(joints.size());

  // Continuous joints take the shorter way round: unwrap each step. Repeated waypoints are dropped
  // (the last one replaces its duplicate so that the goal is exact).
  constexpr double kRepeat = 1e-9;
  std::vector<Eigen::VectorXd> kept;
  kept.reserve(waypoints.size());
  Eigen::VectorXd prev = waypoints[0];
  kept.push_back(prev);
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    Eigen::VectorXd q = waypoints[i];
    for (Eigen::Index j = 0; j < n; ++j) {
      if (joints[static_cast<std::size_t>(j)].topology == robot::Topology::kContinuous) {
        q[j] = prev[j] + WrapToPi(q[j] - prev[j]);
      }
    }
    prev = q;
    if ((q - kept.back()).norm() <= kRepeat) {
      if (i + 1 == waypoints.size() && kept.size() > 1) kept.back() = q;
      continue;
    }
    kept.push_back(q);
  }
  impl->start = kept.front();
  impl->goal = kept.back();
  impl->stats.waypoints = static_cast<int>(kept.size());

  Eigen::VectorXd vmax(n), amax(n), jmax(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const TrajectoryJoint& jt = joints[static_cast<std::size_t>(j)];
    vmax[j] = jt.max_velocity * params.velocity_scaling;
    amax[j] = jt.max_acceleration * params.acceleration_scaling;
    jmax[j] = jt.max_jerk * params.jerk_scaling;
  }

  double t = 0.0;
  if (kept.size() >= 2 && params.profile == Profile::kTimeOptimal) {
    impl->paths = BuildBlendedPaths(kept, params.max_deviation);
    for (std::size_t p = 0; p < impl->paths.size(); ++p) {
      const BlendedPath& path = impl->paths[p];
      impl->stats.blends += path.blends;
      const PhaseProfile prof = ComputeTimeOptimalProfile(path, vmax, amax, params.time_step);
      impl->stats.limit_stretch = std::max(impl->stats.limit_stretch, prof.stretch);
      impl->stats.switching_points += prof.switching_points;
      impl->stats.lowered_switching_points += prof.lowered_switching_points;
      impl->stats.max_lowering = std::max(impl->stats.max_lowering, prof.max_lowering);
      for (const PhaseInterval& iv : prof.intervals) {
        Trajectory::Impl::Interval flat;
        flat.path = static_cast<int>(p);
        flat.phase = iv;
        flat.phase.t0 += t;
        impl->intervals.push_back(flat);
      }
      t += prof.duration;
    }
    impl->stats.pieces = static_cast<int>(impl->paths.size());
    impl->stats.intervals = impl->intervals.size();
  } else if (kept.size() >= 2) {
    for (std::size_t i = 1; i < kept.size(); ++i) {
      Trajectory::Impl::Segment seg;
      seg.from = kept[i - 1];
      const Eigen::VectorXd delta = kept[i] - kept[i - 1];
      const double length = delta.norm();
      seg.direction = delta / length;
      // Path-coordinate limits: the tightest joint along the direction.
      double v = std::numeric_limits<double>::infinity(), a = v, jk = v;
      for (Eigen::Index j = 0; j < n; ++j) {
        const double u = std::abs(seg.direction[j]);
        if (u < 1e-15) continue;
        v = std::min(v, vmax[j] / u);
        a = std::min(a, amax[j] / u);
        jk = std::min(jk, jmax[j] / u);
      }
      seg.law = MakeDoubleS(length, v, a, jk);
      seg.t0 = t;
      t += seg.law.duration;
      impl->segments.push_back(std::move(seg));
    }
    impl->stats.pieces = static_cast<int>(impl->segments.size());
    impl->stats.intervals = 7 * impl->segments.size();
  }
  impl->duration = t;
  return Trajectory(std::move(impl));
}

}  // namespace synergos::trajectory
