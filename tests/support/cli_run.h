// Running the `armature` command line tool from a test: exit status and everything it printed.
#pragma once

#include <string>

namespace armature::testing {

struct CliRun {
  int status;          // exit status, −1 if it did not exit normally
  std::string output;  // stdout and stderr
};

// Runs `armature ARGS`, ARGS split at spaces into its argument vector: no shell, so no quoting
// or redirection (either is refused).
CliRun run_cli(const std::string& args);

}  // namespace armature::testing
