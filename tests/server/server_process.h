#pragma once
// Starts the real synergosd as a child process on a free loopback port (port 0, the bound port read
// back from --port-file) and waits until its health service reports SERVING. The environment variable
// SYNERGOS_TEST_SYNERGOSD names a replacement taking synergosd's flags (tests/deploy: the image).

#include <fcntl.h>
#include <grpcpp/grpcpp.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "grpc/health/v1/health.grpc.pb.h"

namespace synergos::test {

inline std::string MakeTempDir(const std::string& tag) {
  std::string pattern = "/tmp/" + tag + "-XXXXXX";
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  const char* dir = ::mkdtemp(buf.data());
  if (dir == nullptr) throw std::runtime_error("mkdtemp failed");
  return dir;
}

/// Starts the program `args[0]` with `args` as its argv; returns the child's pid. `in_child` runs in
/// the child before the program starts (redirections, environment).
inline pid_t Spawn(std::vector<std::string> args, const std::function<void()>& in_child = nullptr) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (in_child) in_child();
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

/// A waitpid status as a shell reports it: the exit code, or 128 + the signal that ended it.
inline int ExitCode(int status) {
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// Runs `args` to its end with stdout and stderr written to the files `out_path` and `err_path`;
/// `in_child` as for Spawn (after the redirection). Returns ExitCode.
inline int RunCaptured(std::vector<std::string> args, const std::string& out_path,
                       const std::string& err_path, const std::function<void()>& in_child = nullptr) {
  const pid_t pid = Spawn(std::move(args), [&] {
    const int out = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    const int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    ::dup2(out, STDOUT_FILENO);
    ::dup2(err, STDERR_FILENO);
    if (in_child) in_child();
  });
  int status = 0;
  ::waitpid(pid, &status, 0);
  return ExitCode(status);
}

/// How a test reaches its server: the listening address and the channel of the readiness check (and
/// of channel()). The defaults: loopback port 0, plaintext.
struct ServerOptions {
  std::string listen = "127.0.0.1:0";
  std::shared_ptr<grpc::ChannelCredentials> credentials;  ///< null: plaintext
  std::string tls_server_name;  ///< checked against the server certificate instead of the host
};

class ServerProcess {
 public:
  /// `extra` flags are appended to the defaults (loopback port 0, the test's models folder).
  ServerProcess(const std::string& models_dir, const std::vector<std::string>& extra,
                const ServerOptions& options = {}) {
    dir_ = MakeTempDir("synergosd-test");
    const std::string port_file = dir_ + "/port";
    // SYNERGOS_TEST_SYNERGOSD replaces the binary with a program taking the same flags: the
    // container tests (tests/deploy) run this suite against synergosd in its image that way.
    const char* replacement = std::getenv("SYNERGOS_TEST_SYNERGOSD");
    const std::string binary = replacement != nullptr && *replacement != '\0' ? replacement : SYNERGOSD_PATH;
    std::vector<std::string> args = {binary, "--listen", options.listen, "--port-file", port_file,
                                     "--models-dir", models_dir, "--log-level", "warn"};
    args.insert(args.end(), extra.begin(), extra.end());
    pid_ = Spawn(std::move(args));
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (port_ == 0) {
      if (std::chrono::steady_clock::now() > deadline) throw std::runtime_error("synergosd did not start");
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        throw std::runtime_error("synergosd exited at start with status " + std::to_string(status));
      }
      std::ifstream in(port_file);
      in >> port_;
      if (port_ == 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    grpc::ChannelArguments channel_args;
    if (!options.tls_server_name.empty()) channel_args.SetSslTargetNameOverride(options.tls_server_name);
    channel_ = grpc::CreateCustomChannel(
        address(), options.credentials ? options.credentials : grpc::InsecureChannelCredentials(),
        channel_args);
    auto health = grpc::health::v1::Health::NewStub(channel_);
    for (;;) {
      grpc::ClientContext ctx;
      ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(2));
      grpc::health::v1::HealthCheckRequest req;
      grpc::health::v1::HealthCheckResponse resp;
      if (health->Check(&ctx, req, &resp).ok() &&
          resp.status() == grpc::health::v1::HealthCheckResponse::SERVING) {
        break;
      }
      if (std::chrono::steady_clock::now() > deadline) throw std::runtime_error("synergosd never SERVING");
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  ~ServerProcess() {
    Stop();
    std::system(("rm -rf '" + dir_ + "'").c_str());
  }

  /// SIGTERM, then the exit status (0 for a clean drain); -1 when not running.
  int Stop() {
    if (pid_ <= 0) return -1;
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return ExitCode(status);
  }

  /// The loopback address of the bound port (also for a server listening on every interface).
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  const std::shared_ptr<grpc::Channel>& channel() const { return channel_; }

 private:
  std::string dir_;
  pid_t pid_ = -1;
  int port_ = 0;
  std::shared_ptr<grpc::Channel> channel_;
};

}  // namespace synergos::test
