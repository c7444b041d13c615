#pragma once
// The bookshelf problem of thesis Section 5.2.4 (Table 5.3, Fig 5.9) for the hand-arm multi-goal
// planner, shared by tests/planning/hand_arm_bookshelf_test.cc and `synergos-bench table5_3`
// (docs/experiments.md): the grasps' hand postures on the Allegro, the grasp goals of one task
// draw (Alg 14 lines 3-6) and the reference of H for hand motions. Header-only.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "core/collision/collision_checker.h"
#include "core/collision/collision_world.h"
#include "core/demo/generator_grasp.h"
#include "core/mapping/hand_mapper.h"
#include "core/planning/group_checker.h"
#include "core/planning/hand_arm_planner.h"
#include "core/robot/robot_model.h"
#include "core/synergy/basis.h"
#include "core/synergy/human_likeness.h"
#include "core/tasks/sampling.h"
#include "core/tasks/task.h"

namespace synergos::planning::bookshelf {

/// The planning margin of the bookshelf problem, m: 5 mm instead of the default 1 cm. The Allegro's
/// adjacent fingers lie closer than 1 cm to each other in most human hand postures (the grasp
/// models' own among them), so at 1 cm the hand's free space is a small fraction of its limits and
/// no planner solved the task within 10 s. Between two checked states (0.02 rad) a finger point
/// moves about 2 mm at most relative to the other fingers; returned paths are validated at the
/// validation margin (2 mm) afterwards (docs/experiments.md).
inline constexpr double kPlanningMargin = 0.005;

/// Group indices of `sub`'s variables inside `group`.
inline std::vector<int> IndicesIn(const robot::RobotModel& model, const std::string& group,
                                  const std::string& sub) {
  const robot::Group& g = model.FindGroup(group);
  std::vector<int> out;
  for (int v : model.FindGroup(sub).variables)
    out.push_back(
        static_cast<int>(std::find(g.variables.begin(), g.variables.end(), v) - g.variables.begin()));
  return out;
}

// H of the hand motions against one basis everywhere. The thesis's reference, recordings of free
// finger movements, does not exist here, and the grasp models hold zero-order synergies only; the
// reference is therefore the pooled postural synergies of every hand sample of the 180 grasp
// demonstrations (the five grasp models' covariances and means pooled), as a velocity basis of zero
// mean: a hand motion along the main postural synergies is human-like (docs/experiments.md).
inline synergy::SynergyBasis PooledHandBasis(const std::vector<const synergy::SynergyBasis*>& parts) {
  const Eigen::Index n = parts.front()->mean.size();
  double total = 0;
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(n);
  for (const synergy::SynergyBasis* b : parts) {
    total += b->num_samples;
    mean += b->num_samples * b->mean;
  }
  mean /= total;
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(n, n);
  for (const synergy::SynergyBasis* b : parts) {
    const Eigen::VectorXd d = b->mean - mean;
    cov += (b->num_samples - 1) * b->covariance + b->num_samples * d * d.transpose();
  }
  cov /= total - 1;
  return synergy::BasisFromCovariance(
      Eigen::VectorXd::Zero(n), cov, static_cast<int>(total),
      std::vector<synergy::CoordinateKind>(static_cast<std::size_t>(n), synergy::CoordinateKind::kLinear));
}

class ConstantFirstOrderField : public synergy::FirstOrderField {
 public:
  explicit ConstantFirstOrderField(synergy::SynergyBasis basis) : basis_(std::move(basis)) {}
  const synergy::SynergyBasis* BasisAt(const Eigen::VectorXd&) const override { return &basis_; }

 private:
  synergy::SynergyBasis basis_;
};

// The bookshelf problem of one run: the robot's state (home at the drawn base), the 8 grasp goals
// (Alg 14 lines 3-6) and why some were rejected.
struct BookshelfRun {
  Eigen::VectorXd start;  // full state
  planning::GraspGoals goals;
  std::vector<double> closure;  // per goal configuration: fraction of the closing motion kept
  std::vector<double> backoff;  // per goal configuration: the hand backed off from the grasp, m
  std::vector<std::string> names;
};

// The grasps' hand postures on the Allegro: the generator's posture template of each grasp type
// (docs/generated-demonstrations.md, the postures the grasp models were learned from) and its
// fully opened pre-grasp hand, both through the hand mapping of the models (core/mapping).
struct GraspPostures {
  Eigen::VectorXd open;
  std::map<std::string, Eigen::VectorXd> closed;  // by grasp type
};

inline GraspPostures MapGraspPostures(const robot::RobotModelPtr& model, const tasks::Task& task,
                                      const Eigen::VectorXd& context) {
  mapping::HandMapper mapper(model, mapping::Side::kRight);
  auto map = [&](const Eigen::VectorXd& human) {
    const std::vector<double> h(human.data(), human.data() + human.size());
    return mapper.Map(h, Eigen::VectorXd(), "hand", &context).q;
  };
  GraspPostures p;
  p.open = map(demo::OpenHandPosture());
  for (const tasks::Grasp& g : task.grasps) {
    if (!p.closed.count(g.type)) p.closed[g.type] = map(demo::GraspPostureTemplate(g.type));
  }
  return p;
}

// One run's goals (Alg 14 lines 3-6). Per grasp: the flange pose (object pose · grasp frame ·
// flange-in-hand) and closed-form IK of the right arm (GraspGoalConfigurations, every solution,
// nearest to the start first); the hand on its closing motion from the open pre-grasp hand to the
// grasp type's posture, kept up to the last posture (steps of 5 % of the motion) before anything
// comes within the planning margin. The grasps touch the cylinder (the palm of a wrap lies on it),
// so a contact grasp is always inside the 1 cm margin: the goal is the grasp's pre-contact
// configuration, the hand backed off along the grasp's approach direction (its pre-grasp offset) by
// the least of 0, 5, ..., 40 mm that leaves the open hand free; the last centimetres and the
// closing under contact are the grasp controller's. A grasp with no such configuration is rejected
// (line 5).
inline BookshelfRun BookshelfGoals(const robot::RobotModelPtr& model,
                                   const collision::CollisionWorldPtr& world, const tasks::Task& task,
                                   const tasks::TaskPoses& poses, const GraspPostures& postures,
                                   const std::string& group_name) {
  BookshelfRun run;
  run.start = model->HomeState();
  const Eigen::Isometry3d& base = poses.start.base_world;
  run.start[model->FindVariable("base_x_joint")] = base.translation().x();
  run.start[model->FindVariable("base_y_joint")] = base.translation().y();
  run.start[model->FindVariable("base_yaw_joint")] = std::atan2(base.linear()(1, 0), base.linear()(0, 0));
  const robot::Group& group = model->FindGroup(group_name);
  const std::vector<int> hand_idx = IndicesIn(*model, group_name, "right_hand");
  planning::GroupChecker checker(world, group_name, run.start, 0.02);
  collision::CollisionChecker contacts(world);
  const Eigen::Isometry3d flange_in_hand = tasks::MadarFlangeInHand();
  auto with_hand = [&](Eigen::VectorXd q, const Eigen::VectorXd& closed, double s) {
    for (std::size_t h = 0; h < hand_idx.size(); ++h) {
      const auto i = static_cast<Eigen::Index>(h);
      q[hand_idx[h]] = postures.open[i] + s * (closed[i] - postures.open[i]);
    }
    return q;
  };
  for (const tasks::Grasp& g : task.grasps) {
    const Eigen::Isometry3d hand_world = poses.goal.objects.at(g.object) * g.hand_in_object;
    const Eigen::Vector3d away = g.pregrasp_offset.norm() > 0
                                     ? Eigen::Vector3d(hand_world.linear() * g.pregrasp_offset.normalized())
                                     : Eigen::Vector3d(-hand_world.linear().col(0));
    const Eigen::VectorXd& closed = postures.closed.at(g.type);
    bool found = false;
    std::string why;
    for (int back = 0; back <= 8 && !found; ++back) {
      planning::GraspTarget t;
      t.name = g.name;
      t.family = g.family;
      Eigen::Isometry3d h = hand_world;
      h.translation() += 0.005 * back * away;
      t.flange_world = h * flange_in_hand;
      t.hand = closed;
      const planning::GraspGoals ik =
          planning::GraspGoalConfigurations(model, group_name, "right_arm", "right_hand", run.start, {t}, 8);
      if (ik.configurations.empty() && back == 0)
        why = ik.rejected.empty() ? "no IK solution" : ik.rejected.front();
      for (const Eigen::VectorXd& q : ik.configurations) {
        double kept = -1.0;
        for (int step = 0; step <= 20; ++step) {
          if (!checker.IsValid(with_hand(q, closed, step / 20.0))) break;
          kept = step / 20.0;
        }
        if (kept < 0) {
          if (back == 0 && why.empty()) {  // what the nearest solution's open hand touches at the grasp
            Eigen::VectorXd full = run.start;
            model->SetGroupValues(group, with_hand(q, closed, 0.0), full);
            for (const collision::Contact& k :
                 contacts.Contacts(full, *world->AllPairs(), collision::Margin::kPlanning)) {
              if (why.size() < 160) why += (why.empty() ? "" : ", ") + k.body_a + "–" + k.body_b;
            }
          }
          continue;
        }
        run.goals.configurations.push_back(with_hand(q, closed, kept));
        run.goals.families.push_back(g.family);
        run.goals.target.push_back(static_cast<int>(run.names.size()));
        run.closure.push_back(kept);
        run.backoff.push_back(0.005 * back);
        run.names.push_back(g.name);
        found = true;
        break;
      }
    }
    if (!found) run.goals.rejected.push_back(g.name + " (" + why + ")");
  }
  return run;
}

}  // namespace synergos::planning::bookshelf
