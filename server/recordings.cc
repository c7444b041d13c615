#include "server/recordings.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/common/error.h"
#include "core/demo/assembly_reader.h"
#include "core/demo/recording_csv.h"
#include "core/demo/resample.h"
#include "core/demo/vicon_reader.h"
#include "core/learning/adapter.h"
#include "core/mapping/mapper.h"
#include "server/convert.h"

namespace synergos::server {
namespace fs = std::filesystem;
namespace {

std::string Ext(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

std::string FirstLine(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::getline(in, line);
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line = line.substr(3);
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  return line;
}

bool ParseBool(const std::string& text, const std::string& field) {
  if (text == "true" || text == "1") return true;
  if (text == "false" || text == "0") return false;
  throw InvalidArgument(field, "expected true or false, got '" + text.substr(0, 64) + "'");
}

v1::FrameFailure ToProto(mapping::FailureReason r) {
  switch (r) {
    case mapping::FailureReason::kNone: return v1::FRAME_FAILURE_NONE;
    case mapping::FailureReason::kUnreachable: return v1::FRAME_UNREACHABLE;
    case mapping::FailureReason::kInCollision: return v1::FRAME_IN_COLLISION;
    case mapping::FailureReason::kJointLimit: return v1::FRAME_OUTSIDE_LIMITS;
  }
  return v1::FRAME_UNREACHABLE;
}

}  // namespace

std::string ResolveDataFile(const std::string& data_dir, const std::string& file, const std::string& field) {
  if (data_dir.empty()) {
    throw FailedPrecondition(field + ": the server was started without a data directory (--data-dir)");
  }
  if (file.empty()) throw InvalidArgument(field, "required: a file relative to the data directory");
  const fs::path rel(file);
  if (rel.is_absolute() || file.front() == '/' || file.front() == '\\') {
    throw InvalidArgument(field, "expected a path relative to the data directory, got the absolute path '" + file + "'");
  }
  for (const fs::path& part : rel) {
    if (part == "..") throw InvalidArgument(field, "'..' is not allowed: the path must stay inside the data directory");
  }
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(fs::path(data_dir), ec);
  const fs::path full = fs::weakly_canonical(root / rel, ec);
  const std::string r = root.string(), f = full.string();
  if (ec || f.size() <= r.size() || f.compare(0, r.size(), r) != 0 || (f[r.size()] != '/')) {
    throw InvalidArgument(field, "'" + file + "' leaves the data directory");
  }
  if (!fs::is_regular_file(full)) throw NotFound(field + ": no recording '" + file + "' in the data directory");
  return f.substr(r.size() + 1);
}

demo::Recording ReadDataRecording(const std::string& data_dir, const std::string& relative, v1::RecordingFormat format,
                                  const std::string& static_trial, const std::string& field) {
  const std::string full = (fs::path(data_dir) / relative).string();
  if (format == v1::RECORDING_FORMAT_UNSPECIFIED) {
    const std::string ext = Ext(relative);
    if (ext == ".txt") {
      format = v1::RECORDING_ASSEMBLY_TXT;
    } else if (ext == ".csv") {
      format = FirstLine(full).rfind("Trajectories", 0) == 0 ? v1::RECORDING_VICON_CSV : v1::RECORDING_SYNERGOS_CSV;
    } else if (ext == ".bvh") {
      format = v1::RECORDING_BVH;
    } else {
      throw InvalidArgument("format", "cannot tell the format of '" + relative +
                                          "' from its extension (.txt: assembly, .csv: Vicon or Synergos CSV); set "
                                          "format");
    }
  }
  switch (format) {
    case v1::RECORDING_ASSEMBLY_TXT:
      return demo::ReadAssembly(data_dir, relative);
    case v1::RECORDING_SYNERGOS_CSV:
      return demo::ReadRecordingCsv(data_dir, relative);
    case v1::RECORDING_VICON_CSV: {
      std::string stat = static_trial;
      if (stat.empty()) {
        // The ue_adl naming: trial <subject><task letter><side><repetition>, static <subject>_static,
        // the subject being the letters and the first run of digits ("ADL001DR1" -> "ADL001").
        const std::string stem = fs::path(relative).stem().string();
        std::size_t end = 0;
        while (end < stem.size() && std::isalpha(static_cast<unsigned char>(stem[end]))) ++end;
        while (end < stem.size() && std::isdigit(static_cast<unsigned char>(stem[end]))) ++end;
        stat = (fs::path(relative).parent_path() / (stem.substr(0, end) + "_static.csv")).string();
      }
      const std::string stat_rel = ResolveDataFile(data_dir, stat, "static_trial_file");
      const demo::ViconCalibration cal = demo::ReadViconCalibration(data_dir, stat_rel);
      demo::Recording rec = demo::ReadViconTrial(data_dir, relative, cal);
      rec.notes.push_back("calibrated with the static trial " + stat_rel);
      return rec;
    }
    case v1::RECORDING_BVH:
      throw InvalidArgument("format", "BioVision hierarchy files have no reader in this server version; convert "
                                      "to the Synergos recording CSV (docs/recordings.md)");
    default:
      throw InvalidArgument("format", "unknown recording format " + std::to_string(static_cast<int>(format)));
  }
  (void)field;
}

MappingSetup MappingFromProto(const v1::MappingOptions& o, const std::string& field) {
  MappingSetup s;
  if (o.arms() == "left") {
    s.right = false;
  } else if (o.arms() == "right") {
    s.left = false;
  } else if (!o.arms().empty() && o.arms() != "both") {
    throw InvalidArgument(field + ".arms", "expected 'left', 'right' or 'both', got '" + o.arms() + "'");
  }
  s.hands = o.map_hands();
  if (o.move_base()) s.params.base_mode = mapping::BaseMode::kMobile;
  if (!(std::isfinite(o.anthropomorphic_weight()) && (o.anthropomorphic_weight() == 0 || o.anthropomorphic_weight() == 1))) {
    throw InvalidArgument(field + ".anthropomorphic_weight",
                          "Eq 3.11 orders E before A (lexicographically); only 0 or 1 (the default) is accepted");
  }
  if (!(std::isfinite(o.jump_threshold_rad()) && o.jump_threshold_rad() >= 0)) {
    throw InvalidArgument(field + ".jump_threshold_rad", "expected a finite threshold > 0 in rad (0: 0.5)");
  }
  if (o.jump_threshold_rad() > 0) s.params.jump_threshold_rad = o.jump_threshold_rad();
  if (!(std::isfinite(o.resample_hz()) && o.resample_hz() >= 0 && o.resample_hz() <= 10000)) {
    throw InvalidArgument(field + ".resample_hz", "expected a rate in (0, 10000] Hz, or 0 to keep the recording's");
  }
  s.resample_hz = o.resample_hz();
  for (const auto& [key, value] : o.extra()) {
    const std::string f = field + ".extra[" + key + "]";
    if (key == "base_mode") {
      if (value == "fixed_given") s.params.base_mode = mapping::BaseMode::kFixedGiven;
      else if (value == "fixed_optimised") s.params.base_mode = mapping::BaseMode::kFixedOptimised;
      else if (value == "mobile") s.params.base_mode = mapping::BaseMode::kMobile;
      else throw InvalidArgument(f, "expected fixed_given, fixed_optimised or mobile, got '" + value + "'");
    } else if (key == "base_x") {
      s.params.base_pose.x() = ParseNumber(value, f);
    } else if (key == "base_y") {
      s.params.base_pose.y() = ParseNumber(value, f);
    } else if (key == "base_yaw") {
      s.params.base_pose.z() = ParseNumber(value, f);
    } else if (key == "rho") {
      s.params.rho = ParseNumber(value, f);
    } else if (key == "robot_arm_length_m") {
      s.params.robot_arm_length_m = ParseNumber(value, f);
    } else if (key == "base_jump_threshold_m") {
      s.params.base_jump_threshold_m = ParseNumber(value, f);
    } else if (key == "allow_relaxation") {
      s.params.allow_relaxation = ParseBool(value, f);
    } else if (key == "max_evaluations") {
      s.params.max_evaluations = static_cast<int>(ParseNumber(value, f));
    } else if (key == "seed_state") {
      s.params.seed_state = value;
    } else {
      throw InvalidArgument(f, "unknown mapping parameter; expected base_mode, base_x, base_y, base_yaw, rho, "
                               "robot_arm_length_m, base_jump_threshold_m, allow_relaxation, max_evaluations or "
                               "seed_state");
    }
  }
  return s;
}

demo::Recording PrepareRecording(demo::Recording rec, const MappingSetup& setup) {
  if (!setup.left) rec.left = demo::ArmTracks{};
  if (!setup.right) rec.right = demo::ArmTracks{};
  if (setup.resample_hz > 0) rec = demo::Resample(rec, setup.resample_hz);
  return rec;
}

void MapRecordingToResponse(const collision::CollisionWorldPtr& world, const demo::Recording& recording,
                            const MappingSetup& setup, const Call& call, v1::MapResponse* out) {
  learning::AdapterOptions adapter;
  adapter.use_hands = setup.hands;
  std::vector<int> source_frame;
  const std::vector<mapping::HumanFrame> frames = learning::ToHumanFrames(recording, adapter, &source_frame);
  mapping::Mapper mapper(world, setup.params);
  const robot::RobotModel& robot = mapper.robot();
  const robot::Group& whole = robot.FindGroup("whole_body");
  // MapRecording's steps, frame by frame so that a cancelled call stops between frames.
  mapper.SetCalibration(mapper.Calibrate(frames));
  if (setup.params.base_mode == mapping::BaseMode::kFixedOptimised) mapper.OptimiseFixedBase(frames);
  call.CheckStop();
  double sum_e = 0, sum_a = 0;
  int mapped = 0, failed = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    if (k % 16 == 0) call.CheckStop();
    const mapping::HumanFrame& hf = frames[k];
    v1::MappedFrame* f = out->add_frames();
    f->set_time_s(hf.time);
    if (!hf.left_valid && !hf.right_valid) {
      f->set_failure(v1::FRAME_MISSING_MARKERS);
      f->set_failure_reason("no arm tracked: the shoulder, elbow or wrist of each arm is missing in this frame");
      ++failed;
      continue;
    }
    const mapping::FrameMapping m = mapper.MapFrame(hf);
    double e = 0, o = 0;
    int arms = 0, oriented = 0;
    for (const mapping::ArmMapping* a : {&m.left, &m.right}) {
      if (!a->tracked) continue;
      ++arms;
      e += a->position_error_m;
      if (std::isfinite(a->orientation_error_rad)) {
        o += a->orientation_error_rad;
        ++oriented;
      }
    }
    const double position_error = arms > 0 ? e / arms : 0.0;
    f->set_position_error_m(position_error);
    f->set_orientation_error_rad(oriented > 0 ? o / oriented : -1.0);
    f->set_anthropomorphic_error(m.left.dissimilarity + m.right.dissimilarity);
    if (!m.ok) {
      f->set_failure(ToProto(m.failure));
      f->set_failure_reason(m.message.empty() ? std::string(mapping::ToString(m.failure)) : m.message);
      ++failed;
      continue;
    }
    JointStateToProto(robot, whole.variables, robot.GetGroupValues(whole, m.state), f->mutable_configuration());
    if (m.jump) {
      f->set_failure(v1::FRAME_JUMP);
      f->set_failure_reason(std::string(m.base_jump ? "base" : "arm") + " jump: largest joint step " +
                            std::to_string(std::max(m.left.max_joint_step, m.right.max_joint_step)) +
                            " rad against the previous mapped frame (threshold " +
                            std::to_string(setup.params.jump_threshold_rad) + " rad)");
    }
    sum_e += position_error;
    sum_a += m.left.dissimilarity + m.right.dissimilarity;
    ++mapped;
  }
  out->set_recording(recording.source);
  out->set_recording_sha256(recording.source_sha256);
  out->set_num_failed(failed);
  out->set_mean_position_error_m(mapped > 0 ? sum_e / mapped : 0.0);
  out->set_mean_anthropomorphic_error(mapped > 0 ? sum_a / mapped : 0.0);
  out->mutable_status()->set_code(failed == 0 && !frames.empty() ? v1::Status::SUCCESS : v1::Status::PARTIAL);
  if (failed > 0) {
    out->mutable_status()->set_reason(std::to_string(failed) + " of " + std::to_string(frames.size()) +
                                      " frames could not be mapped");
  } else if (frames.empty()) {
    out->mutable_status()->set_reason("the recording has no frames");
  }
  for (const demo::Issue& i : recording.issues) out->add_issues(i.ToString());
  for (const std::string& n : recording.notes) out->add_notes(n);
  out->add_notes(std::string("mapping: base ") + mapping::ToString(setup.params.base_mode) +
                 ", calibration scale left " + std::to_string(mapper.calibration().scale[0]) + ", right " +
                 std::to_string(mapper.calibration().scale[1]));
}

}  // namespace synergos::server
