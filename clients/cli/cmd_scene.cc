// `synergos scene ...`: the Scene service (get, version, diffs, point clouds, regions, padding).
#include <cctype>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli/commands.h"
#include "cli/output.h"
#include "cli/request_file.h"
#include "cli/values.h"

namespace synergos::cli {
namespace {

std::string GeometryText(const v1::Geometry& g) {
  switch (g.shape_case()) {
    case v1::Geometry::kBox:
      return "box " + Num(g.box().size().x(), 4) + " x " + Num(g.box().size().y(), 4) + " x " + Num(g.box().size().z(), 4);
    case v1::Geometry::kSphere:
      return "sphere r " + Num(g.sphere().radius(), 4);
    case v1::Geometry::kCylinder:
      return "cylinder r " + Num(g.cylinder().radius(), 4) + " l " + Num(g.cylinder().length(), 4);
    case v1::Geometry::kCapsule:
      return "capsule r " + Num(g.capsule().radius(), 4) + " l " + Num(g.capsule().length(), 4);
    case v1::Geometry::kMesh:
      return "mesh " + std::to_string(g.mesh().triangles_size() / 3) + " triangles";
    case v1::Geometry::kOctree:
      return "octree " + Num(g.octree().resolution(), 3) + " m, " + std::to_string(g.octree().num_occupied()) + " occupied";
    default:
      return "?";
  }
}

std::string ShapesText(const v1::CollisionObject& o) {
  std::vector<std::string> parts;
  for (const auto& sh : o.shapes()) parts.push_back(GeometryText(sh.geometry()));
  if (parts.size() > 3) return std::to_string(parts.size()) + " shapes (" + parts[0] + ", ...)";
  return Join(parts, "; ");
}

int PrintVersion(Session& s, const google::protobuf::Message& resp, uint64_t version, const v1::ResponseHeader& h,
                 const std::string& extra = "") {
  if (s.json()) {
    PrintJson(resp);
    return kExitOk;
  }
  std::cout << "scene version " << version << extra << "\n";
  PrintHeader(s, h);
  return kExitOk;
}

struct GetArgs {
  uint64_t version = 0;
  bool summary = false;
};

v1::GetSceneResponse GetScene(Session& s, uint64_t version, bool summary) {
  v1::GetSceneRequest req;
  s.Header(&req);
  req.set_robot(s.options().robot);
  req.set_version(version);
  req.set_summary_only(summary);
  return s.Call<v1::GetSceneResponse>(
      "Scene.GetScene", [&](grpc::ClientContext* c, v1::GetSceneResponse* o) { return s.scene().GetScene(c, req, o); });
}

int Get(Session& s, const GetArgs& a) {
  const auto r = GetScene(s, a.version, a.summary);
  if (s.json()) {
    PrintJson(r);
    return kExitOk;
  }
  std::vector<std::string> held;
  for (auto v : r.held_versions()) held.push_back(std::to_string(v));
  Line("scene", r.name());
  Line("version", std::to_string(r.version()) + " (current " + std::to_string(r.current_version()) + ", held " +
                      Join(held, ", ") + ")");
  Line("padding", "planning " + Num(r.padding().planning_margin()) + " m, validation " +
                      Num(r.padding().validation_margin()) + " m");
  std::cout << "frames (" << r.frames_size() << ")\n";
  for (const auto& f : r.frames()) std::printf("  %-24s %s\n", f.name().c_str(), FormatPose(f.pose()).c_str());
  std::cout << "objects (" << r.objects_size() << ")\n";
  for (const auto& o : r.objects()) {
    std::printf("  %-24s %s\n  %-24s %s\n", o.name().c_str(), ShapesText(o).c_str(), "", FormatPose(o.pose()).c_str());
  }
  std::cout << "attached (" << r.attached_size() << ")\n";
  for (const auto& a : r.attached()) {
    std::printf("  %-24s on %s: %s\n", a.object().name().c_str(), a.link().c_str(), ShapesText(a.object()).c_str());
  }
  std::fflush(stdout);
  PrintHeader(s, r.header());
  return kExitOk;
}

int Version(Session& s) {
  v1::GetSceneVersionRequest req;
  s.Header(&req);
  req.set_robot(s.options().robot);
  const auto r = s.Call<v1::GetSceneVersionResponse>(
      "Scene.GetSceneVersion",
      [&](grpc::ClientContext* c, v1::GetSceneVersionResponse* o) { return s.scene().GetSceneVersion(c, req, o); });
  if (s.json()) {
    PrintJson(r);
    return kExitOk;
  }
  std::cout << r.version() << "\n";
  PrintHeader(s, r.header());
  return kExitOk;
}

int Apply(Session& s, v1::ApplySceneDiffRequest req, uint64_t expected_version) {
  s.Header(&req);
  if (!s.options().robot.empty()) req.set_robot(s.options().robot);
  if (expected_version) req.set_expected_version(expected_version);
  const auto r = s.Call<v1::ApplySceneDiffResponse>(
      "Scene.ApplySceneDiff",
      [&](grpc::ClientContext* c, v1::ApplySceneDiffResponse* o) { return s.scene().ApplySceneDiff(c, req, o); });
  return PrintVersion(s, r, r.version(), r.header(),
                      " (" + std::to_string(req.changes_size()) + (req.changes_size() == 1 ? " change)" : " changes)"));
}

struct ObjectArgs {
  std::string name;
  std::string box, sphere, cylinder, capsule;
  std::string pose = "0,0,0";
  std::string frame;
  std::string link;  // attach
  std::vector<std::string> touch;
  std::string link_pose;
  std::string world_pose;
  std::string state;
  std::vector<std::string> names;  // remove
  uint64_t expected_version = 0;
};

v1::Geometry GeometryFromFlags(const ObjectArgs& a) {
  v1::Geometry g;
  int given = 0;
  if (!a.box.empty()) {
    ++given;
    *g.mutable_box()->mutable_size() = ParseVector3(a.box, "--box");
  }
  if (!a.sphere.empty()) {
    ++given;
    const auto v = ParseNumbers(a.sphere, "--sphere");
    if (v.size() != 1) throw UsageError("--sphere: expected one radius, got '" + a.sphere + "'");
    g.mutable_sphere()->set_radius(v[0]);
  }
  for (const auto& [text, flag] : {std::pair{a.cylinder, "--cylinder"}, std::pair{a.capsule, "--capsule"}}) {
    if (text.empty()) continue;
    ++given;
    const auto v = ParseNumbers(text, flag);
    if (v.size() != 2) throw UsageError(std::string(flag) + ": expected RADIUS,LENGTH, got '" + text + "'");
    if (std::string(flag) == "--cylinder") {
      g.mutable_cylinder()->set_radius(v[0]);
      g.mutable_cylinder()->set_length(v[1]);
    } else {
      g.mutable_capsule()->set_radius(v[0]);
      g.mutable_capsule()->set_length(v[1]);
    }
  }
  if (given != 1) {
    throw UsageError("scene add: expected exactly one of --box, --sphere, --cylinder, --capsule, got " +
                     std::to_string(given) + " (meshes: write the diff as a file and use `scene apply`)");
  }
  return g;
}

int Add(Session& s, const ObjectArgs& a) {
  v1::ApplySceneDiffRequest req;
  auto* o = req.add_changes()->mutable_add()->mutable_object();
  o->set_name(a.name);
  *o->mutable_pose() = ParsePose(a.pose, "--pose");
  o->set_frame(a.frame);
  *o->add_shapes()->mutable_geometry() = GeometryFromFlags(a);
  return Apply(s, std::move(req), a.expected_version);
}

int Remove(Session& s, const ObjectArgs& a) {
  v1::ApplySceneDiffRequest req;
  for (const auto& n : a.names) req.add_changes()->mutable_remove()->set_name(n);
  return Apply(s, std::move(req), a.expected_version);
}

int Move(Session& s, const ObjectArgs& a) {
  v1::ApplySceneDiffRequest req;
  auto* m = req.add_changes()->mutable_move();
  m->set_name(a.name);
  *m->mutable_pose() = ParsePose(a.pose, "--pose");
  m->set_frame(a.frame);
  return Apply(s, std::move(req), a.expected_version);
}

int Attach(Session& s, const ObjectArgs& a) {
  v1::ApplySceneDiffRequest req;
  auto* at = req.add_changes()->mutable_attach();
  at->set_name(a.name);
  at->set_link(a.link);
  for (const auto& t : a.touch) at->add_touch_links(t);
  if (!a.link_pose.empty()) *at->mutable_link_pose() = ParsePose(a.link_pose, "--link-pose");
  if (!a.state.empty()) *req.mutable_robot_state() = ResolveJointState(s, a.state, "--state");
  return Apply(s, std::move(req), a.expected_version);
}

int Detach(Session& s, const ObjectArgs& a) {
  v1::ApplySceneDiffRequest req;
  auto* d = req.add_changes()->mutable_detach();
  d->set_name(a.name);
  if (!a.world_pose.empty()) *d->mutable_world_pose() = ParsePose(a.world_pose, "--world-pose");
  if (!a.state.empty()) *req.mutable_robot_state() = ResolveJointState(s, a.state, "--state");
  return Apply(s, std::move(req), a.expected_version);
}

struct CloudArgs {
  std::string file;
  std::string sensor_pose;
  std::string sensor_link;
  std::string octree;
  double resolution = 0.0;
  double self_filter = -1.0;
  bool keep_robot_points = false;
  std::string state;
  uint64_t expected_version = 0;
};

// Points from a text file: three numbers per line (x y z, spaces or commas), '#' starts a comment.
// PCD ASCII files work too: their header lines (starting with a letter) are skipped.
void ReadPoints(const std::string& path, v1::InsertPointCloudRequest* req) {
  std::istringstream in(ReadFile(path, "scene cloud"));
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    if (std::isalpha(static_cast<unsigned char>(line[first]))) {
      if (line.compare(first, 4, "DATA") == 0 && line.find("ascii") == std::string::npos) {
        throw UsageError("scene cloud '" + path + "': only ASCII PCD files are read, this one is binary");
      }
      continue;
    }
    const auto v = TryParseNumbers(line);
    if (!v || v->size() < 3) {
      throw UsageError("scene cloud '" + path + "' line " + std::to_string(number) + ": expected x y z, got '" + line + "'");
    }
    for (int k = 0; k < 3; ++k) req->add_points((*v)[static_cast<std::size_t>(k)]);
  }
}

int Cloud(Session& s, const CloudArgs& a) {
  v1::InsertPointCloudRequest req;
  const bool json_file = a.file.size() > 5 && (a.file.rfind(".json") == a.file.size() - 5 ||
                                               a.file.rfind(".yaml") == a.file.size() - 5 ||
                                               a.file.rfind(".yml") == a.file.size() - 4);
  if (json_file) {
    LoadRequestFile(a.file, &req, "scene cloud");
  } else {
    ReadPoints(a.file, &req);
  }
  s.Header(&req);
  if (!s.options().robot.empty()) req.set_robot(s.options().robot);
  if (!a.octree.empty()) req.set_octree(a.octree);
  if (!a.sensor_link.empty()) {
    auto* l = req.mutable_sensor()->mutable_link();
    l->set_link(a.sensor_link);
    if (!a.sensor_pose.empty()) *l->mutable_pose() = ParsePose(a.sensor_pose, "--sensor-pose");
  } else if (!a.sensor_pose.empty()) {
    *req.mutable_sensor()->mutable_world() = ParsePose(a.sensor_pose, "--sensor-pose");
  }
  if (!req.has_sensor()) throw UsageError("scene cloud: the sensor pose is required: --sensor-pose and/or --sensor-link");
  if (a.resolution > 0) req.set_resolution(a.resolution);
  if (a.self_filter >= 0) req.set_self_filter_padding(a.self_filter);
  if (a.keep_robot_points) req.set_keep_robot_points(true);
  if (!a.state.empty()) *req.mutable_robot_state() = ResolveJointState(s, a.state, "--state");
  if (a.expected_version) req.set_expected_version(a.expected_version);
  const auto r = s.Call<v1::InsertPointCloudResponse>(
      "Scene.InsertPointCloud",
      [&](grpc::ClientContext* c, v1::InsertPointCloudResponse* o) { return s.scene().InsertPointCloud(c, req, o); });
  return PrintVersion(s, r, r.version(), r.header(),
                      ": " + std::to_string(r.points_inserted()) + " points inserted, " +
                          std::to_string(r.points_on_robot()) + " on the robot removed, " +
                          std::to_string(r.occupied_voxels()) + " occupied voxels");
}

struct ClearArgs {
  std::string min, max;
  std::vector<std::string> octrees;
  bool remove_objects = false;
  uint64_t expected_version = 0;
};

int Clear(Session& s, const ClearArgs& a) {
  v1::ClearRegionRequest req;
  s.Header(&req);
  req.set_robot(s.options().robot);
  *req.mutable_min() = ParseVector3(a.min, "--min");
  *req.mutable_max() = ParseVector3(a.max, "--max");
  for (const auto& o : a.octrees) req.add_octrees(o);
  req.set_remove_objects(a.remove_objects);
  req.set_expected_version(a.expected_version);
  const auto r = s.Call<v1::ClearRegionResponse>(
      "Scene.ClearRegion", [&](grpc::ClientContext* c, v1::ClearRegionResponse* o) { return s.scene().ClearRegion(c, req, o); });
  std::vector<std::string> removed(r.removed_objects().begin(), r.removed_objects().end());
  return PrintVersion(s, r, r.version(), r.header(),
                      ": " + std::to_string(r.voxels_cleared()) + " voxels cleared" +
                          (removed.empty() ? "" : ", removed " + Join(removed, ", ")));
}

struct PaddingArgs {
  double planning = -1.0;
  double validation = -1.0;
  uint64_t expected_version = 0;
};

int Padding(Session& s, const PaddingArgs& a) {
  if (a.planning < 0 && a.validation < 0) {
    const auto r = GetScene(s, 0, true);
    if (s.json()) {
      PrintJson(r.padding());
      return kExitOk;
    }
    Line("planning margin", Num(r.padding().planning_margin()) + " m");
    Line("validation margin", Num(r.padding().validation_margin()) + " m");
    PrintHeader(s, r.header());
    return kExitOk;
  }
  v1::SetPaddingRequest req;
  s.Header(&req);
  req.set_robot(s.options().robot);
  // One margin given: the other keeps the current scene's value.
  v1::Padding padding;
  if (a.planning < 0 || a.validation < 0) padding = GetScene(s, 0, true).padding();
  if (a.planning >= 0) padding.set_planning_margin(a.planning);
  if (a.validation >= 0) padding.set_validation_margin(a.validation);
  *req.mutable_padding() = padding;
  req.set_expected_version(a.expected_version);
  const auto r = s.Call<v1::SetPaddingResponse>(
      "Scene.SetPadding", [&](grpc::ClientContext* c, v1::SetPaddingResponse* o) { return s.scene().SetPadding(c, req, o); });
  return PrintVersion(s, r, r.version(), r.header(),
                      ": planning " + Num(padding.planning_margin()) + " m, validation " +
                          Num(padding.validation_margin()) + " m");
}

void ExpectedVersion(CLI::App* c, uint64_t* v) {
  c->add_option("--expected-version", *v, "refuse (FAILED_PRECONDITION) unless this is the current version");
}

}  // namespace

void AddSceneCommands(CLI::App& app, Commands& cmds) {
  Session& s = *cmds.session;
  CLI::App* scene = app.add_subcommand("scene", "The planning scene: objects, octrees, padding, versions (Scene service)");
  scene->require_subcommand(1);
  scene->footer(
      "Examples:\n  synergos scene get\n  synergos scene add crate --box 0.3,0.2,0.2 --pose 0.8,0,0.85\n"
      "  synergos scene remove crate");

  auto get = std::make_shared<GetArgs>();
  CLI::App* g = scene->add_subcommand("get", "The scene (current or a held version): frames, objects, attached objects");
  g->add_option("--version", get->version, "a held version (default the current one)");
  g->add_flag("--summary", get->summary, "summarise meshes (no vertices in --json)");
  g->footer("Example:\n  synergos scene get --json > scene.json");
  cmds.On(g, [&s, get] { return Get(s, *get); });

  CLI::App* v = scene->add_subcommand("version", "The current scene version");
  v->footer("Example:\n  synergos scene version");
  cmds.On(v, [&s] { return Version(s); });

  auto apply_file = std::make_shared<std::string>();
  auto apply_version = std::make_shared<uint64_t>(0);
  CLI::App* ap = scene->add_subcommand("apply", "Apply a diff file (an ApplySceneDiffRequest: add, remove, move, attach, "
                                                "detach, set_frame), all or none");
  ap->add_option("file", *apply_file, "the diff, JSON (protobuf JSON mapping)" +
                                          std::string(YamlSupported() ? " or YAML" : ""))
      ->required();
  ExpectedVersion(ap, apply_version.get());
  ap->footer(
      "Example (diff.json):\n"
      "  {\"changes\": [{\"add\": {\"object\": {\"name\": \"crate\", \"pose\": {\"position\": {\"x\": 0.8, \"z\": 0.85}},\n"
      "     \"shapes\": [{\"geometry\": {\"box\": {\"size\": {\"x\": 0.3, \"y\": 0.2, \"z\": 0.2}}}}]}}}]}\n"
      "  synergos scene apply diff.json");
  cmds.On(ap, [&s, apply_file, apply_version] {
    v1::ApplySceneDiffRequest req;
    LoadRequestFile(*apply_file, &req, "scene apply");
    return Apply(s, std::move(req), *apply_version);
  });

  auto obj = std::make_shared<ObjectArgs>();
  CLI::App* add = scene->add_subcommand("add", "Add a primitive object (one of --box, --sphere, --cylinder, --capsule)");
  add->add_option("name", obj->name, "object name, unique in the scene")->required();
  add->add_option("--box", obj->box, "box full side lengths X,Y,Z, m");
  add->add_option("--sphere", obj->sphere, "sphere RADIUS, m");
  add->add_option("--cylinder", obj->cylinder, "cylinder RADIUS,LENGTH (along z), m");
  add->add_option("--capsule", obj->capsule, "capsule RADIUS,LENGTH (between the cap centres), m");
  add->add_option("--pose", obj->pose, "object pose x,y,z[,qw,qx,qy,qz] in --frame (default the origin)");
  add->add_option("--frame", obj->frame, "frame of --pose: world (default) or a named scene frame");
  ExpectedVersion(add, &obj->expected_version);
  add->footer("Example:\n  synergos scene add bottle --cylinder 0.04,0.25 --pose 0.1,0.2,0.125 --frame table");
  cmds.On(add, [&s, obj] { return Add(s, *obj); });

  CLI::App* rm = scene->add_subcommand("remove", "Remove scene or attached objects by name");
  rm->add_option("names", obj->names, "object names")->required();
  ExpectedVersion(rm, &obj->expected_version);
  rm->footer("Example:\n  synergos scene remove bottle crate");
  cmds.On(rm, [&s, obj] { return Remove(s, *obj); });

  CLI::App* mv = scene->add_subcommand("move", "Set the pose of a scene object (or of an attached one, relative to its link)");
  mv->add_option("name", obj->name, "object name")->required();
  mv->add_option("--pose", obj->pose, "new pose x,y,z[,qw,qx,qy,qz]")->required();
  mv->add_option("--frame", obj->frame, "frame of --pose: world (default) or a named frame");
  ExpectedVersion(mv, &obj->expected_version);
  mv->footer("Example:\n  synergos scene move bottle --pose 0.6,0.1,0.9");
  cmds.On(mv, [&s, obj] { return Move(s, *obj); });

  CLI::App* at = scene->add_subcommand("attach", "Attach a scene object to a robot link (it moves with the link)");
  at->add_option("name", obj->name, "scene object name")->required();
  at->add_option("--link", obj->link, "carrying link")->required();
  at->add_option("--touch", obj->touch, "links allowed to touch it besides --link (repeatable)");
  at->add_option("--link-pose", obj->link_pose, "object pose relative to --link (default: where it is, from --state)");
  at->add_option("--state", obj->state, "robot state for the kept pose (default home)");
  ExpectedVersion(at, &obj->expected_version);
  at->footer("Example:\n  synergos scene attach bottle --link left_palm_link --touch left_index_tip_link");
  cmds.On(at, [&s, obj] { return Attach(s, *obj); });

  CLI::App* de = scene->add_subcommand("detach", "Detach an attached object back into the scene");
  de->add_option("name", obj->name, "attached object name")->required();
  de->add_option("--world-pose", obj->world_pose, "pose once released (default: where it is, from --state)");
  de->add_option("--state", obj->state, "robot state for the kept pose (default home)");
  ExpectedVersion(de, &obj->expected_version);
  de->footer("Example:\n  synergos scene detach bottle --state ready");
  cmds.On(de, [&s, obj] { return Detach(s, *obj); });

  auto cloud = std::make_shared<CloudArgs>();
  CLI::App* pc = scene->add_subcommand("cloud", "Insert a point cloud into an octree, the robot's own points removed");
  pc->add_option("file", cloud->file,
                 "points in the sensor frame: text with x y z per line (or ASCII PCD), m; or a .json "
                 "InsertPointCloudRequest")
      ->required();
  pc->add_option("--sensor-pose", cloud->sensor_pose, "sensor pose x,y,z[,qw,qx,qy,qz]: in the world, or on --sensor-link");
  pc->add_option("--sensor-link", cloud->sensor_link, "robot link carrying the sensor (a head or wrist camera)");
  pc->add_option("--octree", cloud->octree, "octree object (default \"octomap\", created when absent)");
  pc->add_option("--resolution", cloud->resolution, "voxel side of a new octree, m (default 0.02)");
  pc->add_option("--self-filter-padding", cloud->self_filter, "distance to the robot within which points are dropped, m (default 0.02)");
  pc->add_flag("--keep-robot-points", cloud->keep_robot_points, "insert every point, including those on the robot");
  pc->add_option("--state", cloud->state, "robot state when the cloud was taken (default home)");
  ExpectedVersion(pc, &cloud->expected_version);
  pc->footer("Example:\n  synergos scene cloud scan.xyz --sensor-pose 1.5,0,1.6,0,0,0.3827,0.9239 --resolution 0.01");
  cmds.On(pc, [&s, cloud] { return Cloud(s, *cloud); });

  auto clear = std::make_shared<ClearArgs>();
  CLI::App* cl = scene->add_subcommand("clear", "Clear an axis-aligned world box: octree voxels freed, optionally objects removed");
  cl->add_option("--min", clear->min, "box corner x,y,z, m")->required();
  cl->add_option("--max", clear->max, "opposite corner x,y,z, m")->required();
  cl->add_option("--octree", clear->octrees, "octree to clear (repeatable; default every octree)");
  cl->add_flag("--remove-objects", clear->remove_objects, "also remove scene objects lying inside the box");
  ExpectedVersion(cl, &clear->expected_version);
  cl->footer("Example:\n  synergos scene clear --min 0.3,-0.5,0.7 --max 1.0,0.5,1.5 --remove-objects");
  cmds.On(cl, [&s, clear] { return Clear(s, *clear); });

  auto pad = std::make_shared<PaddingArgs>();
  CLI::App* pd = scene->add_subcommand("padding", "Show or set the collision padding (margins) of planning and validation");
  pd->add_option("--planning", pad->planning, "planning margin, m, [0, 0.5]");
  pd->add_option("--validation", pad->validation, "validation margin, m, [0, planning margin]");
  ExpectedVersion(pd, &pad->expected_version);
  pd->footer("Examples:\n  synergos scene padding\n  synergos scene padding --planning 0.02 --validation 0.005");
  cmds.On(pd, [&s, pad] { return Padding(s, *pad); });
}

}  // namespace synergos::cli
