#include "core/scene/geometry.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/common/check.h"
#include "core/common/error.h"

namespace synergos::scene {

std::shared_ptr<const TriangleMesh> LoadMesh(const std::string& path, const Eigen::Vector3d& scale,
                                             const std::string& field) {
  RequireFinite(scale, field + ".scale");
  Assimp::Importer importer;
  // NOTE: no aiProcess_JoinIdenticalVertices: collision only needs triangles, and STL files
  // would otherwise pay a vertex hash per triangle corner.
  const aiScene* ai = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_SortByPType);
  if (ai == nullptr) {
    throw InvalidArgument(field, "cannot read mesh file '" + path + "': " + importer.GetErrorString());
  }
  auto mesh = std::make_shared<TriangleMesh>();
  for (unsigned m = 0; m < ai->mNumMeshes; ++m) {
    const aiMesh* am = ai->mMeshes[m];
    const int offset = static_cast<int>(mesh->vertices.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      mesh->vertices.emplace_back(p.x * scale.x(), p.y * scale.y(), p.z * scale.z());
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no volume
      mesh->triangles.emplace_back(offset + static_cast<int>(face.mIndices[0]),
                                   offset + static_cast<int>(face.mIndices[1]),
                                   offset + static_cast<int>(face.mIndices[2]));
    }
  }
  if (mesh->triangles.empty()) {
    throw InvalidArgument(field, "mesh file '" + path + "' holds no triangles");
  }
  for (const auto& v : mesh->vertices) RequireFinite(v, field + " (vertices of '" + path + "')");
  return mesh;
}

// ---- Octree ------------------------------------------------------------------------------------

Octree::Octree(std::shared_ptr<const octomap::OcTree> tree) : tree_(std::move(tree)) {}

std::shared_ptr<const Octree> Octree::Load(const std::string& path, const std::string& field) {
  std::ifstream probe(path, std::ios::binary);
  if (!probe) throw InvalidArgument(field, "cannot open octree file '" + path + "'");
  probe.close();
  std::shared_ptr<octomap::OcTree> tree;
  const bool binary = path.size() >= 3 && path.compare(path.size() - 3, 3, ".bt") == 0;
  if (binary) {
    tree = std::make_shared<octomap::OcTree>(0.1);
    if (!tree->readBinary(path)) {
      throw InvalidArgument(field, "octree file '" + path + "' is not a binary OctoMap (.bt)");
    }
  } else {
    std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(path));
    auto* as_tree = dynamic_cast<octomap::OcTree*>(any.get());
    if (as_tree == nullptr) {
      throw InvalidArgument(field, "octree file '" + path + "' is not an OctoMap OcTree (.ot)");
    }
    any.release();
    tree.reset(as_tree);
  }
  return std::make_shared<Octree>(std::move(tree));
}

std::shared_ptr<const Octree> Octree::Empty(double resolution) {
  if (!(std::isfinite(resolution) && resolution > 0)) {
    throw InvalidArgument("resolution", "expected a positive octree resolution in metres, got " +
                                            std::to_string(resolution));
  }
  return std::make_shared<Octree>(std::make_shared<octomap::OcTree>(resolution));
}

std::shared_ptr<const Octree> Octree::FromPointCloud(const std::vector<Eigen::Vector3d>& points,
                                                     const Eigen::Vector3d& sensor_origin,
                                                     double resolution) {
  return Empty(resolution)->WithPointCloud(points, sensor_origin);
}

std::shared_ptr<const Octree> Octree::WithPointCloud(const std::vector<Eigen::Vector3d>& points,
                                                     const Eigen::Vector3d& sensor_origin,
                                                     double max_range) const {
  RequireFinite(sensor_origin, "sensor_origin");
  octomap::Pointcloud cloud;
  cloud.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    RequireFinite(points[i], "points[" + std::to_string(i) + "]");
    cloud.push_back(static_cast<float>(points[i].x()), static_cast<float>(points[i].y()),
                    static_cast<float>(points[i].z()));
  }
  auto copy = std::make_shared<octomap::OcTree>(*tree_);
  copy->insertPointCloud(cloud,
                         octomap::point3d(static_cast<float>(sensor_origin.x()),
                                          static_cast<float>(sensor_origin.y()),
                                          static_cast<float>(sensor_origin.z())),
                         max_range);
  copy->updateInnerOccupancy();
  return std::make_shared<Octree>(std::move(copy));
}

std::shared_ptr<const Octree> Octree::WithBoxCleared(const Eigen::Isometry3d& world_from_octree,
                                                     const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                                     std::size_t* cleared) const {
  const octomap::OcTree& source = *tree_;
  auto copy = std::make_shared<octomap::OcTree>(source);
  const double res = copy->getResolution();
  const float free_value = copy->getClampingThresMinLog();
  std::vector<octomap::point3d> to_clear;
  auto inside = [&](const Eigen::Vector3d& local) {
    const Eigen::Vector3d w = world_from_octree * local;
    return (w.array() >= lo.array()).all() && (w.array() <= hi.array()).all();
  };
  for (auto it = source.begin_leafs(); it != source.end_leafs(); ++it) {
    if (!source.isNodeOccupied(*it)) continue;
    const double size = it.getSize();
    const octomap::point3d c = it.getCoordinate();
    if (size <= res * 1.5) {
      if (inside(Eigen::Vector3d(c.x(), c.y(), c.z()))) to_clear.push_back(c);
      continue;
    }
    // A pruned leaf spanning several voxels: visit its finest voxels.
    const int n = static_cast<int>(std::lround(size / res));
    const double start = -0.5 * size + 0.5 * res;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        for (int k = 0; k < n; ++k) {
          const Eigen::Vector3d p(c.x() + start + i * res, c.y() + start + j * res, c.z() + start + k * res);
          if (inside(p)) to_clear.emplace_back(p.x(), p.y(), p.z());
        }
      }
    }
  }
  for (const octomap::point3d& p : to_clear) copy->setNodeValue(p, free_value, true);
  copy->updateInnerOccupancy();
  copy->prune();
  if (cleared) *cleared = to_clear.size();
  return std::make_shared<Octree>(std::move(copy));
}

double Octree::resolution() const { return tree_->getResolution(); }

std::size_t Octree::NumOccupied() const {
  std::size_t n = 0;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    if (tree_->isNodeOccupied(*it)) ++n;
  }
  return n;
}

bool Octree::IsOccupied(const Eigen::Vector3d& point) const {
  const octomap::OcTreeNode* node = tree_->search(point.x(), point.y(), point.z());
  return node != nullptr && tree_->isNodeOccupied(node);
}

// ---- Geometry ----------------------------------------------------------------------------------

const char* GeometryTypeName(GeometryType type) {
  switch (type) {
    case GeometryType::kBox: return "box";
    case GeometryType::kSphere: return "sphere";
    case GeometryType::kCylinder: return "cylinder";
    case GeometryType::kCapsule: return "capsule";
    case GeometryType::kMesh: return "mesh";
    case GeometryType::kOctree: return "octree";
  }
  return "unknown";
}

std::shared_ptr<const Geometry> Geometry::Box(const Eigen::Vector3d& size) {
  auto g = std::make_shared<Geometry>();
  g->type = GeometryType::kBox;
  g->size = size;
  return g;
}
std::shared_ptr<const Geometry> Geometry::Sphere(double radius) {
  auto g = std::make_shared<Geometry>();
  g->type = GeometryType::kSphere;
  g->radius = radius;
  return g;
}
std::shared_ptr<const Geometry> Geometry::Cylinder(double radius, double length) {
  auto g = std::make_shared<Geometry>();
  g->type = GeometryType::kCylinder;
  g->radius = radius;
  g->length = length;
  return g;
}
std::shared_ptr<const Geometry> Geometry::Capsule(double radius, double length) {
  auto g = std::make_shared<Geometry>();
  g->type = GeometryType::kCapsule;
  g->radius = radius;
  g->length = length;
  return g;
}
std::shared_ptr<const Geometry> Geometry::Mesh(std::shared_ptr<const TriangleMesh> mesh,
                                               std::string file) {
  auto g = std::make_shared<Geometry>();
  g->type = GeometryType::kMesh;
  g->mesh = std::move(mesh);
  g->file = std::move(file);
  return g;
}
std::shared_ptr<const Geometry> Geometry::FromOctree(std::shared_ptr<const Octree> octree,
                                                     std::string file) {
  auto g = std::make_shared<Geometry>();
  g->type = GeometryType::kOctree;
  g->octree = std::move(octree);
  g->file = std::move(file);
  return g;
}

void Geometry::BoundingSphere(Eigen::Vector3d* center, double* radius) const {
  *center = Eigen::Vector3d::Zero();
  switch (type) {
    case GeometryType::kBox: *radius = 0.5 * size.norm(); return;
    case GeometryType::kSphere: *radius = this->radius; return;
    case GeometryType::kCylinder:
      *radius = std::hypot(this->radius, 0.5 * length);
      return;
    case GeometryType::kCapsule: *radius = this->radius + 0.5 * length; return;
    case GeometryType::kMesh: {
      Eigen::AlignedBox3d box;
      for (const auto& v : mesh->vertices) box.extend(v);
      *center = box.center();
      double r = 0;
      for (const auto& v : mesh->vertices) r = std::max(r, (v - *center).norm());
      *radius = r;
      return;
    }
    case GeometryType::kOctree: {
      const octomap::OcTree& t = *octree->tree();
      Eigen::AlignedBox3d box;
      for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) {
        if (!t.isNodeOccupied(*it)) continue;
        const double h = 0.5 * it.getSize();
        const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
        box.extend(c - Eigen::Vector3d::Constant(h));
        box.extend(c + Eigen::Vector3d::Constant(h));
      }
      if (box.isEmpty()) {
        *radius = 0.0;
        return;
      }
      *center = box.center();
      *radius = 0.5 * box.diagonal().norm();
      return;
    }
  }
  *radius = 0.0;
}

}  // namespace synergos::scene
