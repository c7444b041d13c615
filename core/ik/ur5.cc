#include "core/ik/ur5.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/common/error.h"

namespace synergos::ik {
namespace {

constexpr double kHalfPi = 0.5 * kPi;

std::string Num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", v);
  return buffer;
}

void ValidatePose(const Eigen::Isometry3d& pose, double tolerance) {
  const Eigen::Matrix4d& m = pose.matrix();
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      if (!std::isfinite(m(r, c))) {
        throw InvalidArgument("pose", "expected finite values, element (" + std::to_string(r) + ", " +
                                          std::to_string(c) + ") is " + Num(m(r, c)));
      }
    }
  }
  if (m(3, 0) != 0.0 || m(3, 1) != 0.0 || m(3, 2) != 0.0 || m(3, 3) != 1.0) {
    throw InvalidArgument("pose", "expected the bottom row (0, 0, 0, 1), got (" + Num(m(3, 0)) + ", " +
                                      Num(m(3, 1)) + ", " + Num(m(3, 2)) + ", " + Num(m(3, 3)) + ")");
  }
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  const double deviation = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (deviation > tolerance) {
    throw InvalidArgument("pose", "expected an orthonormal rotation (max |R^T R - I| <= " + Num(tolerance) +
                                      "), got max |R^T R - I| = " + Num(deviation));
  }
  const double det = r.determinant();
  if (det < 0) {
    throw InvalidArgument("pose", "expected a proper rotation (det R = +1), got det R = " + Num(det));
  }
}

// Accepts v in [lo, hi], or in (lo, hi] when `open_low`; NaN fails both.
void RequireIn(double v, double lo, double hi, bool open_low, const char* field) {
  const bool low_ok = open_low ? v > lo : v >= lo;
  if (!(low_ok && v <= hi)) {
    throw InvalidArgument(field, std::string("expected a value in ") + (open_low ? "(" : "[") + Num(lo) +
                                     ", " + Num(hi) + "], got " + Num(v));
  }
}

void ValidateOptions(const Ur5IkOptions& o) {
  const Ur5Parameters& p = o.parameters;
  const double lengths[6] = {p.d1, p.a2, p.a3, p.d4, p.d5, p.d6};
  static const char* const kLengthFields[6] = {"options.parameters.d1", "options.parameters.a2",
                                               "options.parameters.a3", "options.parameters.d4",
                                               "options.parameters.d5", "options.parameters.d6"};
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(lengths[i])) {
      throw InvalidArgument(kLengthFields[i], "expected a finite length, got " + Num(lengths[i]));
    }
  }
  if (p.a2 == 0.0) throw InvalidArgument("options.parameters.a2", "expected a non-zero length, got 0");
  if (p.a3 == 0.0) throw InvalidArgument("options.parameters.a3", "expected a non-zero length, got 0");
  if (std::abs(p.a2) == std::abs(p.a3)) {
    throw InvalidArgument("options.parameters.a3",
                          "expected |a3| != |a2|, got |a3| = |a2| = " + Num(std::abs(p.a2)));
  }
  if (!(p.d4 > 0.0))
    throw InvalidArgument("options.parameters.d4", "expected a length > 0, got " + Num(p.d4));

  for (int j = 0; j < 6; ++j) {
    const double lo = o.lower[j];
    const double hi = o.upper[j];
    if (!std::isfinite(lo)) {
      throw InvalidArgument("options.lower[" + std::to_string(j) + "]",
                            "expected a finite limit, got " + Num(lo));
    }
    if (!std::isfinite(hi)) {
      throw InvalidArgument("options.upper[" + std::to_string(j) + "]",
                            "expected a finite limit, got " + Num(hi));
    }
    if (lo > hi) {
      throw InvalidArgument("options.lower[" + std::to_string(j) + "]",
                            "expected lower <= upper, got lower " + Num(lo) + " > upper " + Num(hi));
    }
    if (hi - lo > 2.0 * kTwoPi + 1e-9) {
      throw InvalidArgument("options.upper[" + std::to_string(j) + "]",
                            "expected upper - lower <= 4 pi, got " + Num(hi - lo));
    }
  }
  if (o.seed) {
    for (int j = 0; j < 6; ++j) {
      if (!std::isfinite((*o.seed)[j])) {
        throw InvalidArgument("options.seed", "expected finite values, element " + std::to_string(j) +
                                                  " is " + Num((*o.seed)[j]));
      }
    }
  }
  RequireIn(o.wrist_singular_threshold, 0.0, 1e-3, true, "options.wrist_singular_threshold");
  RequireIn(o.branch_merge_threshold, 0.0, 1e-3, true, "options.branch_merge_threshold");
  RequireIn(o.boundary_tolerance, 0.0, 1e-3, false, "options.boundary_tolerance");
}

// The copies q + 2πk of one joint value inside [lo, hi], in increasing order (at most 3 because
// hi − lo <= 4π).
int CopiesInLimits(double q, double lo, double hi, std::array<double, 3>& out) {
  const int k_lo = static_cast<int>(std::ceil((lo - q) / kTwoPi)) - 1;
  const int k_hi = static_cast<int>(std::floor((hi - q) / kTwoPi)) + 1;
  int n = 0;
  for (int k = k_lo; k <= k_hi && n < 3; ++k) {
    const double v = q + kTwoPi * k;
    if (v >= lo && v <= hi) out[n++] = v;
  }
  return n;
}

// Accumulates base solutions of one pose; all fixed-size.
class Solver {
 public:
  Solver(const Eigen::Isometry3d& pose, const Ur5IkOptions& options) : o_(options), p_(options.parameters) {
    r06_ = pose.linear();
    p5_ = pose.translation() - p_.d6 * r06_.col(2);
    preferred_theta6_ = options.seed ? WrapToPi((*options.seed)[5]) : 0.0;
  }

  void Solve() {
    // θ1. Axes 2, 3, 4 are parallel to z1 = (sin θ1, −cos θ1, 0) and the only offset along them is
    // d4 (z4 is perpendicular to z1), so z1·p5 = d4: r·sin(θ1 − ψ) = d4 for p5 = r (cos ψ, sin ψ, ·).
    const double r = std::hypot(p5_.x(), p5_.y());
    if (!(r > 0.0)) return;  // On z0: r < d4, unreachable.
    double k = p_.d4 / r;
    if (k > 1.0 + o_.boundary_tolerance) return;
    k = std::min(k, 1.0);
    const double psi = std::atan2(p5_.y(), p5_.x());
    const double sin_phi = std::sqrt((1.0 - k) * (1.0 + k));
    const bool shoulder_singular = sin_phi < o_.branch_merge_threshold;
    const double phi = shoulder_singular ? 0.0 : std::atan2(sin_phi, k);
    for (int shoulder : {1, -1}) {
      if (shoulder < 0 && shoulder_singular) break;
      SolveForTheta1(WrapToPi(psi + kHalfPi + shoulder * phi), shoulder, shoulder_singular);
    }
  }

  int count() const { return n_; }
  const Ur5IkSolution& solution(int i) const { return solutions_[i]; }

 private:
  void SolveForTheta1(double t1, int shoulder, bool shoulder_singular) {
    const double c1 = std::cos(t1);
    const double s1 = std::sin(t1);
    // R16 = R01ᵀ R06 with R01 = Rz(θ1) Rx(π/2), whose columns are x1 = (c1, s1, 0), y1 = z0 and
    // z1 = (s1, −c1, 0).
    Eigen::Matrix3d r16;
    r16.row(0) = c1 * r06_.row(0) + s1 * r06_.row(1);
    r16.row(1) = r06_.row(2);
    r16.row(2) = s1 * r06_.row(0) - c1 * r06_.row(1);
    // The wrist centre in frame 1, in the plane of axes 2-4.
    const double px = c1 * p5_.x() + s1 * p5_.y();
    const double py = p5_.z() - p_.d1;

    // R16 = Rz(θ234) Ry(−θ5) Rz(θ6); its last row is (sin θ5 cos θ6, −sin θ5 sin θ6, cos θ5).
    const double c5 = r16(2, 2);
    const double abs_s5 = std::hypot(r16(2, 0), r16(2, 1));
    const bool wrist_singular = abs_s5 < o_.wrist_singular_threshold;
    for (int wrist : {1, -1}) {
      if (wrist < 0 && wrist_singular) break;
      Ur5IkSolution base;
      base.q[0] = t1;
      base.shoulder = shoulder;
      base.wrist = wrist;
      base.shoulder_singular = shoulder_singular;
      base.wrist_singular = wrist_singular;
      double t5 = 0.0;
      double t6 = 0.0;
      if (wrist_singular) {
        // NOTE: axes 2, 3, 4 and 6 are parallel and the pose fixes only θ234 ± θ6; θ6 is chosen
        // (the seed's, else 0) and θ2, θ3, θ4 follow from it.
        t5 = c5 >= 0.0 ? 0.0 : -kPi;
        t6 = preferred_theta6_;
        base.free_joint = 5;
      } else {
        t5 = std::atan2(wrist * abs_s5, c5);
        t6 = std::atan2(-wrist * r16(2, 1), wrist * r16(2, 0));
      }
      base.q[4] = t5;
      base.q[5] = t6;
      if (SolvePlanar(base, r16, px, py) > 0 || !wrist_singular) continue;
      // The chosen θ6 leaves wrist 1 out of reach of the upper arm and forearm. Wrist 1 lies on a
      // circle of radius d5 about the wrist centre; put it on the line through the shoulder (the
      // nearest or farthest point), which reaches the annulus whenever any point of the circle does.
      const double rho = std::hypot(px, py);
      if (rho == 0.0) continue;
      for (int side : {1, -1}) {
        // Wrist 1 = p5 − d5 (sin θ234, −cos θ234): direction (sin θ234, −cos θ234) = side·p5/|p5|.
        const double t234 = std::atan2(side * px / rho, -side * py / rho);
        base.q[5] = Theta6FromTheta234(r16, t5, t234);
        if (SolvePlanar(base, r16, px, py) > 0) break;
      }
    }
  }

  // Rz(θ234) = R16 Rz(−θ6) Ry(θ5): its first column is R16 (cos θ5 cos θ6, −cos θ5 sin θ6, −sin θ5).
  static double Theta234(const Eigen::Matrix3d& r16, double t5, double t6) {
    const double c5 = std::cos(t5);
    const Eigen::Vector3d v(c5 * std::cos(t6), -c5 * std::sin(t6), -std::sin(t5));
    const Eigen::Vector3d col = r16 * v;
    return std::atan2(col.y(), col.x());
  }

  // Rz(θ6) = Ry(θ5) Rz(−θ234) R16, from its first column.
  static double Theta6FromTheta234(const Eigen::Matrix3d& r16, double t5, double t234) {
    const Eigen::Vector3d a = Eigen::AngleAxisd(-t234, Eigen::Vector3d::UnitZ()) * r16.col(0);
    const Eigen::Vector3d b = Eigen::AngleAxisd(t5, Eigen::Vector3d::UnitY()) * a;
    return std::atan2(b.y(), b.x());
  }

  // θ2, θ3, θ4 for the given θ1, θ5, θ6 (in `base`); appends up to two solutions, returns how many.
  int SolvePlanar(const Ur5IkSolution& base, const Eigen::Matrix3d& r16, double px, double py) {
    const double t234 = Theta234(r16, base.q[4], base.q[5]);
    // Wrist 1 (frame-4 origin) = wrist centre − d5 (sin θ234, −cos θ234) in the arm plane; the upper
    // arm and forearm reach it: (x, y) = Rz(θ2) (a2 + a3 cos θ3, a3 sin θ3).
    const double x = px - p_.d5 * std::sin(t234);
    const double y = py + p_.d5 * std::cos(t234);
    double c3 = (x * x + y * y - p_.a2 * p_.a2 - p_.a3 * p_.a3) / (2.0 * p_.a2 * p_.a3);
    if (std::abs(c3) > 1.0 + o_.boundary_tolerance) return 0;
    c3 = std::clamp(c3, -1.0, 1.0);
    const double abs_s3 = std::sqrt((1.0 - c3) * (1.0 + c3));
    const bool elbow_singular = abs_s3 < o_.branch_merge_threshold;
    int added = 0;
    for (int elbow : {1, -1}) {
      if (elbow < 0 && elbow_singular) break;
      const double t3 = elbow_singular ? (c3 > 0.0 ? 0.0 : -kPi) : std::atan2(elbow * abs_s3, c3);
      const double t2 = std::atan2(y, x) - std::atan2(p_.a3 * std::sin(t3), p_.a2 + p_.a3 * std::cos(t3));
      Ur5IkSolution s = base;
      s.elbow = elbow;
      s.elbow_singular = elbow_singular;
      s.q[1] = WrapToPi(t2);
      s.q[2] = WrapToPi(t3);
      s.q[3] = WrapToPi(t234 - t2 - t3);
      s.q[4] = WrapToPi(s.q[4]);
      s.q[5] = WrapToPi(s.q[5]);
      solutions_[n_++] = s;
      ++added;
    }
    return added;
  }

  const Ur5IkOptions& o_;
  const Ur5Parameters& p_;
  Eigen::Matrix3d r06_;
  Eigen::Vector3d p5_;
  double preferred_theta6_ = 0.0;
  std::array<Ur5IkSolution, 8> solutions_;
  int n_ = 0;
};

}  // namespace

Eigen::Isometry3d DhTransform(double theta, double d, double a, double alpha) {
  const double ct = std::cos(theta);
  const double st = std::sin(theta);
  const double ca = std::cos(alpha);
  const double sa = std::sin(alpha);
  Eigen::Isometry3d t;
  // clang-format off
  t.matrix() << ct, -st * ca, st * sa, a * ct,
                st, ct * ca, -ct * sa, a * st,
                0.0, sa, ca, d,
                0.0, 0.0, 0.0, 1.0;
  // clang-format on
  return t;
}

Eigen::Isometry3d Ur5ForwardKinematics(const Vector6d& q, const Ur5Parameters& p) {
  const double d[6] = {p.d1, 0.0, 0.0, p.d4, p.d5, p.d6};
  const double a[6] = {0.0, p.a2, p.a3, 0.0, 0.0, 0.0};
  const double alpha[6] = {kHalfPi, 0.0, 0.0, kHalfPi, -kHalfPi, 0.0};
  Eigen::Isometry3d t = DhTransform(q[0], d[0], a[0], alpha[0]);
  for (int i = 1; i < 6; ++i) t = t * DhTransform(q[i], d[i], a[i], alpha[i]);
  return t;
}

const char* ToString(Ur5IkStatus status) {
  switch (status) {
    case Ur5IkStatus::kSolved:
      return "solved";
    case Ur5IkStatus::kUnreachable:
      return "unreachable";
    case Ur5IkStatus::kOutsideLimits:
      return "outside_limits";
  }
  return "unknown";
}

Ur5IkResult SolveUr5Ik(const Eigen::Isometry3d& flange_in_base, const Ur5IkOptions& options) {
  RequireIn(options.orthonormality_tolerance, 0.0, 1e-2, true, "options.orthonormality_tolerance");
  ValidatePose(flange_in_base, options.orthonormality_tolerance);
  ValidateOptions(options);

  Solver solver(flange_in_base, options);
  solver.Solve();

  Ur5IkResult result;
  result.lower = options.lower;
  result.upper = options.upper;
  result.num_base_solutions = solver.count();
  if (solver.count() == 0) {
    result.status = Ur5IkStatus::kUnreachable;
    return result;
  }

  // Copies of every joint of every base solution inside the limits, counted first so that the
  // result vector is allocated exactly once.
  std::array<std::array<std::array<double, 3>, 6>, 8> copies;
  std::array<std::array<int, 6>, 8> num_copies;
  size_t total = 0;
  for (int i = 0; i < solver.count(); ++i) {
    size_t combinations = 1;
    for (int j = 0; j < 6; ++j) {
      int n = CopiesInLimits(solver.solution(i).q[j], options.lower[j], options.upper[j], copies[i][j]);
      if (n > 0 && !options.include_2pi_copies) {
        // Keep the copy nearest the base value.
        int best = 0;
        for (int c = 1; c < n; ++c) {
          if (std::abs(copies[i][j][c] - solver.solution(i).q[j]) <
              std::abs(copies[i][j][best] - solver.solution(i).q[j])) {
            best = c;
          }
        }
        copies[i][j][0] = copies[i][j][best];
        n = 1;
      }
      num_copies[i][j] = n;
      combinations *= static_cast<size_t>(n);
    }
    total += combinations;
  }
  if (total == 0) {
    result.status = Ur5IkStatus::kOutsideLimits;
    return result;
  }
  result.solutions.reserve(total);
  for (int i = 0; i < solver.count(); ++i) {
    bool empty = false;
    for (int j = 0; j < 6; ++j) empty = empty || num_copies[i][j] == 0;
    if (empty) continue;
    std::array<int, 6> digit{};  // Mixed-radix counter over the copies of each joint.
    while (true) {
      Ur5IkSolution s = solver.solution(i);
      for (int j = 0; j < 6; ++j) s.q[j] = copies[i][j][digit[j]];
      result.solutions.push_back(s);
      int j = 0;
      while (j < 6 && ++digit[j] == num_copies[i][j]) digit[j++] = 0;
      if (j == 6) break;
    }
  }
  result.status = Ur5IkStatus::kSolved;
  return result;
}

std::optional<Vector6d> NearestSolution(const Ur5IkResult& result, const Vector6d& seed) {
  for (int j = 0; j < 6; ++j) {
    if (!std::isfinite(seed[j])) {
      throw InvalidArgument("seed",
                            "expected finite values, element " + std::to_string(j) + " is " + Num(seed[j]));
    }
  }
  std::optional<Vector6d> best;
  double best_distance = 0.0;
  for (const Ur5IkSolution& s : result.solutions) {
    Vector6d candidate;
    double distance = 0.0;
    for (int j = 0; j < 6; ++j) {
      std::array<double, 3> copies;
      const int n = CopiesInLimits(s.q[j], result.lower[j], result.upper[j], copies);
      double value = s.q[j];  // Inside the limits by construction; kept if the limits changed.
      for (int c = 0; c < n; ++c) {
        if (std::abs(copies[c] - seed[j]) < std::abs(value - seed[j])) value = copies[c];
      }
      candidate[j] = value;
      distance += (value - seed[j]) * (value - seed[j]);
    }
    if (!best || distance < best_distance) {
      best = candidate;
      best_distance = distance;
    }
  }
  return best;
}

}  // namespace synergos::ik
