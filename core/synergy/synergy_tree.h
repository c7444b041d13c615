#pragma once
// Synergy tree T_KD (thesis Section 4.4.1, Algorithm 8, Eq 4.10): a kd partition of the synergy box
// B_k into synergy cells whose first-order synergies differ, and the vector field of desired
// velocities those cells define (Section 4.4.1, last paragraph; used by Eq 4.11 and Algorithm 10).

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "core/common/error.h"

#include "core/synergy/basis.h"
#include "core/synergy/box.h"
#include "core/synergy/human_likeness.h"
#include "core/synergy/vector_field.h"

namespace synergos::synergy {

/// One node of a kd-tree, stored in depth-first pre-order (node, left subtree, right subtree).
/// Inner nodes: samples (and queries) whose coordinate along `axis` is < `value` go to `left`,
/// the others to `right`. Leaves: `leaf` indexes the tree's leaf bases; axis/left/right are -1.
struct TreeNode {
  int axis = -1;
  double value = 0.0;
  int left = -1;
  int right = -1;
  int leaf = -1;
  bool is_leaf() const { return leaf >= 0; }
};

struct SynergyTreeParams {
  /// Minimum samples in each child cell for a partition to be valid (Section 4.4.1: 100). >= 2.
  int min_samples = 100;
  /// A child cell is valid when its longest side is at most this times its shortest, sides measured
  /// in box coordinates divided by the root box's side on the same axis, over the k axes of B_k
  /// (Section 4.4.1: 1:5; docs/synergy-deviations.md explains the normalisation). >= 1.
  double max_aspect_ratio = 5.0;
  /// Hyperplanes evaluated per axis at each node, evenly spaced strictly inside the cell (the
  /// odd default includes the cell's midpoint). Resolution of the split: cell side / (count + 1).
  /// >= 1. Default 31.
  int candidates_per_axis = 31;
  /// Depth limit (root: 0). The thesis has none; min_samples and the aspect ratio bound the depth
  /// anyway. >= 0. Default 24.
  int max_depth = 24;
  /// p, the number of first-order synergies spanning the desired velocities, is the smallest whose
  /// accumulated variance reaches this fraction (Section 4.4.2: 95 %). In (0, 1]. Default 0.95.
  double velocity_variance = 0.95;
};

/// Everything a synergy tree is made of; what storage writes and reads.
struct SynergyTreeParts {
  Eigen::VectorXd origin;            ///< μ of the zero-order basis, n (joint units)
  Eigen::MatrixXd axes;              ///< U_k, n x k, orthonormal columns
  Eigen::VectorXd half_sides;        ///< λσ_j, k, > 0: the root cell is [-half_sides, half_sides]
  std::vector<TreeNode> nodes;       ///< nodes[0] is the root; pre-order
  std::vector<SynergyBasis> leaves;  ///< first-order bases (velocity units, all kLinear), n-dim
  SynergyTreeParams params;          ///< how the tree was built
};

/// The synergy tree. Implements FirstOrderField (the basis of the cell of q, Section 3.2.2's
/// FoSBASIS) and VectorField (Section 4.4.1: desired velocities from the first p first-order
/// synergies of the cell of q). A q outside B is given the closest cell: the kd cells tile B_k's
/// projection, every split lies strictly inside the root box, so descending with the unclamped
/// box coordinates reaches the cell that contains the projection of q clamped to B_k, which is the
/// cell closest to q.
///
/// Direction of the field (eigenvector signs are arbitrary): each of the first p synergies u_i is
/// oriented along the cell's mean velocity μ̇ (s_i = sign(u_iᵀμ̇)), keeping the basis sign rule when
/// |u_iᵀμ̇| <= 1e-9 (|μ̇| + σ_1); At(q) = Σ_{i<p} s_i σ_i u_i (rad/s). The planner reverses it for
/// the goal tree (Algorithm 10, lines 5-6). Immutable after construction: safe to share between
/// threads.
class SynergyTree : public FirstOrderField, public VectorField {
 public:
  /// @throws InvalidArgument (field "synergy_tree.<part>") when sizes disagree, values are not
  /// finite, the node array is not a pre-order tree over all leaves, or a split lies outside its
  /// cell.
  explicit SynergyTree(SynergyTreeParts parts);

  const SynergyTreeParts& parts() const { return parts_; }
  int dimension() const { return static_cast<int>(parts_.origin.size()); }          ///< n
  int box_dimension() const { return static_cast<int>(parts_.half_sides.size()); }  ///< k
  int num_leaves() const { return static_cast<int>(parts_.leaves.size()); }
  int depth() const { return depth_; }  ///< longest root-to-leaf path, in edges

  /// Index of the synergy cell of q (the closest cell when q is outside B). Does not allocate.
  /// @throws InvalidArgument (field "q") on a size other than n.
  int LeafIndexAt(const Eigen::VectorXd& q) const;
  const SynergyBasis& LeafBasis(int leaf) const { return parts_.leaves.at(static_cast<size_t>(leaf)); }
  /// Cell bounds of a leaf in box coordinates z = U_kᵀ(q - μ), k values each.
  const Eigen::VectorXd& LeafLower(int leaf) const { return lower_.at(static_cast<size_t>(leaf)); }
  const Eigen::VectorXd& LeafUpper(int leaf) const { return upper_.at(static_cast<size_t>(leaf)); }
  /// Longest over shortest side of the leaf cell, sides divided by the root's (1 for k <= 1).
  double LeafAspectRatio(int leaf) const;
  /// p of the leaf: the number of first-order synergies spanning its desired velocities.
  int LeafFieldRank(int leaf) const { return field_rank_.at(static_cast<size_t>(leaf)); }

  /// FirstOrderField: never nullptr (every q has a closest cell). @throws as LeafIndexAt.
  const SynergyBasis* BasisAt(const Eigen::VectorXd& q) const override;
  /// VectorField: the desired velocity at q (see the class comment). @throws as LeafIndexAt.
  Eigen::VectorXd At(const Eigen::VectorXd& q) const override;
  /// The thesis's random choice in the span of the first p synergies (Section 4.4.1): Σ g_i σ_i u_i
  /// with g_i ~ N(0, 1) drawn from `rng`, flipped when needed so that it does not point against
  /// At(q). @throws as LeafIndexAt.
  Eigen::VectorXd SampleVelocity(const Eigen::VectorXd& q, std::mt19937_64& rng) const;

 private:
  SynergyTreeParts parts_;
  std::vector<Eigen::VectorXd> lower_, upper_;  // per leaf, box coordinates
  std::vector<Eigen::MatrixXd> oriented_;       // per leaf: s_i σ_i u_i, n x p
  std::vector<Eigen::VectorXd> field_;          // per leaf: At() value
  std::vector<int> field_rank_;                 // per leaf: p
  int depth_ = 0;
};

/// Algorithm 8 (SYNERGYTREE) with the objective of Eq 4.10, f = max(L(¹S_P, ¹S_L), L(¹S_P, ¹S_R)),
/// L the task likeness of first-order bases (Eq 3.14-3.17). At each cell, the best valid
/// hyperplane normal to each axis of B_k is found, the axes are sorted by their f, and the cell is
/// split by the first (lowest f); with no valid hyperplane the cell becomes a leaf with the
/// first-order basis of its velocities.
/// `configurations` and `velocities`: M x n, row i of one is the velocity at row i of the other
/// (EstimateVelocities per recording, rows of several recordings stacked). `box`: B_k of the
/// zero-order basis of the same configurations. Every sample takes part; samples outside B fall
/// into the boundary cells, as queries do.
/// @throws InvalidArgument naming "configurations", "velocities", "box" or "params".
SynergyTree BuildSynergyTree(const Eigen::MatrixXd& configurations, const Eigen::MatrixXd& velocities,
                             const SynergyBox& box, const SynergyTreeParams& params = {});

namespace internal {
// Shared by the synergy tree and the sector tree.

/// Checks the kd-partition fields common to SynergyTreeParams and SectorTreeParams.
/// @throws InvalidArgument naming "params.<field>".
template <typename Params>
void CheckKdParams(const Params& p) {
  if (p.min_samples < 2) {
    throw InvalidArgument("params.min_samples", "expected >= 2, got " + std::to_string(p.min_samples));
  }
  if (!(p.max_aspect_ratio >= 1.0)) {
    throw InvalidArgument("params.max_aspect_ratio", "expected >= 1, got " + std::to_string(p.max_aspect_ratio));
  }
  if (p.candidates_per_axis < 1) {
    throw InvalidArgument("params.candidates_per_axis",
                          "expected >= 1, got " + std::to_string(p.candidates_per_axis));
  }
  if (p.max_depth < 0) {
    throw InvalidArgument("params.max_depth", "expected >= 0, got " + std::to_string(p.max_depth));
  }
}

/// Longest over shortest of (upper - lower) ./ root_side.
double NormalisedAspectRatio(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                             const Eigen::VectorXd& root_side);

struct KdPartitionParams {
  int min_samples = 100;
  double max_aspect_ratio = 5.0;
  int candidates_per_axis = 31;
  int max_depth = 24;
};

struct KdPartition {
  std::vector<TreeNode> nodes;
  std::vector<SynergyBasis> leaves;
};

/// Recursive partition of samples (Algorithm 8 / Algorithm 11): `coords` (M x d) place each sample
/// in the cell [root_lower, root_upper] (samples outside it belong to the boundary cells); the
/// objective of a split is max(L(P, L), L(P, R)) over bases of `values` (M x m, with `kinds`);
/// leaves hold ComputeBasis of their values.
KdPartition BuildKdPartition(const Eigen::MatrixXd& coords, const Eigen::MatrixXd& values,
                             const std::vector<CoordinateKind>& kinds, const Eigen::VectorXd& root_lower,
                             const Eigen::VectorXd& root_upper, const KdPartitionParams& params);

/// Checks that `nodes` is a pre-order kd-tree whose leaves are 0..num_leaves-1, each once, with axes
/// < d and finite split values strictly inside their cells; fills the leaf cells and the depth.
/// @throws InvalidArgument (field) otherwise.
void ValidateKdNodes(const std::vector<TreeNode>& nodes, int num_leaves, const Eigen::VectorXd& root_lower,
                     const Eigen::VectorXd& root_upper, const std::string& field,
                     std::vector<Eigen::VectorXd>* leaf_lower, std::vector<Eigen::VectorXd>* leaf_upper,
                     int* depth);
}  // namespace internal

}  // namespace synergos::synergy
