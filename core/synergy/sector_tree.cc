#include "core/synergy/sector_tree.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "core/common/check.h"
#include "core/common/error.h"

namespace synergos::synergy {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;

// φ - phi_min taken into [0, 2π).
double AzimuthOffset(double phi, double phi_min) {
  double d = std::fmod(phi - phi_min, kTwoPi);
  if (d < 0.0) d += kTwoPi;
  return d;
}

void CheckParams(const SectorTreeParams& p) { internal::CheckKdParams(p); }

Eigen::Vector2d Lower(const Sector& s) {
  return {s.rho_min, s.phi_min};
}
Eigen::Vector2d Upper(const Sector& s) {
  return {s.rho_max, s.phi_max};
}

}  // namespace

SectorTree::SectorTree(SectorTreeParts parts) : parts_(std::move(parts)) {
  const std::string f = "sector_tree";
  CheckParams(parts_.params);
  const Sector& r = parts_.root;
  if (!(std::isfinite(r.rho_min) && std::isfinite(r.rho_max) && r.rho_min >= 0.0 && r.rho_max > r.rho_min)) {
    throw InvalidArgument(f + ".root", "expected 0 <= rho_min < rho_max, got [" + std::to_string(r.rho_min) +
                                           ", " + std::to_string(r.rho_max) + "]");
  }
  if (!(std::isfinite(r.phi_min) && std::isfinite(r.phi_max) && r.phi_min >= -M_PI && r.phi_min < M_PI &&
        r.phi_max > r.phi_min && r.phi_max <= r.phi_min + kTwoPi)) {
    throw InvalidArgument(f + ".root",
                          "expected -pi <= phi_min < pi and phi_min < phi_max <= phi_min + 2 pi, got [" +
                              std::to_string(r.phi_min) + ", " + std::to_string(r.phi_max) + "]");
  }
  if (parts_.leaves.empty()) throw InvalidArgument(f + ".leaves", "expected at least one leaf, got none");
  const int m = parts_.leaves.front().dimension();
  for (size_t i = 0; i < parts_.leaves.size(); ++i) {
    const SynergyBasis& b = parts_.leaves[i];
    const std::string w = f + ".leaves[" + std::to_string(i) + "]";
    if (m < 1 || b.dimension() != m || b.axes.rows() != m || b.axes.cols() != m || b.sigma.size() != m ||
        b.covariance.rows() != m || b.covariance.cols() != m || static_cast<int>(b.kinds.size()) != m) {
      throw InvalidArgument(w, "expected an upper-body basis of dimension " + std::to_string(m) +
                                   " (mean, sigma, kinds, covariance and axes), as leaf 0");
    }
    RequireFinite(b.mean, w + ".mean");
    RequireFinite(b.axes, w + ".axes");
    RequireFinite(b.sigma, w + ".sigma");
  }
  std::vector<Eigen::VectorXd> lower, upper;
  internal::ValidateKdNodes(parts_.nodes, num_leaves(), Lower(r), Upper(r), f, &lower, &upper, &depth_);
  for (size_t i = 0; i < lower.size(); ++i)
    sectors_.push_back(Sector{lower[i](0), upper[i](0), lower[i](1), upper[i](1)});
}

Eigen::Vector2d SectorTree::Polar(const Eigen::Vector2d& base_xy) const {
  const double phi = std::atan2(base_xy.y(), base_xy.x());
  return {base_xy.norm(), parts_.root.phi_min + AzimuthOffset(phi, parts_.root.phi_min)};
}

int SectorTree::LeafIndexAt(const Eigen::Vector2d& base_xy) const {
  if (!std::isfinite(base_xy.x()) || !std::isfinite(base_xy.y())) RequireFinite(base_xy, "base_xy");
  Eigen::Vector2d p = Polar(base_xy);
  const Sector& r = parts_.root;
  if (p(1) > r.phi_max) {
    // In the root's angular gap: the nearer end, going either way round the table.
    p(1) = (p(1) - r.phi_max) <= (r.phi_min + kTwoPi - p(1)) ? r.phi_max : r.phi_min;
  }
  const TreeNode* node = &parts_.nodes.front();
  while (!node->is_leaf()) {
    node = &parts_.nodes[static_cast<size_t>(p(node->axis) < node->value ? node->left : node->right)];
  }
  return node->leaf;
}

Eigen::Vector2d BaseInTableFrame(const Eigen::Vector2d& base_xy_world,
                                 const Eigen::Vector3d& table_pose_world) {
  RequireFinite(base_xy_world, "base_xy_world");
  RequireFinite(table_pose_world, "table_pose_world");
  const double c = std::cos(table_pose_world(2)), s = std::sin(table_pose_world(2));
  const Eigen::Vector2d d = base_xy_world - table_pose_world.head<2>();
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};  // Rᵀ d
}

SectorTree BuildSectorTree(const Eigen::MatrixXd& base_positions, const Eigen::MatrixXd& upper_body,
                           const std::vector<CoordinateKind>& kinds, const SectorTreeParams& params) {
  CheckParams(params);
  const Eigen::Index count = base_positions.rows();
  if (base_positions.cols() != 2) {
    throw InvalidArgument("base_positions", "expected 2 columns (x, y in the table frame), got " +
                                                std::to_string(base_positions.cols()));
  }
  if (count < 2)
    throw InvalidArgument("base_positions", "expected at least 2 samples, got " + std::to_string(count));
  if (upper_body.rows() != count) {
    throw InvalidArgument("upper_body", "expected one configuration per base position (" +
                                            std::to_string(count) + " rows), got " +
                                            std::to_string(upper_body.rows()));
  }
  if (upper_body.cols() < 1) throw InvalidArgument("upper_body", "expected at least 1 column, got 0");
  RequireSize(static_cast<Eigen::Index>(kinds.size()), upper_body.cols(), "kinds");
  RequireFinite(base_positions, "base_positions");
  RequireFinite(upper_body, "upper_body");

  // Root azimuth range: start after the widest circular gap between the samples' azimuths.
  std::vector<double> phis(static_cast<size_t>(count));
  for (Eigen::Index i = 0; i < count; ++i)
    phis[static_cast<size_t>(i)] = std::atan2(base_positions(i, 1), base_positions(i, 0));
  std::sort(phis.begin(), phis.end());
  size_t gap_end = 0;  // index of the first azimuth after the widest gap
  double widest = phis.front() + kTwoPi - phis.back();
  for (size_t i = 1; i < phis.size(); ++i) {
    if (phis[i] - phis[i - 1] > widest) {
      widest = phis[i] - phis[i - 1];
      gap_end = i;
    }
  }
  Sector root;
  const double span = kTwoPi - widest;
  // NOTE: the margins keep a degenerate range (all samples on one circle or one ray) non-empty.
  const double phi_margin = 1e-9;
  root.phi_min = phis[gap_end] - phi_margin;
  if (root.phi_min < -M_PI) root.phi_min += kTwoPi;
  root.phi_max = root.phi_min + std::min(kTwoPi, span + 2.0 * phi_margin);

  Eigen::MatrixXd coords(count, 2);
  for (Eigen::Index i = 0; i < count; ++i) {
    const double phi = std::atan2(base_positions(i, 1), base_positions(i, 0));
    coords(i, 0) = base_positions.row(i).norm();
    coords(i, 1) = root.phi_min + AzimuthOffset(phi, root.phi_min);
  }
  const double rho_lo = coords.col(0).minCoeff(), rho_hi = coords.col(0).maxCoeff();
  const double rho_margin = 1e-9 * std::max(1.0, rho_hi);
  root.rho_min = std::max(0.0, rho_lo - rho_margin);
  root.rho_max = rho_hi + rho_margin;

  internal::KdPartitionParams kd{params.min_samples, params.max_aspect_ratio, params.candidates_per_axis,
                                 params.max_depth};
  internal::KdPartition partition =
      internal::BuildKdPartition(coords, upper_body, kinds, Lower(root), Upper(root), kd);
  SectorTreeParts parts;
  parts.root = root;
  parts.nodes = std::move(partition.nodes);
  parts.leaves = std::move(partition.leaves);
  parts.params = params;
  return SectorTree(std::move(parts));
}

}  // namespace synergos::synergy
