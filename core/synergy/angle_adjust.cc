#include "core/synergy/angle_adjust.h"

#include <cmath>
#include <string>

#include "core/common/angles.h"
#include "core/common/check.h"
#include "core/common/error.h"

namespace synergos::synergy {

AngleAdjustment AdjustWideRangeAngles(Eigen::MatrixXd& samples, const Eigen::VectorXd& lower,
                                      const Eigen::VectorXd& upper) {
  const Eigen::Index n = samples.cols();
  const Eigen::Index count = samples.rows();
  if (count < 1) throw InvalidArgument("samples", "expected at least 1 sample (row), got 0");
  RequireFinite(samples, "samples");
  RequireSize(lower.size(), n, "lower");
  RequireSize(upper.size(), n, "upper");
  for (Eigen::Index j = 0; j < n; ++j) {
    if (std::isnan(lower(j)))
      throw InvalidArgument("lower", "expected a number, element " + std::to_string(j) + " is NaN");
    if (std::isnan(upper(j)))
      throw InvalidArgument("upper", "expected a number, element " + std::to_string(j) + " is NaN");
    if (lower(j) > upper(j)) {
      throw InvalidArgument("upper", "expected upper >= lower, element " + std::to_string(j) + " has " +
                                         std::to_string(upper(j)) + " < " + std::to_string(lower(j)));
    }
  }

  AngleAdjustment out;
  out.processed = Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(n, false);
  out.mean_angle = Eigen::VectorXd::Zero(n);
  out.resultant_length = Eigen::VectorXd::Zero(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    if (!(upper(j) - lower(j) > kTwoPi)) continue;
    out.processed(j) = true;
    const bool bounded = std::isfinite(lower(j)) && std::isfinite(upper(j));
    const double centre = bounded ? 0.5 * (lower(j) + upper(j)) : 0.0;

    // Eq 3.12: circular mean through the mean sine and cosine.
    double s = 0.0;
    double c = 0.0;
    for (Eigen::Index k = 0; k < count; ++k) {
      s += std::sin(samples(k, j) - centre);
      c += std::cos(samples(k, j) - centre);
    }
    s /= static_cast<double>(count);
    c /= static_cast<double>(count);
    const double r = std::sqrt(s * s + c * c);
    // atan2 returns (-π, π]; the thesis states [-π, π), so π maps to -π.
    double mean = r < kUndefinedMeanResultant ? 0.0 : std::atan2(s, c);
    if (mean >= kPi) mean -= kTwoPi;
    out.mean_angle(j) = mean;
    out.resultant_length(j) = r;

    // Eq 3.13.
    for (Eigen::Index k = 0; k < count; ++k) {
      const double theta = samples(k, j) - centre;
      if (std::abs(theta - mean) <= kPi) continue;
      const double adjusted =
          std::abs(theta) <= kTwoPi ? theta - std::copysign(kTwoPi, theta) : mean + WrapToPi(theta - mean);
      const double value = adjusted + centre;
      if (value < lower(j) || value > upper(j)) {
        ++out.num_kept_out_of_limits;
        continue;
      }
      samples(k, j) = value;
      ++out.num_shifted;
    }
  }
  return out;
}

}  // namespace synergos::synergy
