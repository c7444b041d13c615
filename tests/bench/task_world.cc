#include "tests/bench/task_world.h"

#include <algorithm>
#include <array>
#include <memory>
#include <set>

#include "core/collision/collision_checker.h"
#include "core/planning/thread_pool.h"
#include "core/scene/scene.h"
#include "core/tasks/random.h"
#include "core/tasks/sampling.h"
#include "core/tasks/task_file.h"

namespace synergos::bench {

std::vector<std::string> LinksCarriedBy(const robot::RobotModel& robot, const std::string& link) {
  const int root = robot.FindLink(link);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < robot.links().size(); ++i) {
    for (int l = static_cast<int>(i); l >= 0;) {
      if (l == root) {
        out.push_back(robot.links()[i].name);
        break;
      }
      const int j = robot.links()[static_cast<std::size_t>(l)].parent_joint;
      if (j < 0) break;
      l = robot.joints()[static_cast<std::size_t>(j)].parent_link;
    }
  }
  return out;
}

namespace {

// The arm solutions (joint values, exactly) whose pairs of `arms` without the other arm's bodies were
// found collision-free: the last kSize of one arm.
class CleanArmSolutions {
 public:
  void Add(const Eigen::VectorXd& q, const std::vector<Eigen::Index>& index) {
    Eigen::Matrix<double, 6, 1>& slot = seen_[next_++ % kSize];
    for (int j = 0; j < 6; ++j) slot[j] = q[index[static_cast<std::size_t>(j)]];
    count_ = std::min(count_ + 1, kSize);
  }
  bool Contains(const Eigen::VectorXd& q, const std::vector<Eigen::Index>& index) const {
    for (std::size_t s = 0; s < count_; ++s) {
      bool same = true;
      for (int j = 0; j < 6 && same; ++j) same = seen_[s][j] == q[index[static_cast<std::size_t>(j)]];
      if (same) return true;
    }
    return false;
  }

 private:
  static constexpr std::size_t kSize = 16;
  std::array<Eigen::Matrix<double, 6, 1>, kSize> seen_;
  std::size_t next_ = 0, count_ = 0;
};

}  // namespace

namespace {

// The accept tests of one Table 4.2 sampling thread (SampleTable42Sets): its own checkers and caches.
// The pairs of `arms` fall into three parts: those without the right arm's bodies (the left arm's
// joints alone decide them), those without the left arm's, and those between the arms. A
// combination of the arms' IK solutions is valid (checker.IsValid) exactly when it is within the
// limits and no part has a colliding pair. So: a solution that collides on its own (with the body,
// the scene, itself) rejects every combination holding it (SampleTaskSets' accept_arm), and a
// combination of two solutions found clean on their own needs only the pairs between the arms
// checked.
class Table42Tests {
 public:
  Table42Tests(const robot::RobotModelPtr& model, const collision::CollisionWorldPtr& world,
               planning::GroupChecker& checker)
      : model_(model), arms_(model->FindGroup("arms")), checker_(checker), arm_checker_(world) {
    const collision::CollisionWorld& w = *world;
    const collision::PairSetPtr& pairs = w.GroupPairs("arms");
    const std::vector<int> left_bodies = w.BodiesMovedBy("left_arm"),
                           right_bodies = w.BodiesMovedBy("right_arm");
    alone_[0] = w.PairsWithout(*pairs, right_bodies);
    alone_[1] = w.PairsWithout(*pairs, left_bodies);
    between_ = w.PairsBetween(*pairs, left_bodies, right_bodies);
    // Each arm's coordinates in the group's order.
    for (int side = 0; side < 2; ++side) {
      for (int v : model->FindGroup(side == 0 ? "left_arm" : "right_arm").variables) {
        index_[side].push_back(static_cast<Eigen::Index>(
            std::find(arms_.variables.begin(), arms_.variables.end(), v) - arms_.variables.begin()));
      }
    }
  }

  bool Accept(const Eigen::VectorXd& full) {
    q_ = model_->GetGroupValues(arms_, full);
    if (clean_[0].Contains(q_, index_[0]) && clean_[1].Contains(q_, index_[1])) {
      return WithinLimits(q_) &&
             !arm_checker_.InCollision(checker_.FullState(q_), *between_, collision::Margin::kPlanning);
    }
    return checker_.IsValid(q_);
  }

  bool AcceptArm(const std::string& side, const Eigen::VectorXd& full) {
    q_ = model_->GetGroupValues(arms_, full);
    const int s = side == "left" ? 0 : 1;
    const bool ok =
        !arm_checker_.InCollision(checker_.FullState(q_), *alone_[s], collision::Margin::kPlanning);
    if (ok) clean_[s].Add(q_, index_[s]);
    return ok;
  }

 private:
  bool WithinLimits(const Eigen::VectorXd& g) const {  // as GroupChecker::IsValid
    for (Eigen::Index i = 0; i < g.size(); ++i) {
      if (checker_.continuous()[static_cast<std::size_t>(i)]) continue;
      if (!(g[i] >= checker_.lower()[i] - 1e-9 && g[i] <= checker_.upper()[i] + 1e-9)) return false;
    }
    return true;
  }

  robot::RobotModelPtr model_;
  const robot::Group& arms_;
  planning::GroupChecker& checker_;
  collision::CollisionChecker arm_checker_;
  collision::PairSetPtr alone_[2], between_;
  std::vector<Eigen::Index> index_[2];
  CleanArmSolutions clean_[2];
  Eigen::VectorXd q_;
};

server::SamplingTests TestsOf(const std::shared_ptr<Table42Tests>& t) {
  return {[t](const Eigen::VectorXd& full) { return t->Accept(full); },
          [t](const std::string& side, const Eigen::VectorXd& full) { return t->AcceptArm(side, full); }};
}

}  // namespace

server::TaskSets SampleTable42Sets(const robot::RobotModelPtr& model, const TaskWorld& world,
                                   const synergy::SynergyBox& box, int draws, std::uint64_t seed,
                                   planning::GroupChecker& checker, planning::ThreadPool* pool) {
  const robot::Group& arms = model->FindGroup("arms");
  Eigen::VectorXd reference = model->HomeState();
  model->SetGroupValues(arms, box.mean(), reference);
  const server::SamplingTests own = TestsOf(std::make_shared<Table42Tests>(model, world.world, checker));
  server::SamplingWorkers workers;
  workers.pool = pool;
  workers.make_tests = [&] {
    // Each extra thread: its own group checker, as `checker` (group "arms" at home).
    struct Owned {
      planning::GroupChecker checker;
      Table42Tests tests;
      Owned(const robot::RobotModelPtr& m, const collision::CollisionWorldPtr& w, double resolution)
          : checker(w, "arms", m->HomeState(), resolution), tests(m, w, checker) {}
    };
    auto owned = std::make_shared<Owned>(model, world.world, checker.resolution());
    std::shared_ptr<Table42Tests> tests(owned, &owned->tests);
    return TestsOf(tests);
  };
  return server::SampleTaskSets(model, arms, world.task, model->HomeState(), draws, seed, &reference,
                                own.accept, own.accept_arm, pool != nullptr ? &workers : nullptr);
}

TaskWorld BuildTaskWorld(const robot::RobotModelPtr& model, const std::string& robots,
                         const std::string& task_name) {
  TaskWorld tw;
  tw.task = tasks::LoadTask(robots + "/madar/tasks/" + task_name + ".json");
  const tasks::Task& task = tw.task;
  const scene::ScenePtr loaded = scene::Scene::Load(task.scene_path);
  std::vector<scene::SceneChange> changes;
  tasks::TaskRng rng(7);
  const tasks::TaskPoses poses = tasks::SampleTaskPoses(task, rng);
  std::set<std::string> handled;
  for (tasks::Hand hand : {tasks::Hand::kLeft, tasks::Hand::kRight}) {
    const tasks::HandTarget& target = poses.start.hand(hand);
    if (!target.present || target.grasp.empty()) continue;
    const tasks::Grasp* grasp = task.FindGrasp(target.grasp);
    const tasks::TaskObject* object = task.FindObject(grasp->object);
    const std::string flange = std::string(tasks::HandName(hand)) + "_flange";
    const Eigen::Isometry3d link_pose = target.flange_world.inverse() * poses.start.objects.at(object->name);
    const std::vector<std::string> touch = LinksCarriedBy(*model, flange);
    if (object->in_scene) {
      changes.push_back(scene::SceneChange::Attach(object->scene_object, flange, link_pose, touch));
    } else {
      auto o = std::make_shared<scene::Object>();
      o->name = object->name;
      o->pose = link_pose;
      const tasks::ShapeSpec& s = object->shape;
      scene::ObjectShape shape;
      shape.geometry = s.type == "box"        ? scene::Geometry::Box(s.size)
                       : s.type == "cylinder" ? scene::Geometry::Cylinder(s.radius, s.length)
                                              : scene::Geometry::Sphere(s.radius);
      o->shapes.push_back(shape);
      changes.push_back(scene::SceneChange::AttachNew(o, flange, touch));
    }
    handled.insert(object->in_scene ? object->scene_object : object->name);
    tw.attached.push_back(object->name + " on " + flange);
  }
  // The table scene holds the objects of every table task at nominal places inside the other
  // tasks' areas: only the furniture stays.
  for (const scene::ObjectPtr& o : loaded->objects()) {
    if (o->name != "table" && !handled.count(o->name)) changes.push_back(scene::SceneChange::Remove(o->name));
  }
  tw.world = collision::CollisionWorld::Build(model, loaded->Apply(changes));
  return tw;
}

}  // namespace synergos::bench
