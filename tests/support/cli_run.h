// Running the `armature` command line tool from a test: exit status and everything it printed.
#pragma once

#include <string>

namespace armature::testing {

struct CliRun {
  int status;          // exit status, −1 if it did not exit normally
  std::string output;  // stdout and stderr
};

// Runs `armature ARGS` through the shell (so ARGS may hold quotes and redirections).
CliRun run_cli(const std::string& args);

}  // namespace armature::testing
