#include "core/synergy/vector_field.h"

#include <cmath>
#include <string>

#include "core/common/check.h"
#include "core/common/error.h"

namespace synergos::synergy {

double UpstreamCriterion(const VectorField& field, const std::vector<Eigen::VectorXd>& path,
                         const UpstreamParams& params) {
  if (!(params.resolution > 0.0) || !std::isfinite(params.resolution)) {
    throw InvalidArgument("resolution",
                          "expected a finite length > 0, got " + std::to_string(params.resolution));
  }
  if (path.size() < 2) {
    throw InvalidArgument("path", "expected at least 2 configurations, got " + std::to_string(path.size()));
  }
  const Eigen::Index n = path[0].size();
  if (n < 1) throw InvalidArgument("path", "expected configurations of at least 1 coordinate, got 0");
  for (size_t i = 0; i < path.size(); ++i) {
    RequireSize(path[i].size(), n, "path[" + std::to_string(i) + "]");
    RequireFinite(path[i], "path[" + std::to_string(i) + "]");
  }
  // NOTE: bounds the work a tiny resolution on a long path could request.
  constexpr double kMaxPieces = 1e8;
  double upstream = 0.0;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::VectorXd step = path[i + 1] - path[i];
    const double length = step.norm();
    if (length == 0.0) continue;
    const double wanted = std::ceil(length / params.resolution);
    if (wanted > kMaxPieces) {
      throw InvalidArgument("resolution", "expected at most 1e8 pieces per segment, segment " +
                                              std::to_string(i) + " of length " + std::to_string(length) +
                                              " needs " + std::to_string(wanted));
    }
    const int pieces = static_cast<int>(wanted);
    const Eigen::VectorXd direction = step / length;
    const double piece_length = length / pieces;
    for (int p = 0; p < pieces; ++p) {
      const Eigen::VectorXd q = path[i] + ((p + 0.5) / pieces) * step;
      const Eigen::VectorXd f = field.At(q);
      RequireSize(f.size(), n, "field");
      RequireFinite(f, "field");
      upstream += (f.norm() - f.dot(direction)) * piece_length;  // Eq 4.13
    }
  }
  return upstream;
}

}  // namespace synergos::synergy
