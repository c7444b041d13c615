#include "core/trajectory/validate.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/collision/collision_checker.h"
#include "core/common/angles.h"
#include "core/common/check.h"
#include "core/common/error.h"

namespace synergos::trajectory {
namespace {

// Bound on the evaluation error of one sampled position, relative to 1 + |q| (a few dozen ulps:
// positions come out of a handful of multiply-adds). Finite differences divide it by their time
// steps; that propagated bound is added to each limit, so rounding never refuses a trajectory.
constexpr double kPositionRounding = 1e-13;

std::string Num(double v) {
  std::ostringstream os;
  os.precision(9);
  os << v;
  return os.str();
}

void RequireParam(double v, double lo, double hi, bool lo_open, const std::string& field) {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  if (!ok) {
    throw InvalidArgument(field, std::string("expected a value in ") + (lo_open ? "(" : "[") + Num(lo) + ", " +
                                     Num(hi) + "], got " + Num(v));
  }
}

std::string At(const SampledTrajectory& tr, long point) {
  std::string s = "point " + std::to_string(point);
  if (point >= 0 && static_cast<std::size_t>(point) < tr.points.size() && std::isfinite(tr.points[point].time)) {
    s += " (t = " + Num(tr.points[point].time) + " s)";
  }
  return s;
}

class Collector {
 public:
  explicit Collector(ValidationReport& r) : r_(r) {}
  bool Has(Check c) const {
    return std::any_of(r_.violations.begin(), r_.violations.end(), [c](const Violation& v) { return v.check == c; });
  }
  // Records the first violation of each check only.
  void Add(Check c, long point, const std::string& joint, double value, double limit, const std::string& message) {
    if (Has(c)) return;
    Violation v;
    v.check = c;
    v.point = point;
    v.joint = joint;
    v.value = value;
    v.limit = limit;
    v.message = std::string(CheckName(c)) + ": " + message;
    r_.violations.push_back(std::move(v));
  }
  void Sort() {
    std::stable_sort(r_.violations.begin(), r_.violations.end(),
                     [](const Violation& a, const Violation& b) { return a.check < b.check; });
  }

 private:
  ValidationReport& r_;
};

double Difference(double a, double b, bool continuous) { return continuous ? WrapToPi(a - b) : a - b; }

bool IsPrismatic(const robot::RobotModel& robot, int variable) {
  const robot::Variable& v = robot.variables()[static_cast<std::size_t>(variable)];
  return robot.joints()[static_cast<std::size_t>(v.joint)].kind == robot::JointKind::kPrismatic;
}

}  // namespace

const char* CheckName(Check check) {
  switch (check) {
    case Check::kFinite: return "finite";
    case Check::kJointNames: return "joint names";
    case Check::kTimes: return "times";
    case Check::kPosition: return "position";
    case Check::kVelocity: return "velocity";
    case Check::kAcceleration: return "acceleration";
    case Check::kJerk: return "jerk";
    case Check::kStartState: return "start state";
    case Check::kFinalVelocity: return "final velocity";
    case Check::kCollision: return "collision";
  }
  return "unknown";
}

std::string ValidationReport::Summary() const {
  std::string s;
  for (const Violation& v : violations) {
    if (!s.empty()) s += "; ";
    s += v.message;
  }
  return s;
}

std::optional<Violation> RecheckCollisions(const SampledTrajectory& tr, const CollisionRecheck& c,
                                           std::size_t* states_checked) {
  if (!c.world) throw InvalidArgument("collision.world", "expected a collision world, got none");
  const robot::RobotModel& robot = c.world->robot();
  RequireSize(c.full_state.size(), robot.num_variables(), "collision.full_state");
  RequireFinite(c.full_state, "collision.full_state");
  RequireParam(c.resolution_rad, 0.0, 1.0, true, "collision.resolution_rad");
  RequireParam(c.resolution_m, 0.0, 1.0, true, "collision.resolution_m");
  if (states_checked != nullptr) *states_checked = 0;
  const std::size_t n = tr.points.size();
  if (c.from_point >= n) return std::nullopt;

  const std::size_t m = tr.joint_names.size();
  std::vector<int> vars(m);
  std::vector<double> inv_step(m);
  std::vector<bool> continuous(m);
  for (std::size_t k = 0; k < m; ++k) {
    vars[k] = robot.FindVariable(tr.joint_names[k]);
    continuous[k] = robot.variables()[static_cast<std::size_t>(vars[k])].topology == robot::Topology::kContinuous;
    inv_step[k] = 1.0 / (IsPrismatic(robot, vars[k]) ? c.resolution_m : c.resolution_rad);
  }
  auto state_of = [&](std::size_t i) {
    Eigen::VectorXd s = c.full_state;
    for (std::size_t k = 0; k < m; ++k) {
      const double v = tr.points[i].position[static_cast<Eigen::Index>(k)];
      s[vars[k]] = continuous[k] ? WrapToPi(v) : v;
    }
    return s;
  };
  // Normalised step between two points: > 1 when some coordinate moves more than the resolution.
  auto step = [&](std::size_t a, std::size_t b) {
    double worst = 0.0;
    for (std::size_t k = 0; k < m; ++k) {
      const Eigen::Index j = static_cast<Eigen::Index>(k);
      const double d = Difference(tr.points[b].position[j], tr.points[a].position[j], continuous[k]);
      worst = std::max(worst, std::abs(d) * inv_step[k]);
    }
    return worst;
  };

  collision::CollisionChecker checker(c.world);
  const collision::PairSet& pairs = *c.world->AllPairs();
  const std::uint64_t version = c.world->scene()->version();
  auto report = [&](std::size_t point, const Eigen::VectorXd& state) {
    Violation v;
    v.check = Check::kCollision;
    v.point = static_cast<long>(point);
    v.value = 0.0;
    v.limit = c.world->MarginValue(c.margin);
    std::string bodies;
    for (const collision::Contact& contact : checker.Contacts(state, pairs, c.margin, c.allowed)) {
      bodies = "'" + contact.body_a + "' and '" + contact.body_b + "'";
      break;
    }
    v.message = std::string(CheckName(Check::kCollision)) + ": " + At(tr, v.point) + ": in collision in scene '" +
                c.world->scene()->name() + "' version " + std::to_string(version) + " (margin " + Num(v.limit) +
                " m)" + (bodies.empty() ? std::string() : ", bodies " + bodies);
    return v;
  };

  std::size_t checked = 1;
  Eigen::VectorXd from = state_of(c.from_point);
  if (checker.InCollision(from, pairs, c.margin, c.allowed)) {
    if (states_checked != nullptr) *states_checked = checked;
    return report(c.from_point, from);
  }
  collision::MotionParams mp;
  mp.max_step_rad = c.resolution_rad;
  mp.max_step_m = c.resolution_m;
  mp.check_start = false;
  std::size_t last = c.from_point;
  for (std::size_t i = c.from_point + 1; i < n; ++i) {
    // Checkpoints are the points where the next one would be more than one resolution step away
    // from the last checkpoint; the straight segments between checkpoints are checked at the
    // resolution (points this dense lie on those chords to within microradians).
    if (i + 1 < n && step(last, i + 1) <= 1.0) continue;
    const Eigen::VectorXd to = state_of(i);
    const collision::MotionResult r = checker.CheckMotion(from, to, pairs, c.margin, mp, c.allowed);
    checked += static_cast<std::size_t>(r.states_checked);
    if (!r.valid) {
      const double f = r.collision_fraction;
      const std::size_t point = last + static_cast<std::size_t>(std::lround(f * static_cast<double>(i - last)));
      Eigen::VectorXd at = from;
      for (Eigen::Index j = 0; j < at.size(); ++j) {
        const bool cont = robot.variables()[static_cast<std::size_t>(j)].topology == robot::Topology::kContinuous;
        at[j] = from[j] + f * Difference(to[j], from[j], cont);
      }
      if (states_checked != nullptr) *states_checked = checked;
      return report(point, at);
    }
    from = to;
    last = i;
  }
  if (states_checked != nullptr) *states_checked = checked;
  return std::nullopt;
}

ValidationReport ValidateTrajectory(const SampledTrajectory& tr, const std::vector<TrajectoryJoint>& joints,
                                    const Eigen::VectorXd& controller_state, const ValidationParams& p,
                                    const CollisionRecheck* collision) {
  RequireParam(p.limit_tolerance, 0.0, 0.1, false, "limit_tolerance");
  RequireParam(p.position_tolerance, 0.0, 0.1, false, "position_tolerance");
  RequireParam(p.start_tolerance, 0.0, 1.0, true, "start_tolerance");
  RequireParam(p.final_velocity_tolerance, 0.0, 1.0, false, "final_velocity_tolerance");

  ValidationReport report;
  Collector out(report);
  const std::size_t m = joints.size();
  const std::size_t n = tr.points.size();
  const Eigen::Index mi = static_cast<Eigen::Index>(m);

  // ---- shape: names, order, sizes -----------------------------------------------------------------
  if (tr.joint_names.size() != m) {
    out.Add(Check::kJointNames, -1, "", static_cast<double>(tr.joint_names.size()), static_cast<double>(m),
            "expected " + std::to_string(m) + " joints, got " + std::to_string(tr.joint_names.size()));
  } else {
    for (std::size_t k = 0; k < m; ++k) {
      if (tr.joint_names[k] != joints[k].name) {
        out.Add(Check::kJointNames, -1, tr.joint_names[k], static_cast<double>(k), static_cast<double>(k),
                "joint " + std::to_string(k) + " expected '" + joints[k].name + "', got '" + tr.joint_names[k] + "'");
        break;
      }
    }
  }
  if (n == 0) out.Add(Check::kJointNames, -1, "", 0.0, 1.0, "expected at least one point, got none");
  if (controller_state.size() != mi) {
    out.Add(Check::kStartState, -1, "", static_cast<double>(controller_state.size()), static_cast<double>(m),
            "expected a controller state of " + std::to_string(m) + " values, got " +
                std::to_string(controller_state.size()));
  }
  for (std::size_t i = 0; i < n && !out.Has(Check::kJointNames); ++i) {
    const TrajectoryPoint& pt = tr.points[i];
    if (pt.position.size() != mi || pt.velocity.size() != mi || pt.acceleration.size() != mi) {
      out.Add(Check::kJointNames, static_cast<long>(i), "", static_cast<double>(pt.position.size()),
              static_cast<double>(m),
              At(tr, static_cast<long>(i)) + ": expected " + std::to_string(m) +
                  " positions, velocities and accelerations, got " + std::to_string(pt.position.size()) + ", " +
                  std::to_string(pt.velocity.size()) + " and " + std::to_string(pt.acceleration.size()));
    }
  }
  if (out.Has(Check::kJointNames)) {
    out.Sort();
    return report;
  }

  // ---- finite values ------------------------------------------------------------------------------
  for (std::size_t i = 0; i < n && !out.Has(Check::kFinite); ++i) {
    const TrajectoryPoint& pt = tr.points[i];
    const long li = static_cast<long>(i);
    if (!std::isfinite(pt.time)) {
      out.Add(Check::kFinite, li, "", pt.time, 0.0, At(tr, li) + ": time expected finite, got " + Num(pt.time));
      break;
    }
    for (Eigen::Index k = 0; k < mi; ++k) {
      const char* what = nullptr;
      double v = 0.0;
      if (!std::isfinite(pt.position[k])) {
        what = "position";
        v = pt.position[k];
      } else if (!std::isfinite(pt.velocity[k])) {
        what = "velocity";
        v = pt.velocity[k];
      } else if (!std::isfinite(pt.acceleration[k])) {
        what = "acceleration";
        v = pt.acceleration[k];
      }
      if (what != nullptr) {
        const std::string& name = joints[static_cast<std::size_t>(k)].name;
        out.Add(Check::kFinite, li, name, v, 0.0,
                At(tr, li) + ", joint '" + name + "': " + what + " expected finite, got " + Num(v));
        break;
      }
    }
  }
  if (controller_state.size() == mi) {
    for (Eigen::Index k = 0; k < mi; ++k) {
      if (!std::isfinite(controller_state[k])) {
        const std::string& name = joints[static_cast<std::size_t>(k)].name;
        out.Add(Check::kStartState, -1, name, controller_state[k], 0.0,
                "controller state of joint '" + name + "' expected finite, got " + Num(controller_state[k]));
        break;
      }
    }
  }
  if (out.Has(Check::kFinite)) {
    out.Sort();
    return report;
  }

  // ---- times --------------------------------------------------------------------------------------
  for (std::size_t i = 1; i < n; ++i) {
    if (!(tr.points[i].time > tr.points[i - 1].time)) {
      const long li = static_cast<long>(i);
      out.Add(Check::kTimes, li, "", tr.points[i].time, tr.points[i - 1].time,
              At(tr, li) + ": expected a time after " + Num(tr.points[i - 1].time) + " s (point " +
                  std::to_string(i - 1) + "), got " + Num(tr.points[i].time) + " s");
      break;
    }
  }
  const bool times_ok = !out.Has(Check::kTimes);
  const double rel = 1.0 + p.limit_tolerance;

  // ---- limits on the samples ----------------------------------------------------------------------
  for (std::size_t i = 0; i < n; ++i) {
    const TrajectoryPoint& pt = tr.points[i];
    const long li = static_cast<long>(i);
    for (std::size_t k = 0; k < m; ++k) {
      const Eigen::Index j = static_cast<Eigen::Index>(k);
      const TrajectoryJoint& jt = joints[k];
      auto where = [&] { return At(tr, li) + ", joint '" + jt.name + "': "; };
      if (jt.topology == robot::Topology::kBounded &&
          (pt.position[j] < jt.lower - p.position_tolerance || pt.position[j] > jt.upper + p.position_tolerance)) {
        out.Add(Check::kPosition, li, jt.name, pt.position[j], pt.position[j] < jt.lower ? jt.lower : jt.upper,
                where() + "position " + Num(pt.position[j]) + " outside [" + Num(jt.lower) + ", " + Num(jt.upper) + "]");
      }
      const double vl = jt.max_velocity * rel;
      if (std::abs(pt.velocity[j]) > vl) {
        out.Add(Check::kVelocity, li, jt.name, std::abs(pt.velocity[j]), vl,
                where() + "sampled |velocity| " + Num(std::abs(pt.velocity[j])) + " exceeds the limit " + Num(vl));
      }
      const double al = jt.max_acceleration * rel;
      if (std::abs(pt.acceleration[j]) > al) {
        out.Add(Check::kAcceleration, li, jt.name, std::abs(pt.acceleration[j]), al,
                where() + "sampled |acceleration| " + Num(std::abs(pt.acceleration[j])) + " exceeds the limit " +
                    Num(al));
      }
      if (p.check_jerk && jt.max_jerk > 0.0 && i > 0 && times_ok) {
        const double dt = pt.time - tr.points[i - 1].time;
        const double jerk = std::abs(pt.acceleration[j] - tr.points[i - 1].acceleration[j]) / dt;
        const double jl = jt.max_jerk * rel + 1e-12 * (1.0 + jt.max_acceleration) / dt;
        if (jerk > jl) {
          out.Add(Check::kJerk, li, jt.name, jerk, jl,
                  where() + "|difference of sampled accelerations| / dt " + Num(jerk) + " exceeds the limit " + Num(jl));
        }
      }
    }
  }

  // ---- limits by divided differences of the positions ---------------------------------------------
  // k! · q[t_i, ..., t_{i+k}] is a weighted mean of the k-th derivative over [t_i, t_{i+k}] (positive
  // weights summing to 1), so it is bounded by the limit of that derivative on any grid, uniform or
  // not: these checks hold the stream itself to the limits, not only the sampled derivatives.
  if (times_ok && n >= 2) {
    for (std::size_t k = 0; k < m; ++k) {
      const Eigen::Index j = static_cast<Eigen::Index>(k);
      const TrajectoryJoint& jt = joints[k];
      const bool cont = jt.topology == robot::Topology::kContinuous;
      // v[i] = first difference over [t_i, t_{i+1}], ev[i] its rounding bound; a, ea likewise.
      std::vector<double> v(n - 1), ev(n - 1);
      for (std::size_t i = 0; i + 1 < n; ++i) {
        const double dt = tr.points[i + 1].time - tr.points[i].time;
        const double dq = Difference(tr.points[i + 1].position[j], tr.points[i].position[j], cont);
        v[i] = dq / dt;
        const double scale = 1.0 + std::max(std::abs(tr.points[i].position[j]), std::abs(tr.points[i + 1].position[j]));
        ev[i] = 2.0 * kPositionRounding * scale / dt;
        const double lim = jt.max_velocity * rel + ev[i];
        if (std::abs(v[i]) > lim) {
          const long li = static_cast<long>(i + 1);
          out.Add(Check::kVelocity, li, jt.name, std::abs(v[i]), lim,
                  At(tr, li) + ", joint '" + jt.name + "': |position difference| / dt over points " +
                      std::to_string(i) + "-" + std::to_string(i + 1) + " is " + Num(std::abs(v[i])) +
                      ", exceeds the limit " + Num(lim));
        }
      }
      std::vector<double> a(n >= 3 ? n - 2 : 0), ea(a.size());
      for (std::size_t i = 0; i + 2 < n; ++i) {
        const double span = tr.points[i + 2].time - tr.points[i].time;
        a[i] = 2.0 * (v[i + 1] - v[i]) / span;
        ea[i] = 2.0 * (ev[i] + ev[i + 1]) / span;
        const double lim = jt.max_acceleration * rel + ea[i];
        if (std::abs(a[i]) > lim) {
          const long li = static_cast<long>(i + 1);
          out.Add(Check::kAcceleration, li, jt.name, std::abs(a[i]), lim,
                  At(tr, li) + ", joint '" + jt.name + "': second divided difference of positions over points " +
                      std::to_string(i) + "-" + std::to_string(i + 2) + " gives |acceleration| " +
                      Num(std::abs(a[i])) + ", exceeds the limit " + Num(lim));
        }
      }
      if (p.check_jerk && jt.max_jerk > 0.0) {
        for (std::size_t i = 0; i + 3 < n; ++i) {
          const double span = tr.points[i + 3].time - tr.points[i].time;
          const double jerk = 3.0 * (a[i + 1] - a[i]) / span;
          const double lim = jt.max_jerk * rel + 3.0 * (ea[i] + ea[i + 1]) / span;
          if (std::abs(jerk) > lim) {
            const long li = static_cast<long>(i + 1);
            out.Add(Check::kJerk, li, jt.name, std::abs(jerk), lim,
                    At(tr, li) + ", joint '" + jt.name + "': third divided difference of positions over points " +
                        std::to_string(i) + "-" + std::to_string(i + 3) + " gives |jerk| " + Num(std::abs(jerk)) +
                        ", exceeds the limit " + Num(lim));
          }
        }
      }
    }
  }

  // ---- start and end ------------------------------------------------------------------------------
  if (n > 0 && controller_state.size() == mi && !out.Has(Check::kStartState)) {
    for (std::size_t k = 0; k < m; ++k) {
      const Eigen::Index j = static_cast<Eigen::Index>(k);
      const double d = std::abs(Difference(tr.points[0].position[j], controller_state[j],
                                           joints[k].topology == robot::Topology::kContinuous));
      if (d > p.start_tolerance) {
        out.Add(Check::kStartState, 0, joints[k].name, d, p.start_tolerance,
                At(tr, 0) + ", joint '" + joints[k].name + "': first position " + Num(tr.points[0].position[j]) +
                    " is " + Num(d) + " from the controller's state " + Num(controller_state[j]) +
                    ", more than the tolerance " + Num(p.start_tolerance));
        break;
      }
    }
  }
  if (n > 0) {
    const TrajectoryPoint& last = tr.points.back();
    for (std::size_t k = 0; k < m; ++k) {
      const double v = std::abs(last.velocity[static_cast<Eigen::Index>(k)]);
      if (v > p.final_velocity_tolerance) {
        const long li = static_cast<long>(n - 1);
        out.Add(Check::kFinalVelocity, li, joints[k].name, v, p.final_velocity_tolerance,
                At(tr, li) + ", joint '" + joints[k].name + "': final |velocity| " + Num(v) +
                    " expected at most " + Num(p.final_velocity_tolerance));
        break;
      }
    }
  }

  // ---- collision ----------------------------------------------------------------------------------
  if (collision != nullptr) {
    if (!collision->world) throw InvalidArgument("collision.world", "expected a collision world, got none");
    report.scene_version = collision->world->scene()->version();
    if (!out.Has(Check::kPosition)) {
      std::optional<Violation> hit = RecheckCollisions(tr, *collision, &report.collision_states_checked);
      if (hit) report.violations.push_back(std::move(*hit));
    }
  }
  out.Sort();
  return report;
}

ValidationReport RecheckRemainingPath(const SampledTrajectory& trajectory, double from_time,
                                      std::uint64_t validated_scene_version,
                                      const CollisionRecheck& collision) {
  if (!std::isfinite(from_time)) {
    throw InvalidArgument("from_time", "expected a finite time in seconds, got " + Num(from_time));
  }
  if (!collision.world) throw InvalidArgument("collision.world", "expected a collision world, got none");
  ValidationReport report;
  report.scene_version = collision.world->scene()->version();
  if (report.scene_version == validated_scene_version) return report;
  // The point in effect at from_time: the last one at or before it (times are increasing).
  const auto& pts = trajectory.points;
  const auto it = std::upper_bound(pts.begin(), pts.end(), from_time,
                                   [](double t, const TrajectoryPoint& p) { return t < p.time; });
  CollisionRecheck remaining = collision;
  remaining.from_point = it == pts.begin() ? 0 : static_cast<std::size_t>(it - pts.begin()) - 1;
  std::optional<Violation> hit = RecheckCollisions(trajectory, remaining, &report.collision_states_checked);
  if (hit) {
    hit->message += " (remaining path from t = " + Num(from_time) + " s, validated against scene version " +
                    std::to_string(validated_scene_version) + ")";
    report.violations.push_back(std::move(*hit));
  }
  return report;
}

void ThrowIfRefused(const ValidationReport& report) {
  if (report.ok()) return;
  bool malformed = false;
  for (const Violation& v : report.violations) {
    if (v.check != Check::kStartState && v.check != Check::kCollision) malformed = true;
  }
  if (malformed) throw InvalidArgument("trajectory", report.Summary());
  throw FailedPrecondition("trajectory: " + report.Summary());
}

}  // namespace synergos::trajectory
