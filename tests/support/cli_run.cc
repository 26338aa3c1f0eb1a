// The armature binary the build made (ARMATURE_CLI), run with an argument vector (no shell).
#include "cli_run.h"

#include "armature/eval/process.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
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
  const std::vector<std::string> words = cli_argv(args);
  std::vector<char*> argv;
  for (const std::string& w : words) argv.push_back(const_cast<char*>(w.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, in.c_str(), O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  pid_t pid = 0;
  const int e = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (e != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace armature::testing
