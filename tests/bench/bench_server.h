#pragma once
// The real synergosd for the suites that call it over gRPC (rpc, stream): a child process on a free
// loopback port (port 0, the bound port read back from --port-file), its models folder a fresh
// temporary directory, stopped with SIGTERM.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace synergos::bench {

class SynergosdProcess {
 public:
  /// `extra` flags follow the defaults (loopback port 0, the temporary models folder, log level
  /// warn). @throws std::runtime_error when the server has not bound a port within 60 s.
  explicit SynergosdProcess(const std::vector<std::string>& extra = {}) {
    char dir[] = "/tmp/synergos-bench-server-XXXXXX";
    if (::mkdtemp(dir) == nullptr) throw std::runtime_error("mkdtemp failed");
    dir_ = dir;
    const std::string port_file = dir_ + "/port";
    std::vector<std::string> args = {SYNERGOSD_PATH, "--listen", "127.0.0.1:0", "--port-file", port_file,
                                     "--models-dir", dir_,       "--log-level", "warn"};
    args.insert(args.end(), extra.begin(), extra.end());
    pid_ = ::fork();
    if (pid_ == 0) {
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (port_ == 0) {
      if (std::chrono::steady_clock::now() > deadline) throw std::runtime_error("synergosd did not start");
      std::ifstream in(port_file);
      in >> port_;
      if (port_ == 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  ~SynergosdProcess() {
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    std::system(("rm -rf '" + dir_ + "'").c_str());
  }
  SynergosdProcess(const SynergosdProcess&) = delete;
  SynergosdProcess& operator=(const SynergosdProcess&) = delete;

  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }

 private:
  std::string dir_;
  pid_t pid_ = -1;
  int port_ = 0;
};

}  // namespace synergos::bench
