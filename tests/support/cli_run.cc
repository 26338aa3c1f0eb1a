// popen() of the armature binary the build made (ARMATURE_CLI).
#include "cli_run.h"

#include <cstdio>
#include <sys/wait.h>

namespace armature::testing {

CliRun run_cli(const std::string& args) {
  const std::string command = std::string(ARMATURE_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return {-1, "popen failed: " + command};
  std::string output;
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;) output.append(buf, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

}  // namespace armature::testing
