// The armature binary the build made (ARMATURE_CLI), run with an argument vector (no shell).
#include "cli_run.h"

#include "armature/eval/process.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <vector>

namespace armature::testing {

CliRun run_cli(const std::string& args) {
  if (args.find_first_of("'\"\\<>|;&$`") != std::string::npos) {
    return {-1, "run_cli: arguments are split at spaces, with no quoting or redirection: " + args};
  }
  std::vector<std::string> argv = {ARMATURE_CLI};
  std::istringstream words(args);
  for (std::string w; words >> w;) argv.push_back(w);
  std::string capture = (std::filesystem::temp_directory_path() / "armature-cli-XXXXXX").string();
  const int fd = mkstemp(capture.data());
  if (fd < 0) return {-1, "run_cli: cannot create a temporary file for the output"};
  close(fd);
  const eval::ProgramRun r = eval::run_program(argv, capture);
  std::remove(capture.c_str());
  return {r.status, r.error.empty() ? r.output : r.output + r.error};
}

}  // namespace armature::testing
