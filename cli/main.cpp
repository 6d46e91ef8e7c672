// kinsweep: conservative continuous collision checks of kinematic trees.
#include <iostream>
#include <utility>
#include <vector>

#include "common.hpp"
#include "kinsweep/core/error.hpp"
#include "registry.hpp"

int main(int argc, char** argv) {
  using namespace kinsweep::cli;
  CLI::App app{"kinsweep: real-time conservative continuous collision detection for kinematic trees"};
  app.require_subcommand(1);

  // Every command registers itself in its own cmd_*.cpp (cli/registry.hpp), in link order.
  std::vector<std::pair<CLI::App*, CommandRunner>> registered;
  for (const CommandSetup& setup : registered_commands()) registered.push_back(setup(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kInputError;
  }

  try {
    for (const auto& [sub, runner] : registered)
      if (sub->parsed()) return runner();
  } catch (const kinsweep::Error& e) {
    std::cerr << "kinsweep: error: " << e.what() << "\nverdict: STOP\n";
    return kInputError;
  } catch (const std::exception& e) {
    std::cerr << "kinsweep: error: " << e.what() << "\nverdict: STOP\n";
    return kInputError;
  }
  return kFailure;
}
