#include "core/collision/collision_checker.h"

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_request.h>
#include <fcl/narrowphase/collision_result.h>
#include <fcl/narrowphase/distance.h>
#include <fcl/narrowphase/distance_request.h>
#include <fcl/narrowphase/distance_result.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "core/collision/primitive_tests.h"
#include "core/collision/segment_distance.h"
#include "core/collision/world_impl.h"
#include "core/common/angles.h"
#include "core/common/check.h"
#include "core/common/error.h"

namespace synergos::collision {

// ---- AllowedCollisions -------------------------------------------------------------------------

AllowedCollisions::AllowedCollisions(const CollisionWorld& world)
    : world_(&world), n_(static_cast<std::size_t>(world.num_bodies())), matrix_(n_ * n_, 0) {}

void AllowedCollisions::Allow(const std::string& a, const std::string& b) {
  const int ia = world_->FindBody(a);
  if (b == "*") {
    for (std::size_t j = 0; j < n_; ++j) {
      matrix_[ia * n_ + j] = 1;
      matrix_[j * n_ + ia] = 1;
    }
    return;
  }
  const int ib = world_->FindBody(b);
  matrix_[ia * n_ + ib] = 1;
  matrix_[ib * n_ + ia] = 1;
}

// ---- per-thread state --------------------------------------------------------------------------

// ---- per-thread state --------------------------------------------------------------------------

namespace {

/// A rigid transform as rotation and translation (3x4): products cost 36 multiplications instead of
/// the 64 of a 4x4 matrix.
struct Affine {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

inline void Mul(const Affine& a, const Affine& b, Affine& out) {
  out.R.noalias() = a.R * b.R;
  out.t.noalias() = a.R * b.t;
  out.t += a.t;
}

inline Eigen::Vector3d Apply(const Affine& a, const Eigen::Vector3d& p) {
  return a.R * p + a.t;
}

inline Affine FromIsometry(const Eigen::Isometry3d& x) {
  Affine a;
  a.R = x.linear();
  a.t = x.translation();
  return a;
}

inline Eigen::Isometry3d ToIsometry(const Affine& a) {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.linear() = a.R;
  x.translation() = a.t;
  return x;
}

}  // namespace

struct CollisionChecker::State {
  struct JointRec {
    int parent = -1;
    int variable = -1;
    robot::JointKind kind = robot::JointKind::kFixed;
    Affine origin;
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    /// The axis is +-x, +-y or +-z (index 0..2, sign): the rotation turns two columns of the
    /// origin's rotation instead of a matrix product. -1: any other axis (Rodrigues).
    int axis_index = -1;
    double axis_sign = 1.0;
  };

  const robot::RobotModel* model = nullptr;
  const CollisionWorld::Impl* w = nullptr;
  double margins[3] = {0, 0, 0};
  int nv = 0;
  int world_frame = 0;  ///< index of the pseudo link "world" (identity pose, never stale)

  // Joint of each link (indexed by the child link; root: variable -1, parent -1).
  std::vector<JointRec> link_joint;
  std::vector<int> joint_order_children;  ///< child links in topological order
  std::vector<int> inner_cluster;         ///< per link: rooted cluster whose inner joint it hangs from
  std::vector<bool> is_prismatic_var;
  std::vector<bool> is_continuous_var;

  Eigen::VectorXd q;  ///< the state of the current query
  bool have_state = false;
  // Per link (and the world pseudo link): pose, stale flag, version. A version is a value of
  // `stamp` (64 bits: never wraps); caches derived from a link's frame store the version they saw.
  std::vector<Affine> pose;
  std::vector<char> stale;
  std::vector<std::uint64_t> version;
  std::uint64_t stamp = 1;
  std::vector<Eigen::Isometry3d> link_iso;  ///< LinkPoses output
  std::vector<Affine> rel;                  ///< scratch: link poses relative to a cluster root

  // Geometry in the frame that carries it: the carrier link, the root link of a rooted cluster
  // (cached while the cluster's inner joints keep their values) or the world.
  std::vector<int> body_frame;
  std::vector<Eigen::Vector3d> body_local;
  std::vector<Affine> shape_local;
  std::vector<Eigen::Vector3d> shape_center_local;
  std::vector<Eigen::Vector3d> sub_local;
  std::vector<double> sub_radius;
  std::vector<Eigen::Vector3d> cluster_local;
  std::vector<double> cluster_radius;
  std::vector<char> cluster_stale;  ///< rooted clusters whose inner joints moved

  // Compact copies of the world's per-body data used in the inner loop.
  std::vector<int> body_cluster;
  std::vector<double> body_radius;
  std::vector<int> body_first_shape;
  std::vector<int> body_num_shapes;
  // Frames: the links that carry singleton bodies or root a rooted cluster. SetState brings their
  // poses and the world spheres that hang from them up to date.
  std::vector<int> frames;
  std::vector<std::vector<int>> frame_bodies;  ///< per link: singleton bodies it carries
  std::vector<int> frame_cluster;              ///< per link: rooted cluster it roots, or -1

  // World spheres of bodies, sub-clusters and clusters: current after SetState, except in a
  // rooted cluster whose inner joints moved (brought up to date when it is refreshed).
  std::vector<Eigen::Vector3d> body_world;
  // World-frame caches, valid while the stored version equals the frame's version.
  std::vector<Affine> shape_world;
  std::vector<std::uint64_t> shape_seen;
  std::vector<Eigen::Vector3d> shape_center_world;
  std::vector<int> shape_cluster;
  std::vector<int> shape_frame;  ///< body_frame of the shape's body

  std::vector<Eigen::Vector3d> sub_world;
  std::vector<Eigen::Vector3d> cluster_world;
  // Chain-group spheres, computed once per query (`query` counts the queries).
  std::uint64_t query = 0;
  std::vector<Eigen::Vector3d> group_center;
  std::vector<double> group_radius;
  std::vector<std::uint64_t> group_seen;

  fcl::CollisionRequestd creq;
  fcl::CollisionResultd cres;
  fcl::DistanceRequestd dreq;
  fcl::DistanceResultd dres;

  std::vector<std::pair<int, int>> bisect;
  Eigen::VectorXd interp;
  Eigen::VectorXd delta;
  std::vector<std::pair<int, int>> scratch_pairs;

  // Transform of joint `j` at value `v`: origin, then the joint's motion.
  static void JointTf(const JointRec& j, double v, Affine& out) {
    out = j.origin;
    if (j.variable < 0) return;
    if (j.kind == robot::JointKind::kPrismatic) {
      out.t.noalias() += j.origin.R * (j.axis * v);
    } else if (j.axis_index >= 0) {
      // origin * R_k(v): columns i, j of the origin's rotation turn in their plane.
      const double c = std::cos(v);
      const double sn = j.axis_sign * std::sin(v);
      const int ci = (j.axis_index + 1) % 3;
      const int cj = (j.axis_index + 2) % 3;
      const Eigen::Vector3d x = out.R.col(ci);
      const Eigen::Vector3d y = out.R.col(cj);
      out.R.col(ci) = c * x + sn * y;
      out.R.col(cj) = c * y - sn * x;
    } else {
      out.R = j.origin.R * Eigen::AngleAxisd(v, j.axis).toRotationMatrix();
    }
  }

  // Pose of link `l` for `q`, brought up to date lazily (parents first).
  const Affine& Pose(int l) {
    if (!stale[l]) return pose[l];
    return ComputePose(l);
  }

  const Affine& ComputePose(int l) {
    const JointRec& j = link_joint[l];
    if (j.parent < 0) {
      JointTf(j, j.variable >= 0 ? q[j.variable] : 0.0, pose[l]);
    } else {
      const Affine& parent = Pose(j.parent);
      Affine local;
      JointTf(j, j.variable >= 0 ? q[j.variable] : 0.0, local);
      Mul(parent, local, pose[l]);
    }
    stale[l] = 0;
    version[l] = ++stamp;
    return pose[l];
  }

  // Marks the links whose pose changes from the previous state to `state`, and the rooted clusters
  // whose inner joints moved.
  void SetState(const Eigen::VectorXd& state, const char* field) {
    RequireSize(state.size(), nv, field);
    RequireFinite(state, field);
    ++query;
    if (!have_state) {
      q = state;
      have_state = true;
      std::fill(stale.begin(), stale.end(), 1);
      stale[world_frame] = 0;
      std::fill(cluster_stale.begin(), cluster_stale.end(), 0);
      for (std::size_t c = 0; c < w->clusters.size(); ++c) {
        if (w->clusters[c].root_link >= 0) cluster_stale[c] = 1;
      }
      UpdateFrames();
      return;
    }
    for (int child : joint_order_children) {
      const JointRec& j = link_joint[child];
      char s = stale[child];
      if (j.parent >= 0) s |= stale[j.parent];
      if (j.variable >= 0 && state[j.variable] != q[j.variable]) {
        s = 1;
        if (inner_cluster[child] >= 0) cluster_stale[inner_cluster[child]] = 1;
      }
      stale[child] = s;
    }
    q = state;
    UpdateFrames();
  }

  // Poses of the frames that moved, and the world spheres carried by them.
  void UpdateFrames() {
    for (int f : frames) {
      if (!stale[f]) continue;
      const Affine& p = ComputePose(f);
      for (int b : frame_bodies[f]) {
        body_world[b] = Apply(p, body_local[b]);
        const int first = body_first_shape[b];
        if (body_num_shapes[b] == 1) {  // the body's sphere is its shape's (same local centre)
          shape_center_world[first] = body_world[b];
          continue;
        }
        for (int s = first; s < first + body_num_shapes[b]; ++s) {
          shape_center_world[s] = Apply(p, shape_center_local[s]);
        }
      }
      const int c = frame_cluster[f];
      if (c >= 0 && !cluster_stale[c]) UpdateClusterWorld(c);
    }
  }

  void UpdateClusterWorld(int c) {
    const ClusterRec& cl = w->clusters[c];
    const Affine& p = pose[cl.root_link];
    for (int b : cl.members) {
      body_world[b] = Apply(p, body_local[b]);
      const int first = body_first_shape[b];
      if (body_num_shapes[b] == 1) {
        shape_center_world[first] = body_world[b];
        continue;
      }
      for (int s = first; s < first + body_num_shapes[b]; ++s) {
        shape_center_world[s] = Apply(p, shape_center_local[s]);
      }
    }
    for (int k = cl.first_sub; k < cl.first_sub + cl.num_subs; ++k) sub_world[k] = Apply(p, sub_local[k]);
    cluster_world[c] = Apply(p, cluster_local[c]);
  }

  // Recomputes a rooted cluster's geometry in its root frame and its tight spheres.
  void RefreshCluster(int c) {
    const ClusterRec& cl = w->clusters[c];
    const int root = cl.root_link;
    rel[root] = Affine();
    for (int l : cl.links) {
      const JointRec& j = link_joint[l];
      Affine local;
      JointTf(j, j.variable >= 0 ? q[j.variable] : 0.0, local);
      Mul(rel[j.parent], local, rel[l]);
    }
    for (int b : cl.members) {
      const BodyRec& body = w->bodies[b];
      const Affine& r = rel[body.carrier];
      body_local[b] = Apply(r, body.center);
      for (int s = body.first_shape; s < body.first_shape + body.num_shapes; ++s) {
        const ShapeRec& shape = w->shapes[s];
        Mul(r, FromIsometry(shape.local), shape_local[s]);
        shape_center_local[s] = Apply(shape_local[s], shape.sphere_center);
      }
      // One shape: the body's sphere is the shape's sphere; share its centre exactly.
      if (body.num_shapes == 1) body_local[b] = shape_center_local[body.first_shape];
    }
    // Spheres about the mean of the member shapes' centres, enclosing every member shape sphere.
    auto enclose = [&](const std::vector<int>& bodies, Eigen::Vector3d& center, double& radius) {
      center.setZero();
      int n = 0;
      for (int b : bodies) {
        const BodyRec& body = w->bodies[b];
        for (int s = body.first_shape; s < body.first_shape + body.num_shapes; ++s, ++n) {
          center += shape_center_local[s];
        }
      }
      if (n > 0) center /= static_cast<double>(n);
      radius = 0.0;
      for (int b : bodies) {
        const BodyRec& body = w->bodies[b];
        for (int s = body.first_shape; s < body.first_shape + body.num_shapes; ++s) {
          radius = std::max(radius, (shape_center_local[s] - center).norm() + w->shapes[s].sphere_radius);
        }
      }
    };
    enclose(cl.members, cluster_local[c], cluster_radius[c]);
    for (int k = cl.first_sub; k < cl.first_sub + cl.num_subs; ++k) {
      enclose(w->subs[k].members, sub_local[k], sub_radius[k]);
    }
    cluster_stale[c] = 0;
    // Invalidate the world caches derived from the root frame.
    Pose(root);
    version[root] = ++stamp;
    UpdateClusterWorld(c);
  }

  const Eigen::Vector3d& BodyCenter(int b) {
    const int c = body_cluster[b];
    if (cluster_stale[c]) RefreshCluster(c);
    return body_world[b];
  }

  // World transform of a shape. Precondition (as for the accessors below): a rooted cluster
  // carrying it is not stale (a block refreshes its clusters when it is entered); every frame's
  // pose is current after SetState.
  const Affine& ShapeTf(int s) {
    const int f = shape_frame[s];
    if (shape_seen[s] != version[f]) {
      Mul(pose[f], shape_local[s], shape_world[s]);
      shape_seen[s] = version[f];
    }
    return shape_world[s];
  }

  // World centre of a shape's bounding sphere.
  const Eigen::Vector3d& ShapeCenter(int s) const { return shape_center_world[s]; }

  // World sphere of a sub-cluster (a singleton's: its body's sphere); its cluster is not stale.
  const Eigen::Vector3d& SubCenter(int k, double& radius) const {
    const SubRec& sub = w->subs[k];
    if (sub.body >= 0) {
      radius = body_radius[sub.body];
      return body_world[sub.body];
    }
    radius = sub_radius[k];
    return sub_world[k];
  }

  // World centre of a rooted cluster's tight sphere (radius cluster_radius[c]).
  const Eigen::Vector3d& ClusterCenter(int c) {
    if (cluster_stale[c]) RefreshCluster(c);
    return cluster_world[c];
  }

  // Shapes of `body` (bits of `mask`, bit k = its k-th shape) that may lie within `r` of the point
  // `c`: shape sphere against the ball, and for a box the box itself against the ball.
  std::uint64_t NearMask(int body, std::uint64_t mask, const Eigen::Vector3d& c, double r) {
    const int first = body_first_shape[body];
    std::uint64_t out = 0;
    for (std::uint64_t m = mask; m != 0; m &= m - 1) {
      const int k = __builtin_ctzll(m);
      const int s = first + k;
      const ShapeRec& shape = w->shapes[s];
      const double rr = shape.sphere_radius + r;
      if ((ShapeCenter(s) - c).squaredNorm() >= rr * rr) continue;
      if (shape.kind == ShapeKind::kBox) {
        const Affine& tf = ShapeTf(s);
        const Eigen::Vector3d local = tf.R.transpose() * (c - tf.t);
        const Eigen::Vector3d excess = (local.cwiseAbs() - shape.half_extents).cwiseMax(0.0);
        if (excess.squaredNorm() >= r * r) continue;
      } else if (shape.kind == ShapeKind::kCylinder) {
        const Affine& tf = ShapeTf(s);
        const Eigen::Vector3d local = tf.R.transpose() * (c - tf.t);
        const double radial =
            std::max(0.0, std::sqrt(local.x() * local.x() + local.y() * local.y()) - shape.radius);
        const double axial = std::max(0.0, std::abs(local.z()) - shape.half_length);
        if (radial * radial + axial * axial >= r * r) continue;
      }
      out |= std::uint64_t{1} << k;
    }
    return out;
  }

  // Whether the spheres of the rooted clusters a != b overlap once padded by `pad`. While a
  // cluster's inner joints moved since its cache was made, the reach bounds about the roots' origins
  // (valid in every configuration) reject first, without refreshing the caches.
  bool ClustersMayTouch(int a, int b, double pad) {
    const ClusterRec& ca = w->clusters[a];
    const ClusterRec& cb = w->clusters[b];
    if (cluster_stale[a] || cluster_stale[b]) {
      const double r = ca.radius + cb.radius + pad;
      if ((Pose(ca.root_link).t - Pose(cb.root_link).t).squaredNorm() >= r * r) return false;
    }
    const Eigen::Vector3d& wa = ClusterCenter(a);
    const Eigen::Vector3d& wb = ClusterCenter(b);
    const double r = cluster_radius[a] + cluster_radius[b] + pad;
    return (wa - wb).squaredNorm() < r * r;
  }

  // Sphere of a chain group for the current query: about the mean of its clusters' sphere centres,
  // enclosing them (a rooted cluster whose inner joints moved contributes its reach bound about the
  // root's origin, so that the sphere does not force a refresh).
  const Eigen::Vector3d& GroupSphere(int g, double& radius) {
    if (group_seen[g] != query) {
      const GroupRec& group = w->groups[g];
      auto sphere = [&](int c, double& r) -> const Eigen::Vector3d& {
        const ClusterRec& cl = w->clusters[c];
        if (cl.root_link < 0) {
          r = body_radius[cl.body];
          return body_world[cl.body];
        }
        if (cluster_stale[c]) {
          r = cl.radius;
          return pose[cl.root_link].t;
        }
        r = cluster_radius[c];
        return cluster_world[c];
      };
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      double r = 0.0;
      for (const int c : group.clusters) mean += sphere(c, r);
      mean /= static_cast<double>(group.clusters.size());
      double enclosing = 0.0;
      for (const int c : group.clusters) {
        const Eigen::Vector3d& center = sphere(c, r);
        enclosing = std::max(enclosing, (center - mean).norm() + r);
      }
      group_center[g] = mean;
      group_radius[g] = enclosing;
      group_seen[g] = query;
    }
    radius = group_radius[g];
    return group_center[g];
  }

  // Whether the two sides of a span (at least one a chain group) may touch: group spheres against
  // each other, a group's sphere against a singleton's shapes (boxes and cylinders exactly:
  // NearMask), or against a rooted cluster's sphere. Padded by `pad`.
  bool SidesMayTouch(const PairSet::Span& span, double pad) {
    int ga = span.group_a;
    int gb = span.group_b;
    int other = span.side_b;  // the side that is not `ga` when it is not a group
    if (ga < 0) {
      std::swap(ga, gb);
      other = span.side_a;
    }
    double ra = 0.0;
    const Eigen::Vector3d& ca = GroupSphere(ga, ra);
    if (gb >= 0) {
      double rb = 0.0;
      const Eigen::Vector3d& cb = GroupSphere(gb, rb);
      const double r = ra + rb + pad;
      return (ca - cb).squaredNorm() < r * r;
    }
    const int c = other;
    const ClusterRec& cl = w->clusters[c];
    if (cl.root_link < 0) {
      const double r = ra + body_radius[cl.body] + pad;
      if ((body_world[cl.body] - ca).squaredNorm() >= r * r) return false;
      return body_num_shapes[cl.body] == 1 && w->shapes[body_first_shape[cl.body]].round
                 ? true
                 : NearMask(cl.body, LowBits(body_num_shapes[cl.body]), ca, ra + pad) != 0;
    }
    if (cluster_stale[c]) {
      const double r = ra + cl.radius + pad;
      return (Pose(cl.root_link).t - ca).squaredNorm() < r * r;
    }
    const double r = ra + cluster_radius[c] + pad;
    return (cluster_world[c] - ca).squaredNorm() < r * r;
  }

  static void Segment(const Affine& tf, double half, Eigen::Vector3d& p, Eigen::Vector3d& e) {
    const Eigen::Vector3d axis = tf.R.col(2) * half;
    p = tf.t - axis;
    e = tf.t + axis;
  }

  // FCL geometry variant of a shape under `margin`: exact, or grown by half or all of the margin.
  static int Variant(Margin margin, bool full) {
    if (margin == Margin::kNone) return kExact;
    if (margin == Margin::kPlanning) return full ? kPlanningFull : kPlanningHalf;
    return full ? kValidationFull : kValidationHalf;
  }

  bool FclCollide(const ShapeRec& a, const Eigen::Isometry3d& ta, int va, const ShapeRec& b,
                  const Eigen::Isometry3d& tb, int vb) {
    cres.clear();
    fcl::collide(a.geometry[va].get(), ta, b.geometry[vb].get(), tb, creq, cres);
    return cres.isCollision();
  }

  bool FclCollide(const ShapeRec& a, const Affine& ta, int va, const ShapeRec& b, const Affine& tb, int vb) {
    return FclCollide(a, ToIsometry(ta), va, b, ToIsometry(tb), vb);
  }

  double FclDistance(const ShapeRec& a, const Affine& ta, const ShapeRec& b, const Affine& tb) {
    dres.clear();
    return fcl::distance(a.geometry[kExact].get(), ToIsometry(ta), b.geometry[kExact].get(), ToIsometry(tb),
                         dreq, dres);
  }

  // Segment of a round shape (sphere or capsule) expressed in the frame `frame`: start p, direction d.
  static void SegmentIn(const Affine& frame, const Affine& tf, double half, Eigen::Vector3d& p,
                        Eigen::Vector3d& d) {
    const Eigen::Vector3d axis = tf.R.col(2) * half;
    p.noalias() = frame.R.transpose() * (tf.t - axis - frame.t);
    d.noalias() = frame.R.transpose() * (2.0 * axis);
  }

  // Round shape a (sphere/capsule) against any shape b under margin m: the round side grows by the
  // whole margin, b stays exact. Exact for every b (the offset of a capsule is a capsule).
  bool RoundCollides(const ShapeRec& a, const Affine& ta, const ShapeRec& b, const Affine& tb, Margin margin,
                     double m) {
    const double r = a.radius + m;
    switch (b.kind) {
      case ShapeKind::kSphere:
      case ShapeKind::kCapsule: {
        Eigen::Vector3d pa, ea, pb, eb;
        Segment(ta, a.half_length, pa, ea);
        Segment(tb, b.half_length, pb, eb);
        const double rr = r + b.radius;
        return SegmentSegmentDistanceSquared(pa, ea, pb, eb) < rr * rr;
      }
      case ShapeKind::kBox: {
        Eigen::Vector3d p, d;
        SegmentIn(tb, ta, a.half_length, p, d);
        return SegmentBoxDistanceSquared(p, d, b.half_extents, r * r) < r * r;
      }
      case ShapeKind::kCylinder: {
        Eigen::Vector3d p, d;
        SegmentIn(tb, ta, a.half_length, p, d);
        if (a.half_length == 0.0) return PointCylinderDistance(p, b.radius, b.half_length) < r;
        // The cylinder lies inside the capsule on its axis with its radius (reject), and holds
        // the capsule of its radius whose caps end at its faces when it is longer than wide
        // (accept); only the band between needs the search.
        const double h = b.half_length;
        const double rr = r + b.radius;
        const Eigen::Vector3d e = p + d;
        if (SegmentSegmentDistanceSquared(p, e, Eigen::Vector3d(0, 0, -h), Eigen::Vector3d(0, 0, h)) >=
            rr * rr) {
          return false;
        }
        if (h >= b.radius) {
          const double hi = h - b.radius;
          if (SegmentSegmentDistanceSquared(p, e, Eigen::Vector3d(0, 0, -hi), Eigen::Vector3d(0, 0, hi)) <
              rr * rr) {
            return true;
          }
        }
        return SegmentCylinderDistance(p, d, b.radius, h, r, r) < r;
      }
      default:
        return FclCollide(a, ta, Variant(margin, true), b, tb, kExact);
    }
  }

  // The narrow phase (docs/collision.md, "Margins"): a pair collides under margin m when its
  // distance is below m, exactly when a side is round, approximately (both sides grown by m/2)
  // for box/cylinder pairs.
  bool ShapesCollide(int i, int j, Margin margin) {
    const ShapeRec& a = w->shapes[i];
    const ShapeRec& b = w->shapes[j];
    const double m = margins[static_cast<int>(margin)];
    const Affine& ta = ShapeTf(i);
    const Affine& tb = ShapeTf(j);
    if (a.round) return RoundCollides(a, ta, b, tb, margin, m);
    if (b.round) return RoundCollides(b, tb, a, ta, margin, m);
    if (a.inflatable && b.inflatable) {
      const double g = 0.5 * m;
      const bool box_a = a.kind == ShapeKind::kBox;
      const bool box_b = b.kind == ShapeKind::kBox;
      if (box_a && box_b) {  // exact in closed form
        const Eigen::Matrix3d rot = ta.R.transpose() * tb.R;
        const Eigen::Vector3d t = ta.R.transpose() * (tb.t - ta.t);
        if (m == 0.0) return BoxesIntersect(a.half_extents, b.half_extents, rot, t);
        return BoxesCloserThan(a.half_extents, b.half_extents, rot, t, m);
      }
      // A grown cylinder (radius r + g, half height h + g) lies inside the capsule of that radius
      // on its axis: a cheap rejection before FCL.
      if (box_a || box_b) {
        const ShapeRec& box = box_a ? a : b;
        const ShapeRec& cyl = box_a ? b : a;
        Eigen::Vector3d p, d;
        SegmentIn(box_a ? ta : tb, box_a ? tb : ta, cyl.half_length + g, p, d);
        const double rr = cyl.radius + g;
        const Eigen::Vector3d grown = box.half_extents + Eigen::Vector3d::Constant(g);
        if (SegmentBoxDistanceSquared(p, d, grown) >= rr * rr) return false;
        // Separating axes of the grown shapes: a rejection that spares most FCL calls.
        const Affine& tbox = box_a ? ta : tb;
        const Affine& tcyl = box_a ? tb : ta;
        if (BoxCylinderSeparated(grown, tbox.R, tbox.t, tcyl.R.col(2), cyl.radius + g, cyl.half_length + g,
                                 tcyl.t)) {
          return false;
        }
      } else {
        Eigen::Vector3d pa, ea, pb, eb;
        Segment(ta, a.half_length + g, pa, ea);
        Segment(tb, b.half_length + g, pb, eb);
        const double rr = a.radius + b.radius + 2.0 * g;
        if (SegmentSegmentDistanceSquared(pa, ea, pb, eb) >= rr * rr) return false;
        if (CylindersSeparated(ta.R.col(2), a.radius + g, a.half_length + g, ta.t, tb.R.col(2), b.radius + g,
                               b.half_length + g, tb.t)) {
          return false;
        }
      }
      const int v = Variant(margin, false);
      return FclCollide(a, ta, v, b, tb, v);
    }
    if (a.inflatable) return FclCollide(a, ta, Variant(margin, true), b, tb, kExact);
    if (b.inflatable) return FclCollide(a, ta, kExact, b, tb, Variant(margin, true));
    if (m > 0) {
      // Neither side can be inflated (mesh/octree against mesh/octree): distance threshold.
      return FclDistance(a, ta, b, tb) < m;
    }
    return FclCollide(a, ta, kExact, b, tb, kExact);
  }

  // The same verdict by FCL alone (InCollisionPlainFcl): no closed forms, no culling.
  bool ShapesCollidePlainFcl(int i, int j, Margin margin, const Eigen::Isometry3d& ta,
                             const Eigen::Isometry3d& tb) {
    const ShapeRec& a = w->shapes[i];
    const ShapeRec& b = w->shapes[j];
    const double m = margins[static_cast<int>(margin)];
    if (m == 0.0) return FclCollide(a, ta, kExact, b, tb, kExact);
    if (a.round) return FclCollide(a, ta, Variant(margin, true), b, tb, kExact);
    if (b.round) return FclCollide(a, ta, kExact, b, tb, Variant(margin, true));
    if (a.kind == ShapeKind::kBox && b.kind == ShapeKind::kBox) {
      dres.clear();
      return fcl::distance(a.geometry[kExact].get(), ta, b.geometry[kExact].get(), tb, dreq, dres) < m;
    }
    if (a.inflatable && b.inflatable) {
      const int v = Variant(margin, false);
      return FclCollide(a, ta, v, b, tb, v);
    }
    if (a.inflatable) return FclCollide(a, ta, Variant(margin, true), b, tb, kExact);
    if (b.inflatable) return FclCollide(a, ta, kExact, b, tb, Variant(margin, true));
    dres.clear();
    return fcl::distance(a.geometry[kExact].get(), ta, b.geometry[kExact].get(), tb, dreq, dres) < m;
  }

  double ShapeDistance(int i, int j) {
    const ShapeRec* a = &w->shapes[i];
    const ShapeRec* b = &w->shapes[j];
    const Affine* ta = &ShapeTf(i);
    const Affine* tb = &ShapeTf(j);
    if (!a->round && b->round) {
      std::swap(a, b);
      std::swap(ta, tb);
    }
    if (a->round) {
      if (b->round) {
        Eigen::Vector3d pa, ea, pb, eb;
        Segment(*ta, a->half_length, pa, ea);
        Segment(*tb, b->half_length, pb, eb);
        return std::max(0.0,
                        std::sqrt(SegmentSegmentDistanceSquared(pa, ea, pb, eb)) - a->radius - b->radius);
      }
      if (b->kind == ShapeKind::kBox || b->kind == ShapeKind::kCylinder) {
        Eigen::Vector3d p, d;
        SegmentIn(*tb, *ta, a->half_length, p, d);
        const double d0 = b->kind == ShapeKind::kBox
                              ? std::sqrt(SegmentBoxDistanceSquared(p, d, b->half_extents))
                              : SegmentCylinderDistance(p, d, b->radius, b->half_length);
        return std::max(0.0, d0 - a->radius);
      }
    }
    return std::max(0.0, FclDistance(*a, *ta, *b, *tb));
  }

  // Shape spheres, then (when a side is a box) the other side's sphere against the box itself,
  // then the narrow phase. `pad` (2m) covers the reach of every inflated variant.
  // Only the shapes of `a` in `mask_a` are tested (bit k: its k-th shape).
  bool BodiesCollide(int a, int b, Margin margin, double pad, std::uint64_t mask_a = ~std::uint64_t{0}) {
    const int fa = body_first_shape[a];
    const int fb = body_first_shape[b];
    const int nb = body_num_shapes[b];
    const bool single = body_num_shapes[a] == 1 && nb == 1;  // the body spheres said it all
    for (std::uint64_t m = mask_a & LowBits(body_num_shapes[a]); m != 0; m &= m - 1) {
      const int i = fa + __builtin_ctzll(m);
      const ShapeRec& si = w->shapes[i];
      for (int j = fb; j < fb + nb; ++j) {
        const ShapeRec& sj = w->shapes[j];
        if (!single) {
          const double r = si.sphere_radius + sj.sphere_radius + pad;
          if ((ShapeCenter(i) - ShapeCenter(j)).squaredNorm() >= r * r) continue;
        }
        const bool box_i = si.kind == ShapeKind::kBox;
        const bool box_j = sj.kind == ShapeKind::kBox;
        if (box_i || box_j) {
          // The box with the larger sphere against the other shape's sphere: point-box distance.
          const bool use_i = box_i && (!box_j || si.sphere_radius >= sj.sphere_radius);
          const int box = use_i ? i : j;
          const int other = use_i ? j : i;
          const Affine& tf = ShapeTf(box);
          const Eigen::Vector3d local = tf.R.transpose() * (ShapeCenter(other) - tf.t);
          const Eigen::Vector3d excess = (local.cwiseAbs() - w->shapes[box].half_extents).cwiseMax(0.0);
          const double r = w->shapes[other].sphere_radius + pad;
          if (excess.squaredNorm() >= r * r) continue;
        }
        if (ShapesCollide(i, j, margin)) return true;
      }
    }
    return false;
  }

  bool BodiesCollidePlainFcl(int a, int b, Margin margin) {
    const BodyRec& A = w->bodies[a];
    const BodyRec& B = w->bodies[b];
    for (int i = A.first_shape; i < A.first_shape + A.num_shapes; ++i) {
      const int ca = A.carrier;
      const Eigen::Isometry3d ta = ca < 0 ? w->shapes[i].local : ToIsometry(Pose(ca)) * w->shapes[i].local;
      for (int j = B.first_shape; j < B.first_shape + B.num_shapes; ++j) {
        const int cb = B.carrier;
        const Eigen::Isometry3d tb = cb < 0 ? w->shapes[j].local : ToIsometry(Pose(cb)) * w->shapes[j].local;
        if (ShapesCollidePlainFcl(i, j, margin, ta, tb)) return true;
      }
    }
    return false;
  }

  static std::uint64_t LowBits(int n) { return n >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << n) - 1; }

  // The core loop: cluster spheres, sub-cluster spheres, body spheres, then BodiesCollide. A block
  // between a singleton body and a rooted cluster tests the body's shapes one by one (boxes as
  // boxes) and carries the mask of those still in reach down to the member pairs.
  template <typename OnHit>
  void Run(const PairSet& set, Margin margin, const AllowedCollisions* allowed, OnHit&& on_hit) {
    // 2m: inflated boxes and cylinders reach up to sqrt(3) * m beyond their exact bounding sphere.
    const double pad = 2.0 * margins[static_cast<int>(margin)];
    auto pair = [&](int a, int b) {
      if (allowed != nullptr && allowed->IsAllowed(a, b)) return true;
      if (BodiesCollide(a, b, margin, pad)) return on_hit(a, b);
      return true;
    };
    for (const PairSet::Span& span : set.spans) {
      if (span.test && !SidesMayTouch(span, pad)) continue;
      for (int bi = span.block_begin; bi < span.block_end; ++bi) {
        const PairSet::Block& bl = set.blocks[bi];
        if (bl.single) {  // one pair of two singleton clusters: the body spheres are the clusters'
          const int k = set.subs[bl.sub_begin].begin;
          const int a = set.pairs[k].first;
          const int b = set.pairs[k].second;
          const double r = body_radius[a] + body_radius[b] + pad;
          if ((body_world[a] - body_world[b]).squaredNorm() >= r * r) continue;
          if (!pair(a, b)) return;
          continue;
        }
        const ClusterRec& ca = w->clusters[bl.cluster_a];
        const ClusterRec& cb = w->clusters[bl.cluster_b];
        if (ca.root_link < 0 || cb.root_link < 0) {
          const int x = ca.root_link < 0 ? ca.body : cb.body;
          const int c = ca.root_link < 0 ? bl.cluster_b : bl.cluster_a;
          const bool x_first = ca.root_link < 0;
          if (cluster_stale[c]) {
            const double r = w->clusters[c].radius + body_radius[x] + pad;
            if ((pose[w->clusters[c].root_link].t - body_world[x]).squaredNorm() >= r * r) continue;
          }
          const Eigen::Vector3d& cc = ClusterCenter(c);
          const std::uint64_t mask = NearMask(x, LowBits(body_num_shapes[x]), cc, cluster_radius[c] + pad);
          if (mask == 0) continue;
          for (int sb = bl.sub_begin; sb < bl.sub_end; ++sb) {
            const PairSet::SubBlock& sub = set.subs[sb];
            double rk = 0.0;
            const Eigen::Vector3d& ck = SubCenter(x_first ? sub.sub_b : sub.sub_a, rk);
            const std::uint64_t mk = NearMask(x, mask, ck, rk + pad);
            if (mk == 0) continue;
            for (int k = sub.begin; k < sub.end; ++k) {
              const int a = set.pairs[k].first;
              const int b = set.pairs[k].second;
              const int other = a == x ? b : a;
              const std::uint64_t mb = NearMask(x, mk, body_world[other], body_radius[other] + pad);
              if (mb == 0) continue;
              if (allowed != nullptr && allowed->IsAllowed(a, b)) continue;
              if (BodiesCollide(x, other, margin, pad, mb) && !on_hit(a, b)) return;
            }
          }
          continue;
        }
        if (bl.cluster_a != bl.cluster_b) {
          if (!ClustersMayTouch(bl.cluster_a, bl.cluster_b, pad)) continue;  // refreshes both
        } else if (cluster_stale[bl.cluster_a]) {
          RefreshCluster(bl.cluster_a);
        }
        for (int sb = bl.sub_begin; sb < bl.sub_end; ++sb) {
          const PairSet::SubBlock& sub = set.subs[sb];
          if (sub.sub_a != sub.sub_b) {
            double ra = 0.0;
            double rb = 0.0;
            const Eigen::Vector3d& ca = SubCenter(sub.sub_a, ra);
            const Eigen::Vector3d& cb = SubCenter(sub.sub_b, rb);
            const double r = ra + rb + pad;
            if ((ca - cb).squaredNorm() >= r * r) continue;
          }
          for (int k = sub.begin; k < sub.end; ++k) {
            const int a = set.pairs[k].first;
            const int b = set.pairs[k].second;
            const double r = body_radius[a] + body_radius[b] + pad;
            if ((body_world[a] - body_world[b]).squaredNorm() >= r * r) continue;
            if (!pair(a, b)) return;
          }
        }
      }
    }
  }
};

CollisionChecker::CollisionChecker(CollisionWorldPtr world)
    : world_(std::move(world)), s_(std::make_unique<State>()) {
  if (!world_) throw InvalidArgument("world", "expected a collision world, got null");
  State& s = *s_;
  s.model = &world_->robot();
  s.w = &world_->impl();
  for (int k = 0; k < 3; ++k) s.margins[k] = s.w->margins[k];
  s.nv = s.model->num_variables();
  const int nl = static_cast<int>(s.model->links().size());
  s.world_frame = nl;
  s.link_joint.assign(nl + 1, State::JointRec{});
  for (const robot::Joint& j : s.model->joints()) {
    State::JointRec& r = s.link_joint[j.child_link];
    r.parent = j.parent_link;
    r.variable = j.variable;
    r.kind = j.kind;
    r.origin = FromIsometry(j.origin);
    r.axis = j.axis.normalized();
    for (int k = 0; k < 3; ++k) {
      for (const double sign : {1.0, -1.0}) {
        if ((r.axis - sign * Eigen::Vector3d::Unit(k)).norm() < 1e-12) {
          r.axis_index = k;
          r.axis_sign = sign;
        }
      }
    }
    s.joint_order_children.push_back(j.child_link);
  }
  s.inner_cluster.assign(nl + 1, -1);
  const auto& clusters = s.w->clusters;
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    for (int l : clusters[c].links) s.inner_cluster[l] = static_cast<int>(c);
  }
  s.is_prismatic_var.assign(s.nv, false);
  s.is_continuous_var.assign(s.nv, false);
  for (int v = 0; v < s.nv; ++v) {
    const robot::Variable& var = s.model->variables()[v];
    s.is_continuous_var[v] = var.topology == robot::Topology::kContinuous;
    s.is_prismatic_var[v] = s.model->joints()[var.joint].kind == robot::JointKind::kPrismatic;
  }
  s.pose.assign(nl + 1, Affine());
  s.stale.assign(nl + 1, 1);
  s.stale[nl] = 0;
  s.version.assign(nl + 1, 1);
  s.link_iso.assign(nl, Eigen::Isometry3d::Identity());
  s.rel.assign(nl, Affine());
  const int nb = world_->num_bodies();
  const std::size_t ns = s.w->shapes.size();
  s.body_frame.assign(nb, nl);
  s.body_local.assign(nb, Eigen::Vector3d::Zero());
  s.shape_local.assign(ns, Affine());
  s.shape_center_local.assign(ns, Eigen::Vector3d::Zero());
  for (int b = 0; b < nb; ++b) {
    const BodyRec& body = s.w->bodies[b];
    const ClusterRec& cl = clusters[body.cluster];
    // Rooted members get their local geometry when the cluster is first refreshed.
    if (cl.root_link >= 0) {
      s.body_frame[b] = cl.root_link;
      continue;
    }
    s.body_frame[b] = body.carrier >= 0 ? body.carrier : nl;
    s.body_local[b] = body.center;
    for (int i = body.first_shape; i < body.first_shape + body.num_shapes; ++i) {
      s.shape_local[i] = FromIsometry(s.w->shapes[i].local);
      s.shape_center_local[i] = Apply(s.shape_local[i], s.w->shapes[i].sphere_center);
    }
    if (body.num_shapes == 1) s.body_local[b] = s.shape_center_local[body.first_shape];
  }
  const std::size_t nsub = s.w->subs.size();
  const std::size_t nc = clusters.size();
  s.sub_local.assign(nsub, Eigen::Vector3d::Zero());
  s.sub_radius.assign(nsub, 0.0);
  s.cluster_local.assign(nc, Eigen::Vector3d::Zero());
  s.cluster_radius.assign(nc, 0.0);
  s.cluster_stale.assign(nc, 0);
  // Version 0 is never a frame's version: every world cache starts invalid.
  s.body_world.assign(nb, Eigen::Vector3d::Zero());
  s.shape_world.assign(ns, Affine());
  s.shape_seen.assign(ns, 0);
  s.shape_center_world.assign(ns, Eigen::Vector3d::Zero());
  s.shape_cluster.assign(ns, 0);
  s.shape_frame.assign(ns, nl);

  s.sub_world.assign(nsub, Eigen::Vector3d::Zero());
  s.cluster_world.assign(nc, Eigen::Vector3d::Zero());
  s.group_center.assign(s.w->groups.size(), Eigen::Vector3d::Zero());
  s.group_radius.assign(s.w->groups.size(), 0.0);
  s.group_seen.assign(s.w->groups.size(), 0);
  s.body_cluster.assign(nb, 0);
  s.body_radius.assign(nb, 0.0);
  s.body_first_shape.assign(nb, 0);
  s.body_num_shapes.assign(nb, 0);
  s.frame_bodies.assign(nl + 1, {});
  s.frame_cluster.assign(nl + 1, -1);
  std::vector<char> is_frame(nl, 0);
  for (int b = 0; b < nb; ++b) {
    const BodyRec& body = s.w->bodies[b];
    s.body_cluster[b] = body.cluster;
    s.body_radius[b] = body.radius;
    s.body_first_shape[b] = body.first_shape;
    s.body_num_shapes[b] = body.num_shapes;
    const int f = s.body_frame[b];
    for (int i = body.first_shape; i < body.first_shape + body.num_shapes; ++i) {
      s.shape_cluster[i] = body.cluster;
      s.shape_frame[i] = f;
    }
    if (f == nl) {
      s.body_world[b] = s.body_local[b];  // scene objects: world frame, fixed
      for (int i = body.first_shape; i < body.first_shape + body.num_shapes; ++i) {
        s.shape_center_world[i] = s.shape_center_local[i];
      }
    } else if (clusters[body.cluster].root_link < 0) {
      s.frame_bodies[f].push_back(b);
      is_frame[f] = 1;
    }
  }
  for (std::size_t c = 0; c < nc; ++c) {
    if (clusters[c].root_link < 0) continue;
    s.frame_cluster[clusters[c].root_link] = static_cast<int>(c);
    is_frame[clusters[c].root_link] = 1;
  }
  for (int l = 0; l < nl; ++l) {
    if (is_frame[l]) s.frames.push_back(l);
  }
  s.creq.num_max_contacts = 1;
  s.creq.enable_contact = false;
  s.q = Eigen::VectorXd::Zero(s.nv);
  s.interp = Eigen::VectorXd::Zero(s.nv);
  s.delta = Eigen::VectorXd::Zero(s.nv);
}

CollisionChecker::~CollisionChecker() = default;

bool CollisionChecker::InCollision(const Eigen::VectorXd& state, Margin margin) {
  return InCollision(state, *world_->AllPairs(), margin, nullptr);
}

bool CollisionChecker::InCollision(const Eigen::VectorXd& state, const PairSet& pairs, Margin margin,
                                   const AllowedCollisions* allowed) {
  s_->SetState(state, "state");
  bool hit = false;
  s_->Run(pairs, margin, allowed, [&](int, int) {
    hit = true;
    return false;
  });
  return hit;
}

bool CollisionChecker::InCollisionPlainFcl(const Eigen::VectorXd& state, const PairSet& pairs,
                                           Margin margin) {
  s_->SetState(state, "state");
  for (const auto& p : pairs.pairs) {
    if (s_->BodiesCollidePlainFcl(p.first, p.second, margin)) return true;
  }
  return false;
}

void CollisionChecker::ContactPairsPlainFcl(const Eigen::VectorXd& state, const PairSet& pairs, Margin margin,
                                            std::vector<std::pair<int, int>>& out) {
  out.clear();
  s_->SetState(state, "state");
  for (const auto& p : pairs.pairs) {
    if (s_->BodiesCollidePlainFcl(p.first, p.second, margin)) {
      out.emplace_back(std::min(p.first, p.second), std::max(p.first, p.second));
    }
  }
}

void CollisionChecker::ContactPairs(const Eigen::VectorXd& state, const PairSet& pairs, Margin margin,
                                    std::vector<std::pair<int, int>>& out, const AllowedCollisions* allowed) {
  out.clear();
  s_->SetState(state, "state");
  s_->Run(pairs, margin, allowed, [&](int a, int b) {
    out.emplace_back(std::min(a, b), std::max(a, b));
    return true;
  });
}

std::vector<Contact> CollisionChecker::Contacts(const Eigen::VectorXd& state, const PairSet& pairs,
                                                Margin margin, const AllowedCollisions* allowed) {
  ContactPairs(state, pairs, margin, s_->scratch_pairs, allowed);
  std::vector<Contact> out;
  for (const auto& p : s_->scratch_pairs) {
    out.push_back(Contact{world_->body(p.first).name, world_->body(p.second).name});
  }
  return out;
}

DistanceResult CollisionChecker::MinDistance(const Eigen::VectorXd& state, const std::vector<int>& set_a,
                                             const std::vector<int>& set_b) {
  State& s = *s_;
  s.SetState(state, "state");
  const int nb = world_->num_bodies();
  for (const auto* set : {&set_a, &set_b}) {
    for (std::size_t i = 0; i < set->size(); ++i) {
      const int b = (*set)[i];
      if (b < 0 || b >= nb) {
        throw InvalidArgument(
            std::string(set == &set_a ? "set_a" : "set_b") + "[" + std::to_string(i) + "]",
            "expected a body index in [0, " + std::to_string(nb) + "), got " + std::to_string(b));
      }
    }
  }
  DistanceResult best;
  best.distance = std::numeric_limits<double>::infinity();
  for (int a : set_a) {
    for (int b : set_b) {
      if (a == b) continue;
      if (!s.w->candidate_matrix[static_cast<std::size_t>(a) * nb + b]) continue;
      const BodyRec& A = s.w->bodies[a];
      const BodyRec& B = s.w->bodies[b];
      // Lower bound from the bounding spheres: skip pairs that cannot beat the best so far.
      const double lower = (s.BodyCenter(a) - s.BodyCenter(b)).norm() - A.radius - B.radius;
      if (lower >= best.distance) continue;
      for (int i = A.first_shape; i < A.first_shape + A.num_shapes; ++i) {
        for (int j = B.first_shape; j < B.first_shape + B.num_shapes; ++j) {
          const double d = s.ShapeDistance(i, j);
          if (d < best.distance) {
            best.distance = d;
            best.body_a = a;
            best.body_b = b;
          }
        }
      }
    }
  }
  return best;
}

MotionResult CollisionChecker::CheckMotion(const Eigen::VectorXd& from, const Eigen::VectorXd& to,
                                           const PairSet& pairs, Margin margin, const MotionParams& params,
                                           const AllowedCollisions* allowed) {
  State& s = *s_;
  RequireSize(from.size(), s.nv, "from");
  RequireFinite(from, "from");
  RequireSize(to.size(), s.nv, "to");
  RequireFinite(to, "to");
  if (!(std::isfinite(params.max_step_rad) && params.max_step_rad > 0)) {
    throw InvalidArgument("max_step_rad",
                          "expected a positive step in rad, got " + std::to_string(params.max_step_rad));
  }
  if (!(std::isfinite(params.max_step_m) && params.max_step_m > 0)) {
    throw InvalidArgument("max_step_m",
                          "expected a positive step in m, got " + std::to_string(params.max_step_m));
  }
  double steps = 1.0;
  for (int v = 0; v < s.nv; ++v) {
    double d = to[v] - from[v];
    if (s.is_continuous_var[v]) d = WrapToPi(d);
    s.delta[v] = d;
    steps = std::max(
        steps, std::ceil(std::abs(d) / (s.is_prismatic_var[v] ? params.max_step_m : params.max_step_rad)));
  }
  const int n = static_cast<int>(steps);
  MotionResult result;
  auto check = [&](int k) {
    s.interp = from + s.delta * (static_cast<double>(k) / n);
    ++result.states_checked;
    if (InCollision(s.interp, pairs, margin, allowed)) {
      result.valid = false;
      result.collision_fraction = static_cast<double>(k) / n;
      return false;
    }
    return true;
  };
  if (params.check_start && !check(0)) return result;
  if (!check(n)) return result;
  // Bisection order: breadth-first over intervals, each interior state once.
  s.bisect.clear();
  s.bisect.emplace_back(0, n);
  for (std::size_t head = 0; head < s.bisect.size(); ++head) {
    const auto [lo, hi] = s.bisect[head];
    if (hi - lo < 2) continue;
    const int mid = lo + (hi - lo) / 2;
    if (!check(mid)) return result;
    s.bisect.emplace_back(lo, mid);
    s.bisect.emplace_back(mid, hi);
  }
  return result;
}

const std::vector<Eigen::Isometry3d>& CollisionChecker::LinkPoses(const Eigen::VectorXd& state) {
  State& s = *s_;
  s.SetState(state, "state");
  for (std::size_t l = 0; l < s.link_iso.size(); ++l) s.link_iso[l] = ToIsometry(s.Pose(static_cast<int>(l)));
  return s.link_iso;
}

}  // namespace synergos::collision
