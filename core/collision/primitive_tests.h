#pragma once
// Closed-form tests between primitives for the checker's narrow phase (docs/collision.md, "Narrow
// phase"). Header-only so the inner loop inlines them. Shapes are given in the frame of the box or
// cylinder (centred, axis-aligned; the cylinder's axis is z), segments by their two end points; a
// sphere is a segment of zero length.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

namespace synergos::collision {

/// Squared distance from the segment [p, p + d] to the solid axis-aligned box |x_i| <= h_i (0 when
/// they intersect). Exact: the squared distance of p + t d to the box is a sum of per-axis terms
/// max(0, |x_i(t)| - h_i)^2, a convex piecewise quadratic in t whose pieces end where x_i(t) crosses
/// +-h_i; its minimum is the smallest of the pieces' minima. Stops as soon as a value below
/// `stop_below` (squared) is found and returns that value.
inline double SegmentBoxDistanceSquared(const Eigen::Vector3d& p, const Eigen::Vector3d& d,
                                        const Eigen::Vector3d& h, double stop_below = 0.0) {
  double breaks[8];
  int n = 0;
  breaks[n++] = 0.0;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) continue;
    for (const double face : {h[i], -h[i]}) {
      const double t = (face - p[i]) / d[i];
      if (t > 0.0 && t < 1.0) breaks[n++] = t;
    }
  }
  breaks[n++] = 1.0;
  for (int k = 2; k < n - 1; ++k) {  // insertion sort of the at most six interior breaks
    const double v = breaks[k];
    int m = k;
    for (; m > 1 && breaks[m - 1] > v; --m) breaks[m] = breaks[m - 1];
    breaks[m] = v;
  }
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k + 1 < n; ++k) {
    const double t0 = breaks[k];
    const double t1 = breaks[k + 1];
    if (t1 < t0) continue;
    const double tm = 0.5 * (t0 + t1);
    // On this piece every axis is either inside its slab (no term) or beyond one face (a linear
    // excess alpha + beta t): the squared distance is A t^2 + B t + C.
    double a = 0.0;
    double b = 0.0;
    double c = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double x = p[i] + tm * d[i];
      double alpha;
      double beta;
      if (x > h[i]) {
        alpha = p[i] - h[i];
        beta = d[i];
      } else if (x < -h[i]) {
        alpha = -h[i] - p[i];
        beta = -d[i];
      } else {
        continue;
      }
      a += beta * beta;
      b += 2.0 * alpha * beta;
      c += alpha * alpha;
    }
    double t = t0;
    if (a > 0.0) t = std::clamp(-b / (2.0 * a), t0, t1);
    double v = (a * t + b) * t + c;
    if (a <= 0.0) v = std::min(v, (a * t1 + b) * t1 + c);
    v = std::max(v, 0.0);
    if (v < best) {
      best = v;
      if (best < stop_below) return best;
    }
  }
  return best;
}

/// Distance from point `x` to the solid cylinder of radius `r` and half height `h` about z.
inline double PointCylinderDistance(const Eigen::Vector3d& x, double r, double h) {
  const double radial = std::max(0.0, std::sqrt(x.x() * x.x() + x.y() * x.y()) - r);
  const double axial = std::max(0.0, std::abs(x.z()) - h);
  return std::sqrt(radial * radial + axial * axial);
}

/// Distance from the segment [p, p + d] to the solid cylinder (radius r, half height h, axis z).
/// The point distance is convex along the segment; a golden-section search brackets its minimum
/// to 1e-12 of the segment, so the value is within 1e-12 * |d| of the exact distance (the distance
/// is 1-Lipschitz in the point). Stops early once a value below `stop_below` is seen, and once the
/// minimum is known to be at least `stop_above` (then returns a value >= stop_above): on the
/// bracket [lo, hi] the distance is at least min(f1, f2) - |d| (hi - lo).
inline double SegmentCylinderDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& d, double r, double h,
                                      double stop_below = 0.0,
                                      double stop_above = std::numeric_limits<double>::infinity()) {
  auto f = [&](double t) { return PointCylinderDistance(p + t * d, r, h); };
  const double len = d.norm();
  constexpr double kInvPhi = 0.6180339887498949;
  double lo = 0.0;
  double hi = 1.0;
  double best = std::min(f(0.0), f(1.0));
  if (best < stop_below) return best;
  double x1 = hi - kInvPhi * (hi - lo);
  double x2 = lo + kInvPhi * (hi - lo);
  double f1 = f(x1);
  double f2 = f(x2);
  while (hi - lo > 1e-12) {
    best = std::min(best, std::min(f1, f2));
    if (best < stop_below) return best;
    // Outside [lo, hi] the values seen bound the minimum (convexity); inside, Lipschitz.
    if (std::min(f1, f2) - len * (hi - lo) >= stop_above && best >= stop_above) return best;
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - kInvPhi * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + kInvPhi * (hi - lo);
      f2 = f(x2);
    }
  }
  return std::min(best, std::min(f1, f2));
}

/// Separating-axis test of two solid boxes (Gottschalk; Ericson, Real-Time Collision Detection,
/// 4.4.1): half extents `ha`, `hb`; box b sits at rotation `rot` and translation `t` in a's frame.
/// True when they intersect (touching counts; parallel edges get a 1e-12 guard, so boxes closer
/// than that may count as touching).
inline bool BoxesIntersect(const Eigen::Vector3d& ha, const Eigen::Vector3d& hb, const Eigen::Matrix3d& rot,
                           const Eigen::Vector3d& t) {
  constexpr double kEps = 1e-12;
  Eigen::Matrix3d abs_rot;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) abs_rot(i, j) = std::abs(rot(i, j)) + kEps;
  }
  for (int i = 0; i < 3; ++i) {  // a's face normals
    if (std::abs(t[i]) > ha[i] + hb.dot(abs_rot.row(i))) return false;
  }
  for (int j = 0; j < 3; ++j) {  // b's face normals
    if (std::abs(t.dot(rot.col(j))) > ha.dot(abs_rot.col(j)) + hb[j]) return false;
  }
  for (int i = 0; i < 3; ++i) {  // edge cross products a_i x b_j
    const int i1 = (i + 1) % 3;
    const int i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3;
      const int j2 = (j + 2) % 3;
      const double ra = ha[i1] * abs_rot(i2, j) + ha[i2] * abs_rot(i1, j);
      const double rb = hb[j1] * abs_rot(i, j2) + hb[j2] * abs_rot(i, j1);
      if (std::abs(t[i2] * rot(i1, j) - t[i1] * rot(i2, j)) > ra + rb) return false;
    }
  }
  return true;
}

/// True when one of the 15 separating axes of two solid boxes (half extents `ha`, `hb`, box b at
/// rotation `rot` and translation `t` in a's frame) separates them by more than `m` >= 0: then
/// their distance exceeds m (the gap along any unit direction is a lower bound of the distance).
/// The gap along an edge cross product a_i x b_j is measured on the unit axis (its length is
/// sqrt(1 - rot(i, j)^2)); nearly parallel edge pairs are skipped (no rejection).
inline bool BoxesSeparatedBy(const Eigen::Vector3d& ha, const Eigen::Vector3d& hb, const Eigen::Matrix3d& rot,
                             const Eigen::Vector3d& t, double m) {
  constexpr double kEps = 1e-12;
  Eigen::Matrix3d abs_rot;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) abs_rot(i, j) = std::abs(rot(i, j)) + kEps;
  }
  for (int i = 0; i < 3; ++i) {  // a's face normals (unit)
    if (std::abs(t[i]) - (ha[i] + hb.dot(abs_rot.row(i))) > m) return true;
  }
  for (int j = 0; j < 3; ++j) {  // b's face normals (unit)
    if (std::abs(t.dot(rot.col(j))) - (ha.dot(abs_rot.col(j)) + hb[j]) > m) return true;
  }
  const double m2 = m * m;
  for (int i = 0; i < 3; ++i) {  // edge cross products a_i x b_j
    const int i1 = (i + 1) % 3;
    const int i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const double len2 = 1.0 - rot(i, j) * rot(i, j);
      if (len2 < 1e-9) continue;
      const int j1 = (j + 1) % 3;
      const int j2 = (j + 2) % 3;
      const double ra = ha[i1] * abs_rot(i2, j) + ha[i2] * abs_rot(i1, j);
      const double rb = hb[j1] * abs_rot(i, j2) + hb[j2] * abs_rot(i, j1);
      const double gap = std::abs(t[i2] * rot(i1, j) - t[i1] * rot(i2, j)) - (ra + rb);
      if (gap > 0.0 && gap * gap > m2 * len2) return true;
    }
  }
  return false;
}

/// True when two solid boxes are closer than `m` (> 0): half extents `ha`, `hb`, box b at `rot`,
/// `t` in a's frame. Exact: the distance of two boxes is attained at a vertex or on an edge of one
/// of them, so it is the smallest distance from an edge of either box to the other box
/// (SegmentBoxDistanceSquared, 24 calls at most). An axis separating them by more than m rejects
/// first (BoxesSeparatedBy), intersecting boxes accept.
inline bool BoxesCloserThan(const Eigen::Vector3d& ha, const Eigen::Vector3d& hb, const Eigen::Matrix3d& rot,
                            const Eigen::Vector3d& t, double m) {
  if (BoxesSeparatedBy(ha, hb, rot, t, m)) return false;
  if (BoxesIntersect(ha, hb, rot, t)) return true;
  const double m2 = m * m;
  // Edges of `h` (in its own frame) mapped by (r, o) into the other box's frame.
  auto edges_within = [m2](const Eigen::Vector3d& h, const Eigen::Matrix3d& r, const Eigen::Vector3d& o,
                           const Eigen::Vector3d& other) {
    for (int axis = 0; axis < 3; ++axis) {
      const int u = (axis + 1) % 3;
      const int v = (axis + 2) % 3;
      const Eigen::Vector3d d = r.col(axis) * (2.0 * h[axis]);
      for (int su = -1; su <= 1; su += 2) {
        for (int sv = -1; sv <= 1; sv += 2) {
          const Eigen::Vector3d p =
              o + r.col(axis) * (-h[axis]) + r.col(u) * (su * h[u]) + r.col(v) * (sv * h[v]);
          if (SegmentBoxDistanceSquared(p, d, other, m2) < m2) return true;
        }
      }
    }
    return false;
  };
  if (edges_within(hb, rot, t, ha)) return true;
  const Eigen::Matrix3d rot_inv = rot.transpose();
  return edges_within(ha, rot_inv, -(rot_inv * t), hb);
}

/// Half width of a solid cylinder (unit axis `a`, radius r, half height h) along the unit direction n.
inline double CylinderSupport(const Eigen::Vector3d& n, const Eigen::Vector3d& a, double r, double h) {
  const double c = std::abs(n.dot(a));
  return h * c + r * std::sqrt(std::max(0.0, 1.0 - c * c));
}

/// True when a separating axis proves that a solid box (half extents `hb`, rotation `rb`, centre
/// `cb`) and a solid cylinder (unit axis `a`, radius r, half height h, centre `cc`) are disjoint:
/// the box's face normals, the cylinder's axis, the axis crossed with each box edge and the line
/// of the centres. A rejection only (an undecided pair may still be apart).
inline bool BoxCylinderSeparated(const Eigen::Vector3d& hb, const Eigen::Matrix3d& rb,
                                 const Eigen::Vector3d& cb, const Eigen::Vector3d& a, double r, double h,
                                 const Eigen::Vector3d& cc) {
  const Eigen::Vector3d t = cc - cb;
  auto separated = [&](const Eigen::Vector3d& n) {  // n unit
    const double box = hb.x() * std::abs(n.dot(rb.col(0))) + hb.y() * std::abs(n.dot(rb.col(1))) +
                       hb.z() * std::abs(n.dot(rb.col(2)));
    return std::abs(n.dot(t)) > box + CylinderSupport(n, a, r, h);
  };
  for (int i = 0; i < 3; ++i) {
    if (separated(rb.col(i))) return true;
  }
  if (separated(a)) return true;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d n = a.cross(rb.col(i));
    const double len = n.norm();
    if (len > 1e-9 && separated(n / len)) return true;
  }
  const double tl = t.norm();
  return tl > 1e-12 && separated(t / tl);
}

/// True when a separating axis proves two solid cylinders (unit axes a1, a2, radii r1, r2, half
/// heights h1, h2, centres c1, c2) disjoint: each axis, their cross product, the line of the
/// centres and the centre line's components perpendicular to each axis. A rejection only.
inline bool CylindersSeparated(const Eigen::Vector3d& a1, double r1, double h1, const Eigen::Vector3d& c1,
                               const Eigen::Vector3d& a2, double r2, double h2, const Eigen::Vector3d& c2) {
  const Eigen::Vector3d t = c2 - c1;
  auto separated = [&](const Eigen::Vector3d& n) {  // n unit
    return std::abs(n.dot(t)) > CylinderSupport(n, a1, r1, h1) + CylinderSupport(n, a2, r2, h2);
  };
  if (separated(a1) || separated(a2)) return true;
  const Eigen::Vector3d n = a1.cross(a2);
  const double len = n.norm();
  if (len > 1e-9 && separated(n / len)) return true;
  const double tl = t.norm();
  if (tl <= 1e-12) return false;
  if (separated(t / tl)) return true;
  for (const Eigen::Vector3d* a : {&a1, &a2}) {
    const Eigen::Vector3d p = t - a->dot(t) * *a;
    const double pl = p.norm();
    if (pl > 1e-9 && separated(p / pl)) return true;
  }
  return false;
}

}  // namespace synergos::collision
