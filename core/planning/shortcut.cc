#include "core/planning/shortcut.h"

#include <algorithm>
#include <cmath>

#include "core/common/angles.h"
#include "core/common/error.h"
#include "core/planning/query.h"

namespace synergos::planning {
namespace {

double Uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);  // 53-bit draw in [0, 1)
}

Eigen::VectorXd Delta(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const std::vector<bool>& continuous) {
  Eigen::VectorXd d = b - a;
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    if (continuous[static_cast<std::size_t>(i)]) d[i] = WrapToPi(d[i]);
  }
  return d;
}

double SegmentMotion(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const std::vector<bool>& continuous) {
  return Delta(a, b, continuous).lpNorm<1>();
}

}  // namespace

double JointMotion(const std::vector<Eigen::VectorXd>& path, const std::vector<bool>& continuous) {
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) total += SegmentMotion(path[i], path[i + 1], continuous);
  return total;
}

ShortcutReport ShortcutPath(std::vector<Eigen::VectorXd>& path, GroupChecker& checker,
                            const synergy::SynergyBox* box, const ShortcutOptions& options,
                            std::mt19937_64& rng, const CancellationToken* stop) {
  if (options.attempts < 1) {
    throw InvalidArgument("shortcut.attempts", "expected >= 1, got " + std::to_string(options.attempts));
  }
  if (options.keep_in_box && box == nullptr) {
    throw InvalidArgument("shortcut.keep_in_box", "keeping the path in B_k needs PlanningRequest::box");
  }
  const std::vector<bool>& continuous = checker.continuous();
  ShortcutReport report;
  report.applied = true;
  const std::int64_t checks0 = checker.collision_checks();
  report.length_before = JointMotion(path, continuous);
  std::vector<double> cumulative;
  auto in_box = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    const Eigen::VectorXd d = Delta(a, b, continuous);
    const int steps = std::max(1, static_cast<int>(std::ceil(d.lpNorm<Eigen::Infinity>() / checker.resolution())));
    for (int k = 0; k <= steps; ++k) {
      const Eigen::VectorXd q = a + (static_cast<double>(k) / steps) * d;
      if (!box->Contains(AlignToBox(q, *box, continuous), 1e-6)) return false;
    }
    return true;
  };
  for (int attempt = 0; attempt < options.attempts; ++attempt) {
    if (path.size() < 3) break;
    if (stop != nullptr && stop->ShouldStop()) break;
    ++report.attempts;
    cumulative.assign(1, 0.0);
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      cumulative.push_back(cumulative.back() + SegmentMotion(path[i], path[i + 1], continuous));
    }
    const double total = cumulative.back();
    if (!(total > 0)) break;
    double u1 = Uniform(rng) * total, u2 = Uniform(rng) * total;
    if (u1 > u2) std::swap(u1, u2);
    auto segment_of = [&](double u) {
      const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), u);
      return std::min<std::size_t>(static_cast<std::size_t>(it - cumulative.begin()) - 1, path.size() - 2);
    };
    const std::size_t i = segment_of(u1), j = segment_of(u2);
    if (j <= i) continue;  // both on one segment: nothing to cut
    auto point = [&](std::size_t s, double u) {
      const double len = cumulative[s + 1] - cumulative[s];
      const double t = len > 0 ? std::clamp((u - cumulative[s]) / len, 0.0, 1.0) : 0.0;
      return Eigen::VectorXd(path[s] + t * Delta(path[s], path[s + 1], continuous));
    };
    const Eigen::VectorXd a = point(i, u1), b = point(j, u2);
    const double replaced = u2 - u1;
    const double shortcut = SegmentMotion(a, b, continuous);
    if (!(shortcut < replaced - 1e-9)) continue;
    if (options.keep_in_box && !in_box(a, b)) continue;
    // a and b lie on checked motions, but between their checked states: every new motion is
    // checked again at the resolution (CheckMotion includes its end state).
    if (!checker.IsValid(a)) continue;
    if (!checker.CheckMotion(path[i], a, stop) || !checker.CheckMotion(a, b, stop) ||
        !checker.CheckMotion(b, path[j + 1], stop)) {
      continue;
    }
    std::vector<Eigen::VectorXd> next(path.begin(), path.begin() + static_cast<std::ptrdiff_t>(i) + 1);
    auto push = [&](const Eigen::VectorXd& q) {
      if ((q - next.back()).lpNorm<Eigen::Infinity>() > 1e-9) next.push_back(q);
    };
    push(a);
    push(b);
    for (std::size_t k = j + 1; k < path.size(); ++k) push(path[k]);
    if ((next.back() - path.back()).lpNorm<Eigen::Infinity>() > 1e-9) next.push_back(path.back());
    next.back() = path.back();  // the exact goal stays
    path.swap(next);
    ++report.accepted;
  }
  report.length_after = JointMotion(path, continuous);
  report.collision_checks = checker.collision_checks() - checks0;
  return report;
}

}  // namespace synergos::planning
