#include "core/synergy/model.h"

#include <cmath>
#include <set>
#include <string>

#include "core/common/check.h"
#include "core/common/error.h"

namespace synergos::synergy {
namespace {

bool IsSha256Hex(const std::string& s) {
  if (s.size() != 64) return false;
  for (char c : s) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

void CheckBasis(const SynergyBasis& b, int n, const std::string& field) {
  if (b.dimension() != n) {
    throw InvalidArgument(field + ".mean", "expected " + std::to_string(n) +
                                               " coordinates (one per joint name), got " +
                                               std::to_string(b.dimension()));
  }
  if (b.covariance.rows() != n || b.covariance.cols() != n || b.axes.rows() != n || b.axes.cols() != n) {
    throw InvalidArgument(field,
                          "expected " + std::to_string(n) + "x" + std::to_string(n) + " covariance and axes");
  }
  RequireSize(b.sigma.size(), n, field + ".sigma");
  RequireSize(static_cast<Eigen::Index>(b.kinds.size()), n, field + ".kinds");
  RequireFinite(b.mean, field + ".mean");
  RequireFinite(b.covariance, field + ".covariance");
  RequireFinite(b.axes, field + ".axes");
  RequireFinite(b.sigma, field + ".sigma");
  if (b.num_samples < 2) {
    throw InvalidArgument(field + ".num_samples",
                          "expected at least 2, got " + std::to_string(b.num_samples));
  }
  for (int j = 0; j < n; ++j) {
    if (!(b.sigma(j) >= 0.0) || (j > 0 && b.sigma(j) > b.sigma(j - 1))) {
      throw InvalidArgument(field + ".sigma", "expected non-negative values in decreasing order; sigma[" +
                                                  std::to_string(j) + "] = " + std::to_string(b.sigma(j)));
    }
  }
}

}  // namespace

void ValidateModel(const SynergyModel& model, const std::string& field) {
  if (model.format_version != kModelFormatVersion) {
    throw InvalidArgument(field + ".format_version", "expected " + std::to_string(kModelFormatVersion) +
                                                         ", got " + std::to_string(model.format_version));
  }
  const ModelProvenance& p = model.provenance;
  const std::string pf = field + ".provenance";
  if (p.joint_names.empty())
    throw InvalidArgument(pf + ".joint_names", "expected at least one joint name, got none");
  std::set<std::string> unique;
  for (const std::string& j : p.joint_names) {
    if (j.empty()) throw InvalidArgument(pf + ".joint_names", "expected non-empty joint names");
    if (!unique.insert(j).second)
      throw InvalidArgument(pf + ".joint_names", "joint name '" + j + "' appears twice");
  }
  if (!p.robot_description_sha256.empty() && !IsSha256Hex(p.robot_description_sha256)) {
    throw InvalidArgument(pf + ".robot_description_sha256",
                          "expected 64 lower-case hex digits, got '" + p.robot_description_sha256 + "'");
  }
  for (size_t i = 0; i < p.recordings.size(); ++i) {
    if (p.recordings[i].name.empty() || !IsSha256Hex(p.recordings[i].sha256)) {
      throw InvalidArgument(pf + ".recordings[" + std::to_string(i) + "]",
                            "expected a name and a SHA-256 of 64 lower-case hex digits, got '" +
                                p.recordings[i].name + "' / '" + p.recordings[i].sha256 + "'");
    }
  }
  if (!(p.alpha > 0.0 && p.alpha < 1.0))
    throw InvalidArgument(pf + ".alpha", "expected (0, 1), got " + std::to_string(p.alpha));
  if (!(p.beta >= 0.0 && p.beta < 1.0))
    throw InvalidArgument(pf + ".beta", "expected [0, 1), got " + std::to_string(p.beta));
  if (p.finite_difference_order != 0 &&
      (p.finite_difference_order < 2 || p.finite_difference_order % 2 != 0)) {
    throw InvalidArgument(
        pf + ".finite_difference_order",
        "expected 0 (no velocities) or an even order >= 2, got " + std::to_string(p.finite_difference_order));
  }

  const int n = static_cast<int>(p.joint_names.size());
  if (model.zero_order) {
    CheckBasis(model.zero_order->basis, n, field + ".zero_order.basis");
    if (model.zero_order->box_params.alpha != p.alpha || model.zero_order->box_params.beta != p.beta) {
      throw InvalidArgument(field + ".zero_order.box_params",
                            "expected the provenance's alpha and beta (" + std::to_string(p.alpha) + ", " +
                                std::to_string(p.beta) + "), got (" +
                                std::to_string(model.zero_order->box_params.alpha) + ", " +
                                std::to_string(model.zero_order->box_params.beta) + ")");
    }
    (void)model.zero_order->Box();  // throws InvalidArgument on a basis the box cannot use
  }
  if (model.first_order) CheckBasis(*model.first_order, n, field + ".first_order");
  if (model.synergy_tree && model.synergy_tree->dimension() != n) {
    throw InvalidArgument(field + ".synergy_tree", "expected " + std::to_string(n) + " coordinates, got " +
                                                       std::to_string(model.synergy_tree->dimension()));
  }
  if (model.sector_tree && model.sector_tree->dimension() > n) {
    throw InvalidArgument(field + ".sector_tree", "expected at most " + std::to_string(n) +
                                                      " upper-body coordinates, got " +
                                                      std::to_string(model.sector_tree->dimension()));
  }
  for (size_t i = 0; i < model.phase_splits.size(); ++i) {
    const PhaseSplit& s = model.phase_splits[i];
    if (s.split_index < 1 || s.split_index >= s.num_samples || !std::isfinite(s.transition_time) ||
        !(s.likeness >= 0.0 && s.likeness <= 1.0)) {
      throw InvalidArgument(
          field + ".phase_splits[" + std::to_string(i) + "]",
          "expected 0 < split_index < num_samples, a finite time and a likeness in [0, 1], got index " +
              std::to_string(s.split_index) + " of " + std::to_string(s.num_samples) + ", likeness " +
              std::to_string(s.likeness));
    }
  }
}

}  // namespace synergos::synergy
