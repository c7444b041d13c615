// Mapping service: recordings (a file of the data directory, or client-streamed frames) mapped to
// MADAR configurations with per-frame errors (docs/server.md, "Mapping"; server/recordings.h).

#include <cmath>
#include <map>

#include "core/common/error.h"
#include "core/learning/learner.h"
#include "server/convert.h"
#include "server/recordings.h"
#include "server/services.h"

namespace synergos::server {
namespace {

// Most frames one MapStream call may send.
constexpr std::size_t kMaxStreamFrames = 200000;

// Joint-centre names of streamed frames (the Synergos recording CSV's point names).
bool PointOf(const std::string& name, demo::Side* side, int* point) {
  static const std::map<std::string, std::pair<demo::Side, int>> names = {
      {"left_shoulder", {demo::Side::kLeft, 0}},  {"left_elbow", {demo::Side::kLeft, 1}},
      {"left_wrist", {demo::Side::kLeft, 2}},     {"right_shoulder", {demo::Side::kRight, 0}},
      {"right_elbow", {demo::Side::kRight, 1}},   {"right_wrist", {demo::Side::kRight, 2}}};
  const auto it = names.find(name);
  if (it == names.end()) return false;
  *side = it->second.first;
  *point = it->second.second;
  return true;
}

demo::PointTrack& Track(demo::Recording& r, demo::Side side, int point) {
  demo::ArmTracks& arm = r.arm(side);
  return point == 0 ? arm.shoulder : point == 1 ? arm.elbow : arm.wrist;
}

// The streamed frames as a canonical recording.
demo::Recording StreamRecording(const v1::RecordingStart& start, const std::vector<v1::RecordingFrame>& frames) {
  if (start.format() != v1::RECORDING_SYNERGOS_CSV) {
    throw InvalidArgument("start.format", "streamed frames must use RECORDING_SYNERGOS_CSV naming (joint centres "
                                          "left_shoulder, left_elbow, left_wrist, right_... in the canonical human "
                                          "frame, m); Vicon marker sets need their static trial (use MapFile)");
  }
  if (!(std::isfinite(start.frame_rate_hz()) && start.frame_rate_hz() > 0)) {
    throw InvalidArgument("start.frame_rate_hz", "expected a rate > 0 in Hz");
  }
  if (frames.empty()) throw InvalidArgument("frames", "expected at least one frame after the start message");
  demo::Recording r;
  const std::size_t n = frames.size();
  r.rate_hz = start.frame_rate_hz();
  r.source = start.name().empty() ? std::string("stream") : start.name();
  r.source_line.assign(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const v1::RecordingFrame& f = frames[k];
    const std::string field = "frames[" + std::to_string(k) + "]";
    if (!std::isfinite(f.time_s()) || (k > 0 && !(f.time_s() > r.time.back()))) {
      throw InvalidArgument(field + ".time_s", "expected finite, strictly increasing times, got " + std::to_string(f.time_s()));
    }
    r.time.push_back(f.time_s());
    for (int j = 0; j < f.markers_size(); ++j) {
      const v1::MarkerSample& m = f.markers(j);
      const std::string mf = field + ".markers[" + std::to_string(j) + "]";
      demo::Side side;
      int point = 0;
      if (!PointOf(m.name(), &side, &point)) {
        throw InvalidArgument(mf + ".name", "expected left_|right_ shoulder, elbow or wrist, got '" + m.name() + "'");
      }
      demo::PointTrack& t = Track(r, side, point);
      if (!t.present) demo::ResetPointTrack(t, n);
      if (m.occluded()) continue;
      if (t.valid[k]) throw InvalidArgument(mf + ".name", "'" + m.name() + "' given twice in one frame");
      t.values[k] = VectorFromProto(m.position(), mf + ".position");
      t.valid[k] = true;
    }
  }
  r.notes.push_back("streamed by the client: " + std::to_string(n) + " frames, no wrist orientation");
  r.Validate();
  r.source_sha256 = learning::RecordingContentSha256(r);
  return r;
}

// MapStream: reads the start message and every frame, then maps on the scheduler.
class MapStreamReactor final : public grpc::ServerReadReactor<v1::MapStreamMessage> {
 public:
  MapStreamReactor(ServerState& state, grpc::CallbackServerContext* context, v1::MapResponse* response)
      : state_(state), context_(context), response_(response) {
    call.method = "Mapping.MapStream";
    StartRead(&message_);
  }
  void OnCancel() override { call.token.Cancel(); }
  void OnDone() override { delete this; }
  void OnReadDone(bool ok) override {
    if (!ok) {  // the client half-closed: map what came
      Run();
      return;
    }
    if (!started_) {
      if (message_.message_case() != v1::MapStreamMessage::kStart) {
        Finish(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "start: the first message must hold the recording's start"));
        return;
      }
      start_ = message_.start();
      const grpc::Status admitted = AdmitCall(state_.runtime, context_, start_.header(), call);
      if (!admitted.ok()) {
        Finish(admitted);
        return;
      }
      started_ = true;
    } else if (message_.message_case() != v1::MapStreamMessage::kFrame) {
      Finish(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                          "frames[" + std::to_string(frames_.size()) + "]: expected a frame; the start comes once"));
      return;
    } else if (frames_.size() >= kMaxStreamFrames) {
      Finish(grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                          "frames: at most " + std::to_string(kMaxStreamFrames) + " frames per call"));
      return;
    } else {
      frames_.push_back(std::move(*message_.mutable_frame()));
    }
    StartRead(&message_);
  }
  Call call;

 private:
  void Run() {
    if (!started_) {
      Finish(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "start: the stream ended before the start message"));
      return;
    }
    const bool queued = state_.runtime.scheduler->TrySubmit([this] {
      Finish(RunCall(call, response_->mutable_header(), [this](Call& c) {
        const RobotEntry& robot = state_.Robot(start_.options().robot());
        const MappingSetup setup = MappingFromProto(start_.options(), "start.options");
        const demo::Recording rec = PrepareRecording(StreamRecording(start_, frames_), setup);
        MapRecordingToResponse(robot.scenes->Current()->World(), rec, setup, c, response_);
      }));
    });
    if (!queued) Finish(QueueRefusal(state_.runtime, call));
  }

  ServerState& state_;
  grpc::CallbackServerContext* context_;
  v1::MapResponse* response_;
  v1::MapStreamMessage message_;
  v1::RecordingStart start_;
  std::vector<v1::RecordingFrame> frames_;
  bool started_ = false;
};

}  // namespace

grpc::ServerReadReactor<v1::MapStreamMessage>* MappingService::MapStream(grpc::CallbackServerContext* ctx,
                                                                         v1::MapResponse* resp) {
  return new MapStreamReactor(state_, ctx, resp);
}

grpc::ServerUnaryReactor* MappingService::MapFile(grpc::CallbackServerContext* ctx, const v1::MapFileRequest* req,
                                                  v1::MapResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Mapping.MapFile", req, resp,
                    [this](Call& call, const v1::MapFileRequest& r, v1::MapResponse& out) {
    const RobotEntry& robot = state_.Robot(r.options().robot());
    const std::string rel = ResolveDataFile(state_.data_dir, r.file(), "file");
    const MappingSetup setup = MappingFromProto(r.options(), "options");
    const demo::Recording rec =
        PrepareRecording(ReadDataRecording(state_.data_dir, rel, r.format(), r.static_trial_file(), "file"), setup);
    MapRecordingToResponse(robot.scenes->Current()->World(), rec, setup, call, &out);
  });
}

}  // namespace synergos::server
