// synergos: the command-line client of synergosd (docs/cli.md). Global options, the subcommands
// and the exit codes; each subcommand lives in its cmd_*.cc file.
#include <CLI/CLI.hpp>
#include <cstring>
#include <iostream>

#include "cli/commands.h"
#include "cli/output.h"
#include "cli/request_file.h"

namespace synergos::cli {
namespace {

const char* kFooter =
    "Exit codes:\n"
    "  0  ok\n"
    "  1  the call succeeded but the result is negative: no path found, IK unreachable, invalid path,\n"
    "     frames that failed to map, health not SERVING, a model file refused on reload, an\n"
    "     execution ABORTED or STOPPED\n"
    "  2  bad usage: unknown flag, malformed value or request file (nothing was sent)\n"
    "  3  the server refused the request: INVALID_ARGUMENT, NOT_FOUND, FAILED_PRECONDITION (the\n"
    "     message names the field)\n"
    "  4  server unavailable or too slow: UNAVAILABLE, DEADLINE_EXCEEDED\n"
    "  5  UNIMPLEMENTED: this server does not serve the RPC\n"
    "  6  RESOURCE_EXHAUSTED: the server's queue is full or a message is too large\n"
    "  7  UNAUTHENTICATED or PERMISSION_DENIED (bearer token, client certificate)\n"
    "  8  CANCELLED\n"
    "  9  INTERNAL or another error (the message names the request id)\n"
    "Environment: SYNERGOS_SERVER (--server), SYNERGOS_TOKEN (--token), SYNERGOS_TOKEN_FILE,\n"
    "  SYNERGOS_CA, SYNERGOS_CERT, SYNERGOS_KEY (TLS files).\n"
    "Examples:\n"
    "  synergos health --wait\n"
    "  synergos robot info\n"
    "  synergos plan --group arms --start home --goal ready --time 1 --instances 4 --seed 7\n"
    "  synergos --server robot-pc:50051 --ca ca.pem scene get --json\n"
    "Every subcommand has --help with an example; docs/cli.md has the rest.";

int Run(int argc, char** argv) {
  GlobalOptions options;
  Session session(&options);
  Commands commands;
  commands.session = &session;

  CLI::App app{"synergos: command-line client of the Synergos motion-planning server (synergosd).\n"
               "Request files are JSON (protobuf JSON mapping of the request message)" +
                   std::string(YamlSupported() ? " or YAML (.yaml, .yml)." : "; this build reads no YAML."),
               "synergos"};
  app.fallthrough();  // global options may also follow the subcommand
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("synergos ") + SYNERGOS_VERSION);
  app.footer(kFooter);
  app.option_defaults()->group("Global options");
  app.add_option("--server", options.server, "synergosd address HOST:PORT (default 127.0.0.1:50051)")
      ->envname("SYNERGOS_SERVER");
  app.add_option("--timeout", options.timeout_s, "deadline of each call, s (default: none, the server's default of 30 s applies)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--request-id", options.request_id, "request id sent with every call (default: the server assigns one)");
  app.add_option("--token", options.token, "bearer token sent as 'authorization: Bearer TOKEN'")->envname("SYNERGOS_TOKEN");
  app.add_option("--token-file", options.token_file, "file holding the bearer token")->envname("SYNERGOS_TOKEN_FILE");
  app.add_flag("--tls", options.tls, "use TLS with the system's root certificates");
  app.add_option("--ca", options.ca_file, "PEM roots that signed the server certificate (implies TLS)")->envname("SYNERGOS_CA");
  app.add_option("--cert", options.cert_file, "client certificate chain, PEM, for mutual TLS (with --key)")->envname("SYNERGOS_CERT");
  app.add_option("--key", options.key_file, "client private key, PEM, for mutual TLS (with --cert)")->envname("SYNERGOS_KEY");
  app.add_option("--tls-server-name", options.tls_server_name, "name to check the server certificate against (default the host)");
  app.add_option("--robot", options.robot, "robot name (default: the server's default robot)");
  app.add_flag("--json", options.json, "machine-readable output: the response in the protobuf JSON mapping");
  app.add_flag("-v,--verbose", options.verbose, "also print request ids and server times (stderr)");
  app.add_flag_function("--no-progress", [&options](std::int64_t) { options.progress = false; }, "no live progress line");
  app.option_defaults()->group("Options");

  AddPlanCommand(app, commands);
  AddMapCommand(app, commands);
  AddSynergiesCommands(app, commands);
  AddEvaluateCommand(app, commands);
  AddSceneCommands(app, commands);
  AddRobotCommands(app, commands);
  AddHealthCommand(app, commands);
  AddExecuteCommands(app, commands);

  bool json_requested = false;
  for (int i = 1; i < argc; ++i) json_requested = json_requested || std::strcmp(argv[i], "--json") == 0;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // The deepest subcommand that was named, so that the hint points at its --help.
    std::string path = "synergos";
    const CLI::App* at = &app;
    while (!at->get_subcommands().empty()) {
      at = at->get_subcommands().front();
      path += " " + at->get_name();
    }
    return ReportUsageError(json_requested, e.what() + std::string(" (see '") + path + " --help')");
  }
  const CLI::App* leaf = &app;
  while (!leaf->get_subcommands().empty()) leaf = leaf->get_subcommands().front();
  const auto it = commands.actions.find(leaf);
  if (it == commands.actions.end()) return ReportUsageError(options.json, "no command given (see 'synergos --help')");
  try {
    return it->second();
  } catch (const RpcError& e) {
    return ReportRpcError(session, e);
  } catch (const UsageError& e) {
    return ReportUsageError(options.json, e.what());
  } catch (const std::exception& e) {
    std::cerr << "synergos: " << e.what() << "\n";
    return kExitInternal;
  }
}

}  // namespace
}  // namespace synergos::cli

int main(int argc, char** argv) { return synergos::cli::Run(argc, argv); }
