#include "core/robot/robot_model.h"

#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>

#include "core/common/angles.h"
#include "core/common/error.h"
#include "core/common/hash.h"

namespace synergos::robot {

namespace {

std::string AtLine(const std::string& file, const tinyxml2::XMLElement* e) {
  return file + ":" + std::to_string(e->GetLineNum());
}

/// Checks the URDF text for what urdfdom would silently accept or reject without saying where:
/// XML well-formedness, unsupported joint types and elements. Names the file, line and element.
void ValidateUrdfXml(const std::string& xml, const std::string& file) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    throw InvalidArgument(file + ":" + std::to_string(doc.ErrorLineNum()),
                          std::string("malformed XML: ") + doc.ErrorStr());
  }
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) throw InvalidArgument(file, "expected a <robot> root element");
  for (const auto* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    const char* type = j->Attribute("type");
    const std::string where = AtLine(file, j) + " joint '" + (name ? name : "?") + "'";
    if (name == nullptr) throw InvalidArgument(AtLine(file, j), "<joint> without a name attribute");
    if (type == nullptr) throw InvalidArgument(where, "missing type attribute");
    const std::string t = type;
    if (t != "revolute" && t != "continuous" && t != "prismatic" && t != "fixed") {
      throw InvalidArgument(where, "unsupported joint type '" + t +
                                       "' (supported: revolute, continuous, prismatic, fixed; write a "
                                       "planar base as prismatic x, prismatic y and a continuous yaw)");
    }
    for (const char* unsupported : {"mimic", "calibration", "safety_controller"}) {
      if (j->FirstChildElement(unsupported) != nullptr) {
        throw InvalidArgument(where, std::string("unsupported element <") + unsupported + ">");
      }
    }
    if ((t == "revolute" || t == "prismatic") && j->FirstChildElement("limit") == nullptr) {
      throw InvalidArgument(where, "a " + t + " joint needs a <limit> element");
    }
  }
  for (const auto* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    for (const auto* c = l->FirstChildElement("collision"); c; c = c->NextSiblingElement("collision")) {
      const auto* g = c->FirstChildElement("geometry");
      if (g == nullptr || g->FirstChildElement() == nullptr) {
        throw InvalidArgument(AtLine(file, c), "<collision> without a <geometry> shape");
      }
      const std::string shape = g->FirstChildElement()->Name();
      if (shape != "sphere" && shape != "box" && shape != "cylinder" && shape != "mesh") {
        throw InvalidArgument(AtLine(file, g->FirstChildElement()),
                              "unsupported geometry <" + shape + "> (sphere, box, cylinder, mesh)");
      }
    }
  }
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

bool MatchesPattern(const std::string& pattern, const std::string& name) {
  if (!pattern.empty() && pattern.back() == '*') {
    return name.compare(0, pattern.size() - 1, pattern, 0, pattern.size() - 1) == 0;
  }
  return pattern == name;
}

const char* RequireAttribute(const tinyxml2::XMLElement* e, const char* attribute,
                             const std::string& file) {
  const char* v = e->Attribute(attribute);
  if (v == nullptr) {
    throw InvalidArgument(AtLine(file, e), std::string("<") + e->Name() + "> needs a '" + attribute +
                                               "' attribute");
  }
  return v;
}

double RequireDouble(const tinyxml2::XMLElement* e, const char* attribute, const std::string& file) {
  const char* text = RequireAttribute(e, attribute, file);
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v)) {
    throw InvalidArgument(AtLine(file, e), std::string("attribute '") + attribute +
                                               "' expected a finite number, got '" + text + "'");
  }
  return v;
}

}  // namespace

/// Builds a RobotModel from parsed inputs; a friend so the model itself stays immutable.
class RobotModelBuilder {
 public:
  static std::shared_ptr<const RobotModel> Build(const std::string& urdf_xml,
                                                 const std::string& groups_xml,
                                                 const std::string& base_dir,
                                                 const std::string& urdf_name,
                                                 const std::string& groups_name) {
    std::shared_ptr<RobotModel> m(new RobotModel());
    m->description_hash_ = Sha256Hex(urdf_xml + groups_xml);
    LoadUrdf(*m, urdf_xml, base_dir, urdf_name);
    LoadGroups(*m, groups_xml, groups_name);
    return m;
  }

 private:
  static void LoadUrdf(RobotModel& m, const std::string& xml, const std::string& base_dir,
                       const std::string& file) {
    ValidateUrdfXml(xml, file);
    // urdfdom reports its own errors through console_bridge; ValidateUrdfXml above has already
    // named most problems with line numbers, so keep its output for the rest.
    const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
    if (!model) {
      throw InvalidArgument(file, "urdfdom could not build a model (a link or joint refers to a "
                                  "missing element, or the tree has several roots or a loop)");
    }
    m.name_ = model->getName();
    const urdf::LinkConstSharedPtr root = model->getRoot();
    if (!root) throw InvalidArgument(file, "the URDF has no root link");

    // Breadth-first from the root: parents precede children, as Kinematics requires.
    std::deque<urdf::LinkConstSharedPtr> queue{root};
    while (!queue.empty()) {
      const urdf::LinkConstSharedPtr link = queue.front();
      queue.pop_front();
      Link out;
      out.name = link->name;
      const int link_index = static_cast<int>(m.links_.size());
      if (link->parent_joint) {
        const urdf::Joint& uj = *link->parent_joint;
        Joint j;
        j.name = uj.name;
        j.parent_link = m.link_index_.at(uj.parent_link_name);
        j.child_link = link_index;
        j.origin = ToIsometry(uj.parent_to_joint_origin_transform);
        switch (uj.type) {
          case urdf::Joint::REVOLUTE: j.kind = JointKind::kRevolute; break;
          case urdf::Joint::CONTINUOUS: j.kind = JointKind::kContinuous; break;
          case urdf::Joint::PRISMATIC: j.kind = JointKind::kPrismatic; break;
          case urdf::Joint::FIXED: j.kind = JointKind::kFixed; break;
          default:
            throw InvalidArgument(file + " joint '" + uj.name + "'", "unsupported joint type");
        }
        if (j.kind != JointKind::kFixed) {
          const Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
          if (!(axis.norm() > 1e-9) || !axis.allFinite()) {
            throw InvalidArgument(file + " joint '" + uj.name + "'", "axis must be a non-zero vector");
          }
          j.axis = axis.normalized();
          Variable v;
          v.name = uj.name;
          v.joint = static_cast<int>(m.joints_.size());
          if (j.kind == JointKind::kContinuous) {
            v.topology = Topology::kContinuous;
            v.limits.lower = -kPi;
            v.limits.upper = kPi;
          } else {
            v.limits.lower = uj.limits->lower;
            v.limits.upper = uj.limits->upper;
            if (!(v.limits.lower < v.limits.upper)) {
              throw InvalidArgument(file + " joint '" + uj.name + "'",
                                    "expected lower < upper limit, got " + std::to_string(v.limits.lower) +
                                        " and " + std::to_string(v.limits.upper));
            }
          }
          v.limits.max_velocity = uj.limits ? uj.limits->velocity : 0.0;
          if (!(v.limits.max_velocity > 0.0)) {
            throw InvalidArgument(file + " joint '" + uj.name + "'",
                                  "expected a positive <limit velocity>, got " +
                                      std::to_string(v.limits.max_velocity));
          }
          // Provisional index; LoadGroups reorders variables by the state group.
          j.variable = static_cast<int>(m.variables_.size());
          m.variables_.push_back(v);
        }
        out.parent_joint = static_cast<int>(m.joints_.size());
        m.joints_.push_back(j);
      }
      for (const auto& c : link->collision_array) {
        out.collision.push_back(ConvertShape(*c, base_dir, file, link->name));
      }
      m.link_index_[out.name] = link_index;
      m.links_.push_back(std::move(out));
      for (const auto& child : link->child_links) queue.push_back(child);
    }
  }

  static Shape ConvertShape(const urdf::Collision& c, const std::string& base_dir,
                            const std::string& file, const std::string& link) {
    Shape s;
    s.origin = ToIsometry(c.origin);
    const std::string where = file + " link '" + link + "' collision";
    switch (c.geometry->type) {
      case urdf::Geometry::SPHERE: {
        const auto& g = static_cast<const urdf::Sphere&>(*c.geometry);
        s.type = ShapeType::kSphere;
        s.size = Eigen::Vector3d(g.radius, 0, 0);
        if (!(g.radius > 0)) throw InvalidArgument(where, "sphere radius must be positive");
        break;
      }
      case urdf::Geometry::BOX: {
        const auto& g = static_cast<const urdf::Box&>(*c.geometry);
        s.type = ShapeType::kBox;
        s.size = Eigen::Vector3d(g.dim.x, g.dim.y, g.dim.z);
        if (!(s.size.minCoeff() > 0)) throw InvalidArgument(where, "box sides must be positive");
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& g = static_cast<const urdf::Cylinder&>(*c.geometry);
        s.type = ShapeType::kCylinder;
        s.size = Eigen::Vector3d(g.radius, g.length, 0);
        if (!(g.radius > 0 && g.length > 0)) {
          throw InvalidArgument(where, "cylinder radius and length must be positive");
        }
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& g = static_cast<const urdf::Mesh&>(*c.geometry);
        s.type = ShapeType::kMesh;
        s.size = Eigen::Vector3d(g.scale.x, g.scale.y, g.scale.z);
        if (g.filename.rfind("package://", 0) == 0) {
          throw InvalidArgument(where, "package:// mesh paths are not supported; give a path "
                                       "relative to the URDF's folder: '" + g.filename + "'");
        }
        std::filesystem::path p(g.filename);
        if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
        s.mesh_path = p.lexically_normal().string();
        break;
      }
      default:
        throw InvalidArgument(where, "unsupported geometry");
    }
    return s;
  }

  static void LoadGroups(RobotModel& m, const std::string& xml, const std::string& file) {
    tinyxml2::XMLDocument doc;
    if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
      throw InvalidArgument(file + ":" + std::to_string(doc.ErrorLineNum()),
                            std::string("malformed XML: ") + doc.ErrorStr());
    }
    const tinyxml2::XMLElement* root = doc.FirstChildElement("robot_groups");
    if (root == nullptr) throw InvalidArgument(file, "expected a <robot_groups> root element");
    if (const char* robot = root->Attribute("robot"); robot && m.name_ != robot) {
      throw InvalidArgument(AtLine(file, root), "groups file is for robot '" + std::string(robot) +
                                                    "', the URDF describes '" + m.name_ + "'");
    }
    const std::string state_group = RequireAttribute(root, "state_group", file);

    // Names of the provisional variables (URDF order), to resolve joint names before reordering.
    std::unordered_map<std::string, int> provisional;
    for (size_t i = 0; i < m.variables_.size(); ++i) provisional[m.variables_[i].name] = static_cast<int>(i);

    struct RawGroup {
      std::string name;
      std::vector<int> provisional_vars;
    };
    std::vector<RawGroup> raw;
    std::unordered_map<std::string, int> raw_index;
    static const std::set<std::string> kKnown = {"group",           "distance_weight",
                                                 "joint_topology",  "acceleration_limit",
                                                 "group_state",     "capsule",
                                                 "disable_collisions", "never_seen_colliding"};
    for (const auto* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
      if (kKnown.count(e->Name()) == 0) {
        throw InvalidArgument(AtLine(file, e), std::string("unknown element <") + e->Name() + ">");
      }
    }
    for (const auto* g = root->FirstChildElement("group"); g; g = g->NextSiblingElement("group")) {
      RawGroup rg;
      rg.name = RequireAttribute(g, "name", file);
      if (raw_index.count(rg.name)) throw InvalidArgument(AtLine(file, g), "duplicate group '" + rg.name + "'");
      for (const auto* c = g->FirstChildElement(); c; c = c->NextSiblingElement()) {
        const std::string kind = c->Name();
        const std::string name = RequireAttribute(c, "name", file);
        if (kind == "joint") {
          const auto it = provisional.find(name);
          if (it == provisional.end()) {
            throw InvalidArgument(AtLine(file, c), "group '" + rg.name + "': '" + name +
                                                       "' is not an actuated joint of the URDF");
          }
          rg.provisional_vars.push_back(it->second);
        } else if (kind == "group") {
          const auto it = raw_index.find(name);
          if (it == raw_index.end()) {
            throw InvalidArgument(AtLine(file, c), "group '" + rg.name + "' includes '" + name +
                                                       "', which is not defined above it");
          }
          const auto& sub = raw[it->second].provisional_vars;
          rg.provisional_vars.insert(rg.provisional_vars.end(), sub.begin(), sub.end());
        } else {
          throw InvalidArgument(AtLine(file, c), "a group holds <joint> and <group>, not <" + kind + ">");
        }
      }
      std::set<int> unique(rg.provisional_vars.begin(), rg.provisional_vars.end());
      if (unique.size() != rg.provisional_vars.size()) {
        throw InvalidArgument(AtLine(file, g), "group '" + rg.name + "' lists a joint twice");
      }
      if (rg.provisional_vars.empty()) throw InvalidArgument(AtLine(file, g), "group '" + rg.name + "' is empty");
      raw_index[rg.name] = static_cast<int>(raw.size());
      raw.push_back(std::move(rg));
    }
    const auto sg = raw_index.find(state_group);
    if (sg == raw_index.end()) {
      throw InvalidArgument(AtLine(file, root), "state_group '" + state_group + "' is not defined");
    }
    const auto& order = raw[sg->second].provisional_vars;
    if (order.size() != m.variables_.size()) {
      throw InvalidArgument(AtLine(file, root), "state_group '" + state_group + "' must list every one of the " +
                                                    std::to_string(m.variables_.size()) +
                                                    " actuated joints, it lists " + std::to_string(order.size()));
    }
    // Reorder variables to the state group's order.
    std::vector<int> new_index(m.variables_.size());
    std::vector<Variable> reordered;
    for (size_t i = 0; i < order.size(); ++i) {
      new_index[order[i]] = static_cast<int>(i);
      reordered.push_back(m.variables_[order[i]]);
    }
    m.variables_ = std::move(reordered);
    for (auto& j : m.joints_) {
      if (j.variable >= 0) j.variable = new_index[j.variable];
    }
    for (size_t i = 0; i < m.variables_.size(); ++i) m.variable_index_[m.variables_[i].name] = static_cast<int>(i);

    std::vector<double> weights(m.variables_.size(), 1.0);
    for (const auto* e = root->FirstChildElement("distance_weight"); e; e = e->NextSiblingElement("distance_weight")) {
      const int v = ResolveJoint(m, RequireAttribute(e, "joint", file), AtLine(file, e));
      weights[v] = RequireDouble(e, "value", file);
      if (!(weights[v] > 0)) throw InvalidArgument(AtLine(file, e), "distance weight must be positive");
    }
    for (const auto& rg : raw) {
      Group g;
      g.name = rg.name;
      for (int pv : rg.provisional_vars) {
        g.variables.push_back(new_index[pv]);
        g.distance_weights.push_back(weights[new_index[pv]]);
      }
      m.groups_.push_back(std::move(g));
    }

    for (const auto* e = root->FirstChildElement("joint_topology"); e; e = e->NextSiblingElement("joint_topology")) {
      const int v = ResolveJoint(m, RequireAttribute(e, "joint", file), AtLine(file, e));
      const std::string type = RequireAttribute(e, "type", file);
      const Topology urdf_topology = m.variables_[v].topology;
      if (type != "bounded" && type != "continuous") {
        throw InvalidArgument(AtLine(file, e), "topology type expected bounded or continuous, got '" + type + "'");
      }
      if ((type == "continuous") != (urdf_topology == Topology::kContinuous)) {
        throw InvalidArgument(AtLine(file, e), "joint '" + m.variables_[v].name + "' is declared " + type +
                                                   " but its URDF type disagrees");
      }
    }

    std::vector<bool> has_acc(m.variables_.size(), false);
    for (const auto* e = root->FirstChildElement("acceleration_limit"); e;
         e = e->NextSiblingElement("acceleration_limit")) {
      const std::string pattern = RequireAttribute(e, "joints", file);
      const double value = RequireDouble(e, "value", file);
      if (!(value > 0)) throw InvalidArgument(AtLine(file, e), "acceleration limit must be positive");
      bool matched = false;
      for (size_t i = 0; i < m.variables_.size(); ++i) {
        if (MatchesPattern(pattern, m.variables_[i].name)) {
          m.variables_[i].limits.max_acceleration = value;
          has_acc[i] = true;
          matched = true;
        }
      }
      if (!matched) throw InvalidArgument(AtLine(file, e), "pattern '" + pattern + "' matches no actuated joint");
    }
    for (size_t i = 0; i < m.variables_.size(); ++i) {
      if (!has_acc[i]) {
        throw InvalidArgument(file, "joint '" + m.variables_[i].name + "' has no <acceleration_limit>");
      }
    }

    for (const auto* e = root->FirstChildElement("group_state"); e; e = e->NextSiblingElement("group_state")) {
      NamedState s;
      s.name = RequireAttribute(e, "name", file);
      s.group = RequireAttribute(e, "group", file);
      const Group* group = nullptr;
      for (const auto& g : m.groups_) {
        if (g.name == s.group) group = &g;
      }
      if (group == nullptr) throw InvalidArgument(AtLine(file, e), "group_state '" + s.name + "': unknown group '" + s.group + "'");
      s.values = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(group->variables.size()),
                                           std::numeric_limits<double>::quiet_NaN());
      for (const auto* j = e->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
        const int v = ResolveJoint(m, RequireAttribute(j, "name", file), AtLine(file, j));
        const auto pos = std::find(group->variables.begin(), group->variables.end(), v);
        if (pos == group->variables.end()) {
          throw InvalidArgument(AtLine(file, j), "joint '" + m.variables_[v].name + "' is not in group '" + s.group + "'");
        }
        s.values[pos - group->variables.begin()] = RequireDouble(j, "value", file);
      }
      for (Eigen::Index i = 0; i < s.values.size(); ++i) {
        if (std::isnan(s.values[i])) {
          throw InvalidArgument(AtLine(file, e), "group_state '" + s.name + "' gives no value for joint '" +
                                                     m.variables_[group->variables[i]].name + "'");
        }
      }
      m.CheckGroupValues(*group, s.values, file + " group_state '" + s.name + "'");
      m.named_states_.push_back(std::move(s));
    }

    for (const auto* e = root->FirstChildElement("capsule"); e; e = e->NextSiblingElement("capsule")) {
      Link& link = m.links_[ResolveLink(m, RequireAttribute(e, "link", file), AtLine(file, e))];
      bool any = false;
      for (auto& s : link.collision) {
        // The capsule rule (docs/robot-description.md): same radius, segment length = cylinder
        // length, so the capsule envelops the cylinder.
        if (s.type == ShapeType::kCylinder) {
          s.type = ShapeType::kCapsule;
          any = true;
        }
      }
      if (!any) throw InvalidArgument(AtLine(file, e), "capsule rule for link '" + link.name + "', which has no cylinder");
    }

    const size_t n_links = m.links_.size();
    m.disabled_matrix_.assign(n_links, std::vector<bool>(n_links, false));
    for (const auto* e = root->FirstChildElement("disable_collisions"); e;
         e = e->NextSiblingElement("disable_collisions")) {
      DisabledPair p;
      p.link_a = ResolveLink(m, RequireAttribute(e, "link1", file), AtLine(file, e));
      p.link_b = ResolveLink(m, RequireAttribute(e, "link2", file), AtLine(file, e));
      p.reason = RequireAttribute(e, "reason", file);
      if (p.reason != "adjacent" && p.reason != "always") {
        throw InvalidArgument(AtLine(file, e), "reason expected adjacent or always, got '" + p.reason + "'");
      }
      m.disabled_matrix_[p.link_a][p.link_b] = m.disabled_matrix_[p.link_b][p.link_a] = true;
      m.disabled_pairs_.push_back(p);
    }
    for (const auto* e = root->FirstChildElement("never_seen_colliding"); e;
         e = e->NextSiblingElement("never_seen_colliding")) {
      ResolveLink(m, RequireAttribute(e, "link1", file), AtLine(file, e));
      ResolveLink(m, RequireAttribute(e, "link2", file), AtLine(file, e));
    }
  }

  static int ResolveJoint(const RobotModel& m, const std::string& name, const std::string& where) {
    const auto it = m.variable_index_.find(name);
    if (it == m.variable_index_.end()) throw InvalidArgument(where, "'" + name + "' is not an actuated joint");
    return it->second;
  }
  static int ResolveLink(const RobotModel& m, const std::string& name, const std::string& where) {
    const auto it = m.link_index_.find(name);
    if (it == m.link_index_.end()) throw InvalidArgument(where, "'" + name + "' is not a link of the URDF");
    return it->second;
  }
};

std::shared_ptr<const RobotModel> RobotModel::Load(const std::string& urdf_path,
                                                   const std::string& groups_path) {
  const std::string urdf = ReadFile(urdf_path);
  const std::string groups = ReadFile(groups_path);
  const std::string base_dir = std::filesystem::path(urdf_path).parent_path().string();
  return RobotModelBuilder::Build(urdf, groups, base_dir, urdf_path, groups_path);
}

std::shared_ptr<const RobotModel> RobotModel::FromStrings(const std::string& urdf_xml,
                                                          const std::string& groups_xml,
                                                          const std::string& base_dir) {
  return RobotModelBuilder::Build(urdf_xml, groups_xml, base_dir, "urdf", "groups");
}

bool RobotModel::IsPairDisabled(int link_a, int link_b) const {
  return disabled_matrix_[link_a][link_b];
}

int RobotModel::FindLink(const std::string& name) const {
  const auto it = link_index_.find(name);
  if (it == link_index_.end()) throw NotFound("unknown link '" + name + "' of robot '" + name_ + "'");
  return it->second;
}

int RobotModel::FindVariable(const std::string& name) const {
  const auto it = variable_index_.find(name);
  if (it == variable_index_.end()) throw NotFound("unknown joint '" + name + "' of robot '" + name_ + "'");
  return it->second;
}

const Group& RobotModel::FindGroup(const std::string& name) const {
  for (const auto& g : groups_) {
    if (g.name == name) return g;
  }
  std::string known;
  for (const auto& g : groups_) known += (known.empty() ? "" : ", ") + g.name;
  throw NotFound("unknown group '" + name + "' (groups: " + known + ")");
}

const NamedState& RobotModel::FindNamedState(const std::string& name) const {
  for (const auto& s : named_states_) {
    if (s.name == name) return s;
  }
  throw NotFound("unknown named state '" + name + "' of robot '" + name_ + "'");
}

Eigen::VectorXd RobotModel::HomeState() const {
  const NamedState& home = FindNamedState("home");
  Eigen::VectorXd state = Eigen::VectorXd::Zero(num_variables());
  SetGroupValues(FindGroup(home.group), home.values, state);
  return state;
}

void RobotModel::SetGroupValues(const Group& group, const Eigen::VectorXd& values,
                                Eigen::VectorXd& state) const {
  if (values.size() != static_cast<Eigen::Index>(group.variables.size())) {
    throw InvalidArgument(group.name, "expected " + std::to_string(group.variables.size()) +
                                          " values, got " + std::to_string(values.size()));
  }
  if (state.size() != num_variables()) {
    throw InvalidArgument("state", "expected " + std::to_string(num_variables()) + " values, got " +
                                       std::to_string(state.size()));
  }
  for (size_t i = 0; i < group.variables.size(); ++i) state[group.variables[i]] = values[static_cast<Eigen::Index>(i)];
}

Eigen::VectorXd RobotModel::GetGroupValues(const Group& group, const Eigen::VectorXd& state) const {
  if (state.size() != num_variables()) {
    throw InvalidArgument("state", "expected " + std::to_string(num_variables()) + " values, got " +
                                       std::to_string(state.size()));
  }
  Eigen::VectorXd values(static_cast<Eigen::Index>(group.variables.size()));
  for (size_t i = 0; i < group.variables.size(); ++i) values[static_cast<Eigen::Index>(i)] = state[group.variables[i]];
  return values;
}

namespace {
void CheckValue(const Variable& v, double value, const std::string& field, double tolerance) {
  if (!std::isfinite(value)) {
    throw InvalidArgument(field, "joint '" + v.name + "' expected a finite value, got " + std::to_string(value));
  }
  if (v.topology == Topology::kBounded &&
      (value < v.limits.lower - tolerance || value > v.limits.upper + tolerance)) {
    std::ostringstream ss;
    ss.precision(17);
    ss << "joint '" << v.name << "' expected a value in [" << v.limits.lower << ", " << v.limits.upper
       << "], got " << value;
    throw InvalidArgument(field, ss.str());
  }
}
}  // namespace

void RobotModel::CheckState(const Eigen::VectorXd& state, const std::string& field,
                            double tolerance) const {
  if (state.size() != num_variables()) {
    throw InvalidArgument(field, "expected " + std::to_string(num_variables()) + " joint values, got " +
                                     std::to_string(state.size()));
  }
  for (int i = 0; i < num_variables(); ++i) CheckValue(variables_[i], state[i], field, tolerance);
}

void RobotModel::CheckGroupValues(const Group& group, const Eigen::VectorXd& values,
                                  const std::string& field, double tolerance) const {
  if (values.size() != static_cast<Eigen::Index>(group.variables.size())) {
    throw InvalidArgument(field, "group '" + group.name + "' expected " + std::to_string(group.variables.size()) +
                                     " joint values, got " + std::to_string(values.size()));
  }
  for (size_t i = 0; i < group.variables.size(); ++i) {
    CheckValue(variables_[group.variables[i]], values[static_cast<Eigen::Index>(i)], field, tolerance);
  }
}

}  // namespace synergos::robot
