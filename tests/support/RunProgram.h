#pragma once
// tests/support/RunProgram: runs one of the project's programs as a user would (through
// the shell) and captures what it printed and how it exited. Shared by the suites that
// test command-line tools (tests/tools, tests/regress).

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace tako::test {

struct ProgramOutput {
  int exitCode = -1;  ///< the program's exit status; −1 when it did not exit normally
  std::string text;   ///< stdout, and stderr too when merged
};

/// Runs `exe args` and collects its output; stderr is merged in, or dropped.
inline ProgramOutput runProgram(const std::string& exe, const std::string& args, bool mergeStderr = true) {
  const std::string command = exe + " " + args + (mergeStderr ? " 2>&1" : " 2>/dev/null");
  ProgramOutput out;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  std::array<char, 4096> buffer{};
  std::size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.text.append(buffer.data(), n);
  const int status = pclose(pipe);
  out.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

}  // namespace tako::test
