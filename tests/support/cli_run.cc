// The armature binary the build made (ARMATURE_CLI), run with an argument vector (no shell).
#include "cli_run.h"

#include "armature/eval/process.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <vector>

namespace armature::testing {

namespace {
std::vector<std::string> cli_argv(const std::string& args) {
  std::vector<std::string> argv = {ARMATURE_CLI};
  std::istringstream words(args);
  for (std::string w; words >> w;) argv.push_back(w);
  return argv;
}
bool has_shell_syntax(const std::string& args) { return args.find_first_of("'\"\\<>|;&$`") != std::string::npos; }
}  // namespace

CliRun run_cli(const std::string& args) {
  if (has_shell_syntax(args)) {
    return {-1, "run_cli: arguments are split at spaces, with no quoting or redirection: " + args};
  }
  const std::vector<std::string> argv = cli_argv(args);
  return run_cli(std::vector<std::string>(argv.begin() + 1, argv.end()));
}

CliRun run_cli(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {ARMATURE_CLI};
  argv.insert(argv.end(), args.begin(), args.end());
  std::string capture = (std::filesystem::temp_directory_path() / "armature-cli-XXXXXX").string();
  const int fd = mkstemp(capture.data());
  if (fd < 0) return {-1, "run_cli: cannot create a temporary file for the output"};
  close(fd);
  const eval::ProgramRun r = eval::run_program(argv, capture);
  std::remove(capture.c_str());
  return {r.status, r.error.empty() ? r.output : r.output + r.error};
}

int run_cli_with_streams(const std::string& args, const std::string& in, const std::string& out,
                         const std::string& err) {
  if (has_shell_syntax(args)) return -1;
  eval::ProgramStreams streams;
  streams.input = in;
  streams.output = out;
  streams.error = err;
  return eval::run_program(cli_argv(args), streams).status;
}

}  // namespace armature::testing
