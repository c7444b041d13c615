#pragma once
// synergosd's configuration: a JSON file (`--config`) overridden by command-line flags. Every field,
// its default, unit and range: docs/server.md, "Configuration".

#include <cstdint>
#include <string>
#include <vector>

namespace synergos::server {

struct TlsConfig {
  std::string cert_file;       ///< PEM server certificate chain; TLS is on when set
  std::string key_file;        ///< PEM private key of the certificate
  std::string client_ca_file;  ///< PEM CA bundle that client certificates are verified against
  bool require_client_cert = false;  ///< mutual TLS: refuse clients without a valid certificate
  bool enabled() const { return !cert_file.empty(); }
};

struct ServerConfig {
  std::string listen = "127.0.0.1:50051";  ///< HOST:PORT; port 0 picks a free port
  bool insecure = false;      ///< allow a non-loopback address without TLS
  std::string robots_dir;     ///< robot descriptions; default: the build's robots folder
  std::string robot = "madar";  ///< the robot to load (robots_dir/<robot>/<robot>.urdf)
  /// Writable model folder (<name>.synm). Default: robots_dir/<robot>/models.
  std::string models_dir;
  /// Initial scene file; relative names are looked up in robots_dir/<robot>/scenes. Empty: an empty
  /// scene.
  std::string scene;
  std::string data_dir;       ///< recordings for Mapping.MapFile; empty: none
  std::string log_level = "info";
  bool reflection = true;
  int worker_threads = 0;     ///< 0: one per core
  int queue_limit = 64;       ///< waiting calls beyond the running ones, >= 1
  double default_deadline_s = 30.0;  ///< for calls that carry no deadline, > 0
  double shutdown_drain_s = 5.0;     ///< time running calls get at shutdown, >= 0
  int max_message_bytes = 16 * 1024 * 1024;  ///< receive and send limit, >= 1024
  int max_concurrent_streams = 100;          ///< per HTTP/2 connection, >= 1
  int scene_history = 16;     ///< scene versions held for GetScene and Evaluation, >= 1
  double planning_margin = 0.01;     ///< m, initial padding
  double validation_margin = 0.002;  ///< m, initial padding
  std::string bearer_token;       ///< when set, every call needs `authorization: Bearer <token>`
  std::string bearer_token_file;  ///< the token read from a file (first line)
  std::string port_file;          ///< when set, the bound port is written there once listening
  TlsConfig tls;
};

/// Reads a JSON configuration file over the defaults in `config`. Unknown keys are errors.
/// @throws InvalidArgument naming the file and the key.
void LoadConfigFile(const std::string& path, ServerConfig& config);

/// Checks ranges and the security rule (non-loopback needs TLS or `insecure`); reads the token file.
/// @throws InvalidArgument naming the field.
void ValidateConfig(ServerConfig& config);

/// True for 127.0.0.0/8, ::1, localhost and unix: addresses.
bool IsLoopbackAddress(const std::string& listen);

}  // namespace synergos::server
