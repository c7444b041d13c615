#include "cli/output.h"

#include <google/protobuf/util/json_util.h>

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

namespace synergos::cli {

std::string ToJson(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  std::string out;
  const auto status = google::protobuf::util::MessageToJsonString(message, &out, options);
  if (!status.ok()) {
    // Only non-finite doubles can fail here; they are printed as text so the output stays JSON.
    nlohmann::json err = {{"error", {{"code", "CLIENT"}, {"message", std::string(status.message())}}}};
    return err.dump(2);
  }
  while (!out.empty() && out.back() == '\n') out.pop_back();
  return out;
}

void PrintJson(const google::protobuf::Message& message) { std::cout << ToJson(message) << "\n" << std::flush; }

std::string Num(double value, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, value);
  return buf;
}

std::string Fixed(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

std::string Join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i) out += sep;
    out += parts[i];
  }
  return out;
}

std::string FormatValues(const google::protobuf::RepeatedField<double>& values, int decimals) {
  std::vector<std::string> parts;
  for (double v : values) parts.push_back(Fixed(v, decimals));
  return "[" + Join(parts, ", ") + "]";
}

std::string FormatPose(const v1::Pose& pose) {
  const auto& p = pose.position();
  std::string out = "xyz (" + Fixed(p.x(), 4) + ", " + Fixed(p.y(), 4) + ", " + Fixed(p.z(), 4) + ") m";
  if (pose.has_orientation()) {
    const auto& q = pose.orientation();
    out += "  wxyz (" + Fixed(q.w(), 4) + ", " + Fixed(q.x(), 4) + ", " + Fixed(q.y(), 4) + ", " + Fixed(q.z(), 4) + ")";
  }
  return out;
}

std::string FormatJointState(const v1::JointState& state, int decimals) {
  if (state.names_size() == 0) return FormatValues(state.positions(), decimals);
  std::vector<std::string> parts;
  for (int i = 0; i < state.names_size() && i < state.positions_size(); ++i) {
    parts.push_back(state.names(i) + "=" + Fixed(state.positions(i), decimals));
  }
  return Join(parts, " ");
}

void Line(const std::string& key, const std::string& value, int width) {
  std::string k = key + ":";
  if (static_cast<int>(k.size()) < width) k.resize(static_cast<std::size_t>(width), ' ');
  std::cout << k << " " << value << "\n";
}

void PrintHeader(const Session& session, const v1::ResponseHeader& header) {
  if (!session.options().verbose) return;
  std::cerr << "request " << header.request_id() << ": server " << Fixed(header.server_time_s() * 1e3, 3)
            << " ms, queued " << Fixed(header.queue_time_s() * 1e3, 3) << " ms, synergosd "
            << header.server_version() << "\n";
}

int ReportRpcError(const Session& session, const RpcError& error) {
  const grpc::StatusCode code = error.status().error_code();
  const int exit_code = ExitCodeFor(code);
  std::cerr << "synergos: " << error.rpc() << " failed: " << StatusCodeName(code);
  if (!error.status().error_message().empty()) std::cerr << ": " << error.status().error_message();
  std::cerr << "\n";
  std::string hint;
  if (code == grpc::StatusCode::UNAVAILABLE) {
    hint = "is synergosd running and listening on " + session.options().server +
           "? (set the address with --server HOST:PORT or SYNERGOS_SERVER)";
  } else if (code == grpc::StatusCode::UNIMPLEMENTED) {
    hint = "the server at " + session.options().server + " does not serve " + error.rpc() +
           " (its core part has not landed in that server build)";
  } else if (code == grpc::StatusCode::DEADLINE_EXCEEDED) {
    hint = "the call's deadline passed; raise --timeout (now " +
           (session.options().timeout_s > 0 ? Num(session.options().timeout_s) + " s" : std::string("the server's default")) +
           ")";
  } else if (code == grpc::StatusCode::UNAUTHENTICATED) {
    hint = "pass the server's bearer token with --token, --token-file or SYNERGOS_TOKEN";
  }
  if (!hint.empty()) std::cerr << "synergos: " << hint << "\n";
  if (session.json()) {
    nlohmann::json out = {{"error",
                           {{"rpc", error.rpc()},
                            {"code", StatusCodeName(code)},
                            {"code_number", static_cast<int>(code)},
                            {"message", error.status().error_message()},
                            {"exit_code", exit_code}}}};
    std::cout << out.dump(2) << "\n" << std::flush;
  }
  return exit_code;
}

int ReportUsageError(bool json, const std::string& message) {
  std::cerr << "synergos: " << message << "\n";
  if (json) {
    nlohmann::json out = {{"error", {{"code", "USAGE"}, {"message", message}, {"exit_code", kExitUsage}}}};
    std::cout << out.dump(2) << "\n" << std::flush;
  }
  return kExitUsage;
}

}  // namespace synergos::cli
