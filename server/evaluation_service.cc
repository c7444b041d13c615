// Evaluation service: validity of a path against a scene version (core/collision), its length and
// clearance, and the synergy metrics H (core/synergy/human_likeness.h), U (vector_field.h) and the
// share of the path in B_k (box.h).

#include <algorithm>
#include <cmath>

#include "core/collision/collision_checker.h"
#include "core/common/angles.h"
#include "core/common/error.h"
#include "core/synergy/human_likeness.h"
#include "core/synergy/vector_field.h"
#include "server/convert.h"
#include "server/services.h"

namespace synergos::server {
namespace {

// FoSBasis(q) of a model with one first-order basis and no synergy tree: the same basis everywhere.
class ConstantFirstOrderField : public synergy::FirstOrderField {
 public:
  explicit ConstantFirstOrderField(const synergy::SynergyBasis& basis) : basis_(basis) {}
  const synergy::SynergyBasis* BasisAt(const Eigen::VectorXd&) const override { return &basis_; }

 private:
  const synergy::SynergyBasis& basis_;
};

// Group-space difference b - a, continuous coordinates the shorter way round.
Eigen::VectorXd Difference(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const std::vector<bool>& continuous) {
  Eigen::VectorXd d = b - a;
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    if (continuous[static_cast<std::size_t>(i)]) d[i] = WrapToPi(d[i]);
  }
  return d;
}

void AddContacts(const std::vector<collision::Contact>& contacts, v1::PathViolation* v) {
  for (const collision::Contact& c : contacts) {
    v1::AllowedCollision* pc = v->add_contacts();
    pc->set_a(c.body_a);
    pc->set_b(c.body_b);
  }
}

}  // namespace

grpc::ServerUnaryReactor* EvaluationService::EvaluatePath(grpc::CallbackServerContext* ctx,
                                                          const v1::EvaluatePathRequest* req,
                                                          v1::EvaluatePathResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Evaluation.EvaluatePath", req, resp,
                    [this](Call& call, const v1::EvaluatePathRequest& r, v1::EvaluatePathResponse& out) {
    const RobotEntry& entry = state_.Robot(r.robot());
    const robot::RobotModel& robot = *entry.model;
    const robot::Group& group = FindGroup(robot, r.group(), "group");
    const std::vector<std::string> names = GroupJointNames(robot, group);
    const int n = static_cast<int>(names.size());

    // ---- input ----
    const v1::JointTrajectory& path = r.path();
    if (path.joint_names_size() != 0 &&
        !std::equal(names.begin(), names.end(), path.joint_names().begin(), path.joint_names().end())) {
      throw InvalidArgument("path.joint_names", "expected empty or the " + std::to_string(n) + " joints of group '" +
                                                    group.name + "' in group order");
    }
    if (path.points_size() == 0) throw InvalidArgument("path.points", "expected at least one point");
    std::vector<Eigen::VectorXd> q;
    for (int i = 0; i < path.points_size(); ++i) {
      const std::string f = "path.points[" + std::to_string(i) + "].positions";
      const auto& pos = path.points(i).positions();
      if (pos.size() != n) {
        throw InvalidArgument(f, "expected " + std::to_string(n) + " values (group '" + group.name + "'), got " +
                                     std::to_string(pos.size()));
      }
      Eigen::VectorXd v(n);
      for (int j = 0; j < n; ++j) v[j] = FiniteValue(pos.Get(j), f + "[" + std::to_string(j) + "] ('" + names[static_cast<std::size_t>(j)] + "')");
      q.push_back(std::move(v));
    }
    const Eigen::VectorXd base = FullStateFromProto(robot, r.base_state(), "base_state", robot.HomeState());
    const double max_step = r.max_step_rad() == 0.0 ? 0.02 : r.max_step_rad();
    if (!(max_step > 0.0) || !std::isfinite(max_step)) {
      throw InvalidArgument("max_step_rad", "expected a step > 0 rad, got " + std::to_string(r.max_step_rad()));
    }
    const double upstream_resolution = r.upstream_resolution() == 0.0 ? 0.01 : r.upstream_resolution();
    if (!(upstream_resolution > 0.0) || !std::isfinite(upstream_resolution)) {
      throw InvalidArgument("upstream_resolution", "expected a step > 0 rad, got " + std::to_string(r.upstream_resolution()));
    }
    ModelEntryPtr model;
    if (!r.model().empty()) {
      ModelRegistry::CheckName(r.model(), "model");
      model = state_.models->Find(r.model(), "model");
      if (model->model.provenance.joint_names != names) {
        throw InvalidArgument("model", "model '" + model->name + "' was learned on group '" +
                                           model->model.provenance.group_name + "', the path is of group '" + group.name + "'");
      }
    }
    SceneVersionPtr version = entry.scenes->Current();
    if (r.scene_version() != 0) version = entry.scenes->Get(r.scene_version());
    const collision::CollisionWorldPtr world = version->World();
    collision::Margin margin = collision::Margin::kValidation;
    if (r.margin() == v1::CHECK_MARGIN_PLANNING) margin = collision::Margin::kPlanning;
    if (r.margin() == v1::CHECK_MARGIN_NONE) margin = collision::Margin::kNone;
    collision::AllowedCollisions allowed(*world);
    for (int i = 0; i < r.allowed_collisions_size(); ++i) {
      const v1::AllowedCollision& a = r.allowed_collisions(i);
      try {
        allowed.Allow(a.a(), a.b());
      } catch (const NotFound& e) {
        throw NotFound("allowed_collisions[" + std::to_string(i) + "]: " + e.what());
      }
    }
    std::vector<bool> continuous;
    for (int v : group.variables) {
      continuous.push_back(robot.variables()[static_cast<std::size_t>(v)].topology == robot::Topology::kContinuous);
    }
    auto full = [&](const Eigen::VectorXd& g) {
      Eigen::VectorXd s = base;
      robot.SetGroupValues(group, g, s);
      return s;
    };
    out.set_scene_version(version->version());

    // ---- validity ----
    collision::CollisionChecker checker(world);
    const collision::PairSet& pairs = *world->AllPairs();
    collision::MotionParams motion;
    motion.max_step_rad = max_step;
    motion.max_step_m = 0.5 * max_step;
    bool valid = true;
    int states_checked = 0;
    v1::PathViolation* violation = nullptr;
    for (int i = 0; i < static_cast<int>(q.size()) && valid; ++i) {
      try {
        robot.CheckGroupValues(group, q[static_cast<std::size_t>(i)], "path.points[" + std::to_string(i) + "]");
      } catch (const InvalidArgument& e) {
        valid = false;
        violation = out.mutable_violation();
        violation->set_kind(v1::PathViolation::JOINT_LIMIT);
        violation->set_point(i);
        violation->set_segment(-1);
        violation->set_fraction(-1);
        violation->set_reason(e.what());
      }
    }
    for (int i = 0; i < static_cast<int>(q.size()) && valid; ++i) {
      call.CheckStop();
      const Eigen::VectorXd s = full(q[static_cast<std::size_t>(i)]);
      ++states_checked;
      if (checker.InCollision(s, pairs, margin, &allowed)) {
        valid = false;
        violation = out.mutable_violation();
        violation->set_kind(v1::PathViolation::COLLISION);
        violation->set_point(i);
        violation->set_segment(-1);
        violation->set_fraction(-1);
        AddContacts(checker.Contacts(s, pairs, margin, &allowed), violation);
        violation->set_reason("path.points[" + std::to_string(i) + "] is in collision");
        break;
      }
      if (i + 1 == static_cast<int>(q.size())) break;
      const Eigen::VectorXd t = full(q[static_cast<std::size_t>(i) + 1]);
      const collision::MotionResult m = checker.CheckMotion(s, t, pairs, margin, motion, &allowed);
      states_checked += m.states_checked;
      if (!m.valid) {
        valid = false;
        violation = out.mutable_violation();
        violation->set_kind(v1::PathViolation::COLLISION);
        violation->set_segment(i);
        violation->set_point(-1);
        violation->set_fraction(m.collision_fraction);
        const Eigen::VectorXd at = q[static_cast<std::size_t>(i)] +
                                   m.collision_fraction * Difference(q[static_cast<std::size_t>(i)], q[static_cast<std::size_t>(i) + 1], continuous);
        AddContacts(checker.Contacts(full(at), pairs, margin, &allowed), violation);
        violation->set_reason("segment " + std::to_string(i) + " collides at fraction " + std::to_string(m.collision_fraction));
      }
    }
    out.set_valid(valid);
    out.set_states_checked(states_checked);
    out.mutable_status()->set_code(valid ? v1::Status::SUCCESS : v1::Status::INVALID_PATH);
    if (violation) out.mutable_status()->set_reason(violation->reason());

    // ---- length (the group's weighted metric) ----
    double length = 0.0;
    double plain_length = 0.0;
    for (std::size_t i = 0; i + 1 < q.size(); ++i) {
      const Eigen::VectorXd d = Difference(q[i], q[i + 1], continuous);
      double w2 = 0.0;
      for (int j = 0; j < n; ++j) {
        const double w = static_cast<std::size_t>(j) < group.distance_weights.size() ? group.distance_weights[static_cast<std::size_t>(j)] : 1.0;
        w2 += w * d[j] * d[j];
      }
      length += std::sqrt(w2);
      plain_length += d.norm();
    }
    out.set_length(length);

    // ---- clearance: the group's moving bodies against the scene objects ----
    out.set_clearance(-1.0);
    const bool clearance = r.has_compute_clearance() ? r.compute_clearance() : true;
    const std::vector<int> scene_bodies = world->SceneObjectBodies();
    if (clearance && !scene_bodies.empty()) {
      const std::vector<int> moving = world->BodiesMovedBy(group.name);
      collision::DistanceResult best;
      best.distance = std::numeric_limits<double>::infinity();
      auto measure = [&](const Eigen::VectorXd& g) {
        const collision::DistanceResult d = checker.MinDistance(full(g), moving, scene_bodies);
        if (d.distance < best.distance) best = d;
      };
      for (std::size_t i = 0; i < q.size(); ++i) {
        call.CheckStop();
        measure(q[i]);
        if (i + 1 == q.size()) break;
        const Eigen::VectorXd d = Difference(q[i], q[i + 1], continuous);
        const int pieces = std::max(1, static_cast<int>(std::ceil(d.cwiseAbs().maxCoeff() / max_step)));
        for (int k = 1; k < pieces; ++k) measure(q[i] + (static_cast<double>(k) / pieces) * d);
      }
      if (best.body_a >= 0) {
        out.set_clearance(best.distance);
        out.set_clearance_robot_body(world->body(best.body_a).name);
        out.set_clearance_scene_body(world->body(best.body_b).name);
      }
    }

    // ---- synergy metrics ----
    out.set_human_likeness(-1.0);
    out.set_upstream(-1.0);
    out.set_fraction_in_box(-1.0);
    if (!model) return;
    out.set_model(model->name);
    out.set_model_revision(model->revision);
    out.set_model_sha256(model->sha256);
    const synergy::SynergyModel& m = model->model;
    const bool moves = q.size() >= 2 && plain_length > 0.0;
    if (moves && (m.synergy_tree || m.first_order)) {
      synergy::HumanLikenessParams hp;
      hp.continuous = continuous;
      std::optional<ConstantFirstOrderField> constant;
      const synergy::FirstOrderField* field = nullptr;
      if (m.synergy_tree) {
        field = &*m.synergy_tree;
      } else {
        constant.emplace(*m.first_order);
        field = &*constant;
      }
      out.set_human_likeness(synergy::HumanLikeness(*field, q, hp));
    }
    if (moves && m.synergy_tree) {
      synergy::UpstreamParams up;
      up.resolution = upstream_resolution;
      out.set_upstream(synergy::UpstreamCriterion(*m.synergy_tree, q, up));
    }
    if (model->box) {
      const synergy::SynergyBox& box = *model->box;
      // Continuous coordinates are compared with the representative nearest the box mean.
      auto near_box = [&](Eigen::VectorXd v) {
        for (int j = 0; j < n; ++j) {
          if (continuous[static_cast<std::size_t>(j)]) v[j] = box.mean()[j] + WrapToPi(v[j] - box.mean()[j]);
        }
        return v;
      };
      constexpr double kTolerance = 1e-6;
      if (!moves) {
        out.set_fraction_in_box(box.Contains(near_box(q[0]), kTolerance) ? 1.0 : 0.0);
      } else {
        double inside = 0.0;
        for (std::size_t i = 0; i + 1 < q.size(); ++i) {
          const Eigen::VectorXd d = Difference(q[i], q[i + 1], continuous);
          const double len = d.norm();
          if (len == 0.0) continue;
          const int pieces = std::max(1, static_cast<int>(std::ceil(len / 0.01)));
          for (int k = 0; k < pieces; ++k) {
            const Eigen::VectorXd mid = q[i] + ((k + 0.5) / pieces) * d;
            if (box.Contains(near_box(mid), kTolerance)) inside += len / pieces;
          }
        }
        out.set_fraction_in_box(inside / plain_length);
      }
    }
  });
}

}  // namespace synergos::server
