#include "core/learning/learner.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "core/common/error.h"
#include "core/common/hash.h"
#include "core/demo/recording_csv.h"
#include "core/mapping/mapper.h"
#include "core/synergy/angle_adjust.h"
#include "core/synergy/finite_difference.h"
#include "core/synergy/phase.h"

namespace synergos::learning {
namespace {

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string Vec(const Eigen::VectorXd& v) {
  std::string s;
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? " " : "") + Num(v[i]);
  return s;
}

double YawOf(const Eigen::Matrix3d& r) { return std::atan2(r(1, 0), r(0, 0)); }

// Base pose (x, y, yaw) in the world of a canonical-frame pelvis pose.
Eigen::Vector3d PelvisBase(const Eigen::Isometry3d& human_in_world, const Eigen::Isometry3d& pelvis) {
  const Eigen::Isometry3d w = human_in_world * pelvis;
  return Eigen::Vector3d(w.translation().x(), w.translation().y(), YawOf(w.linear()));
}

MappedRecording MapOne(const collision::CollisionWorldPtr& world, const Source& source, const MapSpec& spec) {
  MappedRecording out;
  out.name = source.name;
  out.sha256 = source.sha256;
  out.label = source.label;
  out.extra_refs = source.extra_refs;
  out.notes = source.recording.notes;
  for (const demo::Issue& issue : source.recording.issues) {
    (issue.action == demo::IssueAction::kRepaired ? out.issues_repaired : out.issues_dropped) += 1;
  }
  const std::vector<mapping::HumanFrame> frames = ToHumanFrames(source.recording, spec.adapter);
  mapping::MappingParams params = spec.params;
  if (spec.human_in_world_from_recording) params.human_in_world = source.recording.frame.canonical_from_source.inverse();
  if (spec.calibrate_at_final_pose) {
    std::vector<mapping::HumanFrame> last;
    const mapping::HumanFrame* final_frame = nullptr;
    for (auto it = frames.rbegin(); it != frames.rend() && static_cast<int>(last.size()) < spec.final_stand_frames; ++it) {
      if (!it->pelvis) continue;
      if (!final_frame) final_frame = &*it;
      last.push_back(*it);
    }
    const auto first = std::find_if(frames.begin(), frames.end(), [](const mapping::HumanFrame& f) { return f.pelvis.has_value(); });
    if (!final_frame || first == frames.end()) {
      throw InvalidArgument(source.name, "calibration at the final pose needs a pelvis track");
    }
    mapping::MappingParams cal_params = params;
    cal_params.base_mode = mapping::BaseMode::kFixedGiven;
    cal_params.base_pose = PelvisBase(params.human_in_world, *final_frame->pelvis);
    mapping::Mapper calibrator(world, cal_params);
    params.calibration = calibrator.Calibrate(last);
    params.base_pose = PelvisBase(params.human_in_world, *first->pelvis);
  }
  mapping::Mapper mapper(world, params);
  const mapping::MappingResult result = mapper.MapRecording(frames);
  for (const std::string& note : result.notes) out.notes.push_back(note);
  out.failed = result.failed;
  out.relaxed = result.relaxed;
  out.collision_relaxed = result.collision_relaxed;
  out.jumps = result.jumps;
  out.position_only = result.position_only;
  out.fixed_base = result.fixed_base;
  out.calibration = result.calibration;
  const std::size_t n = result.frames.size();
  const int nv = mapper.robot().num_variables();
  out.time.resize(n);
  out.states.resize(static_cast<Eigen::Index>(n), nv);
  out.ok.assign(n, 0);
  out.jump.assign(n, 0);
  out.frame_collision_relaxed.assign(n, 0);
  for (int s = 0; s < 2; ++s) {
    out.tracked[s].assign(n, 0);
    out.hand_mapped[s].assign(n, 0);
  }
  out.tracking_error.assign(n, 0.0);
  out.dissimilarity.assign(n, 0.0);
  out.position_error.assign(n, 0.0);
  out.orientation_error.assign(n, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t k = 0; k < n; ++k) {
    const mapping::FrameMapping& f = result.frames[k];
    out.time[k] = f.time;
    out.states.row(static_cast<Eigen::Index>(k)) = f.state.transpose();
    out.ok[k] = f.ok;
    if (!f.ok) {
      out.failures[mapping::ToString(f.failure)] += 1;
      if (out.first_failure.empty()) out.first_failure = "t = " + Num(f.time) + " s: " + f.message;
    }
    out.jump[k] = f.jump;
    out.frame_collision_relaxed[k] = f.left.collision_relaxed || f.right.collision_relaxed;
    for (int s = 0; s < 2; ++s) {
      const mapping::ArmMapping& arm = f.arm(static_cast<mapping::Side>(s));
      out.tracked[s][k] = arm.tracked;
      out.hand_mapped[s][k] = f.hand(static_cast<mapping::Side>(s)).mapped;
      if (!arm.tracked) continue;
      out.tracking_error[k] += arm.tracking_error;
      out.dissimilarity[k] += arm.dissimilarity;
      out.position_error[k] = std::max(out.position_error[k], arm.position_error_m);
      if (!arm.position_only && std::isfinite(arm.orientation_error_rad)) {
        const double prev = out.orientation_error[k];
        out.orientation_error[k] = std::isnan(prev) ? arm.orientation_error_rad : std::max(prev, arm.orientation_error_rad);
      }
    }
  }
  return out;
}

struct GroupInfo {
  std::vector<int> variables;
  std::vector<std::string> names;
  std::vector<synergy::CoordinateKind> kinds;
  Eigen::VectorXd lower, upper;  // for the angle adjustment: ∓inf for continuous joints
  bool needs_arm[2] = {false, false};
  bool needs_hand[2] = {false, false};
};

GroupInfo Group(const robot::RobotModel& robot, const std::string& name) {
  GroupInfo g;
  const robot::Group& group = robot.FindGroup(name);
  g.variables = group.variables;
  const int n = static_cast<int>(group.variables.size());
  g.lower.resize(n);
  g.upper.resize(n);
  for (int i = 0; i < n; ++i) {
    const robot::Variable& v = robot.variables()[static_cast<std::size_t>(group.variables[static_cast<std::size_t>(i)])];
    g.names.push_back(v.name);
    const robot::JointKind kind = robot.joints()[static_cast<std::size_t>(v.joint)].kind;
    g.kinds.push_back(kind == robot::JointKind::kPrismatic ? synergy::CoordinateKind::kLinear
                                                           : synergy::CoordinateKind::kAngular);
    const bool continuous = v.topology == robot::Topology::kContinuous || kind == robot::JointKind::kContinuous;
    g.lower[i] = continuous ? -std::numeric_limits<double>::infinity() : v.limits.lower;
    g.upper[i] = continuous ? std::numeric_limits<double>::infinity() : v.limits.upper;
    const bool left = v.name.rfind("left_", 0) == 0, right = v.name.rfind("right_", 0) == 0;
    const bool hand = v.name.find("_index_") != std::string::npos || v.name.find("_middle_") != std::string::npos ||
                      v.name.find("_ring_") != std::string::npos || v.name.find("_thumb_") != std::string::npos;
    if (left || right) {
      const int s = left ? 0 : 1;
      (hand ? g.needs_hand[s] : g.needs_arm[s]) = true;
    }
  }
  return g;
}

Eigen::MatrixXd Columns(const Eigen::MatrixXd& states, const std::vector<int>& rows, const std::vector<int>& cols) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < cols.size(); ++c) {
      out(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = states(rows[r], cols[c]);
    }
  }
  return out;
}

}  // namespace

std::string RecordingContentSha256(const demo::Recording& recording) {
  std::ostringstream out;
  demo::WriteRecordingCsv(recording, out);
  return Sha256Hex(out.str());
}

std::vector<MappedRecording> MapSources(const collision::CollisionWorldPtr& world, const std::vector<Source>& sources,
                                        const MapSpec& spec) {
  std::vector<MappedRecording> out(sources.size());
  std::atomic<std::size_t> next{0};
  std::mutex error_mutex;
  std::exception_ptr error;
  std::size_t error_index = sources.size();
  auto work = [&]() {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= sources.size()) return;
      try {
        out[i] = MapOne(world, sources[i], spec);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (i < error_index) {  // report the first failing source, whatever the thread order
          error_index = i;
          error = std::current_exception();
        }
      }
    }
  };
  const int jobs = std::max(1, std::min<int>(spec.jobs, static_cast<int>(sources.size())));
  std::vector<std::thread> threads;
  for (int t = 1; t < jobs; ++t) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  if (error) {
    try {
      std::rethrow_exception(error);
    } catch (const std::exception& e) {
      throw InvalidArgument(sources[error_index].name, std::string("mapping failed: ") + e.what());
    }
  }
  return out;
}

std::map<std::string, std::string> MappingParametersText(const MapSpec& spec) {
  const mapping::MappingParams& p = spec.params;
  std::map<std::string, std::string> m;
  m["base_mode"] = mapping::ToString(p.base_mode);
  m["base_pose"] = Vec(p.base_pose);
  m["rho"] = Num(p.rho);
  m["rho_without_orientation"] = "1";
  Eigen::VectorXd w(9);
  for (int i = 0; i < 9; ++i) w[i] = p.point_weights[static_cast<std::size_t>(i)];
  m["point_weights"] = Vec(w);
  m["jump_threshold_rad"] = Num(p.jump_threshold_rad);
  m["base_jump_threshold_m"] = Num(p.base_jump_threshold_m);
  m["allow_relaxation"] = p.allow_relaxation ? "true" : "false";
  if (p.relax_collisions) m["relax_collisions"] = "true";  // absent = false (the models learned before it)
  m["scene"] = p.scene ? p.scene->name() : std::string("empty");
  m["margin"] = p.margin == collision::Margin::kPlanning ? "planning" : p.margin == collision::Margin::kValidation ? "validation" : "none";
  m["seed_state"] = p.seed_state;
  m["robot_arm_length_m"] = p.robot_arm_length_m > 0 ? Num(p.robot_arm_length_m) : std::string("ready");
  m["max_evaluations"] = std::to_string(p.max_evaluations);
  m["xtol"] = Num(p.xtol);
  m["penalties"] = Num(p.penalty_unreachable) + " " + Num(p.penalty_collision) + " " + Num(p.penalty_jump);
  if (p.base_mode == mapping::BaseMode::kMobile) {
    m["base_step"] = Num(p.base_step_m) + " m " + Num(p.base_step_rad) + " rad";
  }
  if (p.base_mode == mapping::BaseMode::kFixedOptimised) {
    m["base_search"] = Num(p.base_search_m) + " m " + Num(p.base_search_rad) + " rad, " +
                       std::to_string(p.base_search_frames) + " frames";
  }
  m["calibration"] = p.calibration ? "given"
                     : spec.calibrate_at_final_pose
                         ? "per recording: scale = robot / human arm length; offsets at the final pelvis pose"
                         : "per recording: scale = robot / median human arm length, offset = robot - mean human shoulder";
  m["hand_fingertip_mapping"] = p.hand.fingertip_mapping ? "true" : "false";
  m["adapter_stride"] = std::to_string(spec.adapter.stride);
  m["adapter_orientation"] = spec.adapter.use_orientation ? "where measured" : "ignored";
  if (spec.human_in_world_from_recording) m["human_in_world"] = "the recording's source frame (task world)";
  return m;
}

LearnedModel LearnModel(const robot::RobotModel& robot, const std::vector<MappedRecording>& mapped, const ModelSpec& spec) {
  const GroupInfo g = Group(robot, spec.group);
  const GroupInfo pg = Group(robot, spec.phase_group.empty() ? spec.group : spec.phase_group);
  const int n = static_cast<int>(g.variables.size());
  LearnedModel learned;
  ModelStats& st = learned.stats;
  synergy::SynergyModel& model = learned.model;
  model.task = spec.task;
  synergy::ModelProvenance& pv = model.provenance;
  pv.robot_name = robot.name();
  pv.group_name = spec.group;
  pv.joint_names = g.names;
  pv.robot_description_sha256 = robot.description_hash();
  pv.alpha = spec.alpha;
  pv.beta = spec.beta;
  pv.finite_difference_order = (spec.first_order || spec.synergy_tree) ? spec.finite_difference_order : 0;
  pv.mapping_parameters = spec.mapping_parameters;

  // Per recording: the usable rows, split by phase when asked.
  std::vector<Eigen::MatrixXd> config_blocks;  // raw group values of the rows used, per recording
  std::vector<std::vector<int>> rows_used;
  std::vector<const MappedRecording*> used;
  std::set<std::string> seen_refs;
  double e_sum = 0, a_sum = 0, p_sum = 0, o_sum = 0;
  int o_count = 0;
  st.tracking_error_max = st.dissimilarity_max = st.position_error_max = 0;
  st.orientation_error_max = std::numeric_limits<double>::quiet_NaN();
  double t_sum = 0, l_sum = 0;
  int collision_relaxed_left_out = 0;
  for (const MappedRecording& rec : mapped) {
    if (!spec.labels.empty() && std::find(spec.labels.begin(), spec.labels.end(), rec.label) == spec.labels.end()) continue;
    std::vector<int> rows;
    for (std::size_t k = 0; k < rec.time.size(); ++k) {
      bool use = rec.ok[k] != 0;
      const bool relaxed = k < rec.frame_collision_relaxed.size() && rec.frame_collision_relaxed[k];
      if (use && relaxed && !spec.use_collision_relaxed) {
        use = false;
        ++collision_relaxed_left_out;
      }
      for (int s = 0; s < 2 && use; ++s) {
        if (g.needs_arm[s] && !rec.tracked[s][k]) use = false;
        if ((g.needs_hand[s] || pg.needs_hand[s]) && !rec.hand_mapped[s][k]) use = false;
      }
      if (use) rows.push_back(static_cast<int>(k));
    }
    if (rows.empty()) continue;
    if (spec.phase != PhasePart::kAll) {
      Eigen::VectorXd times(static_cast<Eigen::Index>(rows.size()));
      for (std::size_t i = 0; i < rows.size(); ++i) times[static_cast<Eigen::Index>(i)] = rec.time[static_cast<std::size_t>(rows[i])];
      const Eigen::MatrixXd phase_q = Columns(rec.states, rows, pg.variables);
      synergy::PhaseSplit split = synergy::DetectPhaseTransition(times, phase_q, pg.kinds);
      split.recording = rec.name;
      model.phase_splits.push_back(split);
      t_sum += split.transition_time;
      l_sum += split.likeness;
      std::vector<int> part;
      if (spec.phase == PhasePart::kPreGrasp) {
        part.assign(rows.begin(), rows.begin() + split.split_index);
      } else {
        part.assign(rows.begin() + split.split_index, rows.end());
      }
      rows = std::move(part);
    }
    st.recordings += 1;
    st.frames_total += static_cast<int>(rec.time.size());
    st.failed += rec.failed;
    st.relaxed += rec.relaxed;
    st.collision_relaxed += rec.collision_relaxed;
    st.jumps += rec.jumps;
    st.position_only += rec.position_only;
    for (const auto& [reason, count] : rec.failures) st.failures[reason] += count;
    for (int k : rows) {
      const std::size_t u = static_cast<std::size_t>(k);
      e_sum += rec.tracking_error[u];
      a_sum += rec.dissimilarity[u];
      p_sum += rec.position_error[u];
      st.tracking_error_max = std::max(st.tracking_error_max, rec.tracking_error[u]);
      st.dissimilarity_max = std::max(st.dissimilarity_max, rec.dissimilarity[u]);
      st.position_error_max = std::max(st.position_error_max, rec.position_error[u]);
      if (!std::isnan(rec.orientation_error[u])) {
        o_sum += rec.orientation_error[u];
        ++o_count;
        st.orientation_error_max = std::isnan(st.orientation_error_max) ? rec.orientation_error[u]
                                                                          : std::max(st.orientation_error_max, rec.orientation_error[u]);
      }
    }
    st.frames_used += static_cast<int>(rows.size());
    if (seen_refs.insert(rec.name).second) pv.recordings.push_back({rec.name, rec.sha256});
    for (const synergy::RecordingRef& ref : rec.extra_refs) {
      if (seen_refs.insert(ref.name).second) pv.recordings.push_back(ref);
    }
    config_blocks.push_back(Columns(rec.states, rows, g.variables));
    rows_used.push_back(std::move(rows));
    used.push_back(&rec);
  }
  if (st.frames_used < n + 1 || st.frames_used < 2) {
    throw InvalidArgument("mapped", "model '" + spec.name + "': " + std::to_string(st.frames_used) +
                                        " usable frames, expected at least " + std::to_string(std::max(n + 1, 2)));
  }
  st.tracking_error_mean = e_sum / st.frames_used;
  st.dissimilarity_mean = a_sum / st.frames_used;
  st.position_error_mean = p_sum / st.frames_used;
  st.orientation_error_mean = o_count ? o_sum / o_count : std::numeric_limits<double>::quiet_NaN();
  st.phase_splits = static_cast<int>(model.phase_splits.size());
  if (st.phase_splits) {
    st.transition_mean_s = t_sum / st.phase_splits;
    st.transition_likeness_mean = l_sum / st.phase_splits;
  }

  // Angle adjustment over all samples (Eq 3.12-3.13), then the zero-order basis and box.
  Eigen::MatrixXd samples(st.frames_used, n);
  {
    Eigen::Index r = 0;
    for (const Eigen::MatrixXd& b : config_blocks) {
      samples.middleRows(r, b.rows()) = b;
      r += b.rows();
    }
  }
  const synergy::AngleAdjustment adjust = synergy::AdjustWideRangeAngles(samples, g.lower, g.upper);
  st.angle_shifts = adjust.num_shifted;
  synergy::ZeroOrderSynergies zero;
  zero.basis = synergy::ComputeBasis(samples, g.kinds);
  zero.box_params.alpha = spec.alpha;
  zero.box_params.beta = spec.beta;
  const synergy::SynergyBox box = zero.Box();
  st.k = box.dimension();
  st.lambda = box.lambda();
  st.variances.resize(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    st.variances[static_cast<std::size_t>(j)] = zero.basis.sigma[j] * zero.basis.sigma[j];
    st.total_variance += st.variances[static_cast<std::size_t>(j)];
  }
  model.zero_order = zero;

  // Velocities (Eq 3.1) inside runs of consecutive usable frames without a jump. The raw
  // (unadjusted) values are differentiated: the mapper keeps them continuous, and a 2π shift of
  // Eq 3.13 inside a run would otherwise read as a huge velocity. The rows keep the adjusted values.
  if (spec.first_order || spec.synergy_tree) {
    std::vector<Eigen::MatrixXd> vel_blocks, cfg_blocks;
    Eigen::Index offset = 0;
    for (std::size_t b = 0; b < used.size(); ++b) {
      const MappedRecording& rec = *used[b];
      const std::vector<int>& rows = rows_used[b];
      std::size_t start = 0;
      for (std::size_t i = 1; i <= rows.size(); ++i) {
        const bool cut = i == rows.size() || rows[i] != rows[i - 1] + 1 || rec.jump[static_cast<std::size_t>(rows[i])];
        if (!cut) continue;
        const int len = static_cast<int>(i - start);
        if (len >= spec.min_segment_frames && len > spec.finite_difference_order) {
          Eigen::VectorXd times(len);
          for (int j = 0; j < len; ++j) times[j] = rec.time[static_cast<std::size_t>(rows[start + static_cast<std::size_t>(j)])];
          const Eigen::MatrixXd raw = config_blocks[b].middleRows(static_cast<Eigen::Index>(start), len);
          synergy::FiniteDifferenceParams fd;
          fd.order = spec.finite_difference_order;
          fd.uniform_tolerance = 1e-3;
          const synergy::VelocityEstimate v = synergy::EstimateVelocities(times, raw, fd);
          if (v.resampled) {
            // Non-uniform stamps (a stride over dropped frames cannot occur: runs are consecutive);
            // keep the rows aligned by using the resampled configurations' adjusted copies.
            Eigen::MatrixXd cfg = v.configurations;
            synergy::AdjustWideRangeAngles(cfg, g.lower, g.upper);
            cfg_blocks.push_back(cfg);
          } else {
            cfg_blocks.push_back(samples.middleRows(offset + static_cast<Eigen::Index>(start), len));
          }
          vel_blocks.push_back(v.velocities);
          st.segments += 1;
          st.velocity_samples += static_cast<int>(v.velocities.rows());
        }
        start = i;
      }
      offset += static_cast<Eigen::Index>(rows.size());
    }
    if (st.velocity_samples < 2) {
      throw InvalidArgument("mapped", "model '" + spec.name + "': too few consecutive frames for velocities");
    }
    Eigen::MatrixXd vel(st.velocity_samples, n), cfg(st.velocity_samples, n);
    Eigen::Index r = 0;
    for (std::size_t b = 0; b < vel_blocks.size(); ++b) {
      vel.middleRows(r, vel_blocks[b].rows()) = vel_blocks[b];
      cfg.middleRows(r, cfg_blocks[b].rows()) = cfg_blocks[b];
      r += vel_blocks[b].rows();
    }
    if (spec.first_order) model.first_order = synergy::ComputeFirstOrderBasis(vel);
    if (spec.synergy_tree) {
      model.synergy_tree = synergy::BuildSynergyTree(cfg, vel, box, spec.tree_params);
      st.tree_leaves = model.synergy_tree->num_leaves();
      st.tree_depth = model.synergy_tree->depth();
    }
  }

  if (spec.sector_tree) {
    const int bx = robot.FindVariable("base_x_joint"), by = robot.FindVariable("base_y_joint");
    Eigen::MatrixXd base(st.frames_used, 2);
    Eigen::Index r = 0;
    for (std::size_t b = 0; b < used.size(); ++b) {
      for (int k : rows_used[b]) {
        const Eigen::Vector2d xy(used[b]->states(k, bx), used[b]->states(k, by));
        base.row(r++) = synergy::BaseInTableFrame(xy, spec.table_pose).transpose();
      }
    }
    model.sector_tree = synergy::BuildSectorTree(base, samples, g.kinds, spec.sector_params);
    st.sector_leaves = model.sector_tree->num_leaves();
    st.sector_depth = model.sector_tree->depth();
  }

  int note = 1;
  for (const std::string& text : spec.notes) {
    char key[32];
    std::snprintf(key, sizeof key, "note.%02d", note++);
    pv.mapping_parameters[key] = text;
  }
  pv.mapping_parameters["origin"] = spec.origin;
  if (collision_relaxed_left_out > 0) {
    pv.mapping_parameters["collision_relaxed_frames"] =
        std::to_string(collision_relaxed_left_out) +
        " frames relaxed to avoid a collision: mapped, not used as samples";
  }
  synergy::ValidateModel(model, "model '" + spec.name + "'");
  return learned;
}

}  // namespace synergos::learning
