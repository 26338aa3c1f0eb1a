// Running the `armature` command line tool from a test: exit status and everything it printed.
#pragma once

#include <string>
#include <vector>

namespace armature::testing {

struct CliRun {
  int status;          // exit status, −1 if it did not exit normally
  std::string output;  // stdout and stderr
};

// Runs `armature ARGS`, ARGS split at spaces into its argument vector: no shell, so no quoting
// or redirection (either is refused).
CliRun run_cli(const std::string& args);
// `armature` with these arguments as they are, one each (for an argument with spaces or quotes).
CliRun run_cli(const std::vector<std::string>& args);
// The same, with standard input read from the file `in` and standard output and error written to
// the files `out` and `err`; returns the exit status (−1 if it did not exit normally).
int run_cli_with_streams(const std::string& args, const std::string& in, const std::string& out,
                         const std::string& err);

}  // namespace armature::testing
