// Scene service: scene diffs, point clouds, region clearing and padding over core/scene's
// immutable, versioned scenes (docs/scenes.md), held by the SceneRegistry.

#include <algorithm>
#include <cmath>

#include "core/collision/self_filter.h"
#include "core/common/check.h"
#include "core/common/error.h"
#include "core/robot/kinematics.h"
#include "server/convert.h"
#include "server/services.h"

namespace synergos::server {
namespace {

using scene::Geometry;
using scene::GeometryPtr;

void CheckObjectName(const std::string& name, const std::string& field) {
  if (name.empty() || name.size() > 128 || name == "*") {
    throw InvalidArgument(field, "expected an object name of 1 to 128 characters other than '*', got '" +
                                     name.substr(0, 160) + "'");
  }
}

GeometryPtr GeometryFromProto(const v1::Geometry& g, const std::string& field) {
  GeometryPtr out;
  switch (g.shape_case()) {
    case v1::Geometry::kBox:
      out = Geometry::Box(VectorFromProto(g.box().size(), field + ".box.size"));
      break;
    case v1::Geometry::kSphere: out = Geometry::Sphere(FiniteValue(g.sphere().radius(), field + ".sphere.radius")); break;
    case v1::Geometry::kCylinder:
      out = Geometry::Cylinder(FiniteValue(g.cylinder().radius(), field + ".cylinder.radius"),
                               FiniteValue(g.cylinder().length(), field + ".cylinder.length"));
      break;
    case v1::Geometry::kCapsule:
      out = Geometry::Capsule(FiniteValue(g.capsule().radius(), field + ".capsule.radius"),
                              FiniteValue(g.capsule().length(), field + ".capsule.length"));
      break;
    case v1::Geometry::kMesh: {
      const v1::Geometry::Mesh& m = g.mesh();
      if (m.vertices_size() % 3 != 0 || m.vertices_size() < 9) {
        throw InvalidArgument(field + ".mesh.vertices", "expected 3 values per vertex and at least 3 vertices, got " +
                                                            std::to_string(m.vertices_size()) + " values");
      }
      if (m.triangles_size() % 3 != 0 || m.triangles_size() == 0) {
        throw InvalidArgument(field + ".mesh.triangles", "expected 3 indices per triangle and at least one, got " +
                                                             std::to_string(m.triangles_size()));
      }
      auto mesh = std::make_shared<scene::TriangleMesh>();
      const int nv = m.vertices_size() / 3;
      for (int i = 0; i < nv; ++i) {
        Eigen::Vector3d v(m.vertices(3 * i), m.vertices(3 * i + 1), m.vertices(3 * i + 2));
        RequireFinite(v, field + ".mesh.vertices[" + std::to_string(i) + "]");
        mesh->vertices.push_back(v);
      }
      for (int i = 0; i < m.triangles_size(); ++i) {
        if (m.triangles(i) >= static_cast<std::uint32_t>(nv)) {
          throw InvalidArgument(field + ".mesh.triangles[" + std::to_string(i) + "]",
                                "expected a vertex index below " + std::to_string(nv) + ", got " +
                                    std::to_string(m.triangles(i)));
        }
      }
      for (int t = 0; t < m.triangles_size() / 3; ++t) {
        mesh->triangles.emplace_back(static_cast<int>(m.triangles(3 * t)), static_cast<int>(m.triangles(3 * t + 1)),
                                     static_cast<int>(m.triangles(3 * t + 2)));
      }
      out = Geometry::Mesh(std::move(mesh));
      break;
    }
    case v1::Geometry::kOctree:
      throw InvalidArgument(field + ".octree", "octrees are created with InsertPointCloud, not given inline");
    case v1::Geometry::SHAPE_NOT_SET:
      throw InvalidArgument(field, "expected a geometry (box, sphere, cylinder, capsule or mesh)");
  }
  scene::ValidateGeometry(*out, field);
  return out;
}

// An object from the API; `world_from_frame` places its pose (identity for attached objects).
scene::ObjectPtr ObjectFromProto(const v1::CollisionObject& o, const Eigen::Isometry3d& world_from_frame,
                                 const std::string& field) {
  CheckObjectName(o.name(), field + ".name");
  auto object = std::make_shared<scene::Object>();
  object->name = o.name();
  object->pose = world_from_frame * OptionalPose(o.has_pose(), o.pose(), field + ".pose");
  if (o.shapes_size() == 0) throw InvalidArgument(field + ".shapes", "expected at least one shape");
  for (int i = 0; i < o.shapes_size(); ++i) {
    const std::string f = field + ".shapes[" + std::to_string(i) + "]";
    const v1::ObjectShape& s = o.shapes(i);
    object->shapes.push_back(scene::ObjectShape{GeometryFromProto(s.geometry(), f + ".geometry"),
                                                OptionalPose(s.has_pose(), s.pose(), f + ".pose")});
  }
  return object;
}

Eigen::Isometry3d FramePose(const scene::Scene& s, const std::string& frame, const std::string& field) {
  if (frame.empty() || frame == "world") return Eigen::Isometry3d::Identity();
  try {
    return s.FramePose(frame);
  } catch (const NotFound&) {
    throw NotFound(field + ": the scene has no frame '" + frame + "'");
  }
}

bool IsOctreeObject(const scene::Object& o) {
  return o.shapes.size() == 1 && o.shapes[0].geometry->type == scene::GeometryType::kOctree;
}

void CheckLinks(const robot::RobotModel& robot, const v1::SceneChange::Attach& a, const std::string& field) {
  if (a.link().empty()) throw InvalidArgument(field + ".link", "expected the link to attach to");
  FindLink(robot, a.link(), field + ".link");
  for (int i = 0; i < a.touch_links_size(); ++i) {
    FindLink(robot, a.touch_links(i), field + ".touch_links[" + std::to_string(i) + "]");
  }
}

}  // namespace

grpc::ServerUnaryReactor* SceneService::ApplySceneDiff(grpc::CallbackServerContext* ctx,
                                                       const v1::ApplySceneDiffRequest* req,
                                                       v1::ApplySceneDiffResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Scene.ApplySceneDiff", req, resp,
                    [this](Call&, const v1::ApplySceneDiffRequest& r, v1::ApplySceneDiffResponse& out) {
    const RobotEntry& entry = state_.Robot(r.robot());
    const robot::RobotModel& robot = *entry.model;
    if (r.changes_size() == 0) throw InvalidArgument("changes", "expected at least one change");
    const Eigen::VectorXd state = FullStateFromProto(robot, r.robot_state(), "robot_state", robot.HomeState());
    robot::Kinematics kin(entry.model);
    const std::vector<Eigen::Isometry3d> link_poses = kin.ComputeLinkPoses(state);
    auto link_pose = [&](const std::string& link, const std::string& field) {
      return link_poses[static_cast<std::size_t>(FindLink(robot, link, field))];
    };
    const SceneVersionPtr v = entry.scenes->Update(r.expected_version(), [&](const SceneVersion& current) {
      const scene::Scene& s = *current.scene();
      std::vector<scene::SceneChange> changes;
      for (int i = 0; i < r.changes_size(); ++i) {
        const v1::SceneChange& c = r.changes(i);
        const std::string f = "changes[" + std::to_string(i) + "]";
        switch (c.change_case()) {
          case v1::SceneChange::kAdd: {
            const v1::CollisionObject& o = c.add().object();
            const Eigen::Isometry3d frame = FramePose(s, o.frame(), f + ".add.object.frame");
            changes.push_back(scene::SceneChange::Add(ObjectFromProto(o, frame, f + ".add.object")));
            break;
          }
          case v1::SceneChange::kRemove:
            CheckObjectName(c.remove().name(), f + ".remove.name");
            changes.push_back(scene::SceneChange::Remove(c.remove().name()));
            break;
          case v1::SceneChange::kMove: {
            const v1::SceneChange::Move& m = c.move();
            CheckObjectName(m.name(), f + ".move.name");
            if (!m.has_pose()) throw InvalidArgument(f + ".move.pose", "expected the new pose");
            Eigen::Isometry3d pose = PoseFromProto(m.pose(), f + ".move.pose");
            if (s.FindAttached(m.name())) {
              if (!m.frame().empty()) {
                throw InvalidArgument(f + ".move.frame", "an attached object's pose is relative to its link; "
                                                         "expected no frame, got '" + m.frame() + "'");
              }
            } else {
              pose = FramePose(s, m.frame(), f + ".move.frame") * pose;
            }
            changes.push_back(scene::SceneChange::Move(m.name(), pose));
            break;
          }
          case v1::SceneChange::kAttach: {
            const v1::SceneChange::Attach& a = c.attach();
            CheckLinks(robot, a, f + ".attach");
            const std::vector<std::string> touch(a.touch_links().begin(), a.touch_links().end());
            const bool has_name = !a.name().empty();
            if (has_name == a.has_object()) {
              throw InvalidArgument(f + ".attach", "expected exactly one of 'name' (an existing object) and "
                                                   "'object' (a new one)");
            }
            if (a.has_object()) {
              changes.push_back(scene::SceneChange::AttachNew(
                  ObjectFromProto(a.object(), Eigen::Isometry3d::Identity(), f + ".attach.object"), a.link(), touch));
              break;
            }
            CheckObjectName(a.name(), f + ".attach.name");
            Eigen::Isometry3d pose;
            if (a.has_link_pose()) {
              pose = PoseFromProto(a.link_pose(), f + ".attach.link_pose");
            } else {
              const scene::ObjectPtr o = s.FindObject(a.name());
              if (!o) throw NotFound(f + ".attach.name: no scene object '" + a.name() + "' to attach");
              pose = link_pose(a.link(), f + ".attach.link").inverse() * o->pose;
            }
            changes.push_back(scene::SceneChange::Attach(a.name(), a.link(), pose, touch));
            break;
          }
          case v1::SceneChange::kDetach: {
            const v1::SceneChange::Detach& d = c.detach();
            CheckObjectName(d.name(), f + ".detach.name");
            const scene::AttachedObjectPtr a = s.FindAttached(d.name());
            if (!a) throw NotFound(f + ".detach.name: no attached object '" + d.name() + "'");
            const Eigen::Isometry3d pose = d.has_world_pose()
                                               ? PoseFromProto(d.world_pose(), f + ".detach.world_pose")
                                               : link_pose(a->link, f + ".detach") * a->object->pose;
            changes.push_back(scene::SceneChange::Detach(d.name(), pose));
            break;
          }
          case v1::SceneChange::kSetFrame: {
            const v1::SceneChange::SetFrame& sf = c.set_frame();
            if (sf.name().empty() || sf.name() == "world") {
              throw InvalidArgument(f + ".set_frame.name", "expected a frame name other than 'world', got '" +
                                                               sf.name() + "'");
            }
            if (!sf.has_pose()) throw InvalidArgument(f + ".set_frame.pose", "expected the frame's world pose");
            changes.push_back(scene::SceneChange::SetFrame(sf.name(), PoseFromProto(sf.pose(), f + ".set_frame.pose")));
            break;
          }
          case v1::SceneChange::CHANGE_NOT_SET:
            throw InvalidArgument(f, "expected one of add, remove, move, attach, detach, set_frame");
        }
      }
      return SceneRegistry::Next{s.Apply(changes), current.padding()};
    });
    out.set_version(v->version());
  });
}

grpc::ServerUnaryReactor* SceneService::InsertPointCloud(grpc::CallbackServerContext* ctx,
                                                         const v1::InsertPointCloudRequest* req,
                                                         v1::InsertPointCloudResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Scene.InsertPointCloud", req, resp,
                    [this](Call& call, const v1::InsertPointCloudRequest& r, v1::InsertPointCloudResponse& out) {
    const RobotEntry& entry = state_.Robot(r.robot());
    const robot::RobotModel& robot = *entry.model;
    const std::string name = r.octree().empty() ? std::string("octomap") : r.octree();
    CheckObjectName(name, "octree");
    if (r.points_size() % 3 != 0 || r.points_size() == 0) {
      throw InvalidArgument("points", "expected 3 values (x, y, z) per point and at least one point, got " +
                                          std::to_string(r.points_size()) + " values");
    }
    double resolution = r.resolution() == 0.0 ? 0.02 : r.resolution();
    if (!(resolution >= 0.001 && resolution <= 1.0)) {
      throw InvalidArgument("resolution", "expected metres in [0.001, 1], got " + std::to_string(r.resolution()));
    }
    const double padding = r.has_self_filter_padding() ? r.self_filter_padding() : 0.02;
    if (!(padding >= 0.0 && padding < 1.0)) {
      throw InvalidArgument("self_filter_padding", "expected metres in [0, 1), got " + std::to_string(padding));
    }
    const Eigen::VectorXd state = FullStateFromProto(robot, r.robot_state(), "robot_state", robot.HomeState());
    Eigen::Isometry3d world_from_sensor;
    switch (r.sensor().frame_case()) {
      case v1::SensorPose::kWorld: world_from_sensor = PoseFromProto(r.sensor().world(), "sensor.world"); break;
      case v1::SensorPose::kLink: {
        const v1::LinkMountedSensor& l = r.sensor().link();
        const int link = FindLink(robot, l.link(), "sensor.link.link");
        robot::Kinematics kin(entry.model);
        world_from_sensor = kin.LinkPose(state, link) * OptionalPose(l.has_pose(), l.pose(), "sensor.link.pose");
        break;
      }
      case v1::SensorPose::FRAME_NOT_SET:
        throw InvalidArgument("sensor", "expected the sensor pose (world, or link)");
    }
    std::vector<Eigen::Vector3d> points;
    points.reserve(static_cast<std::size_t>(r.points_size() / 3));
    for (int i = 0; i < r.points_size() / 3; ++i) {
      const Eigen::Vector3d p(r.points(3 * i), r.points(3 * i + 1), r.points(3 * i + 2));
      RequireFinite(p, "points[" + std::to_string(i) + "]");
      points.push_back(world_from_sensor * p);
    }
    call.CheckStop();
    std::size_t on_robot = 0;
    const SceneVersionPtr v = entry.scenes->Update(r.expected_version(), [&](const SceneVersion& current) {
      const scene::ObjectPtr existing = current.scene()->FindObject(name);
      if (existing && !IsOctreeObject(*existing)) {
        throw InvalidArgument("octree", "object '" + name + "' exists and is not an octree");
      }
      if (!existing && current.scene()->FindAttached(name)) {
        throw InvalidArgument("octree", "'" + name + "' is an attached object, not an octree");
      }
      std::vector<Eigen::Vector3d> kept =
          r.keep_robot_points()
              ? points
              : collision::RemoveRobotPoints(current.World(), state, points, padding, &on_robot);
      call.CheckStop();
      out.set_points_inserted(kept.size());
      return SceneRegistry::Next{
          current.scene()->Apply({scene::SceneChange::InsertPointCloud(name, std::move(kept),
                                                                       world_from_sensor.translation(), resolution)}),
          current.padding()};
    });
    out.set_version(v->version());
    out.set_points_on_robot(on_robot);
    const scene::ObjectPtr o = v->scene()->FindObject(name);
    if (o && IsOctreeObject(*o)) out.set_occupied_voxels(o->shapes[0].geometry->octree->NumOccupied());
  });
}

grpc::ServerUnaryReactor* SceneService::ClearRegion(grpc::CallbackServerContext* ctx, const v1::ClearRegionRequest* req,
                                                    v1::ClearRegionResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Scene.ClearRegion", req, resp,
                    [this](Call& call, const v1::ClearRegionRequest& r, v1::ClearRegionResponse& out) {
    const RobotEntry& entry = state_.Robot(r.robot());
    const Eigen::Vector3d lo = VectorFromProto(r.min(), "min");
    const Eigen::Vector3d hi = VectorFromProto(r.max(), "max");
    if (!(lo.array() < hi.array()).all()) {
      throw InvalidArgument("max", "expected min < max on every axis");
    }
    std::size_t cleared = 0;
    std::vector<std::string> removed;
    // Thrown out of the update when nothing lies in the box: no new version is published.
    struct NothingToClear {};
    SceneVersionPtr v;
    try {
    v = entry.scenes->Update(r.expected_version(), [&](const SceneVersion& cur) {
      const scene::Scene& s = *cur.scene();
      std::vector<std::string> targets(r.octrees().begin(), r.octrees().end());
      for (std::size_t i = 0; i < targets.size(); ++i) {
        const scene::ObjectPtr o = s.FindObject(targets[i]);
        if (!o) throw NotFound("octrees[" + std::to_string(i) + "]: no scene object '" + targets[i] + "'");
        if (!IsOctreeObject(*o)) {
          throw InvalidArgument("octrees[" + std::to_string(i) + "]", "object '" + targets[i] + "' is not an octree");
        }
      }
      std::vector<scene::SceneChange> changes;
      for (const scene::ObjectPtr& o : s.objects()) {
        if (IsOctreeObject(*o)) {
          if (!targets.empty() && std::find(targets.begin(), targets.end(), o->name) == targets.end()) continue;
          std::size_t n = 0;
          const Eigen::Isometry3d world_from_octree = o->pose * o->shapes[0].pose;
          auto octree = o->shapes[0].geometry->octree->WithBoxCleared(world_from_octree, lo, hi, &n);
          call.CheckStop();
          if (n == 0) continue;
          cleared += n;
          auto copy = std::make_shared<scene::Object>(*o);
          copy->shapes[0].geometry = Geometry::FromOctree(octree, o->shapes[0].geometry->file);
          changes.push_back(scene::SceneChange::Remove(o->name));
          changes.push_back(scene::SceneChange::Add(copy));
        } else if (r.remove_objects()) {
          const bool inside = std::all_of(o->shapes.begin(), o->shapes.end(), [&](const scene::ObjectShape& sh) {
            Eigen::Vector3d c;
            double radius = 0.0;
            sh.geometry->BoundingSphere(&c, &radius);
            const Eigen::Vector3d w = o->pose * sh.pose * c;
            return ((w.array() - radius) >= lo.array()).all() && ((w.array() + radius) <= hi.array()).all();
          });
          if (inside) {
            removed.push_back(o->name);
            changes.push_back(scene::SceneChange::Remove(o->name));
          }
        }
      }
      if (changes.empty()) throw NothingToClear{};
      return SceneRegistry::Next{s.Apply(changes), cur.padding()};
    });
    } catch (const NothingToClear&) {
      v = entry.scenes->Current();
    }
    out.set_version(v->version());
    out.set_voxels_cleared(cleared);
    for (const std::string& n : removed) out.add_removed_objects(n);
  });
}

grpc::ServerUnaryReactor* SceneService::SetPadding(grpc::CallbackServerContext* ctx, const v1::SetPaddingRequest* req,
                                                   v1::SetPaddingResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Scene.SetPadding", req, resp,
                    [this](Call&, const v1::SetPaddingRequest& r, v1::SetPaddingResponse& out) {
    const RobotEntry& entry = state_.Robot(r.robot());
    if (!r.has_padding()) throw InvalidArgument("padding", "expected the padding to set");
    collision::CollisionParams p;
    p.planning_margin = FiniteValue(r.padding().planning_margin(), "padding.planning_margin");
    p.validation_margin = FiniteValue(r.padding().validation_margin(), "padding.validation_margin");
    if (!(p.planning_margin >= 0.0 && p.planning_margin <= 0.5)) {
      throw InvalidArgument("padding.planning_margin", "expected metres in [0, 0.5], got " + std::to_string(p.planning_margin));
    }
    if (!(p.validation_margin >= 0.0 && p.validation_margin <= p.planning_margin)) {
      throw InvalidArgument("padding.validation_margin", "expected metres in [0, planning_margin = " +
                                                             std::to_string(p.planning_margin) + "], got " +
                                                             std::to_string(p.validation_margin));
    }
    const SceneVersionPtr v = entry.scenes->Update(r.expected_version(), [&](const SceneVersion& cur) {
      // An empty change list gives the same scene as a new version, so every version has one padding.
      return SceneRegistry::Next{cur.scene()->Apply({}), p};
    });
    out.set_version(v->version());
  });
}

grpc::ServerUnaryReactor* SceneService::GetScene(grpc::CallbackServerContext* ctx, const v1::GetSceneRequest* req,
                                                 v1::GetSceneResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Scene.GetScene", req, resp,
                    [this](Call&, const v1::GetSceneRequest& r, v1::GetSceneResponse& out) {
    const RobotEntry& entry = state_.Robot(r.robot());
    const SceneVersionPtr current = entry.scenes->Current();
    SceneVersionPtr v = current;
    if (r.version() != 0) {
      try {
        v = entry.scenes->Get(r.version());
      } catch (const NotFound& e) {
        throw NotFound(std::string("version") + std::string(e.what()).substr(std::string("scene_version").size()));
      }
    }
    const scene::Scene& s = *v->scene();
    out.set_version(v->version());
    out.set_current_version(current->version());
    out.set_name(s.name());
    for (const scene::Frame& f : s.frames()) {
      if (f.name == "world") continue;
      v1::SceneFrame* pf = out.add_frames();
      pf->set_name(f.name);
      PoseToProto(f.pose, pf->mutable_pose());
    }
    for (const scene::ObjectPtr& o : s.objects()) {
      v1::CollisionObject* po = out.add_objects();
      ObjectToProto(*o, r.summary_only(), po);
      po->set_frame("world");
    }
    for (const scene::AttachedObjectPtr& a : s.attached()) {
      v1::AttachedObject* pa = out.add_attached();
      ObjectToProto(*a->object, r.summary_only(), pa->mutable_object());
      pa->set_link(a->link);
      for (const std::string& t : a->touch_links) pa->add_touch_links(t);
    }
    out.mutable_padding()->set_planning_margin(v->padding().planning_margin);
    out.mutable_padding()->set_validation_margin(v->padding().validation_margin);
    for (std::uint64_t h : entry.scenes->HeldVersions()) out.add_held_versions(h);
  });
}

grpc::ServerUnaryReactor* SceneService::GetSceneVersion(grpc::CallbackServerContext* ctx,
                                                        const v1::GetSceneVersionRequest* req,
                                                        v1::GetSceneVersionResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Scene.GetSceneVersion", req, resp,
                    [this](Call&, const v1::GetSceneVersionRequest& r, v1::GetSceneVersionResponse& out) {
    out.set_version(state_.Robot(r.robot()).scenes->Current()->version());
  });
}

}  // namespace synergos::server
