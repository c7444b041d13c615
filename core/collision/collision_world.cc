#include "core/collision/collision_world.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>
#include <unordered_map>

#include "core/collision/world_impl.h"
#include "core/common/check.h"
#include "core/common/error.h"

namespace synergos::collision {
namespace {

// Subtrees whose reach bound is below this become one cluster (a hand, a wrist with its hand).
constexpr double kClusterRadius = 0.30;
// Subtrees whose reach bound is below this and that carry at least two clusters become one chain
// group (a wrist with its hand).
constexpr double kGroupRadius = 0.60;
// A group's sphere is not tested against the singletons on the root's first three ancestors.
constexpr int kGroupChainLinks = 3;

using GeomPtr = std::shared_ptr<fcl::CollisionGeometryd>;

GeomPtr MakeMesh(const scene::TriangleMesh& mesh) {
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Vector3d> vertices(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
  model->addSubModel(vertices, triangles);
  model->endModel();
  model->computeLocalAABB();
  return model;
}

/// A primitive grown by `d` on every side. Exact for spheres and capsules; for boxes and cylinders
/// the result contains the true offset shape (the rounded edges become sharp), so the inflated test
/// is conservative.
GeomPtr MakePrimitive(scene::GeometryType type, const Eigen::Vector3d& box, double radius, double length,
                      double d) {
  GeomPtr g;
  switch (type) {
    case scene::GeometryType::kBox:
      g = std::make_shared<fcl::Boxd>(box.x() + 2 * d, box.y() + 2 * d, box.z() + 2 * d);
      break;
    case scene::GeometryType::kSphere:
      g = std::make_shared<fcl::Sphered>(radius + d);
      break;
    case scene::GeometryType::kCylinder:
      g = std::make_shared<fcl::Cylinderd>(radius + d, length + 2 * d);
      break;
    case scene::GeometryType::kCapsule:
      g = std::make_shared<fcl::Capsuled>(radius + d, length);
      break;
    default:
      break;
  }
  g->computeLocalAABB();
  return g;
}

struct ShapeSource {
  scene::GeometryType type;
  Eigen::Vector3d box = Eigen::Vector3d::Zero();
  double radius = 0;
  double length = 0;
  std::shared_ptr<const scene::TriangleMesh> mesh;
  std::shared_ptr<const scene::Octree> octree;
  Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
};

void SetWords(std::vector<std::uint64_t>& words, int bit) {
  words[static_cast<std::size_t>(bit) / 64] |= std::uint64_t{1} << (bit % 64);
}

bool Intersects(const std::vector<std::uint64_t>& a, const std::vector<std::uint64_t>& b,
                const std::vector<std::uint64_t>& mask) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (((a[i] ^ b[i]) & mask[i]) != 0) return true;
  }
  return false;
}

}  // namespace

PairSetPtr CollisionWorld::Impl::MakePairSet(std::vector<std::pair<int, int>> pairs) const {
  auto set = std::make_shared<PairSet>();
  // Pairs are ordered by span, then by sub-cluster pair. Sub-cluster indices grow with the cluster
  // index, so within a span ordering by sub-cluster pair also orders by cluster pair.
  auto key = [&](const std::pair<int, int>& p) {
    int sa = bodies[p.first].sub;
    int sb = bodies[p.second].sub;
    if (sa > sb) std::swap(sa, sb);
    int ga = Side(subs[sa].cluster);
    int gb = Side(subs[sb].cluster);
    if (ga > gb) std::swap(ga, gb);
    return std::make_tuple(ga, gb, sa, sb);
  };
  std::stable_sort(pairs.begin(), pairs.end(), [&](const auto& x, const auto& y) { return key(x) < key(y); });
  set->pairs = std::move(pairs);
  for (int i = 0; i < static_cast<int>(set->pairs.size()); ++i) {
    const auto [ga, gb, sa, sb] = key(set->pairs[i]);
    int ca = subs[sa].cluster;
    int cb = subs[sb].cluster;
    if (ca > cb) std::swap(ca, cb);
    if (set->spans.empty() || set->spans.back().side_a != ga || set->spans.back().side_b != gb) {
      const int b = static_cast<int>(set->blocks.size());
      const int group_a = cluster_group[ga];
      const int group_b = cluster_group[gb];
      bool test = ga != gb && (group_a >= 0 || group_b >= 0);
      if (test && (group_a < 0 || group_b < 0)) {  // a group against a cluster outside groups
        const auto& chain = groups[group_a >= 0 ? group_a : group_b].chain_clusters;
        test = std::find(chain.begin(), chain.end(), group_a >= 0 ? gb : ga) == chain.end();
      }
      set->spans.push_back(PairSet::Span{ga, gb, group_a, group_b, test, b, b});
    }
    const bool new_block = set->blocks.size() == static_cast<std::size_t>(set->spans.back().block_begin) ||
                           set->blocks.back().cluster_a != ca || set->blocks.back().cluster_b != cb;
    if (new_block) {
      const bool single = clusters[ca].root_link < 0 && clusters[cb].root_link < 0;
      const int sub = static_cast<int>(set->subs.size());
      set->blocks.push_back(PairSet::Block{ca, cb, single, sub, sub});
      set->spans.back().block_end = static_cast<int>(set->blocks.size());
    }
    const int s1 = std::min(sa, sb);
    const int s2 = std::max(sa, sb);
    if (new_block || set->subs.back().sub_a != s1 || set->subs.back().sub_b != s2) {
      set->subs.push_back(PairSet::SubBlock{s1, s2, i, i + 1});
      set->blocks.back().sub_end = static_cast<int>(set->subs.size());
    } else {
      set->subs.back().end = i + 1;
    }
  }
  return set;
}

CollisionWorld::~CollisionWorld() = default;

std::shared_ptr<const CollisionWorld> CollisionWorld::Build(robot::RobotModelPtr robot, scene::ScenePtr scene,
                                                            const CollisionParams& params) {
  if (!robot) throw InvalidArgument("robot", "expected a robot model, got null");
  if (!scene) throw InvalidArgument("scene", "expected a scene, got null");
  RequireFinite(params.planning_margin, "planning_margin");
  RequireFinite(params.validation_margin, "validation_margin");
  if (params.planning_margin < 0 || params.validation_margin < 0 ||
      params.validation_margin > params.planning_margin) {
    throw InvalidArgument("validation_margin",
                          "expected 0 <= validation_margin <= planning_margin, got validation " +
                              std::to_string(params.validation_margin) + " m, planning " +
                              std::to_string(params.planning_margin) + " m");
  }
  auto world = std::shared_ptr<CollisionWorld>(new CollisionWorld());
  world->robot_ = robot;
  world->scene_ = scene;
  world->params_ = params;
  world->impl_ = std::make_unique<Impl>();
  Impl& w = *world->impl_;
  w.margins[static_cast<int>(Margin::kPlanning)] = params.planning_margin;
  w.margins[static_cast<int>(Margin::kValidation)] = params.validation_margin;
  w.margins[static_cast<int>(Margin::kNone)] = 0.0;
  const robot::RobotModel& model = *robot;
  const auto& links = model.links();
  const int num_links = static_cast<int>(links.size());

  std::map<std::string, std::shared_ptr<const scene::TriangleMesh>> robot_meshes;
  auto add_body = [&](BodyInfo info, bool is_robot, int carrier, const std::vector<ShapeSource>& sources) {
    BodyRec b;
    b.info = std::move(info);
    b.robot = is_robot;
    b.carrier = carrier;
    b.first_shape = static_cast<int>(w.shapes.size());
    b.num_shapes = static_cast<int>(sources.size());
    const int index = static_cast<int>(w.bodies.size());
    std::vector<std::pair<Eigen::Vector3d, double>> spheres;
    for (const ShapeSource& src : sources) {
      ShapeRec s;
      s.body = index;
      s.local = src.local;
      scene::Geometry g;
      g.type = src.type;
      g.size = src.box;
      g.radius = src.radius;
      g.length = src.length;
      g.mesh = src.mesh;
      g.octree = src.octree;
      Eigen::Vector3d c;
      double r;
      g.BoundingSphere(&c, &r);
      spheres.emplace_back(src.local * c, r);
      s.sphere_center = c;  // in the shape frame
      s.sphere_radius = r;
      if (src.type == scene::GeometryType::kMesh) {
        s.kind = ShapeKind::kMesh;
        s.geometry[kExact] = MakeMesh(*src.mesh);
        for (int v = 1; v < kNumVariants; ++v) s.geometry[v] = s.geometry[kExact];
      } else if (src.type == scene::GeometryType::kOctree) {
        s.kind = ShapeKind::kOctree;
        auto tree = std::make_shared<fcl::OcTreed>(src.octree->tree());
        tree->computeLocalAABB();
        for (int v = 0; v < kNumVariants; ++v) s.geometry[v] = tree;
      } else {
        s.inflatable = true;
        switch (src.type) {
          case scene::GeometryType::kSphere:
            s.kind = ShapeKind::kSphere;
            break;
          case scene::GeometryType::kCapsule:
            s.kind = ShapeKind::kCapsule;
            break;
          case scene::GeometryType::kBox:
            s.kind = ShapeKind::kBox;
            break;
          default:
            s.kind = ShapeKind::kCylinder;
            break;
        }
        s.round = s.kind == ShapeKind::kSphere || s.kind == ShapeKind::kCapsule;
        s.radius = src.radius;
        s.half_length = s.kind == ShapeKind::kSphere ? 0.0 : 0.5 * src.length;
        s.half_extents = 0.5 * src.box;
        const double pm = params.planning_margin;
        const double vm = params.validation_margin;
        const double d[kNumVariants] = {0.0, 0.5 * pm, pm, 0.5 * vm, vm};
        for (int v = 0; v < kNumVariants; ++v) {
          s.geometry[v] = MakePrimitive(src.type, src.box, src.radius, src.length, d[v]);
        }
      }
      w.shapes.push_back(std::move(s));
    }
    // Bounding sphere of the body: centre of the shape spheres' centres, enclosing radius.
    Eigen::Vector3d center = Eigen::Vector3d::Zero();
    for (const auto& sp : spheres) center += sp.first;
    if (!spheres.empty()) center /= static_cast<double>(spheres.size());
    double radius = 0;
    for (const auto& sp : spheres) radius = std::max(radius, (sp.first - center).norm() + sp.second);
    b.center = center;
    b.radius = radius;
    w.bodies.push_back(std::move(b));
    return index;
  };

  // Robot links.
  w.link_body.assign(num_links, -1);
  for (int l = 0; l < num_links; ++l) {
    const robot::Link& link = links[l];
    if (link.collision.empty()) continue;
    std::vector<ShapeSource> sources;
    for (std::size_t k = 0; k < link.collision.size(); ++k) {
      const robot::Shape& shape = link.collision[k];
      const std::string field = "links[" + link.name + "].collision[" + std::to_string(k) + "]";
      RequireFinite(shape.size, field + ".size");
      RequireFinite(shape.origin.matrix(), field + ".origin");
      ShapeSource src;
      src.local = shape.origin;
      switch (shape.type) {
        case robot::ShapeType::kSphere:
          src.type = scene::GeometryType::kSphere;
          src.radius = shape.size.x();
          break;
        case robot::ShapeType::kBox:
          src.type = scene::GeometryType::kBox;
          src.box = shape.size;
          break;
        case robot::ShapeType::kCylinder:
          src.type = scene::GeometryType::kCylinder;
          src.radius = shape.size.x();
          src.length = shape.size.y();
          break;
        case robot::ShapeType::kCapsule:
          src.type = scene::GeometryType::kCapsule;
          src.radius = shape.size.x();
          src.length = shape.size.y();
          break;
        case robot::ShapeType::kMesh: {
          src.type = scene::GeometryType::kMesh;
          const std::string key = shape.mesh_path + "|" + std::to_string(shape.size.x()) + "|" +
                                  std::to_string(shape.size.y()) + "|" + std::to_string(shape.size.z());
          auto it = robot_meshes.find(key);
          if (it == robot_meshes.end()) {
            it = robot_meshes.emplace(key, scene::LoadMesh(shape.mesh_path, shape.size, field)).first;
          }
          src.mesh = it->second;
          break;
        }
      }
      if (shape.type != robot::ShapeType::kMesh) {
        scene::Geometry g;
        g.type = src.type;
        g.size = src.box;
        g.radius = src.radius;
        g.length = src.length;
        scene::ValidateGeometry(g, field);
      }
      sources.push_back(src);
    }
    w.link_body[l] = add_body(BodyInfo{link.name, BodyKind::kLink, l}, true, l, sources);
  }

  auto object_sources = [&](const scene::Object& o) {
    std::vector<ShapeSource> sources;
    for (const auto& s : o.shapes) {
      ShapeSource src;
      src.type = s.geometry->type;
      src.box = s.geometry->size;
      src.radius = s.geometry->radius;
      src.length = s.geometry->length;
      src.mesh = s.geometry->mesh;
      src.octree = s.geometry->octree;
      src.local = o.pose * s.pose;
      sources.push_back(src);
    }
    return sources;
  };
  std::set<std::string> names;
  for (const auto& b : w.bodies) names.insert(b.info.name);
  for (const auto& o : scene->objects()) {
    if (!names.insert(o->name).second) {
      throw InvalidArgument("scene.objects", "object '" + o->name + "' has the name of a robot link");
    }
    add_body(BodyInfo{o->name, BodyKind::kObject, -1}, false, -1, object_sources(*o));
  }
  // Attached objects: allowed-touch sets by body index.
  std::vector<std::set<int>> touch(w.bodies.size() + scene->attached().size());
  std::vector<int> attached_link;
  for (const auto& a : scene->attached()) {
    const std::string field = "scene.attached '" + a->object->name + "'";
    if (!names.insert(a->object->name).second) {
      throw InvalidArgument(field, "the name is already used by a link or object");
    }
    int link = -1;
    try {
      link = model.FindLink(a->link);
    } catch (const NotFound&) {
      throw InvalidArgument(field + ".link", "unknown robot link '" + a->link + "'");
    }
    const int index = add_body(BodyInfo{a->object->name, BodyKind::kAttached, link}, true, link,
                               object_sources(*a->object));
    std::set<int>& allowed = touch[index];
    if (w.link_body[link] >= 0) allowed.insert(w.link_body[link]);
    for (const auto& t : a->touch_links) {
      int tl = -1;
      try {
        tl = model.FindLink(t);
      } catch (const NotFound&) {
        throw InvalidArgument(field + ".touch_links", "unknown robot link '" + t + "'");
      }
      if (w.link_body[tl] >= 0) allowed.insert(w.link_body[tl]);
    }
  }
  const int num_bodies = static_cast<int>(w.bodies.size());

  // Path variables per link (bitsets), for the "can this pair change" test of group pair lists.
  const std::size_t words = (static_cast<std::size_t>(model.num_variables()) + 63) / 64;
  w.path_vars.assign(num_links, std::vector<std::uint64_t>(std::max<std::size_t>(words, 1), 0));
  for (const robot::Joint& j : model.joints()) {  // parents before children
    w.path_vars[j.child_link] = w.path_vars[j.parent_link];
    if (j.variable >= 0) SetWords(w.path_vars[j.child_link], j.variable);
  }
  const std::vector<std::uint64_t> no_vars(w.path_vars[0].size(), 0);
  auto vars_of = [&](int body) -> const std::vector<std::uint64_t>& {
    const int c = w.bodies[body].carrier;
    return c < 0 ? no_vars : w.path_vars[c];
  };

  // Clusters: reach bound of every link's subtree (sum of joint offsets along the chain, prismatic
  // travel, plus the body sphere), valid for every configuration by the triangle inequality.
  std::vector<double> reach(num_links, 0.0);
  std::vector<int> parent_link(num_links, -1);
  std::vector<double> joint_len(num_links, 0.0);
  for (const robot::Joint& j : model.joints()) {
    parent_link[j.child_link] = j.parent_link;
    double len = j.origin.translation().norm();
    if (j.kind == robot::JointKind::kPrismatic && j.variable >= 0) {
      const auto& lim = model.variables()[j.variable].limits;
      len += std::max(std::abs(lim.lower), std::abs(lim.upper));
    }
    joint_len[j.child_link] = len;
  }
  for (int b = 0; b < num_bodies; ++b) {
    const BodyRec& body = w.bodies[b];
    if (body.carrier < 0) continue;
    double dist = body.center.norm() + body.radius;
    for (int l = body.carrier; l >= 0; l = parent_link[l]) {
      reach[l] = std::max(reach[l], dist);
      dist += joint_len[l];
    }
  }
  std::vector<int> link_cluster(num_links, -1);
  for (int b = 0; b < num_bodies; ++b) {
    BodyRec& body = w.bodies[b];
    int root = -1;
    if (body.carrier >= 0) {
      for (int l = body.carrier; l >= 0 && reach[l] <= kClusterRadius; l = parent_link[l]) root = l;
    }
    if (root < 0) {
      body.cluster = static_cast<int>(w.clusters.size());
      ClusterRec c;
      c.body = b;
      c.radius = body.radius;
      w.clusters.push_back(std::move(c));
    } else {
      if (link_cluster[root] < 0) {
        link_cluster[root] = static_cast<int>(w.clusters.size());
        ClusterRec c;
        c.root_link = root;
        c.radius = reach[root];
        w.clusters.push_back(std::move(c));
      }
      body.cluster = link_cluster[root];
      w.clusters[body.cluster].members.push_back(b);
    }
  }
  // Sub-clusters, numbered in cluster order: a singleton's body; in a rooted cluster the bodies on
  // the root link, and the bodies below each child of the root.
  for (int c = 0; c < static_cast<int>(w.clusters.size()); ++c) {
    ClusterRec& cl = w.clusters[c];
    cl.first_sub = static_cast<int>(w.subs.size());
    if (cl.root_link < 0) {
      SubRec sub;
      sub.cluster = c;
      sub.body = cl.body;
      w.bodies[cl.body].sub = static_cast<int>(w.subs.size());
      w.subs.push_back(std::move(sub));
      cl.num_subs = 1;
      continue;
    }
    std::vector<char> below(num_links, 0);
    below[cl.root_link] = 1;
    for (const robot::Joint& j : model.joints()) {  // parents before children
      if (!below[j.parent_link]) continue;
      below[j.child_link] = 1;
      cl.links.push_back(j.child_link);
      if (j.variable >= 0) cl.inner_variables.push_back(j.variable);
    }
    std::map<int, int> sub_of_branch;  // child of the root (or the root itself) -> sub-cluster
    for (int b : cl.members) {
      int branch = w.bodies[b].carrier;
      while (branch != cl.root_link && parent_link[branch] != cl.root_link) branch = parent_link[branch];
      auto it = sub_of_branch.find(branch);
      if (it == sub_of_branch.end()) {
        it = sub_of_branch.emplace(branch, static_cast<int>(w.subs.size())).first;
        SubRec sub;
        sub.cluster = c;
        w.subs.push_back(std::move(sub));
      }
      w.subs[it->second].members.push_back(b);
      w.bodies[b].sub = it->second;
    }
    cl.num_subs = static_cast<int>(w.subs.size()) - cl.first_sub;
  }

  // Chain groups: the topmost links whose subtree reach bound is at most kGroupRadius and whose
  // subtree carries at least two clusters (a cluster belongs to the subtree of its root link, a
  // singleton to that of its carrier).
  w.cluster_group.assign(w.clusters.size(), -1);
  {
    std::vector<int> anchor_count(num_links, 0);
    std::vector<int> cluster_anchor(w.clusters.size(), -1);
    for (std::size_t c = 0; c < w.clusters.size(); ++c) {
      const ClusterRec& cl = w.clusters[c];
      cluster_anchor[c] = cl.root_link >= 0 ? cl.root_link : w.bodies[cl.body].carrier;
      for (int l = cluster_anchor[c]; l >= 0; l = parent_link[l]) ++anchor_count[l];
    }
    std::vector<int> link_group(num_links, -1);
    std::vector<int> order{0};  // the root, then every child after its parent
    for (const robot::Joint& j : model.joints()) order.push_back(j.child_link);
    for (const int l : order) {
      const int p = parent_link[l];
      if (p >= 0 && link_group[p] >= 0) {
        link_group[l] = link_group[p];
        continue;
      }
      if (reach[l] > kGroupRadius || anchor_count[l] < 2) continue;
      link_group[l] = static_cast<int>(w.groups.size());
      GroupRec g;
      g.root_link = l;
      w.groups.push_back(std::move(g));
    }
    for (std::size_t c = 0; c < w.clusters.size(); ++c) {
      const int a = cluster_anchor[c];
      if (a < 0 || link_group[a] < 0) continue;
      w.cluster_group[c] = link_group[a];
      w.groups[link_group[a]].clusters.push_back(static_cast<int>(c));
    }
    for (GroupRec& g : w.groups) {
      int l = parent_link[g.root_link];
      for (int k = 0; k < kGroupChainLinks && l >= 0; ++k, l = parent_link[l]) {
        const int b = w.link_body[l];
        if (b >= 0 && w.clusters[w.bodies[b].cluster].root_link < 0) {
          g.chain_clusters.push_back(w.bodies[b].cluster);
        }
      }
    }
  }

  // Candidate pairs.
  for (int a = 0; a < num_bodies; ++a) {
    for (int b = a + 1; b < num_bodies; ++b) {
      const BodyRec& A = w.bodies[a];
      const BodyRec& B = w.bodies[b];
      if (!A.robot && !B.robot) continue;
      if (A.info.kind == BodyKind::kLink && B.info.kind == BodyKind::kLink &&
          model.IsPairDisabled(A.info.link, B.info.link)) {
        continue;
      }
      if (touch[a].count(b) || touch[b].count(a)) continue;
      if (A.info.kind == BodyKind::kAttached && B.info.kind == BodyKind::kAttached &&
          A.carrier == B.carrier) {
        continue;
      }
      w.candidates.emplace_back(a, b);
    }
  }
  w.candidate_matrix.assign(static_cast<std::size_t>(num_bodies) * num_bodies, 0);
  for (const auto& p : w.candidates) {
    w.candidate_matrix[static_cast<std::size_t>(p.first) * num_bodies + p.second] = 1;
    w.candidate_matrix[static_cast<std::size_t>(p.second) * num_bodies + p.first] = 1;
  }
  w.all_pairs = w.MakePairSet(w.candidates);
  for (const robot::Group& g : model.groups()) {
    std::vector<std::uint64_t> mask(no_vars.size(), 0);
    for (int v : g.variables) SetWords(mask, v);
    std::vector<std::pair<int, int>> pairs;
    for (const auto& p : w.candidates) {
      if (Intersects(vars_of(p.first), vars_of(p.second), mask)) pairs.push_back(p);
    }
    w.group_names.push_back(g.name);
    w.group_pairs.push_back(w.MakePairSet(std::move(pairs)));
  }
  return world;
}

double CollisionWorld::MarginValue(Margin margin) const {
  return impl_->margins[static_cast<int>(margin)];
}

int CollisionWorld::num_bodies() const {
  return static_cast<int>(impl_->bodies.size());
}

const BodyInfo& CollisionWorld::body(int index) const {
  return impl_->bodies.at(index).info;
}

int CollisionWorld::FindBody(const std::string& name) const {
  for (int i = 0; i < num_bodies(); ++i) {
    if (impl_->bodies[i].info.name == name) return i;
  }
  throw NotFound("no collision body (link with shapes or object) named '" + name + "'");
}

int CollisionWorld::LinkBody(int link) const {
  return impl_->link_body.at(link);
}

std::vector<int> CollisionWorld::BodiesMovedBy(const std::string& group) const {
  const robot::Group& g = robot_->FindGroup(group);
  std::vector<std::uint64_t> mask(impl_->path_vars[0].size(), 0);
  for (int v : g.variables) SetWords(mask, v);
  const std::vector<std::uint64_t> zero(mask.size(), 0);
  std::vector<int> out;
  for (int b = 0; b < num_bodies(); ++b) {
    const int c = impl_->bodies[b].carrier;
    if (c >= 0 && Intersects(impl_->path_vars[c], zero, mask)) out.push_back(b);
  }
  return out;
}

std::vector<int> CollisionWorld::BodiesNamed(const std::vector<std::string>& names) const {
  std::vector<int> out;
  for (const auto& n : names) {
    bool found = false;
    for (int b = 0; b < num_bodies(); ++b) {
      if (impl_->bodies[b].info.name == n) {
        out.push_back(b);
        found = true;
        break;
      }
    }
    if (!found) {
      robot_->FindLink(n);  // throws NotFound for a name that is neither a link nor an object
    }
  }
  return out;
}

std::vector<int> CollisionWorld::SceneObjectBodies() const {
  std::vector<int> out;
  for (int b = 0; b < num_bodies(); ++b) {
    if (impl_->bodies[b].info.kind == BodyKind::kObject) out.push_back(b);
  }
  return out;
}

const PairSetPtr& CollisionWorld::AllPairs() const {
  return impl_->all_pairs;
}

const PairSetPtr& CollisionWorld::GroupPairs(const std::string& group) const {
  for (std::size_t i = 0; i < impl_->group_names.size(); ++i) {
    if (impl_->group_names[i] == group) return impl_->group_pairs[i];
  }
  throw NotFound("robot '" + robot_->name() + "' has no group '" + group + "'");
}

PairSetPtr CollisionWorld::PairsForActiveLinks(const std::vector<int>& active_links) const {
  const int num_links = static_cast<int>(robot_->links().size());
  std::vector<char> active(num_links, 0);
  for (std::size_t i = 0; i < active_links.size(); ++i) {
    const int l = active_links[i];
    if (l < 0 || l >= num_links) {
      throw InvalidArgument(
          "active_links[" + std::to_string(i) + "]",
          "expected a link index in [0, " + std::to_string(num_links) + "), got " + std::to_string(l));
    }
    active[l] = 1;
  }
  std::vector<std::pair<int, int>> pairs;
  for (const auto& p : impl_->candidates) {
    const int ca = impl_->bodies[p.first].carrier;
    const int cb = impl_->bodies[p.second].carrier;
    if ((ca >= 0 && active[ca]) || (cb >= 0 && active[cb])) pairs.push_back(p);
  }
  return impl_->MakePairSet(std::move(pairs));
}

namespace {

// 1 per body of `bodies`; @throws InvalidArgument naming `field`[i] for an index out of range.
std::vector<char> BodyMask(int num_bodies, const std::vector<int>& bodies, const std::string& field) {
  std::vector<char> mask(static_cast<std::size_t>(num_bodies), 0);
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const int b = bodies[i];
    if (b < 0 || b >= num_bodies) {
      throw InvalidArgument(
          field + "[" + std::to_string(i) + "]",
          "expected a body index in [0, " + std::to_string(num_bodies) + "), got " + std::to_string(b));
    }
    mask[static_cast<std::size_t>(b)] = 1;
  }
  return mask;
}

}  // namespace

PairSetPtr CollisionWorld::PairsBetween(const PairSet& pairs, const std::vector<int>& bodies_a,
                                        const std::vector<int>& bodies_b) const {
  const std::vector<char> a = BodyMask(num_bodies(), bodies_a, "bodies_a");
  const std::vector<char> b = BodyMask(num_bodies(), bodies_b, "bodies_b");
  std::vector<std::pair<int, int>> kept;
  for (const auto& p : pairs.pairs) {
    const std::size_t x = static_cast<std::size_t>(p.first), y = static_cast<std::size_t>(p.second);
    if ((a[x] && b[y]) || (a[y] && b[x])) kept.push_back(p);
  }
  return impl_->MakePairSet(std::move(kept));
}

PairSetPtr CollisionWorld::PairsWithout(const PairSet& pairs, const std::vector<int>& bodies) const {
  const std::vector<char> excluded = BodyMask(num_bodies(), bodies, "bodies");
  std::vector<std::pair<int, int>> kept;
  for (const auto& p : pairs.pairs) {
    if (!excluded[static_cast<std::size_t>(p.first)] && !excluded[static_cast<std::size_t>(p.second)]) {
      kept.push_back(p);
    }
  }
  return impl_->MakePairSet(std::move(kept));
}

PairSetPtr CollisionWorld::AllRobotLinkPairs() const {
  std::vector<std::pair<int, int>> pairs;
  for (int a = 0; a < num_bodies(); ++a) {
    if (impl_->bodies[a].info.kind != BodyKind::kLink) continue;
    for (int b = a + 1; b < num_bodies(); ++b) {
      if (impl_->bodies[b].info.kind == BodyKind::kLink) pairs.emplace_back(a, b);
    }
  }
  return impl_->MakePairSet(std::move(pairs));
}

std::size_t CollisionWorld::NumPairs(const PairSet& pairs) {
  return pairs.pairs.size();
}

}  // namespace synergos::collision
