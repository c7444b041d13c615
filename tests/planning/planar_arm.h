#pragma once
// The conceptual example of thesis Section 4.3.2 (Fig 4.8, Table 4.5): a 2-link planar arm moving
// between two configurations among circular obstacles, with three demonstration paths. Shared by
// tests/planning/hd_rrtstar_test.cc and `synergos-bench hd`. The thesis gives no dimensions; these
// are ours: links of 1.0 m and 0.8 m from the origin, C = [-π, π]² (no wrap), three discs. The
// straight start-goal motion crosses a C-obstacle band; the demonstrations go round its upper end
// on a wide arc (collision-free here; the thesis's were not all).

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "core/planning/potential_field.h"

namespace synergos::planning::planar {

struct Disc {
  Eigen::Vector2d centre;
  double radius;
};

struct PlanarArm {
  double l1 = 1.0, l2 = 0.8;
  std::vector<Disc> discs = {{{1.1, 1.0}, 0.3}, {{-0.6, 1.3}, 0.3}, {{0.3, -1.2}, 0.35}};
  Eigen::VectorXd start = Eigen::Vector2d(0.0, 0.0);
  Eigen::VectorXd goal = Eigen::Vector2d(1.4, 0.0);

  static double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const Eigen::Vector2d d = b - a;
    const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (p - a - t * d).norm();
  }
  /// Distance of the links to disc j, m (negative: penetrating).
  double DiscDistance(const Eigen::VectorXd& q, std::size_t j) const {
    const Eigen::Vector2d o(0, 0);
    const Eigen::Vector2d e(l1 * std::cos(q[0]), l1 * std::sin(q[0]));
    const Eigen::Vector2d t = e + Eigen::Vector2d(l2 * std::cos(q[0] + q[1]), l2 * std::sin(q[0] + q[1]));
    const Disc& c = discs[j];
    return std::min(SegmentDistance(c.centre, o, e), SegmentDistance(c.centre, e, t)) - c.radius;
  }
  bool Valid(const Eigen::VectorXd& q) const {
    for (std::size_t j = 0; j < discs.size(); ++j) {
      if (DiscDistance(q, j) <= 0) return false;
    }
    return std::abs(q[0]) <= M_PI && std::abs(q[1]) <= M_PI;
  }
  /// Three demonstrations from the start to the goal round the upper end of the band that blocks
  /// the straight motion: one polyline through (-0.35, 1.2), (-0.15, 2.1), (0.8, 2.0) and two
  /// copies with its inner waypoints shifted by (-0.12, 0.15) and (0.12, -0.12) rad.
  std::vector<std::vector<Eigen::VectorXd>> Demonstrations() const {
    const Eigen::Vector2d inner[3] = {{-0.35, 1.2}, {-0.15, 2.1}, {0.8, 2.0}};
    const Eigen::Vector2d offsets[3] = {{0.0, 0.0}, {-0.12, 0.15}, {0.12, -0.12}};
    std::vector<std::vector<Eigen::VectorXd>> demos;
    for (const auto& o : offsets) {
      std::vector<Eigen::VectorXd> p = {start};
      for (const auto& w : inner) p.push_back(w + o);
      p.push_back(goal);
      demos.push_back(p);
    }
    return demos;
  }
};

/// V_obs of Eq 4.8 for the planar arm: one arm, one obstacle per disc.
class PlanarArmDistances : public WorkspaceDistances {
 public:
  explicit PlanarArmDistances(PlanarArm arm) : arm_(std::move(arm)) {}
  int num_arms() const override { return 1; }
  int num_obstacles() const override { return static_cast<int>(arm_.discs.size()); }
  void Compute(const Eigen::VectorXd& q, WorkspaceDistanceValues& out) override {
    out.arm_obstacle.resize(arm_.discs.size());
    for (std::size_t j = 0; j < arm_.discs.size(); ++j) out.arm_obstacle[j] = std::max(0.0, arm_.DiscDistance(q, j));
  }

 private:
  PlanarArm arm_;
};

class PlanarArmValidity : public ompl::base::StateValidityChecker {
 public:
  PlanarArmValidity(const ompl::base::SpaceInformationPtr& si, PlanarArm arm)
      : ompl::base::StateValidityChecker(si), arm_(std::move(arm)) {}
  bool isValid(const ompl::base::State* s) const override {
    const double* x = s->as<ompl::base::RealVectorStateSpace::StateType>()->values;
    return arm_.Valid(Eigen::Vector2d(x[0], x[1]));
  }

 private:
  PlanarArm arm_;
};

/// The 2-D space [-π, π]², motions checked every 0.01 rad (0.1 % of the extent 8.9 rad).
inline ompl::base::SpaceInformationPtr MakeSpaceInformation(const PlanarArm& arm) {
  auto space = std::make_shared<ompl::base::RealVectorStateSpace>(2);
  space->setBounds(-M_PI, M_PI);
  auto si = std::make_shared<ompl::base::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<PlanarArmValidity>(si, arm));
  si->setStateValidityCheckingResolution(0.01 / space->getMaximumExtent());
  return si;
}

}  // namespace synergos::planning::planar
