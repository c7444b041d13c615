// `synergos health`: the standard grpc.health.v1.Health Check.
#include <chrono>
#include <iostream>
#include <thread>

#include "cli/commands.h"
#include "cli/output.h"

namespace synergos::cli {
namespace {

struct HealthArgs {
  std::string service;
  bool wait = false;
};

int Health(Session& s, const HealthArgs& a) {
  using grpc::health::v1::HealthCheckResponse;
  grpc::health::v1::HealthCheckRequest req;
  req.set_service(a.service);
  HealthCheckResponse resp;
  // --wait: retry until SERVING within the deadline (--timeout, default 10 s).
  const double budget = s.options().timeout_s > 0 ? s.options().timeout_s : 10.0;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(budget);
  for (;;) {
    auto ctx = s.Context(a.wait);
    if (a.wait) {
      const auto left = give_up - std::chrono::steady_clock::now();
      ctx->set_deadline(std::chrono::system_clock::now() +
                        std::chrono::duration_cast<std::chrono::system_clock::duration>(left));
    }
    const grpc::Status status = s.health().Check(ctx.get(), req, &resp);
    if (!a.wait || (status.ok() && resp.status() == HealthCheckResponse::SERVING) ||
        std::chrono::steady_clock::now() >= give_up) {
      if (!status.ok()) throw RpcError("grpc.health.v1.Health.Check", status);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const int code = resp.status() == HealthCheckResponse::SERVING ? kExitOk : kExitNegative;
  if (s.json()) {
    PrintJson(resp);
    return code;
  }
  std::cout << HealthCheckResponse::ServingStatus_Name(resp.status()) << "\n";
  return code;
}

}  // namespace

void AddHealthCommand(CLI::App& app, Commands& cmds) {
  Session& s = *cmds.session;
  auto a = std::make_shared<HealthArgs>();
  CLI::App* h = app.add_subcommand("health", "The server's health (grpc.health.v1 Check): exit 0 when SERVING, 1 otherwise");
  h->add_option("--service", a->service, "service name, e.g. synergos.v1.Planning (default: the whole server)");
  h->add_flag("--wait", a->wait, "wait until SERVING, at most --timeout seconds (default 10)");
  h->footer("Examples:\n  synergos health\n  synergosd & synergos health --wait --timeout 30 && synergos plan ...");
  cmds.On(h, [&s, a] { return Health(s, *a); });
}

}  // namespace synergos::cli
