#include "core/trajectory/path.h"

#include <algorithm>
#include <cmath>

namespace synergos::trajectory {
namespace {

constexpr double kPiValue = 3.14159265358979323846;
// Below this turn angle a waypoint is passed straight: the velocity direction changes by less than
// 1e-10, i.e. a velocity step far below any limit tolerance.
constexpr double kStraightAngle = 1e-10;
// Within this of π the path reverses: it is split there into two rest-to-rest paths.
constexpr double kReversalMargin = 1e-3;
// Straight pieces shorter than this (what is left between two blends that each take half of a
// segment) are dropped.
constexpr double kMinLineLength = 1e-12;

PathSegment Line(const Eigen::VectorXd& from, const Eigen::VectorXd& to) {
  PathSegment seg;
  seg.kind = PathSegment::Kind::kLinear;
  seg.length = (to - from).norm();
  seg.start = from;
  seg.x = (to - from) / seg.length;
  return seg;
}

}  // namespace

void PathSegment::Position(double s, Eigen::VectorXd& out) const {
  if (kind == Kind::kLinear) {
    out = start + s * x;
    return;
  }
  const double half = std::sin(s / (2.0 * radius));
  out = start + (radius * std::sin(s / radius)) * y - (2.0 * radius * half * half) * x;
}

void PathSegment::Derivatives(double s, Eigen::VectorXd& first, Eigen::VectorXd& second) const {
  if (kind == Kind::kLinear) {
    first = x;
    second.setZero(x.size());
    return;
  }
  const double c = std::cos(s / radius);
  const double sn = std::sin(s / radius);
  first = c * y - sn * x;
  second = (-1.0 / radius) * (c * x + sn * y);
}

std::vector<BlendedPath> BuildBlendedPaths(const std::vector<Eigen::VectorXd>& waypoints, double max_deviation) {
  std::vector<BlendedPath> paths;
  const std::size_t n = waypoints.size();
  BlendedPath current;
  current.first = waypoints[0];
  // Where the next straight piece starts: the previous waypoint or the end of the previous blend.
  Eigen::VectorXd line_start = waypoints[0];
  for (std::size_t i = 1; i < n; ++i) {
    const Eigen::VectorXd& q = waypoints[i];
    if (i + 1 == n) {
      if ((q - line_start).norm() > kMinLineLength) current.segments.push_back(Line(line_start, q));
      current.last = q;
      paths.push_back(std::move(current));
      break;
    }
    const Eigen::VectorXd& prev = waypoints[i - 1];
    const Eigen::VectorXd& next = waypoints[i + 1];
    const double len_in = (q - prev).norm();
    const double len_out = (next - q).norm();
    const Eigen::VectorXd u_in = (q - prev) / len_in;
    const Eigen::VectorXd u_out = (next - q) / len_out;
    const double cos_a = u_in.dot(u_out);
    Eigen::VectorXd perp = u_out - cos_a * u_in;  // component of u_out normal to u_in, |perp| = sin α
    const double alpha = std::atan2(perp.norm(), cos_a);
    if (alpha < kStraightAngle) continue;  // the straight piece runs on through q
    if (alpha > kPiValue - kReversalMargin) {
      // Reversal: end this path at q, start a new one there.
      if ((q - line_start).norm() > kMinLineLength) current.segments.push_back(Line(line_start, q));
      current.last = q;
      paths.push_back(std::move(current));
      current = BlendedPath{};
      current.first = q;
      line_start = q;
      continue;
    }
    // Kunz & Stilman Eq. (3)-(5): the blend starts and ends `ell` from q along the segments; its
    // deviation from q is ell·(1 − cos(α/2))/sin(α/2) <= max_deviation.
    const double half = 0.5 * alpha;
    const double ell = std::min({0.5 * len_in, 0.5 * len_out,
                                 max_deviation * std::sin(half) / (1.0 - std::cos(half))});
    const double radius = ell / std::tan(half);
    const Eigen::VectorXd arc_start = q - ell * u_in;
    if ((arc_start - line_start).norm() > kMinLineLength) current.segments.push_back(Line(line_start, arc_start));
    PathSegment arc;
    arc.kind = PathSegment::Kind::kCircular;
    arc.radius = radius;
    arc.length = radius * alpha;
    arc.start = arc_start;
    arc.y = u_in;
    arc.x = -perp / perp.norm();  // centre -> first point is opposite to the turn direction
    current.segments.push_back(std::move(arc));
    ++current.blends;
    line_start = q + ell * u_out;
  }
  return paths;
}

}  // namespace synergos::trajectory
