// Self-registering subcommands: each cmd_*.cpp adds its own options and runner,
// so commands live in one file each and main.cpp never changes to add one.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace kinsweep::cli {

/// Runs a parsed subcommand; returns the process exit code (see Exit in common.hpp).
using CommandRunner = std::function<int()>;
/// Adds a subcommand and its options to the app; returns it and the runner bound to its options.
using CommandSetup = std::function<std::pair<CLI::App*, CommandRunner>(CLI::App&)>;

inline std::vector<CommandSetup>& registered_commands() {
  static std::vector<CommandSetup> commands;
  return commands;
}

/// `static const RegisterCommand reg{[](CLI::App& app) { ... }};` at namespace scope in a cmd_*.cpp.
struct RegisterCommand {
  explicit RegisterCommand(CommandSetup setup) { registered_commands().push_back(std::move(setup)); }
};

}  // namespace kinsweep::cli
