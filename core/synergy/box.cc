#include "core/synergy/box.h"

#include <cmath>
#include <limits>
#include <string>

#include "core/common/check.h"
#include "core/common/error.h"

namespace synergos::synergy {
namespace {

constexpr double kTwoOverSqrtPi = 1.12837916709551257390;

// erf^-1(1 - c) for c in (0, 1], i.e. for y = 1 - c in [0, 1). Taking the complement as input keeps
// full relative precision in the tail (y close to 1), where 1 - y is not representable from y.
double InverseErfFromComplement(double c) {
  if (c <= 0.0) return std::numeric_limits<double>::infinity();
  const double y = 1.0 - c;
  // Giles (2011), single-precision branch pair; w = -log((1 - y)(1 + y)) = -log(c (2 - c)).
  double w = -std::log(c * (2.0 - c));
  double p;
  if (w < 5.0) {
    w -= 2.5;
    p = 2.81022636e-08;
    p = 3.43273939e-07 + p * w;
    p = -3.5233877e-06 + p * w;
    p = -4.39150654e-06 + p * w;
    p = 0.00021858087 + p * w;
    p = -0.00125372503 + p * w;
    p = -0.00417768164 + p * w;
    p = 0.246640727 + p * w;
    p = 1.50140941 + p * w;
  } else {
    w = std::sqrt(w) - 3.0;
    p = -0.000200214257;
    p = 0.000100950558 + p * w;
    p = 0.00134934322 + p * w;
    p = -0.00367342844 + p * w;
    p = 0.00573950773 + p * w;
    p = -0.0076224613 + p * w;
    p = 0.00943887047 + p * w;
    p = 1.00167406 + p * w;
    p = 2.83297682 + p * w;
  }
  double x = p * y;
  // Newton refinement. Central part: g(x) = erf(x) - y, g' = 2/√π exp(-x²). Tail (y >= 0.5):
  // g(x) = log erfc(x) - log c, g' = -2/√π exp(-x²) / erfc(x); the logarithm keeps the step well
  // scaled where Giles' single-precision fit is poor (c below about 1e-12, beyond float range),
  // and erfc avoids the cancellation of erf(x) - y. Converges in 2-3 steps near the fit's range,
  // in under 10 far outside it.
  const double log_c = std::log(c);
  for (int it = 0; it < 30; ++it) {
    const double slope = kTwoOverSqrtPi * std::exp(-x * x);
    double step;
    if (y < 0.5) {
      step = (std::erf(x) - y) / slope;
    } else {
      const double tail = std::erfc(x);
      if (!(tail > 0.0) || slope == 0.0) break;
      step = (std::log(tail) - log_c) / (-slope / tail);
    }
    x -= step;
    if (!(std::abs(step) > 4e-16 * std::abs(x))) break;
  }
  return x;
}

}  // namespace

double InverseErf(double y) {
  if (std::isnan(y) || y < -1.0 || y > 1.0) {
    throw InvalidArgument("y", "expected a value in [-1, 1] for erf^-1, got " + std::to_string(y));
  }
  if (y == 0.0) return 0.0;
  const double x = InverseErfFromComplement(1.0 - std::abs(y));
  return y < 0.0 ? -x : x;
}

double BoxLambda(double alpha, int n) {
  if (!(alpha > 0.0 && alpha < 1.0)) {
    throw InvalidArgument("alpha",
                          "expected a fraction 0 < alpha < 1 (Eq 3.2), got " + std::to_string(alpha));
  }
  if (n < 1) throw InvalidArgument("n", "expected a dimension >= 1, got " + std::to_string(n));
  // Eq 3.2: λ = √2 erf^-1((1 - α)^(1/n)); the complement 1 - (1 - α)^(1/n) = -expm1(log1p(-α) / n)
  // is formed directly, since (1 - α)^(1/n) is close to 1 for large n.
  const double complement = -std::expm1(std::log1p(-alpha) / static_cast<double>(n));
  return std::sqrt(2.0) * InverseErfFromComplement(complement);
}

int ReducedDimension(const Eigen::VectorXd& sigma, double beta) {
  if (!(beta >= 0.0 && beta < 1.0)) {
    throw InvalidArgument("beta", "expected a fraction 0 <= beta < 1, got " + std::to_string(beta));
  }
  RequireFinite(sigma, "sigma");
  const Eigen::VectorXd variance = sigma.array().square();
  for (Eigen::Index j = 0; j < sigma.size(); ++j) {
    if (sigma(j) < 0.0) {
      throw InvalidArgument("sigma", "expected standard deviations >= 0, element " + std::to_string(j) +
                                         " is " + std::to_string(sigma(j)));
    }
  }
  const double total = variance.sum();
  if (total == 0.0) return 0;
  // NOTE: the relative slack keeps β = 0 from demanding more than the rounded total can give.
  const double target = (1.0 - beta) * total * (1.0 - 1e-12);
  double accumulated = 0.0;
  for (Eigen::Index j = 0; j < variance.size(); ++j) {
    accumulated += variance(j);
    if (accumulated >= target) return static_cast<int>(j + 1);
  }
  return static_cast<int>(variance.size());
}

SynergyBox::SynergyBox(const SynergyBasis& basis, const SynergyBoxParams& params) {
  const Eigen::Index n = basis.mean.size();
  if (n < 1) throw InvalidArgument("basis", "expected a basis of at least 1 coordinate, got 0");
  RequireSize(basis.sigma.size(), n, "basis.sigma");
  if (basis.axes.rows() != n || basis.axes.cols() != n) {
    throw InvalidArgument("basis.axes", "expected " + std::to_string(n) + "x" + std::to_string(n) + ", got " +
                                            std::to_string(basis.axes.rows()) + "x" +
                                            std::to_string(basis.axes.cols()));
  }
  RequireFinite(basis.mean, "basis.mean");
  RequireFinite(basis.axes, "basis.axes");
  lambda_ = BoxLambda(params.alpha, static_cast<int>(n));  // Eq 3.2 with the full dimension n
  const int k = ReducedDimension(basis.sigma, params.beta);
  mean_ = basis.mean;
  axes_ = basis.axes.leftCols(k);
  half_widths_ = lambda_ * basis.sigma.head(k);
}

Eigen::VectorXd SynergyBox::ToConfiguration(const Eigen::VectorXd& z) const {
  RequireSize(z.size(), dimension(), "z");
  RequireFinite(z, "z");
  return mean_ + axes_ * z;
}

Eigen::VectorXd SynergyBox::ToBoxCoordinates(const Eigen::VectorXd& q) const {
  RequireSize(q.size(), ambient_dimension(), "q");
  RequireFinite(q, "q");
  return axes_.transpose() * (q - mean_);
}

Eigen::VectorXd SynergyBox::Project(const Eigen::VectorXd& q) const {
  const Eigen::VectorXd z = ToBoxCoordinates(q).cwiseMax(-half_widths_).cwiseMin(half_widths_);
  return mean_ + axes_ * z;
}

bool SynergyBox::ContainsProjection(const Eigen::VectorXd& q, double tolerance) const {
  const Eigen::VectorXd z = ToBoxCoordinates(q);
  return (z.array().abs() <= half_widths_.array() + tolerance).all();
}

bool SynergyBox::Contains(const Eigen::VectorXd& q, double tolerance) const {
  const Eigen::VectorXd z = ToBoxCoordinates(q);
  if (!(z.array().abs() <= half_widths_.array() + tolerance).all()) return false;
  return ((q - mean_) - axes_ * z).norm() <= tolerance;
}

Eigen::VectorXd SynergyBox::SampleCoordinates(std::mt19937_64& rng) const {
  Eigen::VectorXd z(dimension());
  for (Eigen::Index j = 0; j < z.size(); ++j) {
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;  // [0, 1)
    z(j) = (2.0 * u - 1.0) * half_widths_(j);
  }
  return z;
}

Eigen::VectorXd SynergyBox::Sample(std::mt19937_64& rng) const {
  return ToConfiguration(SampleCoordinates(rng));
}

}  // namespace synergos::synergy
