// run_program: posix_spawnp with an argument vector.
#include "armature/eval/process.h"

#include "armature/types.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <sstream>

extern char** environ;

namespace armature::eval {

ProgramRun run_program(const std::vector<std::string>& args, const ProgramStreams& streams) {
  ProgramRun r;
  if (args.empty() || args[0].empty()) {
    r.error = "no program to run";
    return r;
  }
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!streams.input.empty()) posix_spawn_file_actions_addopen(&actions, 0, streams.input.c_str(), O_RDONLY, 0);
  if (!streams.output.empty()) {
    posix_spawn_file_actions_addopen(&actions, 1, streams.output.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  }
  if (streams.error_to_output) {
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
  } else if (!streams.error.empty()) {
    posix_spawn_file_actions_addopen(&actions, 2, streams.error.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  }
  pid_t pid = 0;
  const int e = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (e != 0) {
    r.error = "cannot start " + args[0] + ": " + std::strerror(e);
    return r;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) {
    r.status = WEXITSTATUS(status);
    // posix_spawnp reports a program it found but could not execute as exit status 127.
  } else if (WIFSIGNALED(status)) {
    r.error = args[0] + " was killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
              strsignal(WTERMSIG(status)) + ")";
  }
  return r;
}

ProgramRun run_program(const std::vector<std::string>& args, const std::string& capture) {
  ProgramStreams streams;
  streams.output = capture;
  streams.error_to_output = !capture.empty();
  ProgramRun r = run_program(args, streams);
  if (!capture.empty()) {
    std::ifstream in(capture, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    r.output = text.str();
  }
  return r;
}

}  // namespace armature::eval
