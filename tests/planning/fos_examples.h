#pragma once
// The conceptual examples of thesis Section 4.4.3 and a MADAR arms problem for the first-order
// planners, shared by tests/planning/fos_planners_test.cc and tests/bench/bench_fos.cc
// (docs/planning.md, "First-order planners"). Header-only; OMPL-facing.
//
// - The unit square [0, 1]² (a 2-D point robot, no obstacles; optionally a full-height wall that makes
//   the problem unsolvable, for the termination tests), start and goal states, seeded samplers.
// - The four vector fields of Table 4.8 / Fig 4.13. The thesis shows them only as stream plots; these
//   four are ours, chosen so that the straight start-goal line is not the lowest-U path: (a) a
//   solid-body vortex about the centre, (b) two jets (rightward along the bottom, upward along the
//   right side), (c) a shear flow (left at the bottom, right at the top), (d) a single gyre (up the
//   left side, right along the top).
// - The four-region example of Fig 4.15: a synergy tree built by BuildSynergyTree from synthetic
//   samples whose velocities point down (left third), right (middle-bottom), up (right third) and
//   nowhere in particular (middle-top).
// - MADAR's arms, home -> ready: a synergy tree from synthetic demonstrations along that line.

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/planning/ompl_bridge.h"
#include "core/synergy/basis.h"
#include "core/synergy/box.h"
#include "core/synergy/synergy_tree.h"
#include "core/synergy/vector_field.h"

namespace synergos::planning::fos_examples {

// ---- Table 4.8 / Fig 4.13: four fields on the unit square ----------------------------------------

inline constexpr int kNumFields = 4;

class UnitSquareField : public synergy::VectorField {
 public:
  explicit UnitSquareField(int which) : which_(which) {}
  Eigen::VectorXd At(const Eigen::VectorXd& q) const override {
    const double x = q[0], y = q[1], pi = M_PI;
    Eigen::VectorXd f(2);
    switch (which_) {
      case 0:  // (a) vortex: counter-clockwise solid-body rotation about the centre
        f << -(y - 0.5), x - 0.5;
        f *= 2.0;
        break;
      case 1:  // (b) jets: rightward along the bottom edge, upward along the right edge
        f << 2.0 * std::exp(-std::pow(y / 0.2, 2)), 2.0 * std::exp(-std::pow((1.0 - x) / 0.2, 2));
        break;
      case 2:  // (c) shear: leftward at the bottom, rightward at the top
        f << 2.0 * y - 1.0, 0.0;
        break;
      default:  // (d) gyre: clockwise, up the left side and right along the top
        f << -std::sin(pi * x) * std::cos(pi * y), std::cos(pi * x) * std::sin(pi * y);
        break;
    }
    return f;
  }

 private:
  int which_;
};

inline const char* FieldName(int which) {
  static const char* names[] = {"a_vortex", "b_jets", "c_shear", "d_gyre"};
  return names[which];
}

inline Eigen::VectorXd Vec2(double x, double y) {
  Eigen::VectorXd v(2);
  v << x, y;
  return v;
}

/// Table 4.8 problems: bottom-left to top-right corner.
inline Eigen::VectorXd FieldStart() { return Vec2(0.05, 0.05); }
inline Eigen::VectorXd FieldGoal() { return Vec2(0.95, 0.95); }
/// Fig 4.15: top-left to top-right corner.
inline Eigen::VectorXd RegionStart() { return Vec2(0.05, 0.95); }
inline Eigen::VectorXd RegionGoal() { return Vec2(0.95, 0.95); }

/// The unit square as an OMPL problem: valid = inside the square (and, with `wall`, not in the strip
/// 0.45 <= x <= 0.55, which separates start and goal completely). Motions are checked every 0.005.
struct UnitSquare {
  ompl::base::StateSpacePtr space;
  ompl::base::SpaceInformationPtr si;
  ompl::base::ProblemDefinitionPtr pdef;
};

inline UnitSquare MakeUnitSquare(const Eigen::VectorXd& start, const Eigen::VectorXd& goal, std::uint64_t seed,
                                 bool wall = false) {
  namespace ob = ompl::base;
  UnitSquare u;
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  space->setBounds(0.0, 1.0);
  SeedSamplers(*space, seed);
  u.space = space;
  u.si = std::make_shared<ob::SpaceInformation>(space);
  ob::SpaceInformation* raw = u.si.get();
  u.si->setStateValidityChecker([raw, wall](const ob::State* s) {
    if (!raw->satisfiesBounds(s)) return false;
    const double x = s->as<ob::RealVectorStateSpace::StateType>()->values[0];
    return !(wall && x >= 0.45 && x <= 0.55);
  });
  u.si->setStateValidityCheckingResolution(0.005 / space->getMaximumExtent());
  u.si->setup();
  ob::ScopedState<> s(space), g(space);
  s[0] = start[0];
  s[1] = start[1];
  g[0] = goal[0];
  g[1] = goal[1];
  u.pdef = std::make_shared<ob::ProblemDefinition>(u.si);
  u.pdef->setStartAndGoalStates(s, g);
  return u;
}

/// The solution path of `pdef` as 2-D points.
inline std::vector<Eigen::VectorXd> PathPoints(const ompl::base::ProblemDefinition& pdef) {
  namespace ob = ompl::base;
  std::vector<Eigen::VectorXd> out;
  auto& path = static_cast<ompl::geometric::PathGeometric&>(*pdef.getSolutionPath());
  for (const ob::State* s : path.getStates()) {
    const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    out.push_back(Vec2(v[0], v[1]));
  }
  return out;
}

// ---- Fig 4.15: the four-region synergy tree ---------------------------------------------------------

/// A box B = B_k over the unit square (μ = centre, axes = x and y, half sides 0.5): the frame of the
/// four-region tree (samples spread uniformly over a square have an isotropic covariance, so their own
/// basis would have arbitrary axes).
inline synergy::SynergyBox UnitSquareBox() {
  synergy::SynergyBoxParams params;
  params.beta = 0.0;
  const double lambda = synergy::BoxLambda(params.alpha, 2);
  synergy::SynergyBasis b;
  b.mean = Vec2(0.5, 0.5);
  b.sigma = Vec2(0.5 / lambda, 0.5 / lambda * (1.0 - 1e-9));
  b.covariance = b.sigma.array().square().matrix().asDiagonal();
  b.axes = Eigen::MatrixXd::Identity(2, 2);
  b.num_samples = 2;
  b.kinds.assign(2, synergy::CoordinateKind::kLinear);
  return synergy::SynergyBox(b, params);
}

/// The region of Fig 4.15-a of a point: 0 left (down), 1 middle-bottom (right), 2 right (up), 3
/// middle-top (no clear direction).
inline int Region(double x, double y) {
  if (x < 1.0 / 3.0) return 0;
  if (x > 2.0 / 3.0) return 2;
  return y < 0.5 ? 1 : 3;
}

inline std::shared_ptr<const synergy::SynergyTree> FourRegionTree(int samples = 4000, std::uint64_t seed = 5) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd q(samples, 2), v(samples, 2);
  for (int i = 0; i < samples; ++i) {
    const double x = u(rng), y = u(rng);
    q.row(i) << x, y;
    // Speed varies along the preferred direction (the first synergy), little across it.
    const double speed = 1.0 + 0.4 * n(rng), across = 0.05 * n(rng);
    switch (Region(x, y)) {
      case 0:
        v.row(i) << across, -speed;
        break;
      case 1:
        v.row(i) << speed, across;
        break;
      case 2:
        v.row(i) << across, speed;
        break;
      default:
        v.row(i) << 0.4 * n(rng), 0.4 * n(rng);
        break;
    }
  }
  return std::make_shared<const synergy::SynergyTree>(synergy::BuildSynergyTree(q, v, UnitSquareBox()));
}

// ---- MADAR arms: a synergy tree along home -> ready ----------------------------------------------------

/// Synthetic demonstrations q = home + t (ready - home) + 0.5 g1 d1 + 0.3 g2 d2 + 0.01 g (as the
/// planning tests' LineBox), velocities along ready - home with a varying speed and 2 % isotropic
/// noise. B_k (β = 0.05, the 95 % rule) of their zero-order basis frames the tree.
inline std::shared_ptr<const synergy::SynergyTree> LineTree(const Eigen::VectorXd& home, const Eigen::VectorXd& ready,
                                                            int samples = 1200, std::uint64_t seed = 42) {
  const int dim = static_cast<int>(home.size());
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Eigen::VectorXd d1(dim), d2(dim);
  for (int i = 0; i < dim; ++i) {
    d1[i] = normal(rng);
    d2[i] = normal(rng);
  }
  d1.normalize();
  d2 -= d2.dot(d1) * d1;
  d2.normalize();
  const Eigen::VectorXd dir = (ready - home).normalized();
  Eigen::MatrixXd q(samples, dim), v(samples, dim);
  for (int s = 0; s < samples; ++s) {
    const double t = uniform(rng);
    Eigen::VectorXd c = home + t * (ready - home) + 0.5 * normal(rng) * d1 + 0.3 * normal(rng) * d2;
    Eigen::VectorXd w = (1.0 + 0.3 * normal(rng)) * dir;
    for (int i = 0; i < dim; ++i) {
      c[i] += 0.01 * normal(rng);
      w[i] += 0.02 * normal(rng);
    }
    q.row(s) = c.transpose();
    v.row(s) = w.transpose();
  }
  const auto basis = synergy::ComputeBasis(q, std::vector<synergy::CoordinateKind>(
                                                  static_cast<std::size_t>(dim), synergy::CoordinateKind::kAngular));
  const synergy::SynergyBox box(basis);  // β = 0.05: the 95 % rule
  return std::make_shared<const synergy::SynergyTree>(synergy::BuildSynergyTree(q, v, box));
}

}  // namespace synergos::planning::fos_examples
