// synergos-collision-pairs: samples random whole-body configurations of a robot and writes the
// collision-pair block of its groups file (docs/collision.md, "Collision pairs"):
//   adjacent  - links joined by one actuated joint or only by fixed joints (through links without
//               geometry), disabled;
//   always    - pairs closer than the planning margin (--margin, default the CollisionParams
//               planning margin) in at least --always (default 0.999) of the samples, disabled:
//               a planner can never satisfy such a pair, so checking it only rejects every state;
//   never seen colliding - pairs never in contact (zero margin) in any sample; listed, still checked. Pairs that geometry proves apart (a link rigid
//               with the pair's common ancestor, the other inside a reach sphere that cannot touch
//               it) are marked "proven apart" in a comment; they stay checked as well, because the
//               groups file knows only the reasons adjacent and always.
// Output is deterministic for a given robot description, --samples and --seed.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "core/collision/collision_checker.h"
#include "core/collision/collision_world.h"
#include "core/common/error.h"
#include "core/robot/kinematics.h"
#include "core/robot/robot_model.h"
#include "core/scene/geometry.h"

namespace {

using synergos::robot::RobotModel;

const char* kBegin = "<!-- BEGIN generated collision pairs (synergos-collision-pairs) -->";
const char* kEnd = "<!-- END generated collision pairs -->";

struct Options {
  std::string urdf;
  std::string groups;
  int samples = 20000;
  unsigned seed = 1;
  double always = 0.999;
  double margin = synergos::collision::CollisionParams{}.planning_margin;
  bool write = false;
};

void Usage() {
  std::cerr << "usage: synergos-collision-pairs --urdf FILE --groups FILE [--samples N] [--seed S]\n"
               "                                [--always FRACTION] [--margin M] [--write]\n"
               "  --always: a pair closer than the planning margin M (m) in at least FRACTION\n"
               "  of the samples is disabled as always; never-seen pairs are measured at zero margin.\n"
               "  Prints the generated block; with --write replaces the block between\n"
               "  \"" << kBegin << "\" and \"" << kEnd << "\" in the groups file\n"
               "  (appended before </robot_groups> when the markers are absent).\n";
}

// Bounding sphere of a link shape, in the link frame.
void ShapeSphere(const synergos::robot::Shape& s, Eigen::Vector3d* c, double* r) {
  using synergos::robot::ShapeType;
  Eigen::Vector3d local = Eigen::Vector3d::Zero();
  switch (s.type) {
    case ShapeType::kSphere: *r = s.size.x(); break;
    case ShapeType::kBox: *r = 0.5 * s.size.norm(); break;
    case ShapeType::kCylinder: *r = std::hypot(s.size.x(), 0.5 * s.size.y()); break;
    case ShapeType::kCapsule: *r = s.size.x() + 0.5 * s.size.y(); break;
    case ShapeType::kMesh: {
      auto mesh = synergos::scene::LoadMesh(s.mesh_path, s.size, "mesh");
      synergos::scene::Geometry g;
      g.type = synergos::scene::GeometryType::kMesh;
      g.mesh = mesh;
      g.BoundingSphere(&local, r);
      break;
    }
  }
  *c = s.origin * local;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--urdf") opt.urdf = next();
    else if (a == "--groups") opt.groups = next();
    else if (a == "--samples") opt.samples = std::stoi(next());
    else if (a == "--seed") opt.seed = static_cast<unsigned>(std::stoul(next()));
    else if (a == "--always") opt.always = std::stod(next());
    else if (a == "--margin") opt.margin = std::stod(next());
    else if (a == "--write") opt.write = true;
    else if (a == "--help" || a == "-h") {
      Usage();
      return 0;
    } else {
      std::cerr << "unknown argument " << a << "\n";
      Usage();
      return 2;
    }
  }
  if (opt.urdf.empty() || opt.groups.empty() || opt.samples <= 0 || !(opt.always > 0 && opt.always <= 1) ||
      !(opt.margin >= 0 && std::isfinite(opt.margin))) {
    Usage();
    return 2;
  }
  try {
    const auto model = RobotModel::Load(opt.urdf, opt.groups);
    const auto& links = model->links();
    const int nl = static_cast<int>(links.size());
    synergos::collision::CollisionParams params;
    params.planning_margin = opt.margin;
    params.validation_margin = std::min(params.validation_margin, opt.margin);
    auto world = synergos::collision::CollisionWorld::Build(model, synergos::scene::Scene::Empty(), params);
    synergos::collision::CollisionChecker checker(world);
    const auto pairs = world->AllRobotLinkPairs();

    // ---- adjacency: rigid groups (fixed joints), contracted through groups without geometry ----
    std::vector<int> parent(nl, -1), parent_joint_var(nl, -1);
    std::vector<int> joint_of(nl, -1);
    for (std::size_t j = 0; j < model->joints().size(); ++j) {
      const auto& jt = model->joints()[j];
      parent[jt.child_link] = jt.parent_link;
      parent_joint_var[jt.child_link] = jt.variable;
      joint_of[jt.child_link] = static_cast<int>(j);
    }
    std::vector<int> rigid(nl);
    for (int l = 0; l < nl; ++l) {
      int r = l;
      while (parent[r] >= 0 && parent_joint_var[r] < 0) r = parent[r];
      rigid[l] = r;  // the top link of l's rigid group
    }
    std::vector<char> group_has_geometry(nl, 0);
    for (int l = 0; l < nl; ++l) {
      if (!links[l].collision.empty()) group_has_geometry[rigid[l]] = 1;
    }
    auto geometric_parent = [&](int group) {
      int g = group;
      while (parent[g] >= 0) {
        g = rigid[parent[g]];
        if (group_has_geometry[g]) return g;
      }
      return -1;
    };
    auto adjacent = [&](int a, int b) {
      const int ga = rigid[a], gb = rigid[b];
      return ga == gb || geometric_parent(ga) == gb || geometric_parent(gb) == ga;
    };

    // ---- sampling ----
    std::mt19937_64 rng(opt.seed);
    const int nb = world->num_bodies();
    std::vector<int> count(static_cast<std::size_t>(nb) * nb, 0);       // in contact
    std::vector<int> near_count(static_cast<std::size_t>(nb) * nb, 0);  // within the margin
    std::vector<std::pair<int, int>> hits;
    Eigen::VectorXd q(model->num_variables());
    for (int s = 0; s < opt.samples; ++s) {
      for (int v = 0; v < model->num_variables(); ++v) {
        const auto& lim = model->variables()[v].limits;
        q[v] = std::uniform_real_distribution<double>(lim.lower, lim.upper)(rng);
      }
      checker.ContactPairs(q, *pairs, synergos::collision::Margin::kNone, hits);
      for (const auto& h : hits) ++count[static_cast<std::size_t>(h.first) * nb + h.second];
      checker.ContactPairs(q, *pairs, synergos::collision::Margin::kPlanning, hits);
      for (const auto& h : hits) ++near_count[static_cast<std::size_t>(h.first) * nb + h.second];
    }

    // ---- proof of separation for never-seen pairs (conservative) ----
    synergos::robot::Kinematics kin(model);
    const auto poses = kin.ComputeLinkPoses(model->HomeState());
    std::vector<double> joint_len(nl, 0.0);
    for (const auto& jt : model->joints()) {
      double len = jt.origin.translation().norm();
      if (jt.kind == synergos::robot::JointKind::kPrismatic) len = std::numeric_limits<double>::infinity();
      joint_len[jt.child_link] = len;
    }
    auto proven_apart = [&](int a, int b) {
      // Lowest common ancestor.
      std::vector<int> up_a;
      for (int l = a; l >= 0; l = parent[l]) up_a.push_back(l);
      int lca = b;
      while (std::find(up_a.begin(), up_a.end(), lca) == up_a.end()) lca = parent[lca];
      for (int pass = 0; pass < 2; ++pass) {
        const int rigid_link = pass == 0 ? a : b;
        const int moving = pass == 0 ? b : a;
        if (rigid[rigid_link] != rigid[lca]) continue;  // must be rigid with the ancestor
        // First actuated joint from the ancestor down to `moving`.
        std::vector<int> chain;
        for (int l = moving; l != lca; l = parent[l]) chain.push_back(l);
        std::reverse(chain.begin(), chain.end());
        int first = -1;
        for (std::size_t k = 0; k < chain.size(); ++k) {
          if (parent_joint_var[chain[k]] >= 0) {
            first = static_cast<int>(k);
            break;
          }
        }
        if (first < 0) continue;
        const auto& jt = model->joints()[joint_of[chain[first]]];
        if (jt.kind == synergos::robot::JointKind::kPrismatic) continue;
        // Centre: the first actuated joint's origin, fixed relative to the ancestor.
        const Eigen::Vector3d o = poses[chain[first]].translation();
        double reach = 0;
        for (std::size_t k = first + 1; k < chain.size(); ++k) reach += joint_len[chain[k]];
        double extent = 0;
        for (const auto& s : links[moving].collision) {
          Eigen::Vector3d c;
          double r;
          ShapeSphere(s, &c, &r);
          extent = std::max(extent, c.norm() + r);
        }
        const double radius = reach + extent;
        bool apart = true;
        for (const auto& s : links[rigid_link].collision) {
          Eigen::Vector3d c;
          double r;
          ShapeSphere(s, &c, &r);
          const Eigen::Vector3d cw = poses[rigid_link] * c;
          if ((cw - o).norm() <= radius + r) apart = false;
        }
        if (apart) return true;
      }
      return false;
    };

    // ---- the block ----
    struct Row {
      int a, b;
      std::string kind;
    };
    std::vector<Row> rows;
    int n_adj = 0, n_always = 0, n_never = 0, n_proven = 0;
    for (int a = 0; a < nb; ++a) {
      for (int b = a + 1; b < nb; ++b) {
        const auto& A = world->body(a);
        const auto& B = world->body(b);
        if (A.kind != synergos::collision::BodyKind::kLink || B.kind != synergos::collision::BodyKind::kLink) continue;
        int la = A.link, lb = B.link;
        if (la > lb) std::swap(la, lb);
        const int c = count[static_cast<std::size_t>(a) * nb + b];
        const int near = near_count[static_cast<std::size_t>(a) * nb + b];
        if (adjacent(la, lb)) {
          rows.push_back({la, lb, "adjacent"});
          ++n_adj;
        } else if (near >= opt.always * opt.samples) {
          rows.push_back({la, lb, "always"});
          ++n_always;
        } else if (c == 0) {
          const bool proven = proven_apart(la, lb);
          rows.push_back({la, lb, proven ? "proven" : "never"});
          ++n_never;
          n_proven += proven;
        }
      }
    }
    std::sort(rows.begin(), rows.end(), [](const Row& x, const Row& y) {
      const int kx = x.kind == "adjacent" || x.kind == "always" ? 0 : 1;
      const int ky = y.kind == "adjacent" || y.kind == "always" ? 0 : 1;
      return std::tie(kx, x.a, x.b) < std::tie(ky, y.a, y.b);
    });
    std::ostringstream block;
    block << "  " << kBegin << "\n";
    block << "  <!-- samples=" << opt.samples << " seed=" << opt.seed << " always>=" << opt.always
          << " within margin=" << opt.margin
          << " m: always = closer than the planning margin in that share of the samples, which no"
             " planner can satisfy; never seen = no contact (zero margin) in any sample -->\n";
    block << "  <!-- " << n_adj << " adjacent, " << n_always << " always (disabled); " << n_never
          << " never seen colliding (checked; " << n_proven << " of them proven apart) -->\n";
    for (const Row& r : rows) {
      const std::string& l1 = links[r.a].name;
      const std::string& l2 = links[r.b].name;
      if (r.kind == "adjacent" || r.kind == "always") {
        block << "  <disable_collisions link1=\"" << l1 << "\" link2=\"" << l2 << "\" reason=\"" << r.kind << "\"/>\n";
      } else {
        block << "  <never_seen_colliding link1=\"" << l1 << "\" link2=\"" << l2 << "\"/>"
              << (r.kind == "proven" ? "  <!-- proven apart -->" : "") << "\n";
      }
    }
    block << "  " << kEnd;
    std::cerr << "synergos-collision-pairs: " << opt.samples << " samples, " << n_adj << " adjacent, "
              << n_always << " always, " << n_never << " never seen (" << n_proven << " proven apart), "
              << (synergos::collision::CollisionWorld::NumPairs(*pairs) - n_adj - n_always) << " pairs stay checked\n";
    if (!opt.write) {
      std::cout << block.str() << "\n";
      return 0;
    }
    std::ifstream in(opt.groups);
    std::stringstream text;
    text << in.rdbuf();
    std::string file = text.str();
    const auto begin = file.find(kBegin);
    const auto end = file.find(kEnd);
    if (begin != std::string::npos && end != std::string::npos && end > begin) {
      const auto line_start = file.rfind('\n', begin);
      const std::size_t from = line_start == std::string::npos ? 0 : line_start + 1;
      file.replace(from, end + std::string(kEnd).size() - from, block.str());
    } else {
      const auto close = file.rfind("</robot_groups>");
      if (close == std::string::npos) {
        std::cerr << opt.groups << ": no </robot_groups> to insert the block before\n";
        return 1;
      }
      file.insert(close, block.str() + "\n");
    }
    const std::string tmp = opt.groups + ".tmp";
    {
      std::ofstream out(tmp);
      out << file;
      if (!out) {
        std::cerr << "cannot write " << tmp << "\n";
        return 1;
      }
    }
    if (std::rename(tmp.c_str(), opt.groups.c_str()) != 0) {
      std::cerr << "cannot replace " << opt.groups << "\n";
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "synergos-collision-pairs: " << e.what() << "\n";
    return 1;
  }
}
