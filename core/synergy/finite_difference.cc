#include "core/synergy/finite_difference.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "core/common/angles.h"
#include "core/common/check.h"
#include "core/common/error.h"

namespace synergos::synergy {

std::vector<double> FornbergWeights(int derivative, double x0, const std::vector<double>& nodes) {
  const int count = static_cast<int>(nodes.size());
  if (derivative < 0) {
    throw InvalidArgument("derivative", "expected an order >= 0, got " + std::to_string(derivative));
  }
  if (count <= derivative) {
    throw InvalidArgument(
        "nodes", "expected more than " + std::to_string(derivative) + " nodes, got " + std::to_string(count));
  }
  for (int i = 0; i < count; ++i) {
    for (int j = 0; j < i; ++j) {
      if (nodes[i] == nodes[j]) {
        throw InvalidArgument("nodes", "expected distinct nodes, nodes " + std::to_string(j) + " and " +
                                           std::to_string(i) + " are both " + std::to_string(nodes[i]));
      }
    }
  }
  // Fornberg's recursion: c[j][k] is the weight of node j for the k-th derivative using the nodes
  // seen so far; adding node i updates all weights in O(i * derivative).
  const int m = derivative;
  std::vector<std::vector<double>> c(count, std::vector<double>(m + 1, 0.0));
  double c1 = 1.0;
  double c4 = nodes[0] - x0;
  c[0][0] = 1.0;
  for (int i = 1; i < count; ++i) {
    const int mn = std::min(i, m);
    double c2 = 1.0;
    const double c5 = c4;
    c4 = nodes[i] - x0;
    for (int j = 0; j < i; ++j) {
      const double c3 = nodes[i] - nodes[j];
      c2 *= c3;
      if (j == i - 1) {
        for (int k = mn; k >= 1; --k) c[i][k] = c1 * (k * c[i - 1][k - 1] - c5 * c[i - 1][k]) / c2;
        c[i][0] = -c1 * c5 * c[i - 1][0] / c2;
      }
      for (int k = mn; k >= 1; --k) c[j][k] = (c4 * c[j][k] - k * c[j][k - 1]) / c3;
      c[j][0] = c4 * c[j][0] / c3;
    }
    c1 = c2;
  }
  std::vector<double> weights(count);
  for (int i = 0; i < count; ++i) weights[i] = c[i][m];
  return weights;
}

namespace {

// Linear interpolation of every column of `values` (at strictly increasing `times`) onto `grid`.
Eigen::MatrixXd Resample(const Eigen::VectorXd& times, const Eigen::MatrixXd& values,
                         const Eigen::VectorXd& grid) {
  Eigen::MatrixXd out(grid.size(), values.cols());
  Eigen::Index seg = 0;
  const Eigen::Index last = times.size() - 1;
  for (Eigen::Index r = 0; r < grid.size(); ++r) {
    const double t = grid(r);
    while (seg + 1 < last && times(seg + 1) < t) ++seg;
    const double s = std::clamp((t - times(seg)) / (times(seg + 1) - times(seg)), 0.0, 1.0);
    out.row(r) = (1.0 - s) * values.row(seg) + s * values.row(seg + 1);
  }
  return out;
}

}  // namespace

VelocityEstimate EstimateVelocities(const Eigen::VectorXd& times, const Eigen::MatrixXd& configurations,
                                    const FiniteDifferenceParams& params) {
  const int m = params.order;
  if (m < 2 || m % 2 != 0) {
    throw InvalidArgument("order",
                          "expected an even accuracy order m >= 2 (Eq 3.1), got " + std::to_string(m));
  }
  if (!(params.uniform_tolerance >= 0.0) || !std::isfinite(params.uniform_tolerance)) {
    throw InvalidArgument("uniform_tolerance",
                          "expected a finite value >= 0, got " + std::to_string(params.uniform_tolerance));
  }
  const Eigen::Index count = configurations.rows();
  const Eigen::Index n = configurations.cols();
  if (n < 1) throw InvalidArgument("configurations", "expected at least 1 column (coordinate), got 0");
  RequireSize(times.size(), count, "times");
  if (count <= m) {
    throw InvalidArgument("configurations", "expected more samples than the order m = " + std::to_string(m) +
                                                " (Eq 3.1), got " + std::to_string(count));
  }
  RequireFinite(times, "times");
  RequireFinite(configurations, "configurations");
  if (!params.continuous.empty() && static_cast<Eigen::Index>(params.continuous.size()) != n) {
    throw InvalidArgument("continuous", "expected 0 or " + std::to_string(n) + " flags, got " +
                                            std::to_string(params.continuous.size()));
  }
  double min_step = std::numeric_limits<double>::infinity();
  double max_step = 0.0;
  for (Eigen::Index k = 1; k < count; ++k) {
    const double step = times(k) - times(k - 1);
    if (!(step > 0.0)) {
      throw InvalidArgument("times", "expected strictly increasing time stamps, times[" + std::to_string(k) +
                                         "] = " + std::to_string(times(k)) + " after " +
                                         std::to_string(times(k - 1)));
    }
    min_step = std::min(min_step, step);
    max_step = std::max(max_step, step);
  }

  VelocityEstimate out;
  out.configurations = configurations;
  // Continuous joints: make consecutive differences the wrapped ones, so every later linear
  // operation (interpolation, stencils) sees a continuous signal.
  for (Eigen::Index j = 0; j < n && !params.continuous.empty(); ++j) {
    if (!params.continuous[j]) continue;
    for (Eigen::Index k = 1; k < count; ++k) {
      out.configurations(k, j) =
          out.configurations(k - 1, j) + WrapToPi(configurations(k, j) - configurations(k - 1, j));
    }
  }

  const double h = (times(count - 1) - times(0)) / static_cast<double>(count - 1);
  out.rate = 1.0 / h;
  if ((max_step - min_step) / h > params.uniform_tolerance) {
    out.times = Eigen::VectorXd::LinSpaced(count, times(0), times(count - 1));
    out.configurations = Resample(times, out.configurations, out.times);
    out.resampled = true;
  } else {
    out.times = times;
  }

  // Eq 3.1 (1-based k): forward for k <= m/2, central for m/2 < k <= M - m/2, backward beyond.
  // Each stencil spans m + 1 consecutive samples [start, start + m] evaluated at sample k.
  // NOTE: for m >= 4 and M < 3m/2 the literal forward (backward) window would run past the end
  // (start); it is then shifted inside the recording, which keeps accuracy m.
  const int half = m / 2;
  std::map<Eigen::Index, std::vector<double>> stencils;  // key: k - start
  auto weights_for = [&](Eigen::Index offset) -> const std::vector<double>& {
    auto it = stencils.find(offset);
    if (it == stencils.end()) {
      std::vector<double> nodes(m + 1);
      for (int i = 0; i <= m; ++i) nodes[i] = i;
      it = stencils.emplace(offset, FornbergWeights(1, static_cast<double>(offset), nodes)).first;
    }
    return it->second;
  };
  out.velocities.resize(count, n);
  const Eigen::Index last_start = count - 1 - m;
  for (Eigen::Index k = 0; k < count; ++k) {
    Eigen::Index start;
    if (k < half) {
      start = std::min(k, last_start);  // forward: q_k ... q_{k+m}
    } else if (k <= count - 1 - half) {
      start = k - half;  // central: q_{k-m/2} ... q_{k+m/2}
    } else {
      start = std::max<Eigen::Index>(k - m, 0);  // backward: q_{k-m} ... q_k
    }
    const std::vector<double>& w = weights_for(k - start);
    Eigen::RowVectorXd v = Eigen::RowVectorXd::Zero(n);
    for (int i = 0; i <= m; ++i) v += w[i] * out.configurations.row(start + i);
    out.velocities.row(k) = v / h;
  }
  return out;
}

}  // namespace synergos::synergy
