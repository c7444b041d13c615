#include "core/trajectory/time_optimal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace synergos::trajectory {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Arc integration step bound, rad of arc: keeps the rotation of f' and f'' within one constant-
// acceleration interval small, so the limits hold between integration points up to ~1e-5 relative
// (the remainder is removed by the stretch in ComputeTimeOptimalProfile).
constexpr double kArcStep = 0.01;
// Distance between switching-point candidates on an arc, rad of arc.
constexpr double kScanStep = 0.005;
// Probe distance of the switching-point tests, rad of arc (lines: kLineProbe, their curves are flat).
constexpr double kArcProbe = 1e-4;
constexpr double kLineProbe = 1e-6;
// |f'_j| below which joint j constrains the path velocity only through its curvature term.
constexpr double kTangentEps = 1e-12;
// Switching points start this fraction below the limit curve, so that rounding does not put them above.
constexpr double kBelow = 1.0 - 1e-9;
// Relative tolerance of the switching tests.
constexpr double kTestTol = 1e-10;
// Relative safety on the arc intervals' sampled ratios (5 samples of a ≤ 0.01 rad interval miss the
// true maximum by less than 1e-6).
constexpr double kArcRatioSafety = 1.0 + 4e-6;

struct Node {
  int seg;
  double s;
  double sd;
};

// The limit curves and acceleration bounds of a path (Kunz & Stilman Sec. V).
class PhasePlane {
 public:
  PhasePlane(const BlendedPath& path, const Eigen::VectorXd& vmax, const Eigen::VectorXd& amax)
      : path_(path), vmax_(vmax), amax_(amax) {
    const Eigen::Index n = vmax.size();
    fp_.resize(n);
    fpp_.resize(n);
    ratio_.resize(n);
    width_.resize(n);
  }

  const PathSegment& segment(int g) const { return path_.segments[static_cast<std::size_t>(g)]; }
  int num_segments() const { return static_cast<int>(path_.segments.size()); }
  bool IsLine(int g) const { return segment(g).kind == PathSegment::Kind::kLinear; }

  // Loads f'(s), f''(s) and, per joint with f'_j != 0, the centre −f''_j/f'_j (times sd²) and the
  // half-width a_j/|f'_j| of its admissible path-acceleration interval.
  void Load(int g, double s) {
    segment(g).Derivatives(s, fp_, fpp_);
    for (Eigen::Index j = 0; j < fp_.size(); ++j) {
      const double f = fp_[j];
      if (std::abs(f) < kTangentEps) {
        width_[j] = -1.0;  // marks "no sd̈ constraint"
        continue;
      }
      ratio_[j] = fpp_[j] / f;
      width_[j] = amax_[j] / std::abs(f);
    }
  }

  // True when some joint has f'_j = 0 at the loaded point.
  bool LoadedSingular() const { return (width_.array() < 0.0).any(); }

  // Velocity limit curve: max sd with |f'_j sd| <= v_j.
  double LoadedVelocityLimit() const {
    double best = kInf;
    for (Eigen::Index j = 0; j < fp_.size(); ++j) {
      const double f = std::abs(fp_[j]);
      if (f >= kTangentEps) best = std::min(best, vmax_[j] / f);
    }
    return best;
  }

  // Acceleration limit curve: max sd for which the admissible sd̈ intervals of all joints intersect
  // (Kunz & Stilman Eq. 31-32): pairs |r_i − r_j| sd² <= w_i + w_j, and |f''_j| sd² <= a_j where
  // f'_j = 0. Infinite on straight segments.
  double LoadedAccelerationLimit() const {
    double best = kInf;
    const Eigen::Index n = fp_.size();
    for (Eigen::Index i = 0; i < n; ++i) {
      if (width_[i] < 0.0) {
        const double c = std::abs(fpp_[i]);
        if (c > 0.0) best = std::min(best, std::sqrt(amax_[i] / c));
        continue;
      }
      for (Eigen::Index j = i + 1; j < n; ++j) {
        if (width_[j] < 0.0) continue;
        const double d = std::abs(ratio_[i] - ratio_[j]);
        if (d > 0.0) best = std::min(best, std::sqrt((width_[i] + width_[j]) / d));
      }
    }
    return best;
  }

  // Admissible path accelerations at (loaded s, sd).
  void LoadedBounds(double sd, double& lo, double& hi) const {
    lo = -kInf;
    hi = kInf;
    const double sd2 = sd * sd;
    for (Eigen::Index j = 0; j < fp_.size(); ++j) {
      if (width_[j] < 0.0) continue;
      const double centre = -ratio_[j] * sd2;
      lo = std::max(lo, centre - width_[j]);
      hi = std::min(hi, centre + width_[j]);
    }
  }

  double Limit(int g, double s) {
    if (IsLine(g)) {
      Load(g, s);
      return LoadedVelocityLimit();
    }
    Load(g, s);
    return std::min(LoadedVelocityLimit(), LoadedAccelerationLimit());
  }
  void Bounds(int g, double s, double sd, double& lo, double& hi) {
    Load(g, s);
    LoadedBounds(sd, lo, hi);
  }

  const Eigen::VectorXd& fp() const { return fp_; }
  const Eigen::VectorXd& fpp() const { return fpp_; }

 private:
  const BlendedPath& path_;
  const Eigen::VectorXd& vmax_;
  const Eigen::VectorXd& amax_;
  Eigen::VectorXd fp_, fpp_, ratio_, width_;
};

class ProfileBuilder {
 public:
  ProfileBuilder(const BlendedPath& path, const Eigen::VectorXd& vmax, const Eigen::VectorXd& amax, double dt)
      : plane_(path, vmax, amax), dt_(dt) {}

  std::vector<Node> Run() {
    nodes_.push_back(Node{0, 0.0, 0.0});
    const int last = plane_.num_segments() - 1;
    const Node end{last, Len(last), 0.0};
    // Each round either ends the path or moves the forward front past a switching point.
    const std::size_t max_rounds = 100000 + 1000 * static_cast<std::size_t>(plane_.num_segments());
    for (std::size_t round = 0;; ++round) {
      if (round > max_rounds) throw std::logic_error("time-optimal profile: no progress after many switching points");
      if (Forward()) {
        BackwardAndSplice(end);
        break;
      }
      Node sw;
      if (!FindSwitchingPoint(&sw)) {
        BackwardAndSplice(end);
        break;
      }
      BackwardAndSplice(sw);
    }
    return std::move(nodes_);
  }

 private:
  double Len(int g) const { return plane_.segment(g).length; }
  double Radius(int g) const { return plane_.segment(g).radius; }

  void Push(const Node& n) {
    if (!nodes_.empty()) {
      Node& back = nodes_.back();
      if (back.seg == n.seg && std::abs(n.s - back.s) <= 1e-14 * std::max(1.0, Len(n.seg))) {
        back.sd = n.sd;
        return;
      }
    }
    nodes_.push_back(n);
  }

  // Acceleration bounds of an arc step from (s0, sd0) to s1 (direction +1 forward, −1 backward):
  // those at the step's middle, intersected with those at both ends (the end state predicted with the
  // middle's bound) where they are regular, so that the limits hold at both ends of the interval. The
  // middle stands in at a singular end (f'_j = 0, where joint j drops out of the bounds at the point
  // itself but not beside it) and where the predicted end lies above the limit curve.
  void StepBounds(int g, double s0, double s1, double sd0, double direction, double& lo, double& hi) {
    double lo0, hi0;
    plane_.Bounds(g, s0, sd0, lo0, hi0);
    const bool regular0 = !plane_.LoadedSingular() && lo0 <= hi0;
    plane_.Bounds(g, 0.5 * (s0 + s1), sd0, lo, hi);
    if (regular0) {
      lo = std::max(lo, lo0);
      hi = std::min(hi, hi0);
    }
    const double bound = direction > 0.0 ? hi : lo;
    const double pred = std::sqrt(std::max(0.0, sd0 * sd0 + 2.0 * bound * (s1 - s0)));
    double lo1, hi1;
    plane_.Bounds(g, s1, pred, lo1, hi1);
    if (!plane_.LoadedSingular() && lo1 <= hi1) {
      lo = std::max(lo, lo1);
      hi = std::min(hi, hi1);
    }
  }

  // Forward integration at maximum path acceleration from the last node (Kunz & Stilman Sec. VI-A).
  // Returns true when the end of the path is reached. Otherwise the limit curve was crossed: a
  // tentative node above the curve may have been appended, and hit_seg_/hit_s_ name the last valid
  // position, from which the switching-point search starts.
  bool Forward() {
    Node cur = nodes_.back();
    for (;;) {
      const double len = Len(cur.seg);
      if (cur.s >= len) {
        if (cur.seg + 1 == plane_.num_segments()) return true;
        const Node next{cur.seg + 1, 0.0, cur.sd};
        if (cur.sd > plane_.Limit(next.seg, 0.0)) {
          // The acceleration limit curve drops at the segment boundary (line -> arc).
          hit_seg_ = next.seg;
          hit_s_ = 0.0;
          boundary_hit_ = true;
          return false;
        }
        nodes_.push_back(next);
        cur = next;
        continue;
      }
      double lo, hi;
      plane_.Bounds(cur.seg, cur.s, cur.sd, lo, hi);
      if (plane_.IsLine(cur.seg)) {
        // Closed form: constant bounds and a constant velocity limit on a straight segment.
        const double v = plane_.LoadedVelocityLimit();
        Node n{cur.seg, len, cur.sd};
        if (cur.sd < v * (1.0 - 1e-12)) {
          const double ds_hit = (v * v - cur.sd * cur.sd) / (2.0 * hi);
          if (ds_hit < len - cur.s) {
            n = Node{cur.seg, cur.s + ds_hit, v};
          } else {
            n.sd = std::sqrt(cur.sd * cur.sd + 2.0 * hi * (len - cur.s));
          }
        }
        Push(n);
        cur = nodes_.back();
        continue;
      }
      double ds = cur.sd * dt_ + 0.5 * std::max(hi, 0.0) * dt_ * dt_;
      ds = std::min({ds, Radius(cur.seg) * kArcStep, len - cur.s});
      if (!(ds > 0.0)) ds = std::min(Radius(cur.seg) * kArcStep, len - cur.s);
      double s1 = cur.s + ds;
      if (len - s1 <= 1e-14 * std::max(1.0, len)) s1 = len;
      StepBounds(cur.seg, cur.s, s1, cur.sd, +1.0, lo, hi);
      const double sd1 = std::sqrt(std::max(0.0, cur.sd * cur.sd + 2.0 * hi * (s1 - cur.s)));
      plane_.Load(cur.seg, s1);
      const double v1 = plane_.LoadedVelocityLimit();
      const double a1 = plane_.LoadedAccelerationLimit();
      if (sd1 > 0.0 && sd1 <= std::min(v1, a1)) {
        cur = Node{cur.seg, s1, sd1};
        nodes_.push_back(cur);
        continue;
      }
      if (sd1 > 0.0 && v1 <= a1) {
        // On the velocity limit curve: follow it while its slope is an admissible acceleration.
        const double implied = (v1 * v1 - cur.sd * cur.sd) / (2.0 * (s1 - cur.s));
        if (implied >= lo) {
          cur = Node{cur.seg, s1, v1};
          nodes_.push_back(cur);
          continue;
        }
      }
      if (sd1 > 0.0) nodes_.push_back(Node{cur.seg, s1, sd1});  // tentative, above the curve
      hit_seg_ = cur.seg;
      hit_s_ = cur.s;
      boundary_hit_ = false;
      return false;
    }
  }

  // Switching-point tests at (g, s) on the limit curve c: the minimum-acceleration trajectory
  // backward over `h` and forward over `h` must stay at or below the curve.
  // NOTE: the bounds are taken at the middle of the probe: at a singular point (f'_j = 0, typical at
  // the ends of a blend) joint j drops out of the bounds at the point itself but not beside it.
  bool ForwardOk(int g, double s, double c, double h) {
    double lo, hi;
    plane_.Bounds(g, s + 0.5 * h, c, lo, hi);
    const double sd = std::sqrt(std::max(0.0, c * c + 2.0 * lo * h));
    return sd <= plane_.Limit(g, s + h) + kTestTol * c;
  }
  bool BackwardOk(int g, double s, double c, double h) {
    double lo, hi;
    plane_.Bounds(g, s - 0.5 * h, c, lo, hi);
    const double sd = std::sqrt(std::max(0.0, c * c - 2.0 * lo * h));
    return sd <= plane_.Limit(g, s - h) + kTestTol * c;
  }
  double Probe(int g) const {
    return std::min(plane_.IsLine(g) ? kLineProbe : Radius(g) * kArcProbe, 0.5 * Len(g));
  }

  // The first switching point after the hit (Kunz & Stilman Sec. VI-B): discontinuities of the
  // acceleration limit curve at segment boundaries, and on arcs the tangent and singular points of the
  // acceleration limit curve and the points where the velocity limit curve becomes followable; all
  // are the points where both tests above pass. Arcs are scanned every kScanStep rad, and where the
  // forward test changes from failing to passing the change is located by bisection.
  bool FindSwitchingPoint(Node* out) {
    const int n = plane_.num_segments();
    for (int g = hit_seg_; g < n; ++g) {
      const double start = g == hit_seg_ ? hit_s_ : 0.0;
      if (g > 0 && (g > hit_seg_ || boundary_hit_)) {
        const double left = plane_.Limit(g - 1, Len(g - 1));
        const double right = plane_.Limit(g, 0.0);
        const double c = std::min(left, right) * kBelow;
        if (BackwardOk(g - 1, Len(g - 1), c, Probe(g - 1)) && ForwardOk(g, 0.0, c, Probe(g))) {
          *out = Node{g, 0.0, c};
          return true;
        }
      }
      if (plane_.IsLine(g)) continue;  // flat curves: no interior switching points
      const double r = Radius(g);
      const double len = Len(g);
      const double h = r * kArcProbe;
      const double step = r * kScanStep;
      auto forward_at = [&](double s) {
        const double hh = std::min(h, len - s);
        return hh > 0.0 && ForwardOk(g, s, plane_.Limit(g, s) * kBelow, hh);
      };
      double prev = start;
      bool prev_ok = forward_at(start);
      for (double s = start + step; s < len - h; s += step) {
        const double c = plane_.Limit(g, s) * kBelow;
        const bool f_ok = ForwardOk(g, s, c, h);
        if (f_ok && BackwardOk(g, s, c, std::min(h, s))) {
          *out = Node{g, s, c};
          return true;
        }
        if (f_ok && !prev_ok) {
          double a = prev, b = s;
          for (int it = 0; it < 40 && b - a > 1e-9 * step; ++it) {
            const double m = 0.5 * (a + b);
            (forward_at(m) ? b : a) = m;
          }
          const double cb = plane_.Limit(g, b) * kBelow;
          if (b > start && BackwardOk(g, b, cb, std::min(h, b))) {
            *out = Node{g, b, cb};
            return true;
          }
        }
        prev = s;
        prev_ok = f_ok;
      }
    }
    return false;
  }

  // Backward integration at minimum path acceleration from `start` until it meets the forward
  // profile; the profile is cut there and continued by the backward part (Kunz & Stilman Sec. VI-C).
  void BackwardAndSplice(const Node& start) {
    std::vector<Node> back{start};
    Node cur = start;
    std::size_t j = nodes_.size() - 1;
    bool first_test = true;
    for (;;) {
      if (cur.s <= 0.0) {
        if (cur.seg == 0) throw std::logic_error("time-optimal profile: backward integration missed the forward profile");
        cur = Node{cur.seg - 1, Len(cur.seg - 1), cur.sd};
        back.push_back(cur);
        continue;
      }
      const int g = cur.seg;
      double lo, hi;
      plane_.Bounds(g, cur.s, cur.sd, lo, hi);
      double s1, sd1;
      if (plane_.IsLine(g)) {
        const double v = plane_.LoadedVelocityLimit();
        s1 = 0.0;
        sd1 = cur.sd;
        if (cur.sd < v * (1.0 - 1e-12)) {
          const double ds_v = (v * v - cur.sd * cur.sd) / (-2.0 * lo);
          if (ds_v < cur.s) {
            s1 = cur.s - ds_v;
            sd1 = v;
          } else {
            sd1 = std::sqrt(cur.sd * cur.sd - 2.0 * lo * cur.s);
          }
        }
      } else {
        double ds = cur.sd * dt_ + 0.5 * std::max(-lo, 0.0) * dt_ * dt_;
        ds = std::min({ds, Radius(g) * kArcStep, cur.s});
        if (!(ds > 0.0)) ds = std::min(Radius(g) * kArcStep, cur.s);
        s1 = cur.s - ds;
        if (s1 <= 1e-14 * std::max(1.0, Len(g))) s1 = 0.0;
        StepBounds(g, cur.s, s1, cur.sd, -1.0, lo, hi);
        sd1 = std::sqrt(std::max(0.0, cur.sd * cur.sd - 2.0 * lo * (cur.s - s1)));
        const double limit = plane_.Limit(g, s1);
        if (sd1 > limit) sd1 = limit;  // a switching point located slightly off: stay on the curve
      }
      // Intersection with the forward intervals of segment g overlapping [s1, cur.s].
      auto after = [&](const Node& f) { return f.seg > g || (f.seg == g && f.s > cur.s); };
      while (j > 0 && after(nodes_[j])) --j;
      for (std::size_t k = j;; --k) {
        if (k + 1 < nodes_.size()) {
          const Node& a = nodes_[k];
          const Node& b = nodes_[k + 1];
          if (a.seg != g) break;
          if (b.seg == g && b.s > a.s) {
            if (b.s < s1) break;
            const double x_hi = std::min(b.s, cur.s);
            const double x_lo = std::max(a.s, s1);
            auto fwd_sq = [&](double x) { return a.sd * a.sd + (b.sd * b.sd - a.sd * a.sd) * (x - a.s) / (b.s - a.s); };
            auto bwd_sq = [&](double x) {
              return sd1 * sd1 + (cur.sd * cur.sd - sd1 * sd1) * (x - s1) / (cur.s - s1);
            };
            const double d_hi = bwd_sq(x_hi) - fwd_sq(x_hi);
            const double d_lo = bwd_sq(x_lo) - fwd_sq(x_lo);
            double x = -1.0;
            if (first_test && d_hi >= 0.0) {
              x = x_hi;
            } else if (d_hi < 0.0 && d_lo >= 0.0) {
              x = d_lo == d_hi ? x_hi : x_lo + (x_hi - x_lo) * d_lo / (d_lo - d_hi);
            }
            first_test = false;
            if (x >= 0.0) {
              const double sdx = std::sqrt(std::max(0.0, fwd_sq(x)));
              nodes_.resize(k + 1);
              Push(Node{g, x, sdx});
              for (auto it = back.rbegin(); it != back.rend(); ++it) {
                if (it->seg == g && it->s <= x) continue;
                Push(*it);
              }
              return;
            }
            if (a.s <= s1) break;
          }
        }
        if (k == 0) break;
      }
      cur = Node{g, s1, sd1};
      back.push_back(cur);
    }
  }

  PhasePlane plane_;
  double dt_;
  std::vector<Node> nodes_;
  int hit_seg_ = 0;
  double hit_s_ = 0.0;
  bool boundary_hit_ = false;
};

}  // namespace

PhaseProfile ComputeTimeOptimalProfile(const BlendedPath& path, const Eigen::VectorXd& max_velocity,
                                       const Eigen::VectorXd& max_acceleration, double time_step) {
  ProfileBuilder builder(path, max_velocity, max_acceleration, time_step);
  const std::vector<Node> nodes = builder.Run();

  PhaseProfile profile;
  double t = 0.0;
  for (std::size_t i = 1; i < nodes.size(); ++i) {
    const Node& a = nodes[i - 1];
    const Node& b = nodes[i];
    if (a.seg != b.seg) continue;
    const double ds = b.s - a.s;
    if (!(ds > 0.0)) continue;
    const double sum = a.sd + b.sd;
    if (!(sum > 0.0)) throw std::logic_error("time-optimal profile: an interval at rest");
    PhaseInterval iv;
    iv.segment = a.seg;
    iv.s0 = a.s;
    iv.s1 = b.s;
    iv.sd0 = a.sd;
    iv.dt = 2.0 * ds / sum;
    iv.sdd = (b.sd - a.sd) * sum / (2.0 * ds);
    iv.t0 = t;
    t += iv.dt;
    profile.intervals.push_back(iv);
  }
  // NOTE: an interval a few ulps long (where a backward pass met the forward one next to a node)
  // has an ill-conditioned acceleration; it lasts picoseconds, so it takes its neighbour's.
  auto& ivs = profile.intervals;
  for (std::size_t i = 0; i < ivs.size(); ++i) {
    const PathSegment& seg = path.segments[static_cast<std::size_t>(ivs[i].segment)];
    if (ivs[i].s1 - ivs[i].s0 > 1e-9 * std::max(1.0, seg.length)) continue;
    if (i > 0) {
      ivs[i].sdd = ivs[i - 1].sdd;
    } else if (i + 1 < ivs.size()) {
      ivs[i].sdd = ivs[i + 1].sdd;
    }
  }

  // Dense check of the limits between integration points. Straight intervals are exact (constant
  // f', monotone sd); arc intervals are sampled. Any excess is removed by stretching time by k: sd/k,
  // sdd/k², which scales joint velocities by 1/k and accelerations by 1/k².
  const Eigen::Index n = max_velocity.size();
  Eigen::VectorXd fp(n), fpp(n);
  double ratio_line_v = 0.0, ratio_line_a = 0.0, ratio_arc_v = 0.0, ratio_arc_a = 0.0;
  for (const PhaseInterval& iv : ivs) {
    const PathSegment& seg = path.segments[static_cast<std::size_t>(iv.segment)];
    const bool line = seg.kind == PathSegment::Kind::kLinear;
    const int samples = line ? 2 : 5;
    for (int k = 0; k < samples; ++k) {
      double s, sd, sdd;
      EvaluateInterval(iv, iv.dt * k / (samples - 1), s, sd, sdd);
      seg.Derivatives(s, fp, fpp);
      double rv = 0.0, ra = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) {
        rv = std::max(rv, std::abs(fp[j] * sd) / max_velocity[j]);
        ra = std::max(ra, std::abs(fp[j] * sdd + fpp[j] * sd * sd) / max_acceleration[j]);
      }
      if (line) {
        ratio_line_v = std::max(ratio_line_v, rv);
        ratio_line_a = std::max(ratio_line_a, ra);
      } else {
        ratio_arc_v = std::max(ratio_arc_v, rv);
        ratio_arc_a = std::max(ratio_arc_a, ra);
      }
    }
  }
  const double k = std::max({1.0, ratio_line_v, std::sqrt(ratio_line_a), ratio_arc_v * kArcRatioSafety,
                             std::sqrt(ratio_arc_a * kArcRatioSafety)});
  if (k > 1.0) {
    for (PhaseInterval& iv : ivs) {
      iv.sd0 /= k;
      iv.sdd /= k * k;
      iv.dt *= k;
      iv.t0 *= k;
    }
    t *= k;
  }
  profile.duration = t;
  profile.stretch = k;
  return profile;
}

}  // namespace synergos::trajectory
