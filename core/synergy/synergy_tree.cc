#include "core/synergy/synergy_tree.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "core/common/check.h"
#include "core/common/error.h"
#include "core/synergy/likeness.h"

namespace synergos::synergy {
namespace internal {
namespace {

struct Candidate {
  int axis = -1;
  double value = 0.0;
  double objective = std::numeric_limits<double>::infinity();
  int num_left = 0;
};

class KdBuilder {
 public:
  KdBuilder(const Eigen::MatrixXd& coords, const Eigen::MatrixXd& values,
            const std::vector<CoordinateKind>& kinds, const Eigen::VectorXd& root_lower,
            const Eigen::VectorXd& root_upper, const KdPartitionParams& params)
      : coords_(coords),
        values_(values),
        kinds_(kinds),
        root_side_(root_upper - root_lower),
        params_(params) {}

  void Build(std::vector<int> cell, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, int depth) {
    const int node_index = static_cast<int>(out_.nodes.size());
    out_.nodes.emplace_back();
    const int count = static_cast<int>(cell.size());
    if (depth < params_.max_depth && count >= 2 * params_.min_samples && coords_.cols() > 0) {
      // Algorithm 8 lines 1-2: best hyperplane per axis, sorted by f (Eq 4.10); line 3-4: the first
      // valid one. Candidates are searched among valid hyperplanes only, so the first is taken.
      std::vector<Candidate> best = BestPerAxis(cell, lower, upper);
      std::stable_sort(best.begin(), best.end(),
                       [](const Candidate& a, const Candidate& b) { return a.objective < b.objective; });
      if (!best.empty() && std::isfinite(best.front().objective)) {
        const Candidate& c = best.front();
        std::vector<int> left, right;
        left.reserve(static_cast<size_t>(c.num_left));
        right.reserve(cell.size() - static_cast<size_t>(c.num_left));
        for (int i : cell) (coords_(i, c.axis) < c.value ? left : right).push_back(i);
        std::vector<int>().swap(cell);
        Eigen::VectorXd left_upper = upper, right_lower = lower;
        left_upper(c.axis) = c.value;
        right_lower(c.axis) = c.value;
        out_.nodes[static_cast<size_t>(node_index)].axis = c.axis;
        out_.nodes[static_cast<size_t>(node_index)].value = c.value;
        out_.nodes[static_cast<size_t>(node_index)].left = static_cast<int>(out_.nodes.size());
        Build(std::move(left), lower, left_upper, depth + 1);  // Algorithm 8 line 7
        out_.nodes[static_cast<size_t>(node_index)].right = static_cast<int>(out_.nodes.size());
        Build(std::move(right), right_lower, upper, depth + 1);
        return;
      }
    }
    // Algorithm 8 line 9: a leaf holds the synergies of its samples.
    Eigen::MatrixXd rows(count, values_.cols());
    for (int r = 0; r < count; ++r) rows.row(r) = values_.row(cell[static_cast<size_t>(r)]);
    out_.nodes[static_cast<size_t>(node_index)].leaf = static_cast<int>(out_.leaves.size());
    out_.leaves.push_back(ComputeBasis(rows, kinds_));
  }

  KdPartition Take() { return std::move(out_); }

 private:
  std::vector<Candidate> BestPerAxis(const std::vector<int>& cell, const Eigen::VectorXd& lower,
                                     const Eigen::VectorXd& upper) const {
    const int count = static_cast<int>(cell.size());
    const Eigen::Index m = values_.cols();
    // Parent moments, shifted by the parent mean (conditioning of Σ from sums of outer products).
    Eigen::MatrixXd cell_values(count, m);
    for (int r = 0; r < count; ++r) cell_values.row(r) = values_.row(cell[static_cast<size_t>(r)]);
    const Eigen::VectorXd shift = cell_values.colwise().mean().transpose();
    cell_values.rowwise() -= shift.transpose();
    const Eigen::VectorXd total_sum = cell_values.colwise().sum().transpose();
    Eigen::MatrixXd total_outer = Eigen::MatrixXd::Zero(m, m);
    total_outer.selfadjointView<Eigen::Lower>().rankUpdate(cell_values.transpose());
    const SynergyBasis parent = BasisFromMoments(shift, count, total_sum, total_outer, kinds_, false);

    std::vector<Candidate> best;
    std::vector<std::pair<double, int>> order(static_cast<size_t>(count));
    Eigen::MatrixXd sorted(count, m);
    for (Eigen::Index axis = 0; axis < coords_.cols(); ++axis) {
      for (int r = 0; r < count; ++r)
        order[static_cast<size_t>(r)] = {coords_(cell[static_cast<size_t>(r)], axis), r};
      std::sort(order.begin(), order.end());  // (value, row) pairs: deterministic on ties
      for (int r = 0; r < count; ++r) sorted.row(r) = cell_values.row(order[static_cast<size_t>(r)].second);

      Candidate axis_best;
      Eigen::VectorXd left_sum = Eigen::VectorXd::Zero(m);
      Eigen::MatrixXd left_outer = Eigen::MatrixXd::Zero(m, m);
      int accumulated = 0;
      const int candidates = params_.candidates_per_axis;
      for (int c = 1; c <= candidates; ++c) {
        const double value = lower(axis) + (upper(axis) - lower(axis)) * c / (candidates + 1.0);
        const int num_left = static_cast<int>(
            std::lower_bound(order.begin(), order.end(), std::make_pair(value, -1)) - order.begin());
        if (num_left < params_.min_samples || count - num_left < params_.min_samples) continue;
        Eigen::VectorXd left_upper = upper, right_lower = lower;
        left_upper(axis) = value;
        right_lower(axis) = value;
        if (NormalisedAspectRatio(lower, left_upper, root_side_) > params_.max_aspect_ratio ||
            NormalisedAspectRatio(right_lower, upper, root_side_) > params_.max_aspect_ratio) {
          continue;
        }
        if (num_left > accumulated) {
          const auto block = sorted.middleRows(accumulated, num_left - accumulated);
          left_sum += block.colwise().sum().transpose();
          left_outer.selfadjointView<Eigen::Lower>().rankUpdate(block.transpose());
          accumulated = num_left;
        }
        const SynergyBasis left = BasisFromMoments(shift, num_left, left_sum, left_outer, kinds_, false);
        const SynergyBasis right = BasisFromMoments(shift, count - num_left, total_sum - left_sum,
                                                total_outer - left_outer, kinds_, false);
        // Eq 4.10: f = max(L(P, L), L(P, R)).
        const double f = std::max(TaskLikeness(parent, left), TaskLikeness(parent, right));
        if (std::isfinite(f) && f < axis_best.objective)
          axis_best = Candidate{static_cast<int>(axis), value, f, num_left};
      }
      if (axis_best.axis >= 0) best.push_back(axis_best);
    }
    return best;
  }

  const Eigen::MatrixXd& coords_;
  const Eigen::MatrixXd& values_;
  const std::vector<CoordinateKind>& kinds_;
  const Eigen::VectorXd root_side_;
  const KdPartitionParams params_;
  KdPartition out_;
};

}  // namespace

double NormalisedAspectRatio(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                             const Eigen::VectorXd& root_side) {
  if (lower.size() <= 1) return 1.0;
  const Eigen::ArrayXd sides = (upper - lower).array() / root_side.array();
  return sides.maxCoeff() / sides.minCoeff();
}

KdPartition BuildKdPartition(const Eigen::MatrixXd& coords, const Eigen::MatrixXd& values,
                             const std::vector<CoordinateKind>& kinds, const Eigen::VectorXd& root_lower,
                             const Eigen::VectorXd& root_upper, const KdPartitionParams& params) {
  KdBuilder builder(coords, values, kinds, root_lower, root_upper, params);
  std::vector<int> all(static_cast<size_t>(coords.rows()));
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  builder.Build(std::move(all), root_lower, root_upper, 0);
  return builder.Take();
}

void ValidateKdNodes(const std::vector<TreeNode>& nodes, int num_leaves, const Eigen::VectorXd& root_lower,
                     const Eigen::VectorXd& root_upper, const std::string& field,
                     std::vector<Eigen::VectorXd>* leaf_lower, std::vector<Eigen::VectorXd>* leaf_upper,
                     int* depth) {
  if (nodes.empty()) throw InvalidArgument(field + ".nodes", "expected at least the root node, got none");
  leaf_lower->assign(static_cast<size_t>(num_leaves), Eigen::VectorXd());
  leaf_upper->assign(static_cast<size_t>(num_leaves), Eigen::VectorXd());
  std::vector<bool> seen(static_cast<size_t>(num_leaves), false);
  *depth = 0;
  size_t next = 0;  // pre-order: the next node visited must be the next in the array
  struct Frame {
    int node;
    Eigen::VectorXd lower, upper;
    int depth;
  };
  std::vector<Frame> stack{{0, root_lower, root_upper, 0}};
  while (!stack.empty()) {
    Frame f = std::move(stack.back());
    stack.pop_back();
    const std::string where = field + ".nodes[" + std::to_string(f.node) + "]";
    if (f.node != static_cast<int>(next)) {
      throw InvalidArgument(where, "expected nodes in depth-first pre-order: node " + std::to_string(next) +
                                       " should come here, the tree links to " + std::to_string(f.node));
    }
    ++next;
    const TreeNode& node = nodes[static_cast<size_t>(f.node)];
    *depth = std::max(*depth, f.depth);
    if (node.is_leaf()) {
      if (node.leaf >= num_leaves || seen[static_cast<size_t>(node.leaf)]) {
        throw InvalidArgument(where, "expected a leaf index in [0, " + std::to_string(num_leaves) +
                                         ") used once, got " + std::to_string(node.leaf));
      }
      seen[static_cast<size_t>(node.leaf)] = true;
      (*leaf_lower)[static_cast<size_t>(node.leaf)] = f.lower;
      (*leaf_upper)[static_cast<size_t>(node.leaf)] = f.upper;
      continue;
    }
    if (node.axis < 0 || node.axis >= root_lower.size()) {
      throw InvalidArgument(where, "expected a split axis in [0, " + std::to_string(root_lower.size()) +
                                       "), got " + std::to_string(node.axis));
    }
    if (!(node.value > f.lower(node.axis) && node.value < f.upper(node.axis))) {
      throw InvalidArgument(
          where, "expected the split value strictly inside its cell (" + std::to_string(f.lower(node.axis)) +
                     ", " + std::to_string(f.upper(node.axis)) + "), got " + std::to_string(node.value));
    }
    if (node.left <= f.node || node.right <= node.left || node.right >= static_cast<int>(nodes.size())) {
      throw InvalidArgument(where, "expected children indices after the node and in range, got left " +
                                       std::to_string(node.left) + ", right " + std::to_string(node.right));
    }
    Eigen::VectorXd left_upper = f.upper, right_lower = f.lower;
    left_upper(node.axis) = node.value;
    right_lower(node.axis) = node.value;
    stack.push_back({node.right, right_lower, f.upper, f.depth + 1});
    stack.push_back({node.left, f.lower, left_upper, f.depth + 1});
  }
  if (next != nodes.size()) {
    throw InvalidArgument(field + ".nodes", "expected every node to be reachable from the root; " +
                                                std::to_string(nodes.size() - next) + " are not");
  }
  for (int i = 0; i < num_leaves; ++i) {
    if (!seen[static_cast<size_t>(i)]) {
      throw InvalidArgument(field + ".leaves",
                            "leaf " + std::to_string(i) + " is not referenced by any node");
    }
  }
}

}  // namespace internal

namespace {

void CheckParams(const SynergyTreeParams& p) {
  internal::CheckKdParams(p);
  if (!(p.velocity_variance > 0.0 && p.velocity_variance <= 1.0)) {
    throw InvalidArgument("params.velocity_variance",
                          "expected a fraction in (0, 1], got " + std::to_string(p.velocity_variance));
  }
}

}  // namespace

SynergyTree::SynergyTree(SynergyTreeParts parts) : parts_(std::move(parts)) {
  const std::string f = "synergy_tree";
  CheckParams(parts_.params);
  const Eigen::Index n = parts_.origin.size();
  const Eigen::Index k = parts_.half_sides.size();
  if (n < 1) throw InvalidArgument(f + ".origin", "expected at least 1 coordinate, got 0");
  RequireFinite(parts_.origin, f + ".origin");
  if (parts_.axes.rows() != n || parts_.axes.cols() != k) {
    throw InvalidArgument(f + ".axes", "expected " + std::to_string(n) + "x" + std::to_string(k) + ", got " +
                                           std::to_string(parts_.axes.rows()) + "x" +
                                           std::to_string(parts_.axes.cols()));
  }
  RequireFinite(parts_.axes, f + ".axes");
  RequireFinite(parts_.half_sides, f + ".half_sides");
  if (k > 0 && !(parts_.half_sides.minCoeff() > 0.0)) {
    throw InvalidArgument(f + ".half_sides", "expected positive half sides, got a minimum of " +
                                                 std::to_string(parts_.half_sides.minCoeff()));
  }
  if (parts_.leaves.empty()) throw InvalidArgument(f + ".leaves", "expected at least one leaf, got none");
  for (size_t i = 0; i < parts_.leaves.size(); ++i) {
    const SynergyBasis& b = parts_.leaves[i];
    const std::string w = f + ".leaves[" + std::to_string(i) + "]";
    if (b.dimension() != n || b.axes.rows() != n || b.axes.cols() != n || b.sigma.size() != n ||
        b.covariance.rows() != n || b.covariance.cols() != n ||
        static_cast<Eigen::Index>(b.kinds.size()) != n) {
      throw InvalidArgument(w, "expected a first-order basis of dimension " + std::to_string(n) +
                                   " (mean, sigma, kinds, n x n covariance and axes)");
    }
    RequireFinite(b.mean, w + ".mean");
    RequireFinite(b.axes, w + ".axes");
    RequireFinite(b.sigma, w + ".sigma");
  }
  internal::ValidateKdNodes(parts_.nodes, num_leaves(), -parts_.half_sides, parts_.half_sides, f, &lower_,
                            &upper_, &depth_);

  // Desired velocities per leaf (Section 4.4.1): the first p synergies, oriented along the mean.
  const double beta = 1.0 - parts_.params.velocity_variance;
  for (const SynergyBasis& b : parts_.leaves) {
    const int p = ReducedDimension(b.sigma, std::max(0.0, beta));
    Eigen::MatrixXd oriented(n, p);
    const double scale = 1e-9 * (b.mean.norm() + (n > 0 ? b.sigma(0) : 0.0));
    for (int i = 0; i < p; ++i) {
      const double along = b.axes.col(i).dot(b.mean);
      const double s = std::abs(along) <= scale ? 1.0 : (along > 0 ? 1.0 : -1.0);
      oriented.col(i) = s * b.sigma(i) * b.axes.col(i);
    }
    field_.push_back(oriented.rowwise().sum());
    oriented_.push_back(std::move(oriented));
    field_rank_.push_back(p);
  }
}

double SynergyTree::LeafAspectRatio(int leaf) const {
  return internal::NormalisedAspectRatio(LeafLower(leaf), LeafUpper(leaf), 2.0 * parts_.half_sides);
}

int SynergyTree::LeafIndexAt(const Eigen::VectorXd& q) const {
  if (q.size() != parts_.origin.size()) RequireSize(q.size(), parts_.origin.size(), "q");
  const TreeNode* node = &parts_.nodes.front();
  while (!node->is_leaf()) {
    // z_axis = u_axisᵀ (q - μ); splits lie inside the root box, so no clamping is needed for the
    // closest-cell rule (class comment).
    const double z = parts_.axes.col(node->axis).dot(q - parts_.origin);
    node = &parts_.nodes[static_cast<size_t>(z < node->value ? node->left : node->right)];
  }
  return node->leaf;
}

const SynergyBasis* SynergyTree::BasisAt(const Eigen::VectorXd& q) const {
  return &LeafBasis(LeafIndexAt(q));
}

Eigen::VectorXd SynergyTree::At(const Eigen::VectorXd& q) const {
  return field_[static_cast<size_t>(LeafIndexAt(q))];
}

Eigen::VectorXd SynergyTree::SampleVelocity(const Eigen::VectorXd& q, std::mt19937_64& rng) const {
  const size_t leaf = static_cast<size_t>(LeafIndexAt(q));
  const Eigen::MatrixXd& oriented = oriented_[leaf];
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd g(oriented.cols());
  for (Eigen::Index i = 0; i < g.size(); ++i) g(i) = normal(rng);
  Eigen::VectorXd v = oriented * g;
  if (v.dot(field_[leaf]) < 0.0) v = -v;
  return v;
}

SynergyTree BuildSynergyTree(const Eigen::MatrixXd& configurations, const Eigen::MatrixXd& velocities,
                             const SynergyBox& box, const SynergyTreeParams& params) {
  CheckParams(params);
  const Eigen::Index n = box.ambient_dimension();
  if (configurations.cols() != n) {
    throw InvalidArgument("configurations", "expected " + std::to_string(n) +
                                                " columns (the box's dimension), got " +
                                                std::to_string(configurations.cols()));
  }
  if (velocities.rows() != configurations.rows() || velocities.cols() != n) {
    throw InvalidArgument("velocities", "expected one velocity per configuration, " +
                                            std::to_string(configurations.rows()) + "x" + std::to_string(n) +
                                            ", got " + std::to_string(velocities.rows()) + "x" +
                                            std::to_string(velocities.cols()));
  }
  if (configurations.rows() < 2) {
    throw InvalidArgument("configurations",
                          "expected at least 2 samples, got " + std::to_string(configurations.rows()));
  }
  RequireFinite(configurations, "configurations");
  RequireFinite(velocities, "velocities");
  if (box.dimension() > 0 && !(box.half_widths().minCoeff() > 0.0)) {
    throw InvalidArgument("box", "expected positive half widths");
  }

  const Eigen::MatrixXd z = (configurations.rowwise() - box.mean().transpose()) * box.axes();  // M x k
  internal::KdPartitionParams kd{params.min_samples, params.max_aspect_ratio, params.candidates_per_axis,
                                 params.max_depth};
  const std::vector<CoordinateKind> kinds(static_cast<size_t>(n), CoordinateKind::kLinear);  // velocities
  internal::KdPartition partition =
      internal::BuildKdPartition(z, velocities, kinds, -box.half_widths(), box.half_widths(), kd);
  SynergyTreeParts parts;
  parts.origin = box.mean();
  parts.axes = box.axes();
  parts.half_sides = box.half_widths();
  parts.nodes = std::move(partition.nodes);
  parts.leaves = std::move(partition.leaves);
  parts.params = params;
  return SynergyTree(std::move(parts));
}

}  // namespace synergos::synergy
