#include "core/tasks/task_file.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "core/common/error.h"
#include "core/common/hash.h"
#include "core/scene/scene.h"
#include "core/tasks/grasp_taxonomy.h"
#include "core/tasks/sampling.h"

namespace synergos::tasks {

using Json = nlohmann::json;

const char* HandName(Hand hand) { return hand == Hand::kLeft ? "left" : "right"; }

const Grasp* Task::FindGrasp(const std::string& n) const {
  for (const Grasp& g : grasps) {
    if (g.name == n) return &g;
  }
  return nullptr;
}
const TaskObject* Task::FindObject(const std::string& n) const {
  for (const TaskObject& o : objects) {
    if (o.name == n) return &o;
  }
  return nullptr;
}
const Area* Task::FindArea(const std::string& n) const {
  for (const Area& a : areas) {
    if (a.name == n) return &a;
  }
  return nullptr;
}
const SceneFrame* Task::FindFrame(const std::string& n) const {
  for (const SceneFrame& f : frames) {
    if (f.name == n) return &f;
  }
  return nullptr;
}

namespace {

std::string Dump(const Json& j) {
  std::string s = j.dump();
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

class TaskParser {
 public:
  TaskParser(std::string source, std::string base_dir)
      : source_(std::move(source)), base_dir_(std::move(base_dir)) {}

  Task Parse(const std::string& text);

 private:
  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw InvalidArgument(source_ + ": " + field, what);
  }

  void CheckKeys(const Json& j, const std::set<std::string>& allowed, const std::string& where) const {
    if (!j.is_object()) Fail(where, "expected an object, got " + Dump(j));
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (allowed.count(it.key()) == 0) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        Fail(Join(where, it.key()), "unknown field (expected one of: " + list + ")");
      }
    }
  }

  static std::string Join(const std::string& where, const std::string& key) {
    return where.empty() ? key : where + "." + key;
  }

  std::string String(const Json& j, const std::string& key, const std::string& where,
                     bool required, const std::string& fallback = "") const {
    if (!j.contains(key)) {
      if (required) Fail(Join(where, key), "expected a string, the field is missing");
      return fallback;
    }
    if (!j[key].is_string()) Fail(Join(where, key), "expected a string, got " + Dump(j[key]));
    return j[key].get<std::string>();
  }

  double Number(const Json& j, const std::string& field) const {
    if (!j.is_number()) Fail(field, "expected a number, got " + Dump(j));
    const double v = j.get<double>();
    if (!std::isfinite(v)) Fail(field, "expected a finite number, got " + Dump(j));
    return v;
  }

  double NumberField(const Json& j, const std::string& key, const std::string& where, double fallback,
                     bool required = false) const {
    if (!j.contains(key)) {
      if (required) Fail(Join(where, key), "expected a number, the field is missing");
      return fallback;
    }
    return Number(j[key], Join(where, key));
  }

  Eigen::Vector3d Vec3(const Json& j, const std::string& field) const {
    if (!j.is_array() || j.size() != 3) Fail(field, "expected 3 numbers, got " + Dump(j));
    return Eigen::Vector3d(Number(j[0], field + "[0]"), Number(j[1], field + "[1]"),
                           Number(j[2], field + "[2]"));
  }

  void Range(const Json& j, const std::string& field, double& lo, double& hi) const {
    if (!j.is_array() || j.size() != 2) Fail(field, "expected [lo, hi], got " + Dump(j));
    lo = Number(j[0], field + "[0]");
    hi = Number(j[1], field + "[1]");
    if (lo > hi) Fail(field, "expected lo <= hi, got [" + Dump(j[0]) + ", " + Dump(j[1]) + "]");
  }

  Eigen::Isometry3d FixedPose(const Json& j, const std::string& where) const {
    CheckKeys(j, {"position", "rpy", "orientation"}, where);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    if (j.contains("position")) pose.translation() = Vec3(j["position"], Join(where, "position"));
    if (j.contains("rpy") && j.contains("orientation")) {
      Fail(Join(where, "rpy"), "expected either rpy or orientation, got both");
    }
    if (j.contains("rpy")) {
      const Eigen::Vector3d r = Vec3(j["rpy"], Join(where, "rpy"));
      pose.linear() = RpyToMatrix(r[0], r[1], r[2]);
    }
    if (j.contains("orientation")) {
      const Json& q = j["orientation"];
      const std::string f = Join(where, "orientation");
      if (!q.is_array() || q.size() != 4) Fail(f, "expected a quaternion [w, x, y, z], got " + Dump(q));
      Eigen::Vector4d wxyz;
      for (int i = 0; i < 4; ++i) wxyz[i] = Number(q[i], f + "[" + std::to_string(i) + "]");
      pose = scene::MakePose(pose.translation(), wxyz, source_ + ": " + f);
    }
    return pose;
  }

  // "[-]name[(+|-)number]" or a number.
  Scalar ParseScalar(const Json& j, const std::string& field) {
    Scalar s;
    if (j.is_number()) {
      s.offset = Number(j, field);
      return s;
    }
    if (!j.is_string()) Fail(field, "expected a number or a parameter name, got " + Dump(j));
    std::string text = j.get<std::string>();
    std::size_t i = 0;
    if (!text.empty() && text[0] == '-') {
      s.sign = -1.0;
      i = 1;
    }
    std::size_t end = i;
    while (end < text.size() && (std::isalnum(static_cast<unsigned char>(text[end])) || text[end] == '_')) {
      ++end;
    }
    s.parameter = text.substr(i, end - i);
    if (s.parameter.empty() || std::isdigit(static_cast<unsigned char>(s.parameter[0]))) {
      Fail(field, "expected a parameter name as \"[-]name[(+|-)number]\", got \"" + text + "\"");
    }
    if (end < text.size()) {
      const char op = text[end];
      const std::string rest = text.substr(end + 1);
      char* stop = nullptr;
      const double v = std::strtod(rest.c_str(), &stop);
      if ((op != '+' && op != '-') || rest.empty() || stop == nullptr || *stop != '\0' || !std::isfinite(v)) {
        Fail(field, "expected \"[-]name[(+|-)number]\", got \"" + text + "\"");
      }
      s.offset = op == '+' ? v : -v;
    }
    referenced_.push_back({s.parameter, field});
    return s;
  }

  std::array<Scalar, 3> Scalar3(const Json& j, const std::string& field) {
    if (!j.is_array() || j.size() != 3) Fail(field, "expected 3 numbers or parameter names, got " + Dump(j));
    return {ParseScalar(j[0], field + "[0]"), ParseScalar(j[1], field + "[1]"),
            ParseScalar(j[2], field + "[2]")};
  }

  TransformExpr Transform(const Json& j, const std::string& where) {
    TransformExpr t;
    for (int i = 0; i < 3; ++i) t.position[i].offset = t.rpy[i].offset = 0.0;
    if (j.contains("position")) t.position = Scalar3(j["position"], Join(where, "position"));
    if (j.contains("rpy")) t.rpy = Scalar3(j["rpy"], Join(where, "rpy"));
    return t;
  }

  PoseExpr ParsePoseExpr(const Json& j, const std::string& where, const std::set<std::string>& extra_keys) {
    std::set<std::string> keys = {"frame", "relative_to", "position", "rpy", "then", "area", "polar"};
    keys.insert(extra_keys.begin(), extra_keys.end());
    CheckKeys(j, keys, where);
    PoseExpr p;
    if (j.contains("area")) {
      for (const char* k : {"frame", "relative_to", "position", "rpy", "then", "polar"}) {
        if (j.contains(k)) Fail(Join(where, k), "expected no pose fields beside \"area\"");
      }
      p.kind = PoseExpr::Kind::kArea;
      p.area = String(j, "area", where, true);
      area_refs_.push_back({p.area, Join(where, "area")});
      return p;
    }
    if (j.contains("polar")) {
      for (const char* k : {"frame", "relative_to", "position", "rpy", "then"}) {
        if (j.contains(k)) Fail(Join(where, k), "expected no pose fields beside \"polar\"");
      }
      const Json& q = j["polar"];
      const std::string w = Join(where, "polar");
      CheckKeys(q, {"frame", "radius", "azimuth", "azimuth_offset", "heading", "height"}, w);
      p.kind = PoseExpr::Kind::kPolar;
      p.frame = String(q, "frame", w, false, "world");
      frame_refs_.push_back({p.frame, Join(w, "frame")});
      if (!q.contains("radius")) Fail(Join(w, "radius"), "expected a number or parameter, the field is missing");
      if (!q.contains("azimuth")) Fail(Join(w, "azimuth"), "expected a number or parameter, the field is missing");
      p.radius = ParseScalar(q["radius"], Join(w, "radius"));
      p.azimuth = ParseScalar(q["azimuth"], Join(w, "azimuth"));
      if (q.contains("heading")) p.heading = ParseScalar(q["heading"], Join(w, "heading"));
      if (q.contains("height")) p.height = ParseScalar(q["height"], Join(w, "height"));
      p.azimuth_offset = NumberField(q, "azimuth_offset", w, 0.0);
      return p;
    }
    p.kind = PoseExpr::Kind::kChain;
    if (j.contains("frame") && j.contains("relative_to")) {
      Fail(Join(where, "relative_to"), "expected either frame or relative_to, got both");
    }
    p.frame = String(j, "frame", where, false, "world");
    if (j.contains("frame")) frame_refs_.push_back({p.frame, Join(where, "frame")});
    p.relative_to = String(j, "relative_to", where, false);
    p.chain.push_back(Transform(j, where));
    if (j.contains("then")) {
      const Json& then = j["then"];
      if (!then.is_array()) Fail(Join(where, "then"), "expected an array of {position, rpy}");
      for (std::size_t i = 0; i < then.size(); ++i) {
        const std::string w = Join(where, "then[" + std::to_string(i) + "]");
        CheckKeys(then[i], {"position", "rpy"}, w);
        p.chain.push_back(Transform(then[i], w));
      }
    }
    return p;
  }

  Parameter ParseParameter(const Json& j, const std::string& where) {
    CheckKeys(j, {"name", "range", "values", "unit", "description"}, where);
    Parameter p;
    p.name = String(j, "name", where, true);
    p.unit = String(j, "unit", where, false);
    p.description = String(j, "description", where, false);
    if (j.contains("range") == j.contains("values")) {
      Fail(Join(where, "range"), "expected exactly one of range or values for parameter '" + p.name + "'");
    }
    if (j.contains("range")) {
      Range(j["range"], Join(where, "range"), p.lo, p.hi);
    } else {
      const Json& v = j["values"];
      if (!v.is_array() || v.empty()) Fail(Join(where, "values"), "expected a non-empty array of numbers");
      for (std::size_t i = 0; i < v.size(); ++i) {
        p.values.push_back(Number(v[i], Join(where, "values[" + std::to_string(i) + "]")));
      }
      p.lo = *std::min_element(p.values.begin(), p.values.end());
      p.hi = *std::max_element(p.values.begin(), p.values.end());
    }
    return p;
  }

  std::vector<Parameter> ParseParameters(const Json& doc, const std::string& where) {
    std::vector<Parameter> out;
    if (!doc.contains("parameters")) return out;
    const Json& ps = doc["parameters"];
    if (!ps.is_array()) Fail(Join(where, "parameters"), "expected an array");
    for (std::size_t i = 0; i < ps.size(); ++i) {
      Parameter p = ParseParameter(ps[i], Join(where, "parameters[" + std::to_string(i) + "]"));
      if (declared_params_.count(p.name)) {
        Fail(Join(where, "parameters[" + std::to_string(i) + "].name"), "duplicate parameter '" + p.name + "'");
      }
      declared_params_.insert(p.name);
      out.push_back(p);
    }
    return out;
  }

  HandRequirement ParseHand(const Json& j, const std::string& where) {
    CheckKeys(j, {"grasps", "pose"}, where);
    HandRequirement h;
    if (j.contains("grasps") == j.contains("pose")) {
      Fail(where, "expected exactly one of grasps or pose");
    }
    if (j.contains("grasps")) {
      h.kind = HandRequirement::Kind::kGrasp;
      const Json& g = j["grasps"];
      if (!g.is_array() || g.empty()) Fail(Join(where, "grasps"), "expected a non-empty array of grasp names");
      for (std::size_t i = 0; i < g.size(); ++i) {
        const std::string f = Join(where, "grasps[" + std::to_string(i) + "]");
        if (!g[i].is_string()) Fail(f, "expected a grasp name, got " + Dump(g[i]));
        h.grasps.push_back(g[i].get<std::string>());
        grasp_refs_.push_back({h.grasps.back(), f});
      }
    } else {
      h.kind = HandRequirement::Kind::kPose;
      h.pose = ParsePoseExpr(j["pose"], Join(where, "pose"), {});
    }
    return h;
  }

  ConstraintSet ParseSet(const Json& doc, const std::string& key) {
    ConstraintSet set;
    if (!doc.contains(key)) Fail(key, "expected a constraint set, the field is missing");
    const Json& j = doc[key];
    CheckKeys(j, {"description", "parameters", "base", "objects", "hands", "dimension"}, key);
    set.description = String(j, "description", key, false);
    const std::size_t first_ref = referenced_.size();
    const std::size_t first_area = area_refs_.size();
    set.parameters = ParseParameters(j, key);
    if (j.contains("base")) {
      set.has_base = true;
      set.base = ParsePoseExpr(j["base"], Join(key, "base"), {});
      if (set.base.kind == PoseExpr::Kind::kArea || !set.base.relative_to.empty() || set.base.frame == "base") {
        Fail(Join(key, "base"), "expected a chain or polar pose in a scene frame");
      }
    }
    std::set<std::string> placed;
    if (j.contains("objects")) {
      const Json& os = j["objects"];
      if (!os.is_array()) Fail(Join(key, "objects"), "expected an array");
      for (std::size_t i = 0; i < os.size(); ++i) {
        const std::string w = Join(key, "objects[" + std::to_string(i) + "]");
        ObjectPlacement pl;
        pl.object = String(os[i], "name", w, true);
        if (task_objects_.count(pl.object) == 0) {
          Fail(Join(w, "name"), "expected one of the task's objects, got '" + pl.object + "'");
        }
        if (placed.count(pl.object)) Fail(Join(w, "name"), "object '" + pl.object + "' placed twice");
        pl.pose = ParsePoseExpr(os[i], w, {"name"});
        if (!pl.pose.relative_to.empty() && placed.count(pl.pose.relative_to) == 0) {
          Fail(Join(w, "relative_to"), "expected an object placed earlier in '" + key + "', got '" +
                                           pl.pose.relative_to + "'");
        }
        placed.insert(pl.object);
        set.objects.push_back(pl);
      }
    }
    if (j.contains("hands")) {
      const Json& hs = j["hands"];
      CheckKeys(hs, {"left", "right"}, Join(key, "hands"));
      if (hs.contains("left")) set.left = ParseHand(hs["left"], Join(key, "hands.left"));
      if (hs.contains("right")) set.right = ParseHand(hs["right"], Join(key, "hands.right"));
    }
    for (const HandRequirement* h : {&set.left, &set.right}) {
      if (h->kind == HandRequirement::Kind::kPose && !h->pose.relative_to.empty() &&
          placed.count(h->pose.relative_to) == 0) {
        Fail(Join(key, "hands"), "hand pose relative to '" + h->pose.relative_to + "', not placed in this set");
      }
    }
    set_refs_[key] = {first_ref, referenced_.size(), first_area, area_refs_.size()};
    if (j.contains("dimension")) {
      const double d = Number(j["dimension"], Join(key, "dimension"));
      if (d < 0 || d != std::floor(d)) Fail(Join(key, "dimension"), "expected a whole number >= 0, got " + Dump(j["dimension"]));
      set.declared_dimension = static_cast<int>(d);
    }
    return set;
  }

  Grasp ParseGrasp(const Json& j, const std::string& where) {
    CheckKeys(j, {"name", "object", "hand", "type", "family", "grasp_frame", "pregrasp_offset", "description"}, where);
    Grasp g;
    g.name = String(j, "name", where, true);
    g.object = String(j, "object", where, true);
    if (task_objects_.count(g.object) == 0) {
      Fail(Join(where, "object"), "expected one of the task's objects, got '" + g.object + "'");
    }
    const std::string hand = String(j, "hand", where, true);
    if (hand != "left" && hand != "right") Fail(Join(where, "hand"), "expected \"left\" or \"right\", got \"" + hand + "\"");
    g.hand = hand == "left" ? Hand::kLeft : Hand::kRight;
    g.type = String(j, "type", where, true);
    const GraspTypeInfo* info = FindGraspType(g.type);
    if (info == nullptr) {
      Fail(Join(where, "type"), "expected one of the 15 grasp types of thesis Fig 5.5 (e.g. medium_wrap), got \"" +
                                    g.type + "\"");
    }
    g.family = info->family;
    if (j.contains("family")) {
      const double f = Number(j["family"], Join(where, "family"));
      if (f != info->family) {
        Fail(Join(where, "family"), "grasp type " + g.type + " is in family " + std::to_string(info->family) +
                                        ", got " + Dump(j["family"]));
      }
    }
    if (!j.contains("grasp_frame")) Fail(Join(where, "grasp_frame"), "expected {position, rpy|orientation}, the field is missing");
    g.hand_in_object = FixedPose(j["grasp_frame"], Join(where, "grasp_frame"));
    if (j.contains("pregrasp_offset")) g.pregrasp_offset = Vec3(j["pregrasp_offset"], Join(where, "pregrasp_offset"));
    g.description = String(j, "description", where, false);
    return g;
  }

  RecordedPoses ParseRecordedPoses(const Json& j, const std::string& where) {
    CheckKeys(j, {"base", "left_flange", "right_flange"}, where);
    RecordedPoses r;
    if (j.contains("base")) r.base = FixedPose(j["base"], Join(where, "base"));
    if (j.contains("left_flange")) {
      r.has_left = true;
      r.left_flange = FixedPose(j["left_flange"], Join(where, "left_flange"));
    }
    if (j.contains("right_flange")) {
      r.has_right = true;
      r.right_flange = FixedPose(j["right_flange"], Join(where, "right_flange"));
    }
    return r;
  }

  void ParseRecordings(const Json& j, Task& task) {
    const std::string where = "recordings";
    CheckKeys(j, {"sources", "spread", "queries"}, where);
    if (!j.contains("sources") || !j["sources"].is_array() || j["sources"].empty()) {
      Fail(Join(where, "sources"), "expected a non-empty array of recording paths (relative to the data root)");
    }
    for (std::size_t i = 0; i < j["sources"].size(); ++i) {
      const Json& s = j["sources"][i];
      if (!s.is_string() || s.get<std::string>().empty()) {
        Fail(Join(where, "sources[" + std::to_string(i) + "]"), "expected a path, got " + Dump(s));
      }
      task.recordings.sources.push_back(s.get<std::string>());
    }
    if (!j.contains("spread")) Fail(Join(where, "spread"), "expected {position_m, orientation_rad}, the field is missing");
    const Json& sp = j["spread"];
    CheckKeys(sp, {"position_m", "orientation_rad"}, Join(where, "spread"));
    task.recordings.position_spread_m = NumberField(sp, "position_m", Join(where, "spread"), 0.0, true);
    task.recordings.orientation_spread_rad = NumberField(sp, "orientation_rad", Join(where, "spread"), 0.0, true);
    if (task.recordings.position_spread_m < 0 || task.recordings.orientation_spread_rad < 0) {
      Fail(Join(where, "spread"), "expected non-negative spreads");
    }
    if (j.contains("queries")) {
      const Json& qs = j["queries"];
      if (!qs.is_array()) Fail(Join(where, "queries"), "expected an array");
      for (std::size_t i = 0; i < qs.size(); ++i) {
        const std::string w = Join(where, "queries[" + std::to_string(i) + "]");
        CheckKeys(qs[i], {"source", "start", "goal"}, w);
        RecordedQuery q;
        q.source = String(qs[i], "source", w, true);
        if (!qs[i].contains("start") || !qs[i].contains("goal")) Fail(w, "expected start and goal poses");
        q.start = ParseRecordedPoses(qs[i]["start"], Join(w, "start"));
        q.goal = ParseRecordedPoses(qs[i]["goal"], Join(w, "goal"));
        task.recordings.queries.push_back(q);
      }
    }
  }

  void ParseDemonstration(const Json& j, Task& task) {
    const std::string where = "demonstration";
    CheckKeys(j,
              {"style", "begin", "elbow_swivel_rad", "phases", "targets", "duration_s", "walk_speed_mps",
               "reach_start_fraction", "reach_duration_s"},
              where);
    DemonstrationSpec& d = task.demonstration;
    d.style = String(j, "style", where, true);
    if (d.style != "bimanual" && d.style != "free_movement" && d.style != "approach" && d.style != "none") {
      Fail(Join(where, "style"), "expected bimanual, free_movement, approach or none, got \"" + d.style + "\"");
    }
    if (j.contains("begin")) {
      d.begin = String(j, "begin", where, true);
      if (d.begin != "rest" && d.begin != "start") {
        Fail(Join(where, "begin"), "expected \"rest\" or \"start\", got \"" + d.begin + "\"");
      }
      if (d.style != "bimanual") Fail(Join(where, "begin"), "only a bimanual demonstration has a begin");
    }
    if (j.contains("elbow_swivel_rad")) {
      d.elbow_swivel_rad = Number(j["elbow_swivel_rad"], Join(where, "elbow_swivel_rad"));
      if (!(d.elbow_swivel_rad >= 0.0 && d.elbow_swivel_rad <= M_PI / 2)) {
        Fail(Join(where, "elbow_swivel_rad"),
             "expected an angle in [0, pi/2] rad, got " + std::to_string(d.elbow_swivel_rad));
      }
      if (d.style != "bimanual") {
        Fail(Join(where, "elbow_swivel_rad"), "only a bimanual demonstration has an elbow swivel");
      }
    }
    if (j.contains("phases")) {
      const Json& ps = j["phases"];
      if (!ps.is_array()) Fail(Join(where, "phases"), "expected an array");
      for (std::size_t i = 0; i < ps.size(); ++i) {
        const std::string w = Join(where, "phases[" + std::to_string(i) + "]");
        CheckKeys(ps[i], {"name", "to", "duration_s", "pregrasp", "lift_m", "descend_m", "hold_s"}, w);
        DemoPhase ph;
        ph.name = String(ps[i], "name", w, true);
        ph.to = String(ps[i], "to", w, true);
        if (ph.to != "start" && ph.to != "goal") Fail(Join(w, "to"), "expected \"start\" or \"goal\", got \"" + ph.to + "\"");
        if (!ps[i].contains("duration_s")) Fail(Join(w, "duration_s"), "expected [lo, hi] seconds, the field is missing");
        Range(ps[i]["duration_s"], Join(w, "duration_s"), ph.duration_lo, ph.duration_hi);
        if (ph.duration_lo <= 0.1) Fail(Join(w, "duration_s"), "expected durations above 0.1 s");
        if (ps[i].contains("pregrasp")) {
          if (!ps[i]["pregrasp"].is_boolean()) Fail(Join(w, "pregrasp"), "expected true or false");
          ph.pregrasp = ps[i]["pregrasp"].get<bool>();
        }
        ph.lift_m = NumberField(ps[i], "lift_m", w, 0.0);
        ph.descend_m = NumberField(ps[i], "descend_m", w, 0.0);
        ph.hold_s = NumberField(ps[i], "hold_s", w, 0.25);
        if (ph.hold_s < 0) Fail(Join(w, "hold_s"), "expected a non-negative time");
        d.phases.push_back(ph);
      }
    }
    if (d.style == "bimanual" && d.phases.empty()) Fail(Join(where, "phases"), "expected at least one phase");
    if (j.contains("targets")) {
      const double t = Number(j["targets"], Join(where, "targets"));
      if (t < 1 || t != std::floor(t)) Fail(Join(where, "targets"), "expected a whole number >= 1");
      d.targets = static_cast<int>(t);
    }
    if (j.contains("duration_s")) Range(j["duration_s"], Join(where, "duration_s"), d.duration_lo, d.duration_hi);
    if (j.contains("walk_speed_mps")) {
      Range(j["walk_speed_mps"], Join(where, "walk_speed_mps"), d.walk_speed_lo, d.walk_speed_hi);
      if (d.walk_speed_lo <= 0) Fail(Join(where, "walk_speed_mps"), "expected positive speeds");
    }
    d.reach_start_fraction = NumberField(j, "reach_start_fraction", where, d.reach_start_fraction);
    if (d.reach_start_fraction < 0 || d.reach_start_fraction > 1) {
      Fail(Join(where, "reach_start_fraction"), "expected a fraction in [0, 1]");
    }
    if (j.contains("reach_duration_s")) Range(j["reach_duration_s"], Join(where, "reach_duration_s"), d.reach_lo, d.reach_hi);
  }

  struct Refs {
    std::size_t param_begin, param_end, area_begin, area_end;
  };

  std::string source_, base_dir_;
  std::set<std::string> declared_params_;
  std::set<std::string> task_objects_;
  std::vector<std::pair<std::string, std::string>> referenced_;   // parameter, field
  std::vector<std::pair<std::string, std::string>> area_refs_;    // area, field
  std::vector<std::pair<std::string, std::string>> frame_refs_;   // frame, field
  std::vector<std::pair<std::string, std::string>> grasp_refs_;   // grasp, field
  std::map<std::string, Refs> set_refs_;

  int CountDimension(const Task& task, const ConstraintSet& set, const Refs& refs) const;
};

int TaskParser::CountDimension(const Task& task, const ConstraintSet& set, const Refs& refs) const {
  // Own continuous parameters with lo < hi, plus task-level continuous parameters the set uses,
  // plus the varying axes (x, y, z, yaw) of the areas the set uses.
  std::set<std::string> own;
  int dim = 0;
  for (const Parameter& p : set.parameters) {
    own.insert(p.name);
    if (!p.discrete() && p.lo < p.hi) ++dim;
  }
  std::set<std::string> used;
  for (std::size_t i = refs.param_begin; i < refs.param_end; ++i) used.insert(referenced_[i].first);
  for (const Parameter& p : task.parameters) {
    if (used.count(p.name) && !p.discrete() && p.lo < p.hi) ++dim;
  }
  std::set<std::string> areas;
  for (std::size_t i = refs.area_begin; i < refs.area_end; ++i) areas.insert(area_refs_[i].first);
  for (const std::string& name : areas) {
    const Area* a = task.FindArea(name);
    if (a == nullptr) continue;
    for (int k = 0; k < 3; ++k) dim += a->size[k] > 0 ? 1 : 0;
    dim += a->yaw_lo < a->yaw_hi ? 1 : 0;
  }
  return dim;
}

Task TaskParser::Parse(const std::string& text) {
  Json doc;
  try {
    doc = Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw InvalidArgument(source_, std::string("not valid JSON: ") + e.what());
  }
  if (!doc.is_object()) throw InvalidArgument(source_, "expected a JSON object at the top level");
  CheckKeys(doc, {"format", "format_version", "name", "kind", "thesis", "description", "scene", "base",
                  "parameters", "areas", "objects", "grasps", "start", "goal", "demonstration", "recordings"},
            "");
  if (String(doc, "format", "", true) != "synergos-task") {
    Fail("format", "expected \"synergos-task\", got \"" + doc["format"].get<std::string>() + "\"");
  }
  if (NumberField(doc, "format_version", "", 0.0, true) != 1.0) {
    Fail("format_version", "expected 1, got " + Dump(doc["format_version"]));
  }
  Task task;
  task.source = source_;
  task.file_sha256 = Sha256Hex(text);
  task.name = String(doc, "name", "", true);
  if (task.name.empty()) Fail("name", "expected a task name");
  task.kind = String(doc, "kind", "", false, "sampled");
  if (task.kind != "sampled" && task.kind != "from_recordings") {
    Fail("kind", "expected \"sampled\" or \"from_recordings\", got \"" + task.kind + "\"");
  }
  task.thesis = String(doc, "thesis", "", false);
  task.description = String(doc, "description", "", false);
  task.scene = String(doc, "scene", "", true);
  if (!task.scene.empty() && task.scene[0] == '/') {
    Fail("scene", "expected a path relative to the task file's folder, got \"" + task.scene + "\"");
  }
  task.scene_path = (std::filesystem::path(base_dir_) / task.scene).lexically_normal().string();
  scene::ScenePtr scene;
  try {
    scene = scene::Scene::Load(task.scene_path);
  } catch (const std::exception& e) {
    Fail("scene", std::string("cannot load scene \"") + task.scene + "\": " + e.what());
  }
  for (const scene::Frame& f : scene->frames()) task.frames.push_back({f.name, f.pose});
  if (doc.contains("base")) task.nominal_base = FixedPose(doc["base"], "base");

  task.parameters = ParseParameters(doc, "");
  if (doc.contains("areas")) {
    const Json& as = doc["areas"];
    if (!as.is_array()) Fail("areas", "expected an array");
    for (std::size_t i = 0; i < as.size(); ++i) {
      const std::string w = "areas[" + std::to_string(i) + "]";
      CheckKeys(as[i], {"name", "frame", "center", "size", "yaw", "description"}, w);
      Area a;
      a.name = String(as[i], "name", w, true);
      if (task.FindArea(a.name)) Fail(Join(w, "name"), "duplicate area '" + a.name + "'");
      a.frame = String(as[i], "frame", w, false, "world");
      frame_refs_.push_back({a.frame, Join(w, "frame")});
      if (!as[i].contains("center")) Fail(Join(w, "center"), "expected 3 numbers, the field is missing");
      a.center = Vec3(as[i]["center"], Join(w, "center"));
      if (as[i].contains("size")) a.size = Vec3(as[i]["size"], Join(w, "size"));
      if ((a.size.array() < 0).any()) Fail(Join(w, "size"), "expected non-negative side lengths (m)");
      if (as[i].contains("yaw")) Range(as[i]["yaw"], Join(w, "yaw"), a.yaw_lo, a.yaw_hi);
      a.description = String(as[i], "description", w, false);
      task.areas.push_back(a);
    }
  }
  if (doc.contains("objects")) {
    const Json& os = doc["objects"];
    if (!os.is_array()) Fail("objects", "expected an array");
    for (std::size_t i = 0; i < os.size(); ++i) {
      const std::string w = "objects[" + std::to_string(i) + "]";
      CheckKeys(os[i], {"name", "in_scene", "scene_object", "shape", "description"}, w);
      TaskObject o;
      o.name = String(os[i], "name", w, true);
      if (task_objects_.count(o.name)) Fail(Join(w, "name"), "duplicate object '" + o.name + "'");
      if (os[i].contains("in_scene")) {
        if (!os[i]["in_scene"].is_boolean()) Fail(Join(w, "in_scene"), "expected true or false");
        o.in_scene = os[i]["in_scene"].get<bool>();
      }
      o.scene_object = String(os[i], "scene_object", w, false, o.in_scene ? o.name : "");
      if (o.in_scene && scene->FindObject(o.scene_object) == nullptr) {
        Fail(Join(w, "scene_object"), "expected an object of scene \"" + task.scene + "\", got '" + o.scene_object + "'");
      }
      if (os[i].contains("shape")) {
        const Json& s = os[i]["shape"];
        const std::string ws = Join(w, "shape");
        CheckKeys(s, {"type", "size", "radius", "length"}, ws);
        o.shape.type = String(s, "type", ws, true);
        if (o.shape.type == "box") {
          o.shape.size = Vec3(s.value("size", Json::array()), Join(ws, "size"));
          if ((o.shape.size.array() <= 0).any()) Fail(Join(ws, "size"), "expected positive side lengths (m)");
        } else if (o.shape.type == "cylinder" || o.shape.type == "sphere") {
          o.shape.radius = NumberField(s, "radius", ws, 0.0, true);
          if (o.shape.radius <= 0) Fail(Join(ws, "radius"), "expected a positive radius (m)");
          if (o.shape.type == "cylinder") {
            o.shape.length = NumberField(s, "length", ws, 0.0, true);
            if (o.shape.length <= 0) Fail(Join(ws, "length"), "expected a positive length (m)");
          }
        } else {
          Fail(Join(ws, "type"), "expected box, cylinder or sphere, got \"" + o.shape.type + "\"");
        }
      } else if (!o.in_scene) {
        Fail(Join(w, "shape"), "expected a shape for an object that is not in the scene");
      }
      o.description = String(os[i], "description", w, false);
      task_objects_.insert(o.name);
      task.objects.push_back(o);
    }
  }
  if (doc.contains("grasps")) {
    const Json& gs = doc["grasps"];
    if (!gs.is_array()) Fail("grasps", "expected an array");
    for (std::size_t i = 0; i < gs.size(); ++i) {
      Grasp g = ParseGrasp(gs[i], "grasps[" + std::to_string(i) + "]");
      if (task.FindGrasp(g.name)) Fail("grasps[" + std::to_string(i) + "].name", "duplicate grasp '" + g.name + "'");
      task.grasps.push_back(g);
    }
  }

  if (task.kind == "from_recordings") {
    if (!doc.contains("recordings")) Fail("recordings", "expected the recordings of a from_recordings task, the field is missing");
    ParseRecordings(doc["recordings"], task);
    for (const char* k : {"start", "goal"}) {
      if (doc.contains(k)) Fail(k, "expected no constraint sets in a from_recordings task (the recordings give them)");
    }
    // The recordings give the sets: a hand that some query has is a pose target of both sets
    // (its pose is the recorded flange, drawn by SampleTaskPoses), so that consumers asking which
    // hands a set moves (the N_c query sampling) see it.
    for (const RecordedQuery& q : task.recordings.queries) {
      for (ConstraintSet* set : {&task.start, &task.goal}) {
        const RecordedPoses& r = set == &task.start ? q.start : q.goal;
        if (r.has_left) set->left.kind = HandRequirement::Kind::kPose;
        if (r.has_right) set->right.kind = HandRequirement::Kind::kPose;
      }
    }
    if (!task.recordings.queries.empty()) {
      task.start.description = "the recordings' first collision-free mapped frames, spread";
      task.goal.description = "the recordings' last collision-free mapped frames, spread";
    }
  } else {
    if (doc.contains("recordings")) Fail("recordings", "expected only in a task of kind from_recordings");
    task.start = ParseSet(doc, "start");
    task.goal = ParseSet(doc, "goal");
  }
  if (doc.contains("demonstration")) ParseDemonstration(doc["demonstration"], task);

  // Cross references.
  std::set<std::string> start_params, goal_params;
  for (const Parameter& p : task.start.parameters) start_params.insert(p.name);
  for (const Parameter& p : task.goal.parameters) goal_params.insert(p.name);
  std::set<std::string> task_params;
  for (const Parameter& p : task.parameters) task_params.insert(p.name);
  for (const auto& [key, refs] : set_refs_) {
    const std::set<std::string>& own = key == "start" ? start_params : goal_params;
    for (std::size_t i = refs.param_begin; i < refs.param_end; ++i) {
      const auto& [name, field] = referenced_[i];
      if (!own.count(name) && !task_params.count(name)) {
        Fail(field, "expected a parameter of '" + key + "' or of the task, got '" + name + "'");
      }
    }
  }
  for (const auto& [name, field] : area_refs_) {
    if (!task.FindArea(name)) Fail(field, "expected one of the task's areas, got '" + name + "'");
  }
  for (const auto& [name, field] : frame_refs_) {
    if (name != "world" && name != "base" && !task.FindFrame(name)) {
      Fail(field, "expected world, base or a frame of scene \"" + task.scene + "\", got '" + name + "'");
    }
    if (name == "base" && field.rfind("areas", 0) == 0) Fail(field, "expected a scene frame for an area, got 'base'");
  }
  for (const auto& [name, field] : grasp_refs_) {
    const Grasp* g = task.FindGrasp(name);
    if (!g) Fail(field, "expected one of the task's grasps, got '" + name + "'");
    const bool left = field.find("hands.left") != std::string::npos;
    if ((g->hand == Hand::kLeft) != left) {
      Fail(field, "grasp '" + name + "' is for the " + HandName(g->hand) + " hand");
    }
  }
  // Every grasp used by a set must find its object placed in that set.
  for (const auto& [key, set] : {std::pair<std::string, const ConstraintSet*>{"start", &task.start},
                                 std::pair<std::string, const ConstraintSet*>{"goal", &task.goal}}) {
    for (const HandRequirement* h : {&set->left, &set->right}) {
      for (const std::string& gname : h->grasps) {
        const Grasp* g = task.FindGrasp(gname);
        const bool placed = std::any_of(set->objects.begin(), set->objects.end(),
                                        [&](const ObjectPlacement& p) { return p.object == g->object; });
        if (!placed) Fail(key + ".hands", "grasp '" + gname + "' holds '" + g->object + "', which '" + key + "' does not place");
      }
    }
  }
  if (task.kind == "sampled") {
    for (auto* set : {&task.start, &task.goal}) {
      const std::string key = set == &task.start ? "start" : "goal";
      set->dimension = CountDimension(task, *set, set_refs_.at(key));
      if (set->declared_dimension >= 0 && set->declared_dimension != set->dimension) {
        Fail(key + ".dimension", "declared " + std::to_string(set->declared_dimension) +
                                     ", but the set's ranges and areas give " + std::to_string(set->dimension));
      }
    }
  }
  return task;
}

}  // namespace

Task ParseTask(const std::string& json_text, const std::string& source, const std::string& base_dir) {
  return TaskParser(source, base_dir).Parse(json_text);
}

Task LoadTask(const std::string& path) {
  const std::string text = ReadFile(path);
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return ParseTask(text, path, dir.empty() ? "." : dir);
}

std::vector<std::string> ListTaskFiles(const std::string& folder) {
  std::vector<std::string> out;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.is_regular_file() && entry.path().extension() == ".json") out.push_back(entry.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace synergos::tasks
