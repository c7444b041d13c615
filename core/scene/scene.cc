#include "core/scene/scene.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "core/common/check.h"
#include "core/common/error.h"

namespace synergos::scene {

using Json = nlohmann::json;

// ---- poses and geometry checks -------------------------------------------------------------------

Eigen::Isometry3d MakePose(const Eigen::Vector3d& position, const Eigen::Vector4d& wxyz,
                           const std::string& field) {
  RequireFinite(position, field + ".position");
  RequireFinite(wxyz, field + ".orientation");
  const double n = wxyz.norm();
  if (n < 1e-9) {
    throw InvalidArgument(field + ".orientation",
                          "expected a non-zero quaternion (w, x, y, z), got (0, 0, 0, 0)");
  }
  const Eigen::Quaterniond q(wxyz[0] / n, wxyz[1] / n, wxyz[2] / n, wxyz[3] / n);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.toRotationMatrix();
  pose.translation() = position;
  return pose;
}

void RequireFinitePose(const Eigen::Isometry3d& pose, const std::string& field) {
  RequireFinite(pose.matrix(), field);
}

namespace {
void RequirePositive(double v, const std::string& field, const std::string& what) {
  if (!std::isfinite(v) || v <= 0) {
    std::ostringstream msg;
    msg << "expected a positive " << what << " in metres, got " << v;
    throw InvalidArgument(field, msg.str());
  }
}
}  // namespace

void ValidateGeometry(const Geometry& g, const std::string& field) {
  switch (g.type) {
    case GeometryType::kBox:
      for (int i = 0; i < 3; ++i) RequirePositive(g.size[i], field + ".size", "side length");
      return;
    case GeometryType::kSphere: RequirePositive(g.radius, field + ".radius", "radius"); return;
    case GeometryType::kCylinder:
    case GeometryType::kCapsule:
      RequirePositive(g.radius, field + ".radius", "radius");
      RequirePositive(g.length, field + ".length", "length");
      return;
    case GeometryType::kMesh:
      if (!g.mesh || g.mesh->triangles.empty()) {
        throw InvalidArgument(field, "expected a mesh with triangles");
      }
      return;
    case GeometryType::kOctree:
      if (!g.octree) throw InvalidArgument(field, "expected an octree");
      return;
  }
}

// ---- SceneChange helpers -----------------------------------------------------------------------

SceneChange SceneChange::Add(ObjectPtr object) {
  SceneChange c;
  c.kind = Kind::kAdd;
  c.name = object ? object->name : "";
  c.object = std::move(object);
  return c;
}
SceneChange SceneChange::Remove(const std::string& name) {
  SceneChange c;
  c.kind = Kind::kRemove;
  c.name = name;
  return c;
}
SceneChange SceneChange::Move(const std::string& name, const Eigen::Isometry3d& pose) {
  SceneChange c;
  c.kind = Kind::kMove;
  c.name = name;
  c.pose = pose;
  c.has_pose = true;
  return c;
}
SceneChange SceneChange::Attach(const std::string& name, const std::string& link,
                                const Eigen::Isometry3d& link_pose,
                                std::vector<std::string> touch_links) {
  SceneChange c;
  c.kind = Kind::kAttach;
  c.name = name;
  c.link = link;
  c.pose = link_pose;
  c.has_pose = true;
  c.touch_links = std::move(touch_links);
  return c;
}
SceneChange SceneChange::AttachNew(ObjectPtr object, const std::string& link,
                                   std::vector<std::string> touch_links) {
  SceneChange c;
  c.kind = Kind::kAttach;
  c.name = object ? object->name : "";
  c.object = std::move(object);
  c.link = link;
  c.touch_links = std::move(touch_links);
  return c;
}
SceneChange SceneChange::Detach(const std::string& name, const Eigen::Isometry3d& world_pose) {
  SceneChange c;
  c.kind = Kind::kDetach;
  c.name = name;
  c.pose = world_pose;
  c.has_pose = true;
  return c;
}
SceneChange SceneChange::InsertPointCloud(const std::string& name,
                                          std::vector<Eigen::Vector3d> points,
                                          const Eigen::Vector3d& sensor_origin, double resolution) {
  SceneChange c;
  c.kind = Kind::kInsertPointCloud;
  c.name = name;
  c.points = std::move(points);
  c.sensor_origin = sensor_origin;
  c.resolution = resolution;
  return c;
}
SceneChange SceneChange::SetFrame(const std::string& name, const Eigen::Isometry3d& world_pose) {
  SceneChange c;
  c.kind = Kind::kSetFrame;
  c.name = name;
  c.pose = world_pose;
  c.has_pose = true;
  return c;
}

// ---- the file parser ---------------------------------------------------------------------------

class SceneBuilder {
 public:
  SceneBuilder(std::string source, std::string base_dir)
      : source_(std::move(source)), base_dir_(std::move(base_dir)) {}

  ScenePtr Parse(const std::string& text) {
    Json doc;
    try {
      doc = Json::parse(text);
    } catch (const Json::parse_error& e) {
      throw InvalidArgument(source_, std::string("not valid JSON: ") + e.what());
    }
    if (!doc.is_object()) throw InvalidArgument(source_, "expected a JSON object at the top level");
    CheckKeys(doc, {"format", "format_version", "name", "frames", "objects", "attached"}, "");
    const std::string format = doc.value("format", "");
    if (format != "synergos-scene") {
      throw InvalidArgument(source_ + ": format",
                            "expected \"synergos-scene\", got \"" + format + "\"");
    }
    const int version = doc.value("format_version", 0);
    if (version != 1) {
      throw InvalidArgument(source_ + ": format_version",
                            "expected 1, got " + std::to_string(version));
    }
    auto scene = std::shared_ptr<Scene>(new Scene());
    scene->name_ = doc.value("name", "");
    if (scene->name_.empty()) throw InvalidArgument(source_ + ": name", "expected a scene name");

    if (doc.contains("frames")) {
      const Json& frames = doc["frames"];
      if (!frames.is_array()) throw InvalidArgument(source_ + ": frames", "expected an array");
      for (std::size_t i = 0; i < frames.size(); ++i) {
        const std::string where = "frames[" + std::to_string(i) + "]";
        const Json& f = frames[i];
        if (!f.is_object()) throw InvalidArgument(Field(where), "expected an object");
        CheckKeys(f, {"name", "parent", "position", "orientation"}, where);
        Frame frame;
        frame.name = RequireString(f, "name", where);
        const std::string named = where + " '" + frame.name + "'";
        if (frame.name == "world" || FindFrame(*scene, frame.name) != nullptr) {
          throw InvalidArgument(Field(named + ".name"), "duplicate frame name '" + frame.name + "'");
        }
        const std::string parent = f.value("parent", "world");
        const Eigen::Isometry3d parent_pose = ResolveFrame(*scene, parent, named + ".parent");
        frame.pose = parent_pose * ParsePose(f, named);
        scene->frames_.push_back(frame);
      }
    }
    std::set<std::string> names;
    if (doc.contains("objects")) {
      const Json& objects = doc["objects"];
      if (!objects.is_array()) throw InvalidArgument(source_ + ": objects", "expected an array");
      for (std::size_t i = 0; i < objects.size(); ++i) {
        const std::string where = "objects[" + std::to_string(i) + "]";
        auto object = ParseObject(objects[i], where, *scene, /*attached=*/false);
        if (!names.insert(object->name).second) {
          throw InvalidArgument(Field(where + " '" + object->name + "'.name"),
                                "duplicate object name '" + object->name + "'");
        }
        scene->objects_.push_back(std::move(object));
      }
    }
    if (doc.contains("attached")) {
      const Json& attached = doc["attached"];
      if (!attached.is_array()) throw InvalidArgument(source_ + ": attached", "expected an array");
      for (std::size_t i = 0; i < attached.size(); ++i) {
        const std::string where = "attached[" + std::to_string(i) + "]";
        const Json& a = attached[i];
        auto object = ParseObject(a, where, *scene, /*attached=*/true);
        const std::string named = where + " '" + object->name + "'";
        if (!names.insert(object->name).second) {
          throw InvalidArgument(Field(named + ".name"), "duplicate object name '" + object->name + "'");
        }
        auto att = std::make_shared<AttachedObject>();
        att->object = std::move(object);
        att->link = RequireString(a, "link", named);
        if (a.contains("touch_links")) {
          const Json& t = a["touch_links"];
          if (!t.is_array()) throw InvalidArgument(Field(named + ".touch_links"), "expected an array of link names");
          for (const auto& l : t) {
            if (!l.is_string()) throw InvalidArgument(Field(named + ".touch_links"), "expected link names (strings)");
            att->touch_links.push_back(l.get<std::string>());
          }
        }
        scene->attached_.push_back(std::move(att));
      }
    }
    return scene;
  }

 private:
  std::string Field(const std::string& where) const { return source_ + ": " + where; }

  void CheckKeys(const Json& j, std::initializer_list<const char*> allowed,
                 const std::string& where) const {
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool ok = false;
      for (const char* a : allowed) ok = ok || it.key() == a;
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        throw InvalidArgument(Field(where.empty() ? it.key() : where + "." + it.key()),
                              "unknown field; expected one of: " + list);
      }
    }
  }

  std::string RequireString(const Json& j, const char* key, const std::string& where) const {
    if (!j.contains(key) || !j[key].is_string() || j[key].get<std::string>().empty()) {
      throw InvalidArgument(Field(where + "." + key), "expected a non-empty string");
    }
    return j[key].get<std::string>();
  }

  double RequireNumber(const Json& j, const char* key, const std::string& where) const {
    if (!j.contains(key)) throw InvalidArgument(Field(where + "." + key), "missing; expected a number");
    if (!j[key].is_number()) {
      throw InvalidArgument(Field(where + "." + key), "expected a number, got " + j[key].dump());
    }
    const double v = j[key].get<double>();
    RequireFinite(v, Field(where + "." + key));
    return v;
  }

  template <int N>
  Eigen::Matrix<double, N, 1> Vector(const Json& j, const char* key, const std::string& where) const {
    const std::string field = Field(where + "." + key);
    if (!j.contains(key)) throw InvalidArgument(field, "missing; expected " + std::to_string(N) + " numbers");
    const Json& a = j[key];
    if (!a.is_array() || a.size() != N) {
      throw InvalidArgument(field, "expected an array of " + std::to_string(N) + " numbers, got " + a.dump());
    }
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) {
      if (!a[i].is_number()) throw InvalidArgument(field, "expected numbers, got " + a.dump());
      v[i] = a[i].get<double>();
    }
    RequireFinite(v, field);
    return v;
  }

  Eigen::Isometry3d ParsePose(const Json& j, const std::string& where) const {
    const Eigen::Vector3d p = j.contains("position") ? Vector<3>(j, "position", where)
                                                     : Eigen::Vector3d::Zero();
    const Eigen::Vector4d q = j.contains("orientation") ? Vector<4>(j, "orientation", where)
                                                        : Eigen::Vector4d(1, 0, 0, 0);
    return MakePose(p, q, Field(where));
  }

  static const Frame* FindFrame(const Scene& s, const std::string& name) {
    for (const auto& f : s.frames_) {
      if (f.name == name) return &f;
    }
    return nullptr;
  }

  Eigen::Isometry3d ResolveFrame(const Scene& s, const std::string& name,
                                 const std::string& where) const {
    if (name == "world") return Eigen::Isometry3d::Identity();
    const Frame* f = FindFrame(s, name);
    if (f == nullptr) {
      throw InvalidArgument(Field(where), "unknown frame '" + name +
                                              "' (frames must be defined before they are used)");
    }
    return f->pose;
  }

  std::string Resolve(const std::string& file) const {
    if (!file.empty() && file[0] == '/') return file;
    return base_dir_.empty() ? file : base_dir_ + "/" + file;
  }

  GeometryPtr ParseGeometry(const Json& j, const std::string& where) const {
    const std::string type = RequireString(j, "type", where);
    auto g = std::make_shared<Geometry>();
    if (type == "box") {
      g->type = GeometryType::kBox;
      g->size = Vector<3>(j, "size", where);
    } else if (type == "sphere") {
      g->type = GeometryType::kSphere;
      g->radius = RequireNumber(j, "radius", where);
    } else if (type == "cylinder" || type == "capsule") {
      g->type = type == "cylinder" ? GeometryType::kCylinder : GeometryType::kCapsule;
      g->radius = RequireNumber(j, "radius", where);
      g->length = RequireNumber(j, "length", where);
    } else if (type == "mesh") {
      g->type = GeometryType::kMesh;
      g->file = RequireString(j, "file", where);
      if (j.contains("scale")) g->scale = Vector<3>(j, "scale", where);
      g->mesh = LoadMesh(Resolve(g->file), g->scale, Field(where + ".file"));
    } else if (type == "octree") {
      g->type = GeometryType::kOctree;
      g->file = RequireString(j, "file", where);
      g->octree = Octree::Load(Resolve(g->file), Field(where + ".file"));
    } else {
      throw InvalidArgument(Field(where + ".type"),
                            "expected box, sphere, cylinder, capsule, mesh or octree, got \"" + type + "\"");
    }
    ValidateGeometry(*g, Field(where));
    return g;
  }

  ObjectPtr ParseObject(const Json& j, const std::string& where, const Scene& s,
                        bool attached) const {
    if (!j.is_object()) throw InvalidArgument(Field(where), "expected an object");
    auto object = std::make_shared<Object>();
    object->name = RequireString(j, "name", where);
    const std::string named = where + " '" + object->name + "'";
    static const std::initializer_list<const char*> kSceneKeys = {
        "name", "frame", "position", "orientation", "shapes", "type", "size", "radius", "length",
        "file", "scale"};
    static const std::initializer_list<const char*> kAttachedKeys = {
        "name", "link", "touch_links", "position", "orientation", "shapes", "type", "size",
        "radius", "length", "file", "scale"};
    CheckKeys(j, attached ? kAttachedKeys : kSceneKeys, named);
    Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
    if (!attached && j.contains("frame")) {
      if (!j["frame"].is_string()) throw InvalidArgument(Field(named + ".frame"), "expected a frame name");
      frame = ResolveFrame(s, j["frame"].get<std::string>(), named + ".frame");
    }
    object->pose = frame * ParsePose(j, named);
    if (j.contains("shapes")) {
      if (j.contains("type")) {
        throw InvalidArgument(Field(named), "give either \"shapes\" or a single \"type\", not both");
      }
      const Json& shapes = j["shapes"];
      if (!shapes.is_array() || shapes.empty()) {
        throw InvalidArgument(Field(named + ".shapes"), "expected a non-empty array of shapes");
      }
      for (std::size_t k = 0; k < shapes.size(); ++k) {
        const std::string sw = named + ".shapes[" + std::to_string(k) + "]";
        const Json& sj = shapes[k];
        if (!sj.is_object()) throw InvalidArgument(Field(sw), "expected an object");
        CheckKeys(sj, {"type", "size", "radius", "length", "file", "scale", "position", "orientation"}, sw);
        ObjectShape shape;
        shape.geometry = ParseGeometry(sj, sw);
        shape.pose = ParsePose(sj, sw);
        object->shapes.push_back(shape);
      }
    } else {
      if (!j.contains("type")) {
        throw InvalidArgument(Field(named + ".type"), "missing; expected a geometry type or \"shapes\"");
      }
      ObjectShape shape;
      shape.geometry = ParseGeometry(j, named);
      object->shapes.push_back(shape);
    }
    return object;
  }

  std::string source_;
  std::string base_dir_;
};

// ---- Scene -------------------------------------------------------------------------------------

ScenePtr Scene::Empty(const std::string& name) {
  auto s = std::shared_ptr<Scene>(new Scene());
  s->name_ = name;
  return s;
}

ScenePtr Scene::Load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidArgument(path, "cannot open scene file");
  std::stringstream text;
  text << in.rdbuf();
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
  return FromString(text.str(), path, dir);
}

ScenePtr Scene::FromString(const std::string& json_text, const std::string& source,
                           const std::string& base_dir) {
  return SceneBuilder(source, base_dir).Parse(json_text);
}

Eigen::Isometry3d Scene::FramePose(const std::string& name) const {
  if (name == "world") return Eigen::Isometry3d::Identity();
  for (const auto& f : frames_) {
    if (f.name == name) return f.pose;
  }
  throw NotFound("scene '" + name_ + "' has no frame '" + name + "'");
}

ObjectPtr Scene::FindObject(const std::string& name) const {
  for (const auto& o : objects_) {
    if (o->name == name) return o;
  }
  return nullptr;
}

AttachedObjectPtr Scene::FindAttached(const std::string& name) const {
  for (const auto& a : attached_) {
    if (a->object->name == name) return a;
  }
  return nullptr;
}

namespace {
void ValidateObject(const Object& o, const std::string& field) {
  if (o.name.empty()) throw InvalidArgument(field + ".name", "expected a non-empty object name");
  RequireFinitePose(o.pose, field + " '" + o.name + "'.pose");
  if (o.shapes.empty()) throw InvalidArgument(field + " '" + o.name + "'.shapes", "expected at least one shape");
  for (std::size_t k = 0; k < o.shapes.size(); ++k) {
    const std::string sf = field + " '" + o.name + "'.shapes[" + std::to_string(k) + "]";
    if (!o.shapes[k].geometry) throw InvalidArgument(sf, "expected a geometry");
    RequireFinitePose(o.shapes[k].pose, sf + ".pose");
    ValidateGeometry(*o.shapes[k].geometry, sf);
  }
}

ObjectPtr WithPose(const ObjectPtr& o, const Eigen::Isometry3d& pose) {
  auto copy = std::make_shared<Object>(*o);
  copy->pose = pose;
  return copy;
}
}  // namespace

ScenePtr Scene::Apply(const std::vector<SceneChange>& changes) const {
  auto next = std::shared_ptr<Scene>(new Scene(*this));
  next->version_ = version_ + 1;
  auto& objects = next->objects_;
  auto& attached = next->attached_;
  auto find_object = [&](const std::string& name) {
    return std::find_if(objects.begin(), objects.end(),
                        [&](const ObjectPtr& o) { return o->name == name; });
  };
  auto find_attached = [&](const std::string& name) {
    return std::find_if(attached.begin(), attached.end(),
                        [&](const AttachedObjectPtr& a) { return a->object->name == name; });
  };
  auto taken = [&](const std::string& name) {
    return find_object(name) != objects.end() || find_attached(name) != attached.end();
  };
  for (std::size_t i = 0; i < changes.size(); ++i) {
    const SceneChange& c = changes[i];
    const std::string field = "changes[" + std::to_string(i) + "]";
    if (c.has_pose) RequireFinitePose(c.pose, field + " '" + c.name + "'.pose");
    switch (c.kind) {
      case SceneChange::Kind::kAdd: {
        if (!c.object) throw InvalidArgument(field + ".object", "expected an object to add");
        ValidateObject(*c.object, field);
        if (taken(c.object->name)) {
          throw InvalidArgument(field + ".name", "an object named '" + c.object->name + "' already exists");
        }
        objects.push_back(c.object);
        break;
      }
      case SceneChange::Kind::kRemove: {
        auto it = find_object(c.name);
        if (it != objects.end()) {
          objects.erase(it);
        } else {
          auto at = find_attached(c.name);
          if (at == attached.end()) throw NotFound(field + ": no object '" + c.name + "' to remove");
          attached.erase(at);
        }
        break;
      }
      case SceneChange::Kind::kMove: {
        auto it = find_object(c.name);
        if (it != objects.end()) {
          *it = WithPose(*it, c.pose);
        } else {
          auto at = find_attached(c.name);
          if (at == attached.end()) throw NotFound(field + ": no object '" + c.name + "' to move");
          auto moved = std::make_shared<AttachedObject>(**at);
          moved->object = WithPose(moved->object, c.pose);
          *at = moved;
        }
        break;
      }
      case SceneChange::Kind::kAttach: {
        if (c.link.empty()) throw InvalidArgument(field + ".link", "expected the link to attach to");
        auto att = std::make_shared<AttachedObject>();
        att->link = c.link;
        att->touch_links = c.touch_links;
        if (c.object) {
          ValidateObject(*c.object, field);
          if (taken(c.object->name)) {
            throw InvalidArgument(field + ".name", "an object named '" + c.object->name + "' already exists");
          }
          att->object = c.object;
        } else {
          auto it = find_object(c.name);
          if (it == objects.end()) throw NotFound(field + ": no scene object '" + c.name + "' to attach");
          att->object = c.has_pose ? WithPose(*it, c.pose) : *it;
          objects.erase(it);
        }
        attached.push_back(std::move(att));
        break;
      }
      case SceneChange::Kind::kDetach: {
        auto at = find_attached(c.name);
        if (at == attached.end()) throw NotFound(field + ": no attached object '" + c.name + "' to detach");
        objects.push_back(WithPose((*at)->object, c.pose));
        attached.erase(at);
        break;
      }
      case SceneChange::Kind::kInsertPointCloud: {
        auto it = find_object(c.name);
        std::shared_ptr<const Octree> base;
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        if (it != objects.end()) {
          const Object& o = **it;
          if (o.shapes.size() != 1 || o.shapes[0].geometry->type != GeometryType::kOctree) {
            throw InvalidArgument(field + ".name", "object '" + c.name + "' is not an octree");
          }
          base = o.shapes[0].geometry->octree;
          pose = o.pose * o.shapes[0].pose;
        } else {
          if (taken(c.name)) throw InvalidArgument(field + ".name", "object '" + c.name + "' is attached");
          base = Octree::Empty(c.resolution);
        }
        // Points arrive in the world frame; the octree lives in its object's frame.
        const Eigen::Isometry3d inv = pose.inverse();
        std::vector<Eigen::Vector3d> local;
        local.reserve(c.points.size());
        for (std::size_t p = 0; p < c.points.size(); ++p) {
          RequireFinite(c.points[p], field + ".points[" + std::to_string(p) + "]");
          local.push_back(inv * c.points[p]);
        }
        RequireFinite(c.sensor_origin, field + ".sensor_origin");
        auto object = std::make_shared<Object>();
        object->name = c.name;
        object->pose = pose;
        object->shapes.push_back(
            ObjectShape{Geometry::FromOctree(base->WithPointCloud(local, inv * c.sensor_origin)),
                        Eigen::Isometry3d::Identity()});
        if (it != objects.end()) {
          *it = object;
        } else {
          objects.push_back(object);
        }
        break;
      }
      case SceneChange::Kind::kSetFrame: {
        if (c.name.empty() || c.name == "world") {
          throw InvalidArgument(field + ".name", "expected a frame name other than 'world'");
        }
        auto& frames = next->frames_;
        auto it = std::find_if(frames.begin(), frames.end(), [&](const Frame& f) { return f.name == c.name; });
        if (it != frames.end()) {
          it->pose = c.pose;
        } else {
          frames.push_back(Frame{c.name, c.pose});
        }
        break;
      }
    }
  }
  return next;
}

}  // namespace synergos::scene
