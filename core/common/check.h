#pragma once
// Input checks at the point where values enter the core. Each throws InvalidArgument naming the
// field and stating what was expected and what was given.

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "core/common/error.h"

namespace synergos {

/// @throws InvalidArgument if any coefficient of `m` is NaN or infinite.
template <typename Derived>
void RequireFinite(const Eigen::DenseBase<Derived>& m, const std::string& field) {
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    const double v = static_cast<double>(m.derived().data()[i]);
    if (!std::isfinite(v)) {
      throw InvalidArgument(field, "expected finite values, element " + std::to_string(i) + " is " +
                                       std::to_string(v));
    }
  }
}

inline void RequireFinite(double v, const std::string& field) {
  if (!std::isfinite(v)) throw InvalidArgument(field, "expected a finite value, got " + std::to_string(v));
}

/// @throws InvalidArgument if `size != expected`.
inline void RequireSize(Eigen::Index size, Eigen::Index expected, const std::string& field) {
  if (size != expected) {
    throw InvalidArgument(field, "expected " + std::to_string(expected) + " values, got " +
                                     std::to_string(size));
  }
}

}  // namespace synergos
