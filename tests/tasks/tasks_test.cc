// Tests of core/tasks: every shipped task file loads; query sampling is deterministic per seed,
// stays within the declared ranges and realises the thesis's constraint sets (the pre-assembly
// pose, the pour above the glass, the box shared by start and goal, the 216 approach starts);
// malformed files give errors naming the file and the field.

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "core/common/error.h"
#include "core/tasks/grasp_taxonomy.h"
#include "core/tasks/sampling.h"
#include "core/tasks/task_file.h"

namespace synergos::tasks {
namespace {

const std::string kTasks = std::string(SYNERGOS_TEST_ROBOTS_DIR) + "/madar/tasks";

Task Load(const std::string& name) { return LoadTask(kTasks + "/" + name + ".json"); }

template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected InvalidArgument";
  return "";
}

bool SamePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double tol = 1e-12) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff() <= tol;
}

TEST(TaskFiles, EveryShippedFileLoads) {
  const std::vector<std::string> files = ListTaskFiles(kTasks);
  std::set<std::string> names;
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    Task t;
    ASSERT_NO_THROW(t = LoadTask(f));
    EXPECT_FALSE(t.file_sha256.empty());
    names.insert(t.name);
  }
  for (const char* n : {"assembly", "pouring", "box", "bottle", "approach", "bookshelf_grasp", "free_movement",
                        "lego_assembly_recorded"}) {
    EXPECT_TRUE(names.count(n)) << n;
  }
}

TEST(TaskFiles, ThesisGoalDimensions) {
  EXPECT_EQ(Load("assembly").goal.dimension, 7);  // box 6 DOF + can spin (Section 4.2.3)
  EXPECT_EQ(Load("pouring").goal.dimension, 7);   // glass 3 + height 1 + orientation 3
  EXPECT_EQ(Load("box").goal.dimension, 6);       // box 3 + cube orientation 3
  EXPECT_EQ(Load("bottle").goal.dimension, 7);
}

TEST(GraspTaxonomy, FifteenTypesInFourFamilies) {
  ASSERT_EQ(GraspTypes().size(), 15u);
  std::set<int> families;
  std::set<std::string> names;
  for (const GraspTypeInfo& g : GraspTypes()) {
    families.insert(g.family);
    names.insert(g.name);
  }
  EXPECT_EQ(families, (std::set<int>{1, 2, 3, 4}));
  EXPECT_EQ(names.size(), 15u);
  // Fig 5.10: these four are from four different families.
  std::set<int> fig510;
  for (const char* n : {"thumb_2_finger", "thumb_3_finger", "medium_wrap", "lateral_pinch"}) {
    fig510.insert(FindGraspType(n)->family);
  }
  EXPECT_EQ(fig510.size(), 4u);
  EXPECT_EQ(FindGraspType("platform"), nullptr);
}

TEST(Sampling, DeterministicPerSeedAndDifferentAcrossSeeds) {
  for (const char* name : {"assembly", "pouring", "box", "bottle", "approach", "bookshelf_grasp", "free_movement"}) {
    SCOPED_TRACE(name);
    const Task t = Load(name);
    TaskRng a(42), b(42), c(43);
    const TaskPoses pa = SampleTaskPoses(t, a);
    const TaskPoses pb = SampleTaskPoses(t, b);
    const TaskPoses pc = SampleTaskPoses(t, c);
    EXPECT_EQ(pa.parameters, pb.parameters);
    for (const auto& [obj, pose] : pa.goal.objects) EXPECT_TRUE(SamePose(pose, pb.goal.objects.at(obj), 0.0));
    EXPECT_TRUE(SamePose(pa.goal.base_world, pb.goal.base_world, 0.0));
    if (pa.goal.right.present) {
      EXPECT_TRUE(SamePose(pa.goal.right.flange_world, pb.goal.right.flange_world, 0.0));
    }
    bool differs = pa.parameters != pc.parameters;
    for (const auto& [obj, pose] : pa.start.objects) differs = differs || !SamePose(pose, pc.start.objects.at(obj));
    EXPECT_TRUE(differs);
  }
}

TEST(Sampling, WithinDeclaredRanges) {
  for (const char* name : {"assembly", "pouring", "box", "bottle", "approach", "bookshelf_grasp", "free_movement"}) {
    SCOPED_TRACE(name);
    const Task t = Load(name);
    TaskRng rng(7);
    for (int k = 0; k < 200; ++k) {
      const TaskPoses p = SampleTaskPoses(t, rng);
      for (const auto* ps : {&t.parameters, &t.start.parameters, &t.goal.parameters}) {
        for (const Parameter& param : *ps) {
          const double v = p.parameters.at(param.name);
          EXPECT_GE(v, param.lo);
          EXPECT_LE(v, param.hi);
          if (param.discrete()) {
            EXPECT_NE(std::find(param.values.begin(), param.values.end(), v), param.values.end());
          }
        }
      }
      // Objects placed by an area lie inside it.
      for (const auto* set : {&t.start, &t.goal}) {
        const SetPoses& sp = set == &t.start ? p.start : p.goal;
        for (const ObjectPlacement& pl : set->objects) {
          if (pl.pose.kind != PoseExpr::Kind::kArea) continue;
          const Area* a = t.FindArea(pl.pose.area);
          const Eigen::Isometry3d frame = a->frame == "world" ? Eigen::Isometry3d::Identity() : t.FindFrame(a->frame)->pose;
          const Eigen::Isometry3d local = frame.inverse() * sp.objects.at(pl.object);
          const Eigen::Vector3d d = local.translation() - a->center;
          for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(d[i]), 0.5 * a->size[i] + 1e-12);
          const double yaw = std::atan2(local.linear()(1, 0), local.linear()(0, 0));
          EXPECT_GE(yaw, a->yaw_lo - 1e-12);
          EXPECT_LE(yaw, a->yaw_hi + 1e-12);
          EXPECT_NEAR(local.linear()(2, 2), 1.0, 1e-12);  // upright on the table
        }
        // Grasp targets: hand frame = object * grasp frame, flange = hand * flange_in_hand.
        for (Hand h : {Hand::kLeft, Hand::kRight}) {
          const HandTarget& ht = sp.hand(h);
          if (!ht.present) continue;
          EXPECT_TRUE(SamePose(ht.flange_world, ht.hand_world * MadarFlangeInHand(), 1e-12));
          EXPECT_TRUE(SamePose(sp.base_world * ht.flange_in_base, ht.flange_world, 1e-12));
          if (!ht.grasp.empty()) {
            const Grasp* g = t.FindGrasp(ht.grasp);
            EXPECT_TRUE(SamePose(ht.hand_world, sp.objects.at(g->object) * g->hand_in_object, 1e-12));
            EXPECT_NEAR((ht.pregrasp_hand_world.translation() - ht.hand_world.translation()).norm(),
                        g->pregrasp_offset.norm(), 1e-12);
          }
        }
      }
    }
  }
}

TEST(Sampling, AssemblyGoalIsPreAssembly) {
  const Task t = Load("assembly");
  TaskRng rng(3);
  for (int k = 0; k < 50; ++k) {
    const TaskPoses p = SampleTaskPoses(t, rng);
    const Eigen::Isometry3d box = p.goal.objects.at("assembly_holder");
    const Eigen::Isometry3d can = p.goal.objects.at("assembly_can");
    const Eigen::Vector3d box_axis = box.linear().col(2), can_axis = can.linear().col(2);
    EXPECT_NEAR(box_axis.dot(can_axis), 1.0, 1e-12);  // coaxial
    const Eigen::Vector3d d = can.translation() - box.translation();
    EXPECT_NEAR(d.dot(box_axis), 0.17, 1e-12);  // the can 0.06 m above the opening
    EXPECT_NEAR((d - d.dot(box_axis) * box_axis).norm(), 0.0, 1e-12);
  }
}

TEST(Sampling, PouringOpeningAboveTheGlass) {
  const Task t = Load("pouring");
  TaskRng rng(5);
  for (int k = 0; k < 50; ++k) {
    const TaskPoses p = SampleTaskPoses(t, rng);
    const Eigen::Isometry3d glass = p.goal.objects.at("glass");
    const Eigen::Isometry3d bottle = p.goal.objects.at("bottle");
    EXPECT_NEAR(glass.linear()(2, 2), 1.0, 1e-12);  // vertical
    // held 0.10 m above its place on the table (docs/tasks.md: MADAR's wrist clears the table)
    EXPECT_NEAR(glass.translation().z(), 0.75 + 0.06 + 0.10, 1e-12);
    const Eigen::Vector3d opening = bottle * Eigen::Vector3d(0, 0, 0.125);
    const Eigen::Vector3d rel = opening - glass.translation();
    EXPECT_NEAR(std::hypot(rel.x(), rel.y()), 0.0, 1e-12);
    EXPECT_GE(rel.z() - 0.06, 0.02 - 1e-12);
    EXPECT_LE(rel.z() - 0.06, 0.07 + 1e-12);
    const double tilt = std::acos(bottle.linear()(2, 2));
    EXPECT_GE(tilt, 1.75 - 1e-9);
    EXPECT_LE(tilt, 2.05 + 1e-9);
  }
}

TEST(Sampling, BoxSharesTheBoxPoseBetweenStartAndGoal) {
  const Task t = Load("box");
  TaskRng rng(11);
  const TaskPoses p = SampleTaskPoses(t, rng);
  EXPECT_TRUE(SamePose(p.start.objects.at("box"), p.goal.objects.at("box"), 0.0));
  // The right start and the left goal are fixed in the base frame.
  TaskRng other(12);
  const TaskPoses q = SampleTaskPoses(t, other);
  EXPECT_TRUE(SamePose(p.start.right.flange_in_base, q.start.right.flange_in_base, 1e-12));
  EXPECT_TRUE(SamePose(p.goal.left.flange_in_base, q.goal.left.flange_in_base, 1e-12));
  EXPECT_FALSE(SamePose(p.start.left.flange_in_base, q.start.left.flange_in_base, 1e-6));
}

TEST(Sampling, ApproachGridHas216StartConditions) {
  const Task t = Load("approach");
  const auto grid = EnumerateDiscreteParameters(t);
  ASSERT_EQ(grid.size(), 216u);
  std::set<std::map<std::string, double>> unique(grid.begin(), grid.end());
  EXPECT_EQ(unique.size(), 216u);
  SampleOptions o;
  o.fixed = {{"rho", 2.0}, {"phi", 0.0}, {"theta_t", 0.0}, {"psi", 0.0}, {"h_left", 1.0}, {"h_right", 1.5}};
  TaskRng rng(1);
  const TaskPoses p = SampleTaskPoses(t, rng, o);
  // Table centre at world x 0.8: 2 m behind it, facing it.
  EXPECT_NEAR(p.start.base_world.translation().x(), 0.8 - 2.0, 1e-12);
  EXPECT_NEAR(p.start.base_world.translation().y(), 0.0, 1e-12);
  EXPECT_NEAR(p.start.base_world.translation().z(), 0.0, 1e-12);
  EXPECT_NEAR(p.start.base_world.linear()(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(p.start.objects.at("cylinder_left").translation().z(), 1.0, 1e-12);
  EXPECT_NEAR(p.start.objects.at("cylinder_right").translation().z(), 1.5, 1e-12);
  o.fixed["phi"] = 0.5235987755982988;
  o.fixed["theta_t"] = 0.7853981633974483;
  TaskRng rng2(1);
  const TaskPoses q = SampleTaskPoses(t, rng2, o);
  const Eigen::Vector3d to_table = Eigen::Vector3d(0.8, 0, 0) - q.start.base_world.translation();
  EXPECT_NEAR(to_table.norm(), 2.0, 1e-12);
  // Heading = facing the table turned by theta_t.
  const Eigen::Vector3d fwd = q.start.base_world.linear().col(0);
  EXPECT_NEAR(std::atan2(fwd.y(), fwd.x()) - std::atan2(to_table.y(), to_table.x()), 0.7853981633974483, 1e-12);
  o.fixed["rho"] = 2.5;
  TaskRng rng3(1);
  EXPECT_NE(ErrorOf([&] { SampleTaskPoses(t, rng3, o); }).find("fixed.rho"), std::string::npos);
}

TEST(Sampling, BookshelfPicksAmongEightGrasps) {
  const Task t = Load("bookshelf_grasp");
  ASSERT_EQ(t.goal.right.grasps.size(), 8u);
  std::set<std::string> seen;
  std::set<int> families;
  TaskRng rng(9);
  for (int k = 0; k < 200; ++k) {
    const TaskPoses p = SampleTaskPoses(t, rng);
    EXPECT_FALSE(p.start.right.present);
    seen.insert(p.goal.right.grasp);
    families.insert(p.goal.right.family);
  }
  EXPECT_EQ(seen.size(), 8u);
  EXPECT_EQ(families.size(), 4u);
}

TEST(FromRecordings, RefusesToSampleUntilFilled) {
  const std::string text = R"({
    "format": "synergos-task", "format_version": 1, "name": "rec", "kind": "from_recordings",
    "scene": "../scenes/table.json",
    "recordings": {"sources": ["a.csv"], "spread": {"position_m": 0.02, "orientation_rad": 0.1}}})";
  const Task t = ParseTask(text, "rec.json", kTasks);
  EXPECT_EQ(t.start.left.kind, HandRequirement::Kind::kNone);
  TaskRng rng(1);
  EXPECT_THROW(SampleTaskPoses(t, rng), FailedPrecondition);
}

// The shipped task of the real LEGO recordings has its queries (synergos-recorded-task wrote them
// from the shared data): both hands of both sets are pose targets, one query per recording that
// has both arms.
TEST(FromRecordings, ShippedLegoTaskIsFilled) {
  const Task t = Load("lego_assembly_recorded");
  EXPECT_EQ(t.kind, "from_recordings");
  EXPECT_EQ(t.recordings.sources.size(), 20u);
  EXPECT_GE(t.recordings.queries.size(), 10u);
  for (const ConstraintSet* set : {&t.start, &t.goal}) {
    EXPECT_EQ(set->left.kind, HandRequirement::Kind::kPose);
    EXPECT_EQ(set->right.kind, HandRequirement::Kind::kPose);
  }
  TaskRng rng(1);
  const TaskPoses p = SampleTaskPoses(t, rng);
  EXPECT_TRUE(p.start.left.present && p.start.right.present && p.goal.left.present && p.goal.right.present);
}

TEST(FromRecordings, SamplesAFilledQueryWithinTheSpread) {
  const std::string text = R"({
    "format": "synergos-task", "format_version": 1, "name": "rec", "kind": "from_recordings",
    "scene": "../scenes/table.json",
    "recordings": {
      "sources": ["a.csv", "b.csv"],
      "spread": {"position_m": 0.02, "orientation_rad": 0.1},
      "queries": [
        {"source": "a.csv",
         "start": {"left_flange": {"position": [0.4, 0.25, 0.9], "rpy": [0, 1.5707963267948966, 0]}},
         "goal": {"left_flange": {"position": [0.5, 0.1, 1.0]}, "right_flange": {"position": [0.5, -0.1, 1.0]}}}
      ]
    }})";
  const Task t = ParseTask(text, "rec.json", kTasks);
  TaskRng rng(2);
  for (int k = 0; k < 50; ++k) {
    const TaskPoses p = SampleTaskPoses(t, rng);
    ASSERT_TRUE(p.start.left.present);
    EXPECT_FALSE(p.start.right.present);
    EXPECT_TRUE(p.goal.right.present);
    const Eigen::Vector3d d = p.start.left.flange_world.translation() - Eigen::Vector3d(0.4, 0.25, 0.9);
    EXPECT_LE(d.cwiseAbs().maxCoeff(), 0.02 + 1e-12);
    EXPECT_TRUE(SamePose(p.start.left.hand_world * MadarFlangeInHand(), p.start.left.flange_world, 1e-12));
  }
}

// ---- malformed files -----------------------------------------------------------------------------

std::string Minimal(const std::string& goal_extra, const std::string& top_extra = "") {
  return R"({"format": "synergos-task", "format_version": 1, "name": "t", "scene": "../scenes/table.json",
    "objects": [{"name": "glass"}],
    "grasps": [{"name": "g", "object": "glass", "hand": "right", "type": "medium_wrap",
                "grasp_frame": {"position": [0, 0, 0]}}],)" +
         top_extra + R"(
    "start": {"objects": [{"name": "glass", "frame": "table"}]},
    "goal": {)" + goal_extra + "}}";
}

TEST(Malformed, ErrorsNameFileAndField) {
  // The minimal file itself is valid.
  EXPECT_NO_THROW(ParseTask(Minimal(R"("objects": [{"name": "glass", "frame": "table"}])"), "bad.json", kTasks));
  struct Case {
    std::string text, field;
  };
  const std::vector<Case> cases = {
      {"{not json", "bad.json: not valid JSON"},
      {Minimal(R"("objects": [], "colour": 1)"), "bad.json: goal.colour: unknown field"},
      {Minimal(R"("parameters": [{"name": "x", "range": [1, 0]}])"), "bad.json: goal.parameters[0].range"},
      {Minimal(R"("parameters": [{"name": "x"}])"), "bad.json: goal.parameters[0].range"},
      {Minimal(R"("objects": [{"name": "glass", "frame": "table", "position": ["nope", 0, 0]}])"),
       "bad.json: goal.objects[0].position[0]: expected a parameter of 'goal'"},
      {Minimal(R"("objects": [{"name": "glass", "frame": "table", "position": ["x*2", 0, 0]}])"),
       "bad.json: goal.objects[0].position[0]"},
      {Minimal(R"("objects": [{"name": "glass", "frame": "kitchen"}])"), "bad.json: goal.objects[0].frame"},
      {Minimal(R"("objects": [{"name": "cup", "frame": "table"}])"), "bad.json: goal.objects[0].name"},
      {Minimal(R"("objects": [{"name": "glass", "area": "nowhere"}])"), "bad.json: goal.objects[0].area"},
      {Minimal(R"("objects": [{"name": "glass", "relative_to": "glass"}])"), "bad.json: goal.objects[0].relative_to"},
      {Minimal(R"("objects": [{"name": "glass"}], "hands": {"left": {"grasps": ["g"]}})"),
       "bad.json: goal.hands.left.grasps[0]: grasp 'g' is for the right hand"},
      {Minimal(R"("hands": {"right": {"grasps": ["g"]}})"), "bad.json: goal.hands: grasp 'g' holds 'glass'"},
      {Minimal(R"("dimension": 2)"), "bad.json: goal.dimension: declared 2"},
      {Minimal("", R"("areas": [{"name": "a", "center": [0, 0], "frame": "table"}],)"), "bad.json: areas[0].center"},
      {R"({"format": "synergos-task", "format_version": 1, "name": "t", "scene": "../scenes/nope.json",
           "start": {}, "goal": {}})",
       "bad.json: scene: cannot load scene"},
      {R"({"format": "synergos-task", "format_version": 2, "name": "t", "scene": "../scenes/table.json"})",
       "bad.json: format_version"},
      {R"({"format": "synergos-task", "format_version": 1, "name": "t", "scene": "../scenes/table.json",
           "objects": [{"name": "cup"}], "start": {}, "goal": {}})",
       "bad.json: objects[0].scene_object: expected an object of scene"},
      {R"({"format": "synergos-task", "format_version": 1, "name": "t", "scene": "../scenes/table.json",
           "objects": [{"name": "glass"}],
           "grasps": [{"name": "g", "object": "glass", "hand": "right", "type": "platform", "grasp_frame": {}}],
           "start": {}, "goal": {}})",
       "bad.json: grasps[0].type"},
      {R"({"format": "synergos-task", "format_version": 1, "name": "t", "scene": "../scenes/table.json",
           "objects": [{"name": "glass"}],
           "grasps": [{"name": "g", "object": "glass", "hand": "right", "type": "tripod", "family": 3, "grasp_frame": {}}],
           "start": {}, "goal": {}})",
       "bad.json: grasps[0].family: grasp type tripod is in family 1"},
      {R"({"format": "synergos-task", "format_version": 1, "name": "t", "scene": "../scenes/table.json",
           "objects": [{"name": "glass"}],
           "grasps": [{"name": "g", "object": "glass", "hand": "right", "type": "tripod",
                       "grasp_frame": {"orientation": [0, 0, 0, 0]}}],
           "start": {}, "goal": {}})",
       "bad.json: grasps[0].grasp_frame.orientation"},
      {R"({"format": "synergos-task", "format_version": 1, "name": "t", "scene": "../scenes/table.json",
           "kind": "from_recordings", "recordings": {"sources": [], "spread": {"position_m": 0, "orientation_rad": 0}}})",
       "bad.json: recordings.sources"},
      {R"({"format": "synergos-task", "format_version": 1, "name": "t", "scene": "../scenes/table.json",
           "start": {}, "goal": {}, "demonstration": {"style": "dance"}})",
       "bad.json: demonstration.style"},
      {R"({"format": "synergos-task", "format_version": 1, "name": "t", "scene": "../scenes/table.json",
           "start": {}, "goal": {}, "demonstration": {"style": "bimanual", "elbow_swivel_rad": 2.0,
           "phases": [{"name": "p", "to": "goal", "duration_s": [1, 2]}]}})",
       "bad.json: demonstration.elbow_swivel_rad: expected an angle in [0, pi/2] rad"},
      {R"({"format": "synergos-task", "format_version": 1, "name": "t", "scene": "../scenes/table.json",
           "start": {}, "goal": {}, "demonstration": {"style": "free_movement", "elbow_swivel_rad": 0.5}})",
       "bad.json: demonstration.elbow_swivel_rad: only a bimanual demonstration"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const std::string e = ErrorOf([&] { ParseTask(c.text, "bad.json", kTasks); });
    EXPECT_NE(e.find(c.field), std::string::npos) << e;
  }
}

TEST(Malformed, LoadTaskNamesThePath) {
  EXPECT_THROW(LoadTask(kTasks + "/does_not_exist.json"), NotFound);
}

}  // namespace
}  // namespace synergos::tasks
