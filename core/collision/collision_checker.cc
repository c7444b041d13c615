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
    : world_(&world),
      n_(static_cast<std::size_t>(world.num_bodies())),
      matrix_(n_ * n_, 0) {}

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

struct CollisionChecker::State {
  struct JointRec {
    int parent = -1;
    int variable = -1;
    robot::JointKind kind = robot::JointKind::kFixed;
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    bool z_axis = false;  ///< axis is +z: the rotation is built without Rodrigues
  };

  const robot::RobotModel* model = nullptr;
  const CollisionWorld::Impl* w = nullptr;
  double margins[3] = {0, 0, 0};
  int nv = 0;

  // Joint of each link (indexed by the child link; root: variable -1, parent -1).
  std::vector<JointRec> link_joint;
  std::vector<int> joint_order_children;  ///< child links in topological order
  std::vector<bool> is_prismatic_var;
  std::vector<bool> is_continuous_var;

  Eigen::VectorXd q;  ///< the state of the current query
  bool have_state = false;
  std::vector<Eigen::Isometry3d> link_pose;
  std::vector<char> stale;
  std::vector<std::uint32_t> link_version;
  std::vector<Eigen::Vector3d> body_center;
  std::vector<std::uint32_t> body_center_version;
  std::vector<Eigen::Isometry3d> shape_tf;
  std::vector<std::uint32_t> shape_version;
  std::vector<Eigen::Vector3d> shape_center;
  std::vector<std::uint32_t> center_version;

  fcl::CollisionRequestd creq;
  fcl::CollisionResultd cres;
  fcl::DistanceRequestd dreq;
  fcl::DistanceResultd dres;

  std::vector<std::pair<int, int>> bisect;
  Eigen::VectorXd interp;
  Eigen::VectorXd delta;
  std::vector<std::pair<int, int>> scratch_pairs;

  // Brings the pose of `l` up to date for `q` (lazily, parents first).
  const Eigen::Isometry3d& Pose(int l) {
    if (!stale[l]) return link_pose[l];
    const JointRec& j = link_joint[l];
    if (j.parent < 0) {
      link_pose[l] = j.origin;
    } else {
      const Eigen::Isometry3d& parent = Pose(j.parent);
      if (j.variable < 0) {
        link_pose[l] = parent * j.origin;
      } else {
        const double v = q[j.variable];
        Eigen::Isometry3d& out = link_pose[l];
        out = parent * j.origin;
        if (j.kind == robot::JointKind::kPrismatic) {
          out.translation() += out.linear() * (j.axis * v);
        } else if (j.z_axis) {
          // (parent * origin) * Rz(v): only the first two columns turn.
          const double c = std::cos(v);
          const double sn = std::sin(v);
          const Eigen::Vector3d x = out.linear().col(0);
          const Eigen::Vector3d y = out.linear().col(1);
          out.linear().col(0) = c * x + sn * y;
          out.linear().col(1) = c * y - sn * x;
        } else {
          out.linear() = out.linear() * Eigen::AngleAxisd(v, j.axis).toRotationMatrix();
        }
      }
    }
    stale[l] = 0;
    ++link_version[l];
    return link_pose[l];
  }

  // Marks the links whose pose changes from the previous state to `state`.
  void SetState(const Eigen::VectorXd& state, const char* field) {
    RequireSize(state.size(), nv, field);
    RequireFinite(state, field);
    if (!have_state) {
      q = state;
      have_state = true;
      std::fill(stale.begin(), stale.end(), 1);
      return;
    }
    for (int child : joint_order_children) {
      const JointRec& j = link_joint[child];
      char s = stale[child];
      if (j.parent >= 0) s |= stale[j.parent];
      if (j.variable >= 0 && state[j.variable] != q[j.variable]) s = 1;
      stale[child] = s;
    }
    q = state;
  }

  const Eigen::Vector3d& BodyCenter(int b) {
    const BodyRec& body = w->bodies[b];
    if (body.carrier < 0) return body.center;
    const Eigen::Isometry3d& p = Pose(body.carrier);
    if (body_center_version[b] != link_version[body.carrier]) {
      body_center[b] = p * body.center;
      body_center_version[b] = link_version[body.carrier];
    }
    return body_center[b];
  }

  Eigen::Vector3d ClusterCenter(int c) {
    const ClusterRec& cl = w->clusters[c];
    if (cl.root_link >= 0) return Pose(cl.root_link).translation();
    return BodyCenter(cl.body);
  }

  const Eigen::Isometry3d& ShapeTf(int s) {
    const ShapeRec& shape = w->shapes[s];
    const int carrier = w->bodies[shape.body].carrier;
    if (carrier < 0) return shape.local;
    const Eigen::Isometry3d& p = Pose(carrier);
    if (shape_version[s] != link_version[carrier]) {
      shape_tf[s] = p * shape.local;
      shape_version[s] = link_version[carrier];
    }
    return shape_tf[s];
  }

  static void Segment(const Eigen::Isometry3d& tf, double half, Eigen::Vector3d& p,
                      Eigen::Vector3d& e) {
    const Eigen::Vector3d axis = tf.linear().col(2) * half;
    p = tf.translation() - axis;
    e = tf.translation() + axis;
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

  // Segment of a round shape (sphere or capsule) expressed in the frame `frame`: start p, direction d.
  static void SegmentIn(const Eigen::Isometry3d& frame, const Eigen::Isometry3d& tf, double half,
                        Eigen::Vector3d& p, Eigen::Vector3d& d) {
    const Eigen::Matrix3d rt = frame.linear().transpose();
    const Eigen::Vector3d axis = tf.linear().col(2) * half;
    p = rt * (tf.translation() - axis - frame.translation());
    d = rt * (2.0 * axis);
  }

  // Round shape a (sphere/capsule) against any shape b under margin m: the round side grows by the
  // whole margin, b stays exact. Exact for every b (the offset of a capsule is a capsule).
  bool RoundCollides(const ShapeRec& a, const Eigen::Isometry3d& ta, const ShapeRec& b,
                     const Eigen::Isometry3d& tb, Margin margin, double m) {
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
          if (SegmentSegmentDistanceSquared(p, e, Eigen::Vector3d(0, 0, -hi),
                                            Eigen::Vector3d(0, 0, hi)) < rr * rr) {
            return true;
          }
        }
        return SegmentCylinderDistance(p, d, b.radius, h, r) < r;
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
    const Eigen::Isometry3d& ta = ShapeTf(i);
    const Eigen::Isometry3d& tb = ShapeTf(j);
    if (a.round) return RoundCollides(a, ta, b, tb, margin, m);
    if (b.round) return RoundCollides(b, tb, a, ta, margin, m);
    if (a.inflatable && b.inflatable) {
      const double g = 0.5 * m;
      const bool box_a = a.kind == ShapeKind::kBox;
      const bool box_b = b.kind == ShapeKind::kBox;
      if (box_a && box_b) {  // exact in closed form
        const Eigen::Matrix3d rot = ta.linear().transpose() * tb.linear();
        const Eigen::Vector3d t = ta.linear().transpose() * (tb.translation() - ta.translation());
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
        if (SegmentBoxDistanceSquared(p, d, box.half_extents + Eigen::Vector3d::Constant(g)) >=
            rr * rr) {
          return false;
        }
      } else {
        Eigen::Vector3d pa, ea, pb, eb;
        Segment(ta, a.half_length + g, pa, ea);
        Segment(tb, b.half_length + g, pb, eb);
        const double rr = a.radius + b.radius + 2.0 * g;
        if (SegmentSegmentDistanceSquared(pa, ea, pb, eb) >= rr * rr) return false;
      }
      const int v = Variant(margin, false);
      return FclCollide(a, ta, v, b, tb, v);
    }
    if (a.inflatable) return FclCollide(a, ta, Variant(margin, true), b, tb, kExact);
    if (b.inflatable) return FclCollide(a, ta, kExact, b, tb, Variant(margin, true));
    if (m > 0) {
      // Neither side can be inflated (mesh/octree against mesh/octree): distance threshold.
      dres.clear();
      return fcl::distance(a.geometry[kExact].get(), ta, b.geometry[kExact].get(), tb, dreq, dres) < m;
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
    const Eigen::Isometry3d* ta = &ShapeTf(i);
    const Eigen::Isometry3d* tb = &ShapeTf(j);
    if (!a->round && b->round) {
      std::swap(a, b);
      std::swap(ta, tb);
    }
    if (a->round) {
      if (b->round) {
        Eigen::Vector3d pa, ea, pb, eb;
        Segment(*ta, a->half_length, pa, ea);
        Segment(*tb, b->half_length, pb, eb);
        return std::max(0.0, std::sqrt(SegmentSegmentDistanceSquared(pa, ea, pb, eb)) - a->radius -
                                 b->radius);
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
    dres.clear();
    const double d = fcl::distance(a->geometry[kExact].get(), *ta, b->geometry[kExact].get(), *tb,
                                   dreq, dres);
    return std::max(0.0, d);
  }

  // World centre of a shape's bounding sphere, cached against the carrier's pose version.
  const Eigen::Vector3d& ShapeCenter(int s) {
    const ShapeRec& shape = w->shapes[s];
    const int carrier = w->bodies[shape.body].carrier;
    if (carrier < 0) {
      if (center_version[s] != 0) {
        shape_center[s] = shape.local * shape.sphere_center;
        center_version[s] = 0;
      }
      return shape_center[s];
    }
    const Eigen::Isometry3d& p = Pose(carrier);
    if (center_version[s] != link_version[carrier]) {
      shape_center[s] = p * (shape.local * shape.sphere_center);
      center_version[s] = link_version[carrier];
    }
    return shape_center[s];
  }

  bool BodiesCollide(int a, int b, Margin margin) {
    const BodyRec& A = w->bodies[a];
    const BodyRec& B = w->bodies[b];
    const bool single = A.num_shapes == 1 && B.num_shapes == 1;  // the body spheres said it all
    const double pad = 2.0 * margins[static_cast<int>(margin)];
    for (int i = A.first_shape; i < A.first_shape + A.num_shapes; ++i) {
      for (int j = B.first_shape; j < B.first_shape + B.num_shapes; ++j) {
        if (!single) {
          const double r = w->shapes[i].sphere_radius + w->shapes[j].sphere_radius + pad;
          if ((ShapeCenter(i) - ShapeCenter(j)).squaredNorm() >= r * r) continue;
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
      const Eigen::Isometry3d ta = ca < 0 ? w->shapes[i].local : Pose(ca) * w->shapes[i].local;
      for (int j = B.first_shape; j < B.first_shape + B.num_shapes; ++j) {
        const int cb = B.carrier;
        const Eigen::Isometry3d tb = cb < 0 ? w->shapes[j].local : Pose(cb) * w->shapes[j].local;
        if (ShapesCollidePlainFcl(i, j, margin, ta, tb)) return true;
      }
    }
    return false;
  }

  // The core loop: cluster spheres, then body spheres, then the narrow phase.
  template <typename OnHit>
  void Run(const PairSet& set, Margin margin, const AllowedCollisions* allowed, OnHit&& on_hit) {
    // 2m: inflated boxes and cylinders reach up to sqrt(3) * m beyond their exact bounding sphere.
    const double pad = 2.0 * margins[static_cast<int>(margin)];
    for (const PairSet::ClusterPair& cp : set.cluster_pairs) {
      if (cp.cluster_a != cp.cluster_b) {
        const double r = w->clusters[cp.cluster_a].radius + w->clusters[cp.cluster_b].radius + pad;
        if ((ClusterCenter(cp.cluster_a) - ClusterCenter(cp.cluster_b)).squaredNorm() >= r * r) {
          continue;
        }
      }
      for (int k = cp.begin; k < cp.end; ++k) {
        const int a = set.pairs[k].first;
        const int b = set.pairs[k].second;
        const double r = w->bodies[a].radius + w->bodies[b].radius + pad;
        if ((BodyCenter(a) - BodyCenter(b)).squaredNorm() >= r * r) continue;
        if (allowed != nullptr && allowed->IsAllowed(a, b)) continue;
        if (BodiesCollide(a, b, margin)) {
          if (!on_hit(a, b)) return;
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
  s.link_joint.assign(nl, State::JointRec{});
  for (const robot::Joint& j : s.model->joints()) {
    State::JointRec& r = s.link_joint[j.child_link];
    r.parent = j.parent_link;
    r.variable = j.variable;
    r.kind = j.kind;
    r.origin = j.origin;
    r.axis = j.axis.normalized();
    r.z_axis = (r.axis - Eigen::Vector3d::UnitZ()).norm() < 1e-12;
    s.joint_order_children.push_back(j.child_link);
  }
  s.is_prismatic_var.assign(s.nv, false);
  s.is_continuous_var.assign(s.nv, false);
  for (int v = 0; v < s.nv; ++v) {
    const robot::Variable& var = s.model->variables()[v];
    s.is_continuous_var[v] = var.topology == robot::Topology::kContinuous;
    s.is_prismatic_var[v] = s.model->joints()[var.joint].kind == robot::JointKind::kPrismatic;
  }
  s.link_pose.assign(nl, Eigen::Isometry3d::Identity());
  s.stale.assign(nl, 1);
  s.link_version.assign(nl, 0);
  const int nb = world_->num_bodies();
  s.body_center.assign(nb, Eigen::Vector3d::Zero());
  s.body_center_version.assign(nb, std::numeric_limits<std::uint32_t>::max());
  s.shape_tf.assign(s.w->shapes.size(), Eigen::Isometry3d::Identity());
  s.shape_version.assign(s.w->shapes.size(), std::numeric_limits<std::uint32_t>::max());
  s.shape_center.assign(s.w->shapes.size(), Eigen::Vector3d::Zero());
  s.center_version.assign(s.w->shapes.size(), std::numeric_limits<std::uint32_t>::max());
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

bool CollisionChecker::InCollision(const Eigen::VectorXd& state, const PairSet& pairs,
                                   Margin margin, const AllowedCollisions* allowed) {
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

void CollisionChecker::ContactPairsPlainFcl(const Eigen::VectorXd& state, const PairSet& pairs,
                                            Margin margin, std::vector<std::pair<int, int>>& out) {
  out.clear();
  s_->SetState(state, "state");
  for (const auto& p : pairs.pairs) {
    if (s_->BodiesCollidePlainFcl(p.first, p.second, margin)) {
      out.emplace_back(std::min(p.first, p.second), std::max(p.first, p.second));
    }
  }
}

void CollisionChecker::ContactPairs(const Eigen::VectorXd& state, const PairSet& pairs,
                                    Margin margin, std::vector<std::pair<int, int>>& out,
                                    const AllowedCollisions* allowed) {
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

DistanceResult CollisionChecker::MinDistance(const Eigen::VectorXd& state,
                                             const std::vector<int>& set_a,
                                             const std::vector<int>& set_b) {
  State& s = *s_;
  s.SetState(state, "state");
  const int nb = world_->num_bodies();
  for (const auto* set : {&set_a, &set_b}) {
    for (std::size_t i = 0; i < set->size(); ++i) {
      const int b = (*set)[i];
      if (b < 0 || b >= nb) {
        throw InvalidArgument(std::string(set == &set_a ? "set_a" : "set_b") + "[" +
                                  std::to_string(i) + "]",
                              "expected a body index in [0, " + std::to_string(nb) + "), got " +
                                  std::to_string(b));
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
                                           const PairSet& pairs, Margin margin,
                                           const MotionParams& params,
                                           const AllowedCollisions* allowed) {
  State& s = *s_;
  RequireSize(from.size(), s.nv, "from");
  RequireFinite(from, "from");
  RequireSize(to.size(), s.nv, "to");
  RequireFinite(to, "to");
  if (!(std::isfinite(params.max_step_rad) && params.max_step_rad > 0)) {
    throw InvalidArgument("max_step_rad", "expected a positive step in rad, got " +
                                              std::to_string(params.max_step_rad));
  }
  if (!(std::isfinite(params.max_step_m) && params.max_step_m > 0)) {
    throw InvalidArgument("max_step_m", "expected a positive step in m, got " +
                                            std::to_string(params.max_step_m));
  }
  double steps = 1.0;
  for (int v = 0; v < s.nv; ++v) {
    double d = to[v] - from[v];
    if (s.is_continuous_var[v]) d = WrapToPi(d);
    s.delta[v] = d;
    steps = std::max(steps, std::ceil(std::abs(d) / (s.is_prismatic_var[v] ? params.max_step_m
                                                                             : params.max_step_rad)));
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
  s_->SetState(state, "state");
  for (std::size_t l = 0; l < s_->link_pose.size(); ++l) s_->Pose(static_cast<int>(l));
  return s_->link_pose;
}

}  // namespace synergos::collision
