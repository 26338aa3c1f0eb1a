// Running another program: with an argument vector, never through a shell, so that no name or
// path is ever parsed as shell syntax.
#pragma once

#include <string>
#include <vector>

namespace armature::eval {

struct ProgramRun {
  int status = -1;     // its exit status; −1 when it could not start or did not exit normally
  std::string output;  // what it wrote to stdout and stderr, when captured
  std::string error;   // why it could not start, or the signal that ended it; empty otherwise
};

// Files for a program's standard streams; an empty name leaves the stream this process's.
struct ProgramStreams {
  std::string input, output, error;  // output and error are created or truncated
  bool error_to_output = false;      // stderr goes where stdout goes
};

// Runs argv[0] (looked up in PATH when it holds no '/') with arguments argv. With a `capture`
// path, its stdout and stderr go to that file, which is read back into `output`; without, it
// shares this process's. Throws nothing: a program that cannot start is a ProgramRun with an
// error.
ProgramRun run_program(const std::vector<std::string>& argv, const std::string& capture = "");
// The same with its streams redirected to files (output is not read back).
ProgramRun run_program(const std::vector<std::string>& argv, const ProgramStreams& streams);

}  // namespace armature::eval
