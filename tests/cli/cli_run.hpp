// Runs the kinsweep binary for the CLI tests.
#pragma once

#include <string>

namespace kinsweep::testing {

struct CliRun {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// Runs `kinsweep <args>` (args are passed to the shell as written), with `env`
/// (e.g. "NAME=value") set for that command.
CliRun run_cli(const std::string& args, const std::string& env = "");

/// Writes `text` to a fresh file in the test's temporary directory; returns its path.
std::string write_temp(const std::string& name, const std::string& text);

}  // namespace kinsweep::testing
