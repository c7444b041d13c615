// synergosd: the Synergos motion-planning server. Usage and configuration: docs/server.md.

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <pthread.h>

#include "core/common/log.h"
#include "server/config.h"
#include "server/server.h"

int main(int argc, char** argv) {
  using synergos::server::ServerConfig;
  ServerConfig config;
  if (const char* env = std::getenv("SYNERGOS_ROBOTS_DIR")) {
    config.robots_dir = env;
  } else {
    config.robots_dir = SYNERGOS_DEFAULT_ROBOTS_DIR;
  }

  CLI::App app{"synergosd: the Synergos motion-planning server (gRPC API: docs/api.md)"};
  std::string config_file, listen, robots_dir, models_dir, robot, scene, log_level, port_file, data_dir;
  std::string tls_cert, tls_key, tls_client_ca, token_file;
  bool insecure = false, no_reflection = false, require_client_cert = false;
  int workers = -1, queue_limit = -1, max_message = -1;
  double default_deadline = -1.0, drain = -1.0;
  app.add_option("--config", config_file, "JSON configuration file (docs/server.md); flags override it");
  app.add_option("--listen", listen, "HOST:PORT to listen on (default 127.0.0.1:50051; port 0 picks one)");
  app.add_option("--robots-dir", robots_dir, "robot descriptions folder (default: the build's robots/)");
  app.add_option("--robot", robot, "robot to load (default madar)");
  app.add_option("--models-dir", models_dir, "writable synergy model folder (default <robots-dir>/<robot>/models)");
  app.add_option("--scene", scene, "initial scene: a file, or a name in <robots-dir>/<robot>/scenes (default empty)");
  app.add_option("--data-dir", data_dir, "recordings folder for Mapping.MapFile");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off (default info)");
  app.add_flag("--insecure", insecure, "allow a non-loopback address without TLS");
  app.add_flag("--no-reflection", no_reflection, "do not offer the gRPC reflection service");
  app.add_option("--workers", workers, "worker threads (0: one per core)");
  app.add_option("--queue-limit", queue_limit, "calls that may wait for a worker before RESOURCE_EXHAUSTED");
  app.add_option("--default-deadline", default_deadline, "deadline of calls without one, s");
  app.add_option("--drain", drain, "time running calls get at shutdown, s");
  app.add_option("--max-message-bytes", max_message, "largest request or response, bytes");
  app.add_option("--port-file", port_file, "write the bound port to this file once listening");
  app.add_option("--tls-cert", tls_cert, "PEM server certificate chain: serve TLS (with --tls-key)");
  app.add_option("--tls-key", tls_key, "PEM private key of --tls-cert");
  app.add_option("--tls-client-ca", tls_client_ca,
                 "PEM CA bundle that client certificates are verified against");
  app.add_flag("--require-client-cert", require_client_cert,
               "mutual TLS: refuse clients without a certificate signed by --tls-client-ca");
  app.add_option("--token-file", token_file,
                 "require 'authorization: Bearer <token>', the token read from this file");
  CLI11_PARSE(app, argc, argv);

  try {
    if (!config_file.empty()) synergos::server::LoadConfigFile(config_file, config);
    if (!listen.empty()) config.listen = listen;
    if (!robots_dir.empty()) config.robots_dir = robots_dir;
    if (!robot.empty()) config.robot = robot;
    if (!models_dir.empty()) config.models_dir = models_dir;
    if (!scene.empty()) config.scene = scene;
    if (!data_dir.empty()) config.data_dir = data_dir;
    if (!log_level.empty()) config.log_level = log_level;
    if (!port_file.empty()) config.port_file = port_file;
    if (insecure) config.insecure = true;
    if (!tls_cert.empty()) config.tls.cert_file = tls_cert;
    if (!tls_key.empty()) config.tls.key_file = tls_key;
    if (!tls_client_ca.empty()) config.tls.client_ca_file = tls_client_ca;
    if (require_client_cert) config.tls.require_client_cert = true;
    if (!token_file.empty()) config.bearer_token_file = token_file;
    if (no_reflection) config.reflection = false;
    if (workers >= 0) config.worker_threads = workers;
    if (queue_limit >= 0) config.queue_limit = queue_limit;
    if (default_deadline >= 0) config.default_deadline_s = default_deadline;
    if (drain >= 0) config.shutdown_drain_s = drain;
    if (max_message >= 0) config.max_message_bytes = max_message;
    synergos::log::SetLevel(synergos::log::ParseLevel(config.log_level));
    synergos::server::ValidateConfig(config);
  } catch (const std::exception& e) {
    std::cerr << "synergosd: configuration: " << e.what() << "\n";
    return 2;
  }

  // SIGINT and SIGTERM are taken by sigwait below; blocked before any thread starts so that no
  // other thread receives them.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::signal(SIGPIPE, SIG_IGN);

  synergos::server::SynergosServer server(config);
  try {
    server.Start();
  } catch (const std::exception& e) {
    std::cerr << "synergosd: cannot start: " << e.what() << "\n";
    return 1;
  }
  int received = 0;
  sigwait(&signals, &received);
  synergos::log::Info(std::string("received ") + (received == SIGINT ? "SIGINT" : "SIGTERM"));
  server.Shutdown();
  return 0;
}
