#include "server/config.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/common/error.h"
#include "core/common/hash.h"

namespace synergos::server {
namespace {

using nlohmann::json;

template <typename T>
void Read(const json& object, const char* key, T& out, const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end()) return;
  try {
    out = it->get<T>();
  } catch (const json::exception& e) {
    throw InvalidArgument(where + "." + key, std::string("wrong type: ") + e.what());
  }
}

void RequireKnown(const json& object, const std::vector<std::string>& keys, const std::string& where) {
  if (!object.is_object()) throw InvalidArgument(where, "expected a JSON object");
  for (auto it = object.begin(); it != object.end(); ++it) {
    bool known = false;
    for (const std::string& k : keys) known = known || k == it.key();
    if (!known) throw InvalidArgument(where + "." + it.key(), "unknown configuration key");
  }
}

}  // namespace

void LoadConfigFile(const std::string& path, ServerConfig& c) {
  const std::string text = ReadFile(path);
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {
    throw InvalidArgument(path, std::string("expected a JSON configuration: ") + e.what());
  }
  RequireKnown(root,
               {"listen", "insecure", "robots_dir", "robot", "models_dir", "scene", "data_dir",
                "log_level", "reflection", "scheduler", "limits", "scenes", "auth", "tls"},
               path);
  Read(root, "listen", c.listen, path);
  Read(root, "insecure", c.insecure, path);
  Read(root, "robots_dir", c.robots_dir, path);
  Read(root, "robot", c.robot, path);
  Read(root, "models_dir", c.models_dir, path);
  Read(root, "scene", c.scene, path);
  Read(root, "data_dir", c.data_dir, path);
  Read(root, "log_level", c.log_level, path);
  Read(root, "reflection", c.reflection, path);
  if (root.contains("scheduler")) {
    const json& s = root["scheduler"];
    const std::string w = path + ".scheduler";
    RequireKnown(s, {"worker_threads", "queue_limit", "default_deadline_s", "shutdown_drain_s"}, w);
    Read(s, "worker_threads", c.worker_threads, w);
    Read(s, "queue_limit", c.queue_limit, w);
    Read(s, "default_deadline_s", c.default_deadline_s, w);
    Read(s, "shutdown_drain_s", c.shutdown_drain_s, w);
  }
  if (root.contains("limits")) {
    const json& s = root["limits"];
    const std::string w = path + ".limits";
    RequireKnown(s, {"max_message_bytes", "max_concurrent_streams"}, w);
    Read(s, "max_message_bytes", c.max_message_bytes, w);
    Read(s, "max_concurrent_streams", c.max_concurrent_streams, w);
  }
  if (root.contains("scenes")) {
    const json& s = root["scenes"];
    const std::string w = path + ".scenes";
    RequireKnown(s, {"history", "planning_margin", "validation_margin"}, w);
    Read(s, "history", c.scene_history, w);
    Read(s, "planning_margin", c.planning_margin, w);
    Read(s, "validation_margin", c.validation_margin, w);
  }
  if (root.contains("auth")) {
    const json& s = root["auth"];
    const std::string w = path + ".auth";
    RequireKnown(s, {"bearer_token", "bearer_token_file"}, w);
    Read(s, "bearer_token", c.bearer_token, w);
    Read(s, "bearer_token_file", c.bearer_token_file, w);
  }
  if (root.contains("tls")) {
    const json& s = root["tls"];
    const std::string w = path + ".tls";
    RequireKnown(s, {"cert_file", "key_file", "client_ca_file", "require_client_cert"}, w);
    Read(s, "cert_file", c.tls.cert_file, w);
    Read(s, "key_file", c.tls.key_file, w);
    Read(s, "client_ca_file", c.tls.client_ca_file, w);
    Read(s, "require_client_cert", c.tls.require_client_cert, w);
  }
}

bool IsLoopbackAddress(const std::string& listen) {
  if (listen.rfind("unix:", 0) == 0) return true;
  std::string host = listen;
  if (!host.empty() && host[0] == '[') {
    const auto close = host.find(']');
    host = host.substr(1, close == std::string::npos ? std::string::npos : close - 1);
  } else {
    const auto colon = host.rfind(':');
    if (colon != std::string::npos) host = host.substr(0, colon);
  }
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

void ValidateConfig(ServerConfig& c) {
  if (c.listen.empty()) throw InvalidArgument("listen", "expected HOST:PORT, got an empty string");
  if (c.listen.rfind("unix:", 0) != 0 && c.listen.find(':') == std::string::npos) {
    throw InvalidArgument("listen", "expected HOST:PORT, got '" + c.listen + "'");
  }
  if (c.worker_threads < 0 || c.worker_threads > 1024) {
    throw InvalidArgument("scheduler.worker_threads",
                          "expected 0 (one per core) to 1024, got " + std::to_string(c.worker_threads));
  }
  if (c.queue_limit < 1) {
    throw InvalidArgument("scheduler.queue_limit", "expected >= 1, got " + std::to_string(c.queue_limit));
  }
  if (!(c.default_deadline_s > 0.0) || c.default_deadline_s > 1e6) {
    throw InvalidArgument("scheduler.default_deadline_s",
                          "expected seconds in (0, 1e6], got " + std::to_string(c.default_deadline_s));
  }
  if (!(c.shutdown_drain_s >= 0.0) || c.shutdown_drain_s > 3600) {
    throw InvalidArgument("scheduler.shutdown_drain_s",
                          "expected seconds in [0, 3600], got " + std::to_string(c.shutdown_drain_s));
  }
  if (c.max_message_bytes < 1024) {
    throw InvalidArgument("limits.max_message_bytes",
                          "expected >= 1024 bytes, got " + std::to_string(c.max_message_bytes));
  }
  if (c.max_concurrent_streams < 1) {
    throw InvalidArgument("limits.max_concurrent_streams",
                          "expected >= 1, got " + std::to_string(c.max_concurrent_streams));
  }
  if (c.scene_history < 1) {
    throw InvalidArgument("scenes.history", "expected >= 1, got " + std::to_string(c.scene_history));
  }
  if (!(c.planning_margin >= 0.0 && c.planning_margin <= 0.5)) {
    throw InvalidArgument("scenes.planning_margin",
                          "expected metres in [0, 0.5], got " + std::to_string(c.planning_margin));
  }
  if (!(c.validation_margin >= 0.0 && c.validation_margin <= c.planning_margin)) {
    throw InvalidArgument("scenes.validation_margin",
                          "expected metres in [0, planning_margin], got " + std::to_string(c.validation_margin));
  }
  if (!c.bearer_token_file.empty()) {
    std::istringstream in(ReadFile(c.bearer_token_file));
    std::getline(in, c.bearer_token);
    while (!c.bearer_token.empty() && (c.bearer_token.back() == '\r' || c.bearer_token.back() == ' ')) {
      c.bearer_token.pop_back();
    }
    if (c.bearer_token.empty()) {
      throw InvalidArgument("auth.bearer_token_file", "expected a token on the first line of '" +
                                                          c.bearer_token_file + "', found none");
    }
  }
  if (!c.tls.enabled() &&
      (!c.tls.key_file.empty() || !c.tls.client_ca_file.empty() || c.tls.require_client_cert)) {
    throw InvalidArgument("tls.cert_file", "TLS settings were given without the server certificate");
  }
  for (const auto& [field, file] :
       {std::pair<const char*, const std::string*>{"tls.cert_file", &c.tls.cert_file},
        {"tls.key_file", &c.tls.key_file},
        {"tls.client_ca_file", &c.tls.client_ca_file}}) {
    if (!file->empty() && !std::ifstream(*file).good()) {
      throw InvalidArgument(field, "cannot read the PEM file '" + *file + "'");
    }
  }
  if (c.tls.enabled() && c.tls.key_file.empty()) {
    throw InvalidArgument("tls.key_file", "expected the private key of tls.cert_file");
  }
  if (c.tls.require_client_cert && c.tls.client_ca_file.empty()) {
    throw InvalidArgument("tls.client_ca_file", "mutual TLS needs the CA that signs client certificates");
  }
  if (!IsLoopbackAddress(c.listen) && !c.tls.enabled() && !c.insecure) {
    throw InvalidArgument("listen", "refusing to listen on non-loopback address '" + c.listen +
                                        "' without TLS; configure tls or pass --insecure");
  }
}

}  // namespace synergos::server
