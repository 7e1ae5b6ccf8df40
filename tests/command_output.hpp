#pragma once
// A shell command run to completion, for tests that ask an independent program (redocly,
// promtool, Python's zipfile or ElementTree) what it makes of a file.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace pem::testing {

struct CommandResult {
  int exit_code = -1;  // -1 when it could not start or did not exit normally
  std::string output;  // stdout and stderr together, trailing newlines dropped
};

inline CommandResult run_command(const std::string& command) {
  CommandResult r;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  while (size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) r.output.append(buffer, n);
  const int status = ::pclose(pipe);
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  while (!r.output.empty() && r.output.back() == '\n') r.output.pop_back();
  return r;
}

}  // namespace pem::testing
