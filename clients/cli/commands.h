#pragma once
// The subcommands: each Add*Commands function declares its subcommands on `app` and registers
// what each one runs. An action returns the exit code (docs/cli.md) or throws UsageError/RpcError.

#include <CLI/CLI.hpp>
#include <functional>
#include <map>

#include "cli/session.h"

namespace synergos::cli {

struct Commands {
  Session* session = nullptr;
  std::map<const CLI::App*, std::function<int()>> actions;
  void On(const CLI::App* app, std::function<int()> action) { actions[app] = std::move(action); }
};

void AddRobotCommands(CLI::App& app, Commands& commands);
void AddSceneCommands(CLI::App& app, Commands& commands);
void AddPlanCommand(CLI::App& app, Commands& commands);
void AddMapCommand(CLI::App& app, Commands& commands);
void AddSynergiesCommands(CLI::App& app, Commands& commands);  // models, likeness, learn
void AddEvaluateCommand(CLI::App& app, Commands& commands);
void AddHealthCommand(CLI::App& app, Commands& commands);
void AddExecuteCommands(CLI::App& app, Commands& commands);  // execute, stop, controllers

}  // namespace synergos::cli
