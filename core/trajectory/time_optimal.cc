#include "core/trajectory/time_optimal.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

// Kunz & Stilman, "Time-optimal trajectory generation for path following with bounded acceleration
// and velocity", RSS 2012, Sec. IV-VI, in the (s, w = ṡ²) plane (docs/trajectory.md, "Profiles").
//
// In that plane a constant path acceleration u = s̈ is a straight line (dw/ds = 2u), and every joint
// constraint is linear in (u, w) at a given s: |f'_j u + f''_j w| <= a_j, f'_j² w <= v_j². The profile
// is a chain of such lines ("pieces"), each inside one path segment. Straight segments are integrated
// in closed form with the exact limits. On blends every step is solved for the extreme admissible u
// with the constraints at BOTH of its ends (limits reduced by kArcSlack) and then checked against the
// full limits over its whole length with a bound on the interpolation error, so the limits hold
// between integration points by construction: no stretch of time is needed afterwards.

namespace synergos::trajectory {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Relative reduction of the velocity and acceleration limits used by the integration on blends. It is
// the room for the interpolation error of a step (bounded below and checked) and for rounding, so that
// the full limits hold everywhere. Straight segments use the full limits.
constexpr double kArcSlack = 1e-4;
// Largest integration step on a blend, rad of arc.
constexpr double kMaxArcStep = 0.01;
// A blend step that fails at this length (rad of arc) means the limit curve is reached.
constexpr double kMinArcStep = 1e-10;
// Spacing of the switching-point scan on a blend, rad of arc.
constexpr double kScanStep = 0.005;
// Distance at which the one-sided slopes of the limit curve are taken, rad of arc, and the tolerance of
// the switching-point conditions (relative to the natural slope scale w / r).
constexpr double kSlopeStep = 1e-6;
constexpr double kSlopeTolerance = 1e-7;
// A joint with |f'_j| at most this constrains the acceleration limit curve only through its curvature
// term (|f''_j| w <= a_j); the error of that is of the order of |f'_j| relative.
constexpr double kSingularTangent = 1e-9;
// Where the admissible interval at the limit curve is evaluated: this fraction below it (in w).
constexpr double kBelow = 1e-9;
// Switching points start this fraction below the limit curve (in w).
constexpr double kSwitchBelow = 1e-6;
// Bisection steps locating a switching point between two scan points.
constexpr int kBisections = 32;
// Relative lowerings of a switching point (of its w) tried when the backward integration from it
// cannot be completed (docs/trajectory.md, "Local fallback"). The first entry is the switching point
// itself.
constexpr double kLowerings[] = {0.0, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 0.1, 0.3, 0.6, 0.9, 1.0};
// Upper bound on integration steps of one profile: a defect guard, never expected to be reached.
constexpr std::size_t kMaxSteps = 50'000'000;

// A constant-path-acceleration piece of the profile: w = ṡ² goes linearly from w0 at s0 to w1 at s1
// (s0 < s1, local to segment `seg`) with s̈ = u.
struct Piece {
  int seg = 0;
  double s0 = 0.0, s1 = 0.0;
  double w0 = 0.0, w1 = 0.0;
  double u = 0.0;

  double W(double s) const {
    if (s1 <= s0) return w1;
    return w0 + (w1 - w0) * ((s - s0) / (s1 - s0));
  }
};

// A point of the phase plane.
struct Point {
  int seg = 0;
  double s = 0.0;
  double w = 0.0;
};

// Per-segment data of the limit curves.
struct SegmentData {
  bool line = true;
  double length = 0.0;
  double radius = 0.0;
  // Lines: the path-acceleration bound and the velocity limit (in w) of the tightest joint.
  double line_acc = kInf;
  double line_wv = kInf;
  // Blends: amplitude R_j of f'_j = R_j cos(s/r + φ_j), and min_j a_j / R_j, min_j v_j² / R_j².
  Eigen::VectorXd amplitude;
  double min_a_over_amp = kInf;
  double min_v2_over_amp2 = kInf;
  // Blends: where some f'_j = 0 (the acceleration limit curve is not differentiable there).
  std::vector<double> singular;
};

class Integrator {
 public:
  Integrator(const BlendedPath& path, const Eigen::VectorXd& vmax, const Eigen::VectorXd& amax,
             double time_step)
      : path_(path), vmax_(vmax), amax_(amax), dt_(time_step) {
    const Eigen::Index n = vmax.size();
    va_ = vmax * (1.0 - kArcSlack);
    aa_ = amax * (1.0 - kArcSlack);
    va2_ = va_.cwiseProduct(va_);
    vmax2_ = vmax.cwiseProduct(vmax);
    segs_.resize(path.segments.size());
    profile_.reserve(64 * path.segments.size());
    for (std::size_t g = 0; g < path.segments.size(); ++g) {
      const PathSegment& ps = path.segments[g];
      SegmentData& d = segs_[g];
      d.length = ps.length;
      d.line = ps.kind == PathSegment::Kind::kLinear;
      if (d.line) {
        for (Eigen::Index j = 0; j < n; ++j) {
          const double x = std::abs(ps.x[j]);
          if (x == 0.0) continue;
          d.line_acc = std::min(d.line_acc, amax[j] / x);
          d.line_wv = std::min(d.line_wv, vmax2_[j] / (x * x));
        }
        continue;
      }
      d.radius = ps.radius;
      d.amplitude.resize(n);
      const double alpha = ps.length / ps.radius;
      for (Eigen::Index j = 0; j < n; ++j) {
        // f'_j(s) = y_j cos θ − x_j sin θ, θ = s / r.
        const double amp = std::hypot(ps.x[j], ps.y[j]);
        d.amplitude[j] = amp;
        if (amp == 0.0) continue;
        d.min_a_over_amp = std::min(d.min_a_over_amp, amax[j] / amp);
        d.min_v2_over_amp2 = std::min(d.min_v2_over_amp2, vmax2_[j] / (amp * amp));
        double theta = std::atan2(ps.y[j], ps.x[j]);  // y_j cos θ = x_j sin θ
        if (theta < 0.0) theta += 3.14159265358979323846;
        if (theta > 0.0 && theta < alpha) d.singular.push_back(theta * ps.radius);
      }
      std::sort(d.singular.begin(), d.singular.end());
    }
  }

  PhaseProfile Run();

 private:
  int num_segments() const { return static_cast<int>(segs_.size()); }
  double Len(int g) const { return segs_[static_cast<std::size_t>(g)].length; }
  const SegmentData& Seg(int g) const { return segs_[static_cast<std::size_t>(g)]; }

  // ---- limit curves (Kunz & Stilman Sec. V), in w -------------------------------------------------

  // Velocity limit curve at a blend point: min_j v_j² / f'_j² (reduced limits).
  double VelocityCurve(const Eigen::VectorXd& fp) const {
    double best = kInf;
    for (Eigen::Index j = 0; j < fp.size(); ++j) {
      const double f2 = fp[j] * fp[j];
      if (f2 > 0.0) best = std::min(best, va2_[j] / f2);
    }
    return best;
  }

  // Acceleration limit curve at a blend point (Kunz & Stilman Eq. 31-32, in w): the largest w for
  // which the admissible intervals |u + (f''_j/f'_j) w| <= a_j/|f'_j| of all joints intersect:
  // pairwise |f''_i/f'_i − f''_j/f'_j| w <= a_i/|f'_i| + a_j/|f'_j|, and |f''_j| w <= a_j where f'_j = 0.
  //
  // The pairwise minimum is the root of the concave, piecewise linear
  //   F(w) = min_i (W_i − r_i w) + min_j (W_j + r_j w)   (r = f''/f', W = a/|f'|),
  // found by Newton's method from the right: each step is the root of the active pair, which never
  // undershoots, and it stops at the binding pair after a few O(n) steps.
  double AccelerationCurve(const Eigen::VectorXd& fp, const Eigen::VectorXd& fpp) {
    const Eigen::Index n = fp.size();
    ratio_.resize(n);
    width_.resize(n);
    double best = kInf;
    Eigen::Index m = 0;
    Eigen::Index imax = 0, imin = 0;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (std::abs(fp[j]) <= kSingularTangent) {
        const double c = std::abs(fpp[j]);
        if (c > 0.0) best = std::min(best, aa_[j] / c);
        continue;
      }
      ratio_[m] = fpp[j] / fp[j];
      width_[m] = aa_[j] / std::abs(fp[j]);
      if (ratio_[m] > ratio_[imax]) imax = m;
      if (ratio_[m] < ratio_[imin]) imin = m;
      ++m;
    }
    if (m < 2 || !(ratio_[imax] > ratio_[imin])) return best;
    double w = (width_[imax] + width_[imin]) / (ratio_[imax] - ratio_[imin]);
    for (int it = 0; it < 64; ++it) {
      Eigen::Index i = 0, j = 0;
      double up = kInf, down = kInf;
      for (Eigen::Index k = 0; k < m; ++k) {
        const double a = width_[k] - ratio_[k] * w;
        const double b = width_[k] + ratio_[k] * w;
        if (a < up) {
          up = a;
          i = k;
        }
        if (b < down) {
          down = b;
          j = k;
        }
      }
      // F(w) >= 0: w is the root. (Not tested with a tolerance: near-singular joints make F's terms
      // large; their slopes are as large, so the root is still found precisely.)
      if (up + down >= 0.0 || i == j) break;
      const double next = (width_[i] + width_[j]) / (ratio_[i] - ratio_[j]);
      if (!(next < w)) break;
      w = next;
    }
    return std::min(best, w);
  }

  // The limit curve min(ALC, VLC) at (g, s): lines have only the velocity limit (full limits).
  // Remembers the last few values: the switching-point search asks for the same points repeatedly.
  double Limit(int g, double s) {
    const SegmentData& d = Seg(g);
    if (d.line) return d.line_wv;
    for (const LimitMemo& m : limit_memo_) {
      if (m.seg == g && m.s == s) return m.value;
    }
    const Derivatives& f = Derivs(g, s);
    LimitMemo& m = limit_memo_[limit_next_];
    limit_next_ = (limit_next_ + 1) % limit_memo_.size();
    m = LimitMemo{g, s, std::min(VelocityCurve(f.first), AccelerationCurve(f.first, f.second))};
    return m.value;
  }

  // f'(s) and f''(s) of blend g (as PathSegment::Derivatives), from a small cache: integration steps
  // share their ends.
  struct Derivatives {
    int seg = -1;
    double s = 0.0;
    Eigen::VectorXd first, second;
  };
  const Derivatives& Derivs(int g, double s) {
    for (std::size_t k = 0; k < deriv_cache_.size(); ++k) {
      Derivatives& d = deriv_cache_[k];
      if (d.seg == g && d.s == s) {
        // Never the next to be overwritten: a step holds its two ends at once.
        if (deriv_next_ == k) deriv_next_ = (deriv_next_ + 1) % deriv_cache_.size();
        return d;
      }
    }
    Derivatives& d = deriv_cache_[deriv_next_];
    deriv_next_ = (deriv_next_ + 1) % deriv_cache_.size();
    const PathSegment& ps = path_.segments[static_cast<std::size_t>(g)];
    const double theta = s / ps.radius;
    const double c = std::cos(theta), sn = std::sin(theta);
    const double k = -1.0 / ps.radius;
    const Eigen::Index n = ps.x.size();
    d.first.resize(n);
    d.second.resize(n);
    const double* x = ps.x.data();
    const double* y = ps.y.data();
    for (Eigen::Index j = 0; j < n; ++j) {
      d.first[j] = c * y[j] - sn * x[j];
      d.second[j] = k * (c * x[j] + sn * y[j]);
    }
    d.seg = g;
    d.s = s;
    return d;
  }

  // ---- one integration step on a blend -------------------------------------------------------------

  // Intersects [lo, hi] with {u : |a u + b| <= limit}; false when it is empty for every u.
  static bool Constrain(double a, double b, double limit, double& lo, double& hi) {
    if (a > 0.0) {
      lo = std::max(lo, (-limit - b) / a);
      hi = std::min(hi, (limit - b) / a);
    } else if (a < 0.0) {
      lo = std::max(lo, (limit - b) / a);
      hi = std::min(hi, (-limit - b) / a);
    } else if (std::abs(b) > limit) {
      return false;
    }
    return true;
  }

  // A step on blend g over [sa, sb] from the known w at one end (sa when `forward`, else sb), at the
  // largest (forward) or smallest (backward) constant u for which both ends satisfy the reduced
  // limits; then the whole step is checked against the full limits: the joint accelerations and
  // squared velocities are smooth in s with second derivatives bounded by
  //   |(f'_j u + f''_j w)''| <= R_j (5|u| + w/r) / r²,   |(f'_j² w)''| <= R_j² (2w/r² + 4|u|/r),
  // so their maxima over the step exceed the larger end value by at most that bound · (sb − sa)²/8.
  // Returns false when no such u exists (the limit curve is reached) or the check fails.
  bool ArcStep(int g, double sa, double sb, double w_known, bool forward, Piece* out) {
    ++steps_;
    const SegmentData& d = Seg(g);
    const Derivatives& da = Derivs(g, sa);
    const Derivatives& db = Derivs(g, sb);
    const Eigen::VectorXd& fa_ = da.first;
    const Eigen::VectorXd& fpa_ = da.second;
    const Eigen::VectorXd& fb_ = db.first;
    const Eigen::VectorXd& fpb_ = db.second;
    const double h = sb - sa;
    const Eigen::Index n = fa_.size();
    double lo = -kInf, hi = kInf;
    double u = 0.0, wa = 0.0, wb = 0.0;
    if (forward) {
      wa = w_known;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (!Constrain(fa_[j], fpa_[j] * wa, aa_[j], lo, hi)) return false;
        if (!Constrain(fb_[j] + 2.0 * h * fpb_[j], fpb_[j] * wa, aa_[j], lo, hi)) return false;
      }
      lo = std::max(lo, -wa / (2.0 * h));
      if (!(lo <= hi)) return false;
      u = std::min(hi, (VelocityCurve(fb_) - wa) / (2.0 * h));
      if (!(u >= lo)) return false;
      wb = std::max(0.0, wa + 2.0 * h * u);
    } else {
      wb = w_known;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (!Constrain(fb_[j], fpb_[j] * wb, aa_[j], lo, hi)) return false;
        if (!Constrain(fa_[j] - 2.0 * h * fpa_[j], fpa_[j] * wb, aa_[j], lo, hi)) return false;
      }
      hi = std::min(hi, wb / (2.0 * h));
      if (!(lo <= hi)) return false;
      u = std::max(lo, (wb - VelocityCurve(fa_)) / (2.0 * h));
      if (!(u <= hi)) return false;
      wa = std::max(0.0, wb - 2.0 * h * u);
    }
    // Dense check against the full limits.
    const double r = d.radius;
    const double wmax = std::max(wa, wb);
    const double h2 = h * h / 8.0;
    const double acc_bound = (5.0 * std::abs(u) + wmax / r) / (r * r) * h2;
    const double vel_bound = (2.0 * wmax / (r * r) + 4.0 * std::abs(u) / r) * h2;
    for (Eigen::Index j = 0; j < n; ++j) {
      const double amp = d.amplitude[j];
      const double ga = std::abs(fa_[j] * u + fpa_[j] * wa);
      const double gb = std::abs(fb_[j] * u + fpb_[j] * wb);
      if (std::max(ga, gb) + amp * acc_bound > amax_[j]) return false;
      const double va = fa_[j] * fa_[j] * wa;
      const double vb = fb_[j] * fb_[j] * wb;
      if (std::max(va, vb) + amp * amp * vel_bound > vmax2_[j]) return false;
    }
    *out = Piece{g, sa, sb, wa, wb, u};
    return true;
  }

  // Nominal step length on blend g at path velocity² w with |u| about u_scale: at most kMaxArcStep rad
  // of arc and the time step, and short enough that the interpolation bounds of ArcStep stay within
  // half of kArcSlack.
  double NominalArcStep(int g, double w, double u_scale) const {
    const SegmentData& d = Seg(g);
    const double r = d.radius;
    double theta = kMaxArcStep;
    const double w_est = 2.0 * w + 1e-300;
    const double acc_den = 5.0 * std::abs(u_scale) + w_est / r;
    if (acc_den > 0.0) theta = std::min(theta, std::sqrt(4.0 * kArcSlack * d.min_a_over_amp / acc_den));
    const double vel_den = 2.0 * w_est + 4.0 * std::abs(u_scale) * r;
    if (vel_den > 0.0) theta = std::min(theta, std::sqrt(8.0 * kArcSlack * d.min_v2_over_amp2 / vel_den));
    double h = theta * r;
    const double by_time = std::sqrt(w) * dt_ + 0.5 * std::abs(u_scale) * dt_ * dt_;
    if (by_time > 0.0) h = std::min(h, by_time);
    return std::max(h, 1e3 * kMinArcStep * r);
  }

  // ---- forward integration (Kunz & Stilman Sec. VI-A) ---------------------------------------------

  struct ForwardResult {
    bool reached_end = false;
    Point hit;  ///< where the limit curve stopped the integration (the last valid position)
  };

  // Integrates at the largest admissible path acceleration from `from` (the last point of the
  // profile), following the velocity limit curve where its slope is admissible, until the path end or
  // the limit curve.
  ForwardResult Forward(Point from) {
    ForwardResult res;
    Point cur = from;
    double u_scale = 0.0;
    for (;;) {
      if (cur.s >= Len(cur.seg)) {
        if (cur.seg + 1 == num_segments()) {
          res.reached_end = true;
          return res;
        }
        cur = Point{cur.seg + 1, 0.0, cur.w};
        continue;
      }
      const SegmentData& d = Seg(cur.seg);
      if (d.line) {
        // Closed form: full acceleration up to the velocity limit, then cruise.
        const double len = d.length;
        const double wv = d.line_wv;
        double w = std::min(cur.w, wv);
        if (w < wv) {
          const double s_v = cur.s + (wv - w) / (2.0 * d.line_acc);
          if (s_v < len) {
            Append(Piece{cur.seg, cur.s, s_v, w, wv, d.line_acc});
            Append(Piece{cur.seg, s_v, len, wv, wv, 0.0});
            w = wv;
          } else {
            const double w1 = std::min(wv, w + 2.0 * d.line_acc * (len - cur.s));
            Append(Piece{cur.seg, cur.s, len, w, w1, d.line_acc});
            w = w1;
          }
        } else {
          Append(Piece{cur.seg, cur.s, len, wv, wv, 0.0});
        }
        cur = Point{cur.seg, len, w};
        continue;
      }
      // A blend: steps of at most the nominal length, halved on failure.
      const double len = d.length;
      const double min_step = kMinArcStep * d.radius;
      double h = NominalArcStep(cur.seg, cur.w, u_scale);
      for (;;) {
        if (cur.s >= len) break;
        double sb = cur.s + h;
        if (sb > len - 0.25 * h) sb = len;
        Piece p;
        if (ArcStep(cur.seg, cur.s, sb, cur.w, true, &p)) {
          Append(p);
          cur = Point{cur.seg, sb, p.w1};
          u_scale = p.u;
          h = std::min(2.0 * h, NominalArcStep(cur.seg, cur.w, u_scale));
          continue;
        }
        h *= 0.5;
        if (h < min_step) {
          res.hit = cur;
          return res;
        }
        if (steps_ > kMaxSteps) throw std::logic_error("time-optimal profile: too many integration steps");
      }
    }
  }

  // ---- switching points (Kunz & Stilman Sec. VI-B) ------------------------------------------------

  // Smallest admissible u (reduced limits) just below the limit curve at (g, s) of a blend. On the
  // acceleration limit curve the admissible interval collapses to one value.
  double CurveLow(int g, double s) {
    const double w = Limit(g, s) * (1.0 - kBelow);
    const Derivatives& f = Derivs(g, s);
    double lo = -kInf, hi = kInf;
    for (Eigen::Index j = 0; j < f.first.size(); ++j) Constrain(f.first[j], f.second[j] * w, aa_[j], lo, hi);
    return lo <= hi ? lo : 0.5 * (lo + hi);
  }

  double SlopeStep(int g) const { return kSlopeStep * Seg(g).radius; }
  double SlopeTolerance(int g, double w) const { return kSlopeTolerance * w / Seg(g).radius; }

  // The switching-point conditions at (g, s) for w at (or just below) the limit curve, with the curve's
  // one-sided slopes (in w, over kSlopeStep) and the phase slopes 2u in the middle of those intervals,
  // so that they hold at points where the curve is not differentiable:
  //  - backward: the minimum-acceleration trajectory, integrated backward, stays below the curve
  //    (the curve's left slope <= 2 u_min on the left),
  //  - forward: some admissible trajectory leaves forward without crossing the curve (the curve's right
  //    slope >= 2 u_min on the right).
  // Where w is clearly below the curve on one side (a drop of the curve at a boundary) that side holds.
  bool BackwardOk(int g, double s, double w) {
    if (s <= 0.0) {
      if (g == 0) return true;
      --g;
      s = Len(g);
    }
    const SegmentData& d = Seg(g);
    const double l = Limit(g, s);
    if (d.line) return w <= l;
    if (w < l * (1.0 - 10.0 * kSwitchBelow)) return true;
    const double h = std::min(SlopeStep(g), 0.5 * s);
    const double slope = (l - Limit(g, s - h)) / h;
    return slope <= 2.0 * CurveLow(g, s - 0.5 * h) + SlopeTolerance(g, l);
  }
  bool ForwardOk(int g, double s, double w) {
    const SegmentData& d = Seg(g);
    const double l = Limit(g, s);
    if (d.line) return w <= l;
    if (w < l * (1.0 - 10.0 * kSwitchBelow)) return true;
    const double h = std::min(SlopeStep(g), 0.5 * (d.length - s));
    if (!(h > 0.0)) return true;
    const double slope = (Limit(g, s + h) - l) / h;
    return slope >= 2.0 * CurveLow(g, s + 0.5 * h) - SlopeTolerance(g, l);
  }

  // True when (g, s) lies after `p` on the path (a segment's end is the next one's start).
  bool After(int g, double s, const Point& p) const {
    if (g == p.seg) return s > p.s;
    if (g == p.seg + 1) return s > 0.0 || p.s < Len(p.seg);
    return g > p.seg;
  }

  // The first switching point after the hit, and after `not_before` (the previous switching point):
  //  - discontinuities of the limit curve at segment boundaries (the curvature jumps there),
  //  - on blends, the points where the acceleration limit curve is not differentiable (f'_j = 0,
  //    closed form), its tangent points (where the curve's slope equals the only admissible phase
  //    slope) and the points where the velocity limit curve becomes followable again.
  // The last two are where the forward condition changes from failing to passing along the curve:
  // blends are scanned every kScanStep rad and a change is located by bisection. A candidate is a
  // switching point when both conditions hold. The switching point is placed kSwitchBelow below the
  // curve (in w), which leaves the integration steps from it room to be admissible at both ends.
  bool FindSwitchingPoint(const Point& hit, const Point& not_before, Point* out) {
    const int n = num_segments();
    auto accept = [&](int g, double s, double w) {
      *out = Point{g, s, w * (1.0 - kSwitchBelow)};
      return true;
    };
    for (int g = hit.seg; g < n; ++g) {
      const bool at_start = g > hit.seg || hit.s <= 0.0;
      if (g > 0 && at_start && After(g, 0.0, not_before)) {
        const double w = std::min(Limit(g - 1, Len(g - 1)), Limit(g, 0.0));
        if (BackwardOk(g, 0.0, w) && ForwardOk(g, 0.0, w)) return accept(g, 0.0, w);
      }
      const SegmentData& d = Seg(g);
      if (d.line) continue;  // constant limits: no switching points inside
      const double len = d.length;
      const double start = g == hit.seg ? hit.s : 0.0;
      const double step = kScanStep * d.radius;
      const double last = len - 2.0 * SlopeStep(g);
      // Candidates in order: the scan grid and the non-differentiable points.
      std::size_t next_singular = 0;
      const std::vector<double>& sing = d.singular;
      while (next_singular < sing.size() && sing[next_singular] <= start) ++next_singular;
      double prev_s = start;
      bool prev_ok = ForwardOk(g, start, Limit(g, start));
      if (prev_ok && start > 0.0 && After(g, start, not_before) && BackwardOk(g, start, Limit(g, start))) {
        return accept(g, start, Limit(g, start));
      }
      double grid = start + step;
      for (;;) {
        double c;
        if (next_singular < sing.size() && sing[next_singular] < std::min(grid, last)) {
          c = sing[next_singular++];
        } else if (grid < last) {
          c = grid;
          grid += step;
        } else {
          break;
        }
        const double wc = Limit(g, c);
        const bool ok = ForwardOk(g, c, wc);
        if (ok && !prev_ok) {
          // Locate the change of the forward condition by bisection.
          double a = prev_s, b = c;
          for (int it = 0; it < kBisections; ++it) {
            const double m = 0.5 * (a + b);
            (ForwardOk(g, m, Limit(g, m)) ? b : a) = m;
          }
          const double wb = Limit(g, b);
          if (b < c && After(g, b, not_before) && BackwardOk(g, b, wb)) return accept(g, b, wb);
        }
        if (ok && After(g, c, not_before) && BackwardOk(g, c, wc)) return accept(g, c, wc);
        prev_s = c;
        prev_ok = ok;
      }
    }
    return false;
  }

  // ---- backward integration and intersection (Kunz & Stilman Sec. VI-C) ---------------------------

  enum class Backward { kSpliced, kStuck, kAbove };

  // Compares the backward piece `b` with the profile from index k_ leftwards; on an intersection the
  // profile is cut there and continued by the backward pieces.
  bool Intersect(const Piece& b) {
    while (k_ >= 0) {
      const Piece& p = profile_[static_cast<std::size_t>(k_)];
      if (p.seg > b.seg || (p.seg == b.seg && p.s0 >= b.s1)) {
        --k_;
        continue;
      }
      if (p.seg < b.seg) return false;
      // Overlap of p and b.
      const double xr = std::min(p.s1, b.s1);
      const double xl = std::max(p.s0, b.s0);
      if (xr < xl) return false;
      const double dr = b.W(xr) - p.W(xr);
      const double dl = b.W(xl) - p.W(xl);
      if (first_compare_) {
        first_compare_ = false;
        // The backward trajectory must arrive below the end of the forward one.
        if (dr > 1e-12 * std::max(p.W(xr), 1e-300)) {
          above_ = true;
          return false;
        }
      }
      if (dl >= 0.0) {
        const double x = dr >= 0.0 || dl == dr ? xr : xl + (xr - xl) * (dl / (dl - dr));
        Splice(b, x);
        return true;
      }
      if (p.s0 <= b.s0) return false;  // continue with the next backward piece
      --k_;
    }
    return false;
  }

  void Splice(const Piece& b, double x) {
    const int g = b.seg;
    while (!profile_.empty()) {
      const Piece& p = profile_.back();
      if (p.seg > g || (p.seg == g && p.s0 >= x)) {
        profile_.pop_back();
      } else {
        break;
      }
    }
    double wx = b.W(x);
    if (!profile_.empty()) {
      Piece& p = profile_.back();
      if (p.seg == g && p.s1 > x) {
        wx = p.W(x);
        p.w1 = wx;
        p.s1 = x;
      } else if ((p.seg == g && p.s1 == x) || (p.seg == g - 1 && x == 0.0)) {
        wx = p.w1;
      }
    }
    Piece first = b;
    first.s0 = x;
    first.w0 = wx;
    if (first.s1 > first.s0) profile_.push_back(first);
    for (auto it = back_.rbegin(); it != back_.rend(); ++it) profile_.push_back(*it);
  }

  // Integrates backward at the smallest admissible path acceleration from `from` until the profile is
  // met (then splices) or the limit curve stops it (stuck, *stuck_at set).
  Backward IntegrateBackward(Point from, Point* stuck_at) {
    back_.clear();
    k_ = static_cast<long>(profile_.size()) - 1;
    first_compare_ = true;
    above_ = false;
    Point cur = from;
    double u_scale = 0.0;
    auto take = [&](const Piece& p) {
      if (Intersect(p)) return true;
      back_.push_back(p);
      return false;
    };
    for (;;) {
      if (above_) return Backward::kAbove;
      if (cur.s <= 0.0) {
        if (cur.seg == 0) {
          // At the path start the profile is at rest: this is reached only through rounding.
          *stuck_at = cur;
          return Backward::kStuck;
        }
        cur = Point{cur.seg - 1, Len(cur.seg - 1), cur.w};
        continue;
      }
      const SegmentData& d = Seg(cur.seg);
      if (d.line) {
        const double wv = d.line_wv;
        const double w = std::min(cur.w, wv);
        Piece right, left;
        bool two = false;
        if (w < wv) {
          const double s_v = cur.s - (wv - w) / (2.0 * d.line_acc);
          if (s_v > 0.0) {
            right = Piece{cur.seg, s_v, cur.s, wv, w, -d.line_acc};
            left = Piece{cur.seg, 0.0, s_v, wv, wv, 0.0};
            two = true;
          } else {
            right = Piece{cur.seg, 0.0, cur.s, std::min(wv, w + 2.0 * d.line_acc * cur.s), w, -d.line_acc};
          }
        } else {
          right = Piece{cur.seg, 0.0, cur.s, wv, wv, 0.0};
        }
        if (take(right)) return Backward::kSpliced;
        if (above_) return Backward::kAbove;
        if (two) {
          if (take(left)) return Backward::kSpliced;
          if (above_) return Backward::kAbove;
        }
        cur = Point{cur.seg, 0.0, two ? wv : right.w0};
        continue;
      }
      const double min_step = kMinArcStep * d.radius;
      double h = NominalArcStep(cur.seg, cur.w, u_scale);
      for (;;) {
        double sa = cur.s - h;
        if (sa < 0.25 * h) sa = 0.0;
        Piece p;
        if (ArcStep(cur.seg, sa, cur.s, cur.w, false, &p)) {
          if (take(p)) return Backward::kSpliced;
          if (above_) return Backward::kAbove;
          cur = Point{cur.seg, sa, p.w0};
          u_scale = p.u;
          break;
        }
        h *= 0.5;
        if (h < min_step) {
          *stuck_at = cur;
          return Backward::kStuck;
        }
        if (steps_ > kMaxSteps) throw std::logic_error("time-optimal profile: too many integration steps");
      }
    }
  }

  // Backward integration from a switching point (or the path end), lowering it where needed (the
  // local fallback). Returns false when the path end was spliced, else true and the point the forward
  // integration continues from.
  bool BackwardFrom(Point sp, bool is_end, Point* next) {
    Point stuck;
    if (is_end) {
      const Backward r = IntegrateBackward(sp, &stuck);
      if (r == Backward::kSpliced) return false;
      // The backward integration from the end met the limit curve: a switching point before it was
      // missed. Continue from the point where it stopped, lowered.
      sp = stuck;
    }
    const double w0 = sp.w;
    for (double lowering : kLowerings) {
      if (is_end && lowering == 0.0) continue;
      sp.w = w0 * (1.0 - lowering);
      if (IntegrateBackward(sp, &stuck) == Backward::kSpliced) {
        if (lowering > 0.0) {
          ++lowered_;
          max_lowering_ = std::max(max_lowering_, lowering);
        }
        *next = sp;
        return true;
      }
    }
    throw std::logic_error("time-optimal profile: the backward integration from rest failed");
  }

  void Append(const Piece& p) {
    if (p.s1 > p.s0) profile_.push_back(p);
  }

  const BlendedPath& path_;
  const Eigen::VectorXd& vmax_;
  const Eigen::VectorXd& amax_;
  double dt_;
  Eigen::VectorXd va_, aa_, va2_, vmax2_;
  Eigen::VectorXd ratio_, width_;
  std::array<Derivatives, 4> deriv_cache_;
  std::size_t deriv_next_ = 0;
  struct LimitMemo {
    int seg = -1;
    double s = 0.0;
    double value = 0.0;
  };
  std::array<LimitMemo, 8> limit_memo_;
  std::size_t limit_next_ = 0;
  std::vector<SegmentData> segs_;
  std::vector<Piece> profile_;
  std::vector<Piece> back_;
  long k_ = 0;
  bool first_compare_ = true;
  bool above_ = false;
  std::size_t steps_ = 0;
  int switching_points_ = 0;
  int lowered_ = 0;
  double max_lowering_ = 0.0;
};

PhaseProfile Integrator::Run() {
  const int last = num_segments() - 1;
  const Point end{last, Len(last), 0.0};
  Point from{0, 0.0, 0.0};
  Point not_before{0, -1.0, 0.0};
  const std::size_t max_rounds = 1000 + 10000 * static_cast<std::size_t>(num_segments());
  for (std::size_t round = 0;; ++round) {
    if (round > max_rounds)
      throw std::logic_error("time-optimal profile: no progress after many switching points");
    const ForwardResult fr = Forward(from);
    Point sp;
    if (fr.reached_end || !FindSwitchingPoint(fr.hit, not_before, &sp)) {
      if (!BackwardFrom(end, true, &from)) break;
      not_before = from;
      continue;
    }
    ++switching_points_;
    BackwardFrom(sp, false, &from);
    not_before = from;
  }

  PhaseProfile profile;
  profile.intervals.reserve(profile_.size());
  double t = 0.0;
  for (const Piece& p : profile_) {
    const double ds = p.s1 - p.s0;
    if (!(ds > 0.0)) continue;
    const double sd0 = std::sqrt(std::max(0.0, p.w0));
    const double sd1 = std::sqrt(std::max(0.0, p.w1));
    const double sum = sd0 + sd1;
    if (!(sum > 0.0)) throw std::logic_error("time-optimal profile: an interval at rest");
    PhaseInterval iv;
    iv.segment = p.seg;
    iv.s0 = p.s0;
    iv.s1 = p.s1;
    iv.sd0 = sd0;
    iv.sdd = p.u;
    iv.dt = 2.0 * ds / sum;
    iv.t0 = t;
    t += iv.dt;
    profile.intervals.push_back(iv);
  }
  profile.duration = t;
  profile.switching_points = switching_points_;
  profile.lowered_switching_points = lowered_;
  profile.max_lowering = max_lowering_;
  profile.steps = steps_;
  return profile;
}

}  // namespace

PhaseProfile ComputeTimeOptimalProfile(const BlendedPath& path, const Eigen::VectorXd& max_velocity,
                                       const Eigen::VectorXd& max_acceleration, double time_step) {
  Integrator integrator(path, max_velocity, max_acceleration, time_step);
  return integrator.Run();
}

}  // namespace synergos::trajectory
