#include "core/tasks/sampling.h"

#include <cmath>
#include <sstream>

#include "core/common/error.h"

namespace synergos::tasks {

Eigen::Matrix3d RpyToMatrix(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d MadarFlangeInHand() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  // Columns: the flange axes in hand coordinates.
  t.linear().col(0) = Eigen::Vector3d(0, 0, -1);
  t.linear().col(1) = Eigen::Vector3d(0, 1, 0);
  t.linear().col(2) = Eigen::Vector3d(1, 0, 0);
  t.translation() = Eigen::Vector3d(-0.010, 0, 0);
  return t;
}

namespace {

constexpr double kPi = 3.14159265358979323846;

class Evaluator {
 public:
  Evaluator(const Task& task, const std::map<std::string, double>& params,
            const std::map<std::string, Eigen::Isometry3d>& areas)
      : task_(task), params_(params), areas_(areas) {}

  double Value(const Scalar& s) const {
    if (s.parameter.empty()) return s.offset;
    return s.sign * params_.at(s.parameter) + s.offset;
  }

  Eigen::Isometry3d Frame(const std::string& name, const Eigen::Isometry3d& base) const {
    if (name == "world") return Eigen::Isometry3d::Identity();
    if (name == "base") return base;
    return task_.FindFrame(name)->pose;
  }

  Eigen::Isometry3d Eval(const PoseExpr& e, const Eigen::Isometry3d& base,
                         const std::map<std::string, Eigen::Isometry3d>& objects) const {
    switch (e.kind) {
      case PoseExpr::Kind::kArea: return areas_.at(e.area);
      case PoseExpr::Kind::kPolar: {
        const double a = Value(e.azimuth) + e.azimuth_offset;
        const double r = Value(e.radius);
        Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
        local.translation() = Eigen::Vector3d(r * std::cos(a), r * std::sin(a), Value(e.height));
        local.linear() = RpyToMatrix(0, 0, a + kPi + Value(e.heading));
        return Frame(e.frame, base) * local;
      }
      case PoseExpr::Kind::kChain: {
        Eigen::Isometry3d pose = e.relative_to.empty() ? Frame(e.frame, base) : objects.at(e.relative_to);
        for (const TransformExpr& t : e.chain) {
          Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
          step.translation() = Eigen::Vector3d(Value(t.position[0]), Value(t.position[1]), Value(t.position[2]));
          step.linear() = RpyToMatrix(Value(t.rpy[0]), Value(t.rpy[1]), Value(t.rpy[2]));
          pose = pose * step;
        }
        return pose;
      }
    }
    return Eigen::Isometry3d::Identity();
  }

 private:
  const Task& task_;
  const std::map<std::string, double>& params_;
  const std::map<std::string, Eigen::Isometry3d>& areas_;
};

void DrawParameters(const std::vector<Parameter>& ps, TaskRng& rng, const SampleOptions& options,
                    std::map<std::string, double>& out) {
  for (const Parameter& p : ps) {
    // Always draw, so that fixing one parameter does not shift the others' samples.
    double v = p.discrete() ? p.values[rng.Index(p.values.size())] : rng.Uniform(p.lo, p.hi);
    auto it = options.fixed.find(p.name);
    if (it != options.fixed.end()) {
      v = it->second;
      bool ok = std::isfinite(v) && v >= p.lo && v <= p.hi;
      if (ok && p.discrete()) {
        ok = false;
        for (double x : p.values) ok = ok || std::abs(x - v) <= 1e-12;
      }
      if (!ok) {
        std::ostringstream msg;
        msg << "expected a value of parameter '" << p.name << "' in [" << p.lo << ", " << p.hi << "]"
            << (p.discrete() ? " among its listed values" : "") << ", got " << v;
        throw InvalidArgument("fixed." + p.name, msg.str());
      }
    }
    out[p.name] = v;
  }
}

HandTarget MakeTarget(const Eigen::Isometry3d& hand_world, const Eigen::Isometry3d& base,
                      const Eigen::Isometry3d& flange_in_hand) {
  HandTarget t;
  t.present = true;
  t.hand_world = hand_world;
  t.flange_world = hand_world * flange_in_hand;
  t.flange_in_base = base.inverse() * t.flange_world;
  t.pregrasp_hand_world = t.hand_world;
  t.pregrasp_flange_world = t.flange_world;
  return t;
}

struct HandChoice {
  const Grasp* grasp = nullptr;
};

SetPoses EvaluateSet(const Task& task, const ConstraintSet& set, const Evaluator& ev,
                     const HandChoice choice[2], const SampleOptions& options) {
  SetPoses out;
  out.base_world = set.has_base ? ev.Eval(set.base, Eigen::Isometry3d::Identity(), {}) : task.nominal_base;
  for (const ObjectPlacement& p : set.objects) out.objects[p.object] = ev.Eval(p.pose, out.base_world, out.objects);
  for (int h = 0; h < 2; ++h) {
    const HandRequirement& req = h == 0 ? set.left : set.right;
    HandTarget& target = h == 0 ? out.left : out.right;
    if (req.kind == HandRequirement::Kind::kGrasp) {
      const Grasp* g = choice[h].grasp;
      target = MakeTarget(out.objects.at(g->object) * g->hand_in_object, out.base_world, options.flange_in_hand);
      target.grasp = g->name;
      target.object = g->object;
      target.type = g->type;
      target.family = g->family;
      Eigen::Isometry3d pre = target.hand_world;
      pre.translation() += target.hand_world.linear() * g->pregrasp_offset;
      target.pregrasp_hand_world = pre;
      target.pregrasp_flange_world = pre * options.flange_in_hand;
    } else if (req.kind == HandRequirement::Kind::kPose) {
      target = MakeTarget(ev.Eval(req.pose, out.base_world, out.objects), out.base_world, options.flange_in_hand);
    }
  }
  return out;
}

Eigen::Isometry3d Perturb(const Eigen::Isometry3d& pose, double dp, double dr, TaskRng& rng) {
  Eigen::Vector3d d, w;
  for (int i = 0; i < 3; ++i) d[i] = rng.Uniform(-dp, dp);
  for (int i = 0; i < 3; ++i) w[i] = rng.Uniform(-dr, dr);
  Eigen::Isometry3d out = pose;
  out.translation() += d;
  if (w.norm() > 0) out.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * pose.linear();
  return out;
}

SetPoses RecordedSet(const RecordedPoses& r, const RecordingsSpec& spec, TaskRng& rng,
                     const SampleOptions& options) {
  SetPoses out;
  out.base_world = r.base;
  const Eigen::Isometry3d hand_in_flange = options.flange_in_hand.inverse();
  for (int h = 0; h < 2; ++h) {
    const bool has = h == 0 ? r.has_left : r.has_right;
    const Eigen::Isometry3d flange =
        Perturb(h == 0 ? r.left_flange : r.right_flange, spec.position_spread_m, spec.orientation_spread_rad, rng);
    if (!has) continue;
    (h == 0 ? out.left : out.right) = MakeTarget(flange * hand_in_flange, r.base, options.flange_in_hand);
  }
  return out;
}

}  // namespace

TaskPoses SampleTaskPoses(const Task& task, TaskRng& rng, const SampleOptions& options) {
  TaskPoses out;
  if (task.kind == "from_recordings") {
    if (task.recordings.queries.empty()) {
      throw FailedPrecondition(task.source + ": recordings.queries: the task's " +
                               std::to_string(task.recordings.sources.size()) +
                               " recordings are not mapped yet (the learner fills the queries)");
    }
    const RecordedQuery& q = task.recordings.queries[rng.Index(task.recordings.queries.size())];
    out.start = RecordedSet(q.start, task.recordings, rng, options);
    out.goal = RecordedSet(q.goal, task.recordings, rng, options);
    return out;
  }
  for (const auto& [name, value] : options.fixed) {
    bool known = false;
    for (const auto* ps : {&task.parameters, &task.start.parameters, &task.goal.parameters}) {
      for (const Parameter& p : *ps) known = known || p.name == name;
    }
    if (!known) throw InvalidArgument("fixed." + name, "expected a parameter of task '" + task.name + "'");
  }
  DrawParameters(task.parameters, rng, options, out.parameters);
  std::map<std::string, Eigen::Isometry3d> areas;
  for (const Area& a : task.areas) {
    const Eigen::Vector3d u(rng.Uniform(-0.5 * a.size.x(), 0.5 * a.size.x()),
                            rng.Uniform(-0.5 * a.size.y(), 0.5 * a.size.y()),
                            rng.Uniform(-0.5 * a.size.z(), 0.5 * a.size.z()));
    const double yaw = rng.Uniform(a.yaw_lo, a.yaw_hi);
    const Eigen::Isometry3d frame = a.frame == "world" ? Eigen::Isometry3d::Identity() : task.FindFrame(a.frame)->pose;
    Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
    local.translation() = a.center + u;
    local.linear() = RpyToMatrix(0, 0, yaw);
    areas[a.name] = frame * local;
  }
  DrawParameters(task.start.parameters, rng, options, out.parameters);
  DrawParameters(task.goal.parameters, rng, options, out.parameters);
  HandChoice start_choice[2], goal_choice[2];
  for (auto [set, choice] : {std::pair<const ConstraintSet*, HandChoice*>{&task.start, start_choice},
                             std::pair<const ConstraintSet*, HandChoice*>{&task.goal, goal_choice}}) {
    for (int h = 0; h < 2; ++h) {
      const HandRequirement& req = h == 0 ? set->left : set->right;
      if (req.kind != HandRequirement::Kind::kGrasp) continue;
      choice[h].grasp = task.FindGrasp(req.grasps[rng.Index(req.grasps.size())]);
    }
  }
  const Evaluator ev(task, out.parameters, areas);
  out.start = EvaluateSet(task, task.start, ev, start_choice, options);
  out.goal = EvaluateSet(task, task.goal, ev, goal_choice, options);
  return out;
}

std::vector<std::map<std::string, double>> EnumerateDiscreteParameters(const Task& task) {
  std::vector<const Parameter*> axes;
  for (const auto* ps : {&task.parameters, &task.start.parameters, &task.goal.parameters}) {
    for (const Parameter& p : *ps) {
      if (p.discrete()) axes.push_back(&p);
    }
  }
  std::vector<std::map<std::string, double>> out(1);
  for (const Parameter* p : axes) {
    std::vector<std::map<std::string, double>> next;
    for (const auto& partial : out) {
      for (double v : p->values) {
        auto m = partial;
        m[p->name] = v;
        next.push_back(std::move(m));
      }
    }
    out = std::move(next);
  }
  if (axes.empty()) out.clear();
  return out;
}

}  // namespace synergos::tasks
