#pragma once
// Cartesian sector tree (thesis Section 5.1.2, Algorithm 11): the plane around a table is split into
// annular sectors (ρ, φ of the robot base position in the table frame) whose upper-body synergies
// differ; each leaf sector holds the zero-order basis of the upper-body configurations θ recorded
// with the base inside it, from which the planner takes B_k(χ) (Algorithm 12, line 3).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/synergy/basis.h"
#include "core/synergy/synergy_tree.h"

namespace synergos::synergy {

struct SectorTreeParams {
  /// Minimum samples in each child sector (Section 5.1.2: 5000). >= 2.
  int min_samples = 5000;
  /// Longest over shortest side of a child sector, in the ρ-φ space with each side divided by the
  /// root sector's side (Δρ / Δρ_root, Δφ / Δφ_root), as for the synergy tree. >= 1. Default 5.
  double max_aspect_ratio = 5.0;
  /// Radii and azimuths evaluated per node, evenly spaced strictly inside the sector. >= 1.
  int candidates_per_axis = 31;
  /// Depth limit (root: 0); the thesis has none. >= 0. Default 24.
  int max_depth = 24;
};

/// Axis of a sector split: TreeNode::axis 0 splits by radius ρ (m), 1 by azimuth φ (rad).
enum class SectorAxis { kRho = 0, kPhi = 1 };

/// An annular sector ρ ∈ [rho_min, rho_max], φ ∈ [phi_min, phi_max] (φ in the root's unwrapped
/// range, so phi_max may exceed π).
struct Sector {
  double rho_min = 0.0, rho_max = 0.0;  ///< m
  double phi_min = 0.0, phi_max = 0.0;  ///< rad
};

struct SectorTreeParts {
  Sector root;                       ///< the sector of all samples; phi_min in [-π, π)
  std::vector<TreeNode> nodes;       ///< nodes[0] is the root; pre-order; axis as SectorAxis
  std::vector<SynergyBasis> leaves;  ///< upper-body zero-order bases, all of one dimension
  SectorTreeParams params;           ///< how the tree was built
};

/// Polar coordinates of a base position (x, y) in the table frame: ρ = |(x, y)|, φ = atan2(y, x)
/// unwrapped into [root.phi_min, root.phi_min + 2π).
///
/// Lookup of a position outside the root sector returns the closest sector in the ρ-φ space: ρ is
/// clamped to the root's range and an azimuth in the root's angular gap goes to the nearer of its
/// two ends, after which, as for the synergy tree, the descent reaches the closest leaf.
class SectorTree {
 public:
  /// @throws InvalidArgument (field "sector_tree.<part>") on inconsistent parts.
  explicit SectorTree(SectorTreeParts parts);

  const SectorTreeParts& parts() const { return parts_; }
  int num_leaves() const { return static_cast<int>(parts_.leaves.size()); }
  int dimension() const { return parts_.leaves.front().dimension(); }  ///< upper-body coordinates
  int depth() const { return depth_; }

  /// (ρ, φ) of a base position in the table frame, φ unwrapped into the root's range.
  Eigen::Vector2d Polar(const Eigen::Vector2d& base_xy) const;
  /// Leaf sector of a base position (x, y) in the table frame, m. Does not allocate.
  /// @throws InvalidArgument (field "base_xy") on NaN.
  int LeafIndexAt(const Eigen::Vector2d& base_xy) const;
  const SynergyBasis& LeafBasis(int leaf) const { return parts_.leaves.at(static_cast<size_t>(leaf)); }
  /// LeafBasis(LeafIndexAt(base_xy)).
  const SynergyBasis& BasisAt(const Eigen::Vector2d& base_xy) const {
    return LeafBasis(LeafIndexAt(base_xy));
  }
  const Sector& LeafSector(int leaf) const { return sectors_.at(static_cast<size_t>(leaf)); }

 private:
  SectorTreeParts parts_;
  std::vector<Sector> sectors_;
  int depth_ = 0;
};

/// The base position in the table frame from world coordinates: table pose (x, y, yaw) in the world,
/// base (x, y) in the world, m and rad.
Eigen::Vector2d BaseInTableFrame(const Eigen::Vector2d& base_xy_world,
                                 const Eigen::Vector3d& table_pose_world);

/// Algorithm 11: at each sector, the radius ρ* and the azimuth φ* minimising
/// f = max(L(Q, Q⁻), L(Q, Q⁺)) (L: task likeness of the upper-body zero-order bases, Eq 3.14-3.17)
/// among valid partitions; the better of the two splits the sector, and with neither valid it is a
/// leaf. Q⁻_ρ holds ρ <= split, hence "< split" up to a tie of measure zero; Q⁻_φ the azimuths below
/// φ, which equals the thesis's y <= x tan φ on the table's front half-plane.
/// `base_positions`: M x 2 (x, y) in the table frame, m; `upper_body`: M x m configurations θ
/// (angle-adjusted, Eq 3.13), row-aligned; `kinds`: m entries. The root sector spans the samples'
/// radii and the shortest azimuth interval holding every sample (it starts after the widest
/// angular gap between samples).
/// @throws InvalidArgument naming "base_positions", "upper_body", "kinds" or "params".
SectorTree BuildSectorTree(const Eigen::MatrixXd& base_positions, const Eigen::MatrixXd& upper_body,
                           const std::vector<CoordinateKind>& kinds, const SectorTreeParams& params = {});

}  // namespace synergos::synergy
