// `synergos map`: the Mapping service (a recording file on the server, or frames streamed).
#include <unistd.h>

#include <cctype>
#include <fstream>
#include <cstdio>
#include <iostream>

#include "cli/commands.h"
#include "cli/output.h"
#include "cli/request_file.h"
#include "cli/values.h"

namespace synergos::cli {
namespace {

struct MapArgs {
  std::string file;
  std::string request_file;
  std::string frames_file;
  std::string format;
  std::string arms;
  bool hands = false;
  bool move_base = false;
  double anthropomorphic_weight = 0.0;
  double jump_threshold = 0.0;
  double resample_hz = 0.0;
  std::vector<std::string> extra;
  std::string save;
  int max_failures = 10;
};

v1::RecordingFormat ParseFormat(const std::string& text) {
  if (text.empty()) return v1::RECORDING_FORMAT_UNSPECIFIED;
  std::string upper = "RECORDING_";
  for (char c : text) upper += static_cast<char>(c == '-' ? '_' : std::toupper(static_cast<unsigned char>(c)));
  v1::RecordingFormat f;
  if (v1::RecordingFormat_Parse(upper, &f)) return f;
  throw UsageError("--format: expected vicon_csv, assembly_txt, synergos_csv or bvh, got '" + text + "'");
}

void ApplyOptions(Session& s, const MapArgs& a, v1::MappingOptions* o) {
  if (!s.options().robot.empty()) o->set_robot(s.options().robot);
  if (!a.arms.empty()) o->set_arms(a.arms);
  if (a.hands) o->set_map_hands(true);
  if (a.move_base) o->set_move_base(true);
  if (a.anthropomorphic_weight > 0) o->set_anthropomorphic_weight(a.anthropomorphic_weight);
  if (a.jump_threshold > 0) o->set_jump_threshold_rad(a.jump_threshold);
  if (a.resample_hz > 0) o->set_resample_hz(a.resample_hz);
  for (const auto& e : a.extra) {
    auto [k, v] = ParseKeyValue(e, "--extra");
    (*o->mutable_extra())[k] = v;
  }
}

v1::MapResponse MapFile(Session& s, const MapArgs& a) {
  v1::MapFileRequest req;
  if (!a.request_file.empty()) LoadRequestFile(a.request_file, &req, "--request");
  s.Header(&req);
  if (!a.file.empty()) req.set_file(a.file);
  if (req.file().empty()) throw UsageError("map: give --file NAME (in the server's data directory), --request or --frames");
  if (!a.format.empty()) req.set_format(ParseFormat(a.format));
  ApplyOptions(s, a, req.mutable_options());
  return s.Call<v1::MapResponse>(
      "Mapping.MapFile", [&](grpc::ClientContext* c, v1::MapResponse* o) { return s.mapping().MapFile(c, req, o); });
}

// Frames file: {"start": RecordingStart, "frames": [RecordingFrame, ...]} in the protobuf JSON mapping.
v1::MapResponse MapStream(Session& s, const MapArgs& a) {
  const nlohmann::json doc = LoadDocument(a.frames_file, "--frames");
  if (!doc.is_object() || !doc.contains("start") || !doc.contains("frames") || !doc["frames"].is_array()) {
    throw UsageError("--frames '" + a.frames_file + "': expected {\"start\": RecordingStart, \"frames\": [RecordingFrame, ...]}");
  }
  v1::MapStreamMessage first;
  JsonToMessage(doc["start"], first.mutable_start(), "--frames '" + a.frames_file + "' start");
  s.Header(first.mutable_start());
  if (!a.format.empty()) first.mutable_start()->set_format(ParseFormat(a.format));
  ApplyOptions(s, a, first.mutable_start()->mutable_options());
  std::vector<v1::MapStreamMessage> frames(doc["frames"].size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    JsonToMessage(doc["frames"][i], frames[i].mutable_frame(), "--frames '" + a.frames_file + "' frames[" + std::to_string(i) + "]");
  }
  auto ctx = s.Context();
  v1::MapResponse response;
  auto writer = s.mapping().MapStream(ctx.get(), &response);
  const bool live = !s.json() && s.options().progress && ::isatty(STDERR_FILENO) == 1;
  bool open = writer->Write(first);
  for (std::size_t i = 0; open && i < frames.size(); ++i) {
    open = writer->Write(frames[i]);
    if (live && (i % 100 == 0 || i + 1 == frames.size())) {
      std::cerr << "\r\033[Ksent " << (i + 1) << " / " << frames.size() << " frames" << std::flush;
    }
  }
  if (live) std::cerr << "\r\033[K" << std::flush;
  writer->WritesDone();
  const grpc::Status status = writer->Finish();
  if (!status.ok()) throw RpcError("Mapping.MapStream", status);
  return response;
}

int Map(Session& s, const MapArgs& a) {
  const v1::MapResponse r = a.frames_file.empty() ? MapFile(s, a) : MapStream(s, a);
  if (!a.save.empty()) {
    std::ofstream out(a.save);
    out << ToJson(r) << "\n";
    if (!out) throw UsageError("--save: cannot write '" + a.save + "'");
  }
  const int code = r.status().code() == v1::Status::SUCCESS ? kExitOk : kExitNegative;
  if (s.json()) {
    PrintJson(r);
    return code;
  }
  Line("status", v1::Status_Code_Name(r.status().code()) + (r.status().reason().empty() ? "" : ": " + r.status().reason()));
  Line("recording", r.recording() + " (sha256 " + r.recording_sha256().substr(0, 12) + ")");
  Line("frames", std::to_string(r.frames_size()) + " (" + std::to_string(r.num_failed()) + " failed)");
  Line("mean error E", Num(r.mean_position_error_m(), 4) + " m");
  Line("mean error A", Num(r.mean_anthropomorphic_error(), 4) + " m");
  int shown = 0;
  for (const auto& f : r.frames()) {
    if (f.failure() == v1::FRAME_FAILURE_NONE) continue;
    if (shown++ >= a.max_failures) break;
    std::printf("  t=%.3f s  %s: %s\n", f.time_s(), v1::FrameFailure_Name(f.failure()).c_str(), f.failure_reason().c_str());
  }
  std::fflush(stdout);
  PrintHeader(s, r.header());
  return code;
}

}  // namespace

void AddMapCommand(CLI::App& app, Commands& cmds) {
  Session& s = *cmds.session;
  auto a = std::make_shared<MapArgs>();
  CLI::App* m = app.add_subcommand("map", "Map a human recording to robot configurations (Mapping service); exit 1 when "
                                          "frames failed");
  m->add_option("--file", a->file, "recording file in the server's data directory (Mapping.MapFile)");
  m->add_option("--request", a->request_file, "MapFileRequest file (JSON" + std::string(YamlSupported() ? " or YAML" : "") + ")");
  m->add_option("--frames", a->frames_file,
                "local frames file {\"start\": RecordingStart, \"frames\": [RecordingFrame, ...]}, streamed (Mapping.MapStream)");
  m->add_option("--format", a->format, "vicon_csv, assembly_txt, synergos_csv or bvh (default from the file extension)");
  m->add_option("--arms", a->arms, "left, right or both (default)");
  m->add_flag("--hands", a->hands, "also map the finger joints from hand markers");
  m->add_flag("--move-base", a->move_base, "let the base follow the pelvis");
  m->add_option("--anthropomorphic-weight", a->anthropomorphic_weight, "weight of A against E (default 1)");
  m->add_option("--jump-threshold", a->jump_threshold, "largest joint step between frames, rad (default 0.5)");
  m->add_option("--resample", a->resample_hz, "resample to this rate first, Hz");
  m->add_option("--extra", a->extra, "further mapping parameter NAME=VALUE (repeatable)");
  m->add_option("--save", a->save, "also write the MapResponse as JSON (input of `learn --mapped`)");
  m->add_option("--max-failures", a->max_failures, "failed frames to list (default 10)");
  m->footer(
      "Examples:\n  synergos map --file assembly/subject1.txt --format assembly_txt --save subject1.mapped.json\n"
      "  synergos map --frames reach.frames.json --arms left");
  cmds.On(m, [&s, a] { return Map(s, *a); });
}

}  // namespace synergos::cli
