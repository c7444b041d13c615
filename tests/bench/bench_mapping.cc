// synergos-bench mapping: frames mapped per second (thesis Section 3.1.4, Eq 3.9-3.11) for the arms
// with a fixed base (wrist pose given, and position-only), with a mobile base, and for one Allegro
// hand, and for arms whose every configuration at the target collides (the collision
// relaxation); single thread and all cores (one Mapper per thread, one shared CollisionWorld); ratios
// against the fixed-base single-thread run measured in this process.
// Usage: synergos-bench mapping [ROBOTS_DIR]   (default: $SYNERGOS_ROBOTS_DIR, else ./robots)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "core/collision/collision_world.h"
#include "core/mapping/arm_points.h"
#include "core/mapping/hand_mapper.h"
#include "core/mapping/mapper.h"
#include "core/robot/kinematics.h"
#include "core/robot/robot_model.h"
#include "core/scene/scene.h"
#include "tests/bench/bench.h"

namespace synergos::bench {
namespace {

using mapping::HumanFrame;
using mapping::Mapper;
using mapping::MappingParams;

// A smooth two-arm motion near `ready` (every arm joint within 0.15 rad), turned into "human"
// frames from the robot's own points (scale 1), as in tests/mapping.
std::vector<HumanFrame> Recording(const robot::RobotModelPtr& model, int frames, bool orientation,
                                  Eigen::Isometry3d& human_in_world) {
  const robot::RobotModel& m = *model;
  robot::Kinematics kin(model);
  Eigen::VectorXd ready = m.HomeState();
  const auto& named = m.FindNamedState("ready");
  m.SetGroupValues(m.FindGroup(named.group), named.values, ready);
  const Eigen::Matrix3d flange_in_hand = MappingParams().flange_in_hand;
  std::vector<HumanFrame> out;
  for (int k = 0; k < frames; ++k) {
    Eigen::VectorXd q = ready;
    HumanFrame f;
    f.time = 0.04 * k;
    f.left_valid = f.right_valid = true;
    for (int s = 0; s < 2; ++s) {
      const std::string side = s == 0 ? "left" : "right";
      const auto& g = m.FindGroup(side + "_arm");
      ik::Vector6d a;
      for (int j = 0; j < 6; ++j) {
        q[g.variables[j]] += 0.15 * std::sin(1.3 * f.time + 0.7 * j + 1.9 * s);
        a[j] = q[g.variables[j]];
      }
      mapping::ArmPoints p;
      Eigen::Isometry3d flange;
      mapping::ComputeRobotArmPoints(kin.LinkPose(q, m.FindLink(side + "_arm_base_link")), a, ik::Ur5Parameters{}, p, flange);
      mapping::HumanArmFrame& h = s == 0 ? f.left : f.right;
      h.shoulder = p[mapping::kShoulderPoint];
      h.elbow = p[mapping::kElbowPoint];
      h.wrist = p[mapping::kWristPoint];
      if (orientation) h.wrist_orientation = Eigen::Quaterniond(flange.linear() * flange_in_hand.transpose());
    }
    out.push_back(f);
  }
  human_in_world = Eigen::Isometry3d::Identity();
  return out;
}

// Arms hanging beside the thighs, as in the approach walks: from the `home` posture, both wrists
// moved to 0.3 m above the floor, 0.25 m to the side (inside the round base), sliding forward by
// 2 mm per frame. Every frame needs the collision relaxation (docs/mapping.md, "Collision-free").
std::vector<HumanFrame> HangingRecording(const robot::RobotModelPtr& model, int frames) {
  const robot::RobotModel& m = *model;
  robot::Kinematics kin(model);
  Eigen::VectorXd home = m.HomeState();
  const auto& named = m.FindNamedState("home");
  m.SetGroupValues(m.FindGroup(named.group), named.values, home);
  const Eigen::Matrix3d flange_in_hand = MappingParams().flange_in_hand;
  std::vector<HumanFrame> out;
  for (int k = 0; k < frames; ++k) {
    HumanFrame f;
    f.time = 0.04 * k;
    f.left_valid = f.right_valid = true;
    for (int s = 0; s < 2; ++s) {
      const std::string side = s == 0 ? "left" : "right";
      const ik::Vector6d a = m.GetGroupValues(m.FindGroup(side + "_arm"), home);
      mapping::ArmPoints p;
      Eigen::Isometry3d flange;
      mapping::ComputeRobotArmPoints(kin.LinkPose(home, m.FindLink(side + "_arm_base_link")), a,
                                     ik::Ur5Parameters{}, p, flange);
      mapping::HumanArmFrame& h = s == 0 ? f.left : f.right;
      h.shoulder = p[mapping::kShoulderPoint];
      h.elbow = p[mapping::kElbowPoint];
      h.wrist = Eigen::Vector3d(flange.translation().x() + 0.002 * k, s == 0 ? 0.25 : -0.25, 0.3);
      h.wrist_orientation = Eigen::Quaterniond(flange.linear() * flange_in_hand.transpose());
    }
    out.push_back(f);
  }
  return out;
}

double Seconds(const std::chrono::steady_clock::time_point& t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Frames per second of mapping `frames` with `threads` mappers in parallel (each maps the whole
// recording), median over `repeats`.
double FramesPerSecond(const collision::CollisionWorldPtr& world, const MappingParams& params,
                       const std::vector<HumanFrame>& frames, int threads, int repeats = 3) {
  std::vector<double> rates;
  for (int r = 0; r < repeats; ++r) {
    std::vector<std::unique_ptr<Mapper>> mappers;
    for (int t = 0; t < threads; ++t) mappers.push_back(std::make_unique<Mapper>(world, params));
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) {
      pool.emplace_back([&, t] {
        int ok = 0;
        for (const HumanFrame& f : frames) ok += mappers[t]->MapFrame(f).ok ? 1 : 0;
        DoNotOptimize(ok);
      });
    }
    for (auto& p : pool) p.join();
    rates.push_back(static_cast<double>(frames.size()) * threads / Seconds(t0));
  }
  std::sort(rates.begin(), rates.end());
  return rates[rates.size() / 2];
}

double HandFramesPerSecond(const robot::RobotModelPtr& model, int threads, int frames) {
  std::vector<std::vector<double>> hands(frames, std::vector<double>(mapping::kHumanHandJoints, 0.0));
  for (int k = 0; k < frames; ++k) {
    for (int j = 0; j < mapping::kHumanHandJoints; ++j) hands[k][j] = 0.4 + 0.3 * std::sin(0.05 * k + 0.5 * j);
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      mapping::HandMapper hm(model, mapping::Side::kRight);
      Eigen::VectorXd previous;
      for (const auto& h : hands) previous = hm.Map(h, previous).q;
      DoNotOptimize(previous[0]);
    });
  }
  for (auto& p : pool) p.join();
  return static_cast<double>(frames) * threads / Seconds(t0);
}

int RunMappingBench(const std::vector<std::string>& args) {
  std::string robots = "robots";
  if (const char* env = std::getenv("SYNERGOS_ROBOTS_DIR")) robots = env;
  if (!args.empty()) robots = args[0];
  const auto model = robot::RobotModel::Load(robots + "/madar/madar.urdf", robots + "/madar/madar.groups.xml");
  const auto world = collision::CollisionWorld::Build(model, scene::Scene::Empty());
  const int cores = std::max(1u, std::thread::hardware_concurrency());
  Eigen::Isometry3d hw;
  const std::vector<HumanFrame> pose = Recording(model, 200, true, hw);
  const std::vector<HumanFrame> position = Recording(model, 100, false, hw);
  MappingParams fixed;
  fixed.human_in_world = hw;
  fixed.calibration = mapping::HumanCalibration{};
  MappingParams mobile = fixed;
  mobile.base_mode = mapping::BaseMode::kMobile;

  const double fixed_1 = FramesPerSecond(world, fixed, pose, 1);
  const double fixed_n = FramesPerSecond(world, fixed, pose, cores);
  const double position_1 = FramesPerSecond(world, fixed, position, 1);
  const double mobile_1 = FramesPerSecond(world, mobile, pose, 1);
  const double mobile_n = FramesPerSecond(world, mobile, pose, cores);
  const std::vector<HumanFrame> hanging = HangingRecording(model, 50);
  const double hanging_1 = FramesPerSecond(world, fixed, hanging, 1);
  const double hand_1 = HandFramesPerSecond(model, 1, 400);
  const double hand_n = HandFramesPerSecond(model, cores, 400);
  Metric("threads_all_cores", cores);
  Metric("arms_fixed_base_fps_1_thread", fixed_1, "frames/s");
  Metric("arms_fixed_base_fps_all_cores", fixed_n, "frames/s");
  Metric("arms_fixed_base_position_only_fps_1_thread", position_1, "frames/s");
  Metric("arms_mobile_base_fps_1_thread", mobile_1, "frames/s");
  Metric("arms_mobile_base_fps_all_cores", mobile_n, "frames/s");
  Metric("arms_fixed_base_hanging_collision_relaxed_fps_1_thread", hanging_1, "frames/s");
  Metric("hand_fps_1_thread", hand_1, "frames/s");
  Metric("hand_fps_all_cores", hand_n, "frames/s");
  Metric("mobile_over_fixed_time_ratio", fixed_1 / mobile_1);
  Metric("position_only_over_pose_time_ratio", fixed_1 / position_1);
  Metric("collision_relaxed_over_pose_time_ratio", fixed_1 / hanging_1);
  Metric("fixed_all_cores_over_single_ratio", fixed_n / fixed_1);
  Metric("mobile_all_cores_over_single_ratio", mobile_n / mobile_1);
  return 0;
}

}  // namespace

SYNERGOS_BENCH_SUITE("mapping", "frames mapped per second", RunMappingBench);

}  // namespace synergos::bench
