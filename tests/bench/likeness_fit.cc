#include "tests/bench/likeness_fit.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/common/error.h"

namespace synergos::bench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Wrap(double d) {
  d = std::fmod(d + M_PI, 2.0 * M_PI);
  if (d < 0) d += 2.0 * M_PI;
  return d - M_PI;
}

}  // namespace

std::vector<double> NormalisedTimes(const std::vector<double>& times) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  int finite = 0;
  for (double t : times) {
    if (!std::isfinite(t)) continue;
    ++finite;
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  std::vector<double> out(times.size(), kNaN);
  if (finite < 2 || !(hi > lo)) return out;
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (std::isfinite(times[i])) out[i] = (times[i] - lo) / (hi - lo);
  }
  return out;
}

PlaneFit FitTimePlane(const std::vector<double>& likeness, const std::vector<double>& dimension,
                      const std::vector<double>& t_hat) {
  if (likeness.size() != dimension.size() || likeness.size() != t_hat.size()) {
    throw InvalidArgument("likeness", "expected as many likeness, dimension and t_hat values, got " +
                                          std::to_string(likeness.size()) + ", " +
                                          std::to_string(dimension.size()) + ", " +
                                          std::to_string(t_hat.size()));
  }
  std::vector<std::size_t> used;
  for (std::size_t i = 0; i < likeness.size(); ++i) {
    if (std::isfinite(likeness[i]) && std::isfinite(dimension[i]) && std::isfinite(t_hat[i]))
      used.push_back(i);
  }
  PlaneFit fit;
  fit.points = static_cast<int>(used.size());
  if (used.size() < 3) return fit;
  Eigen::MatrixXd a(static_cast<Eigen::Index>(used.size()), 3);
  Eigen::VectorXd b(static_cast<Eigen::Index>(used.size()));
  for (std::size_t r = 0; r < used.size(); ++r) {
    const auto row = static_cast<Eigen::Index>(r);
    a(row, 0) = 1.0;
    a(row, 1) = likeness[used[r]];
    a(row, 2) = dimension[used[r]];
    b[row] = t_hat[used[r]];
  }
  // Column scaling keeps the rank decision independent of the units of k.
  const Eigen::Vector3d scale = a.colwise().norm().transpose().cwiseMax(1e-300);
  const Eigen::MatrixXd as = a * scale.cwiseInverse().asDiagonal();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(as);
  qr.setThreshold(1e-10);
  if (qr.rank() < 3) return fit;
  const Eigen::Vector3d x = qr.solve(b).cwiseQuotient(scale);
  fit.determined = true;
  fit.k0 = x[0];
  fit.k_likeness = x[1];
  fit.k_dimension = x[2];
  fit.rms_residual = std::sqrt((a * x - b).squaredNorm() / static_cast<double>(used.size()));
  return fit;
}

std::vector<Eigen::VectorXd> DensifyPath(const std::vector<Eigen::VectorXd>& path, double max_step,
                                         const std::vector<bool>& continuous) {
  if (!(max_step > 0) || !std::isfinite(max_step)) {
    throw InvalidArgument("max_step", "expected a finite step > 0 rad, got " + std::to_string(max_step));
  }
  std::vector<Eigen::VectorXd> out;
  if (path.empty()) return out;
  const Eigen::Index n = path.front().size();
  if (!continuous.empty() && static_cast<Eigen::Index>(continuous.size()) != n) {
    throw InvalidArgument("continuous", "expected " + std::to_string(n) +
                                            " entries (one per coordinate), got " +
                                            std::to_string(continuous.size()));
  }
  for (std::size_t s = 0; s + 1 < path.size(); ++s) {
    Eigen::VectorXd d = path[s + 1] - path[s];
    for (Eigen::Index j = 0; j < n && !continuous.empty(); ++j) {
      if (continuous[static_cast<std::size_t>(j)]) d[j] = Wrap(d[j]);
    }
    const int steps = std::max(1, static_cast<int>(std::ceil(d.cwiseAbs().maxCoeff() / max_step - 1e-12)));
    for (int k = 0; k < steps; ++k) out.push_back(path[s] + (static_cast<double>(k) / steps) * d);
  }
  out.push_back(path.back());
  return out;
}

}  // namespace synergos::bench
