#pragma once
// The `pemrender` subcommands. Each returns the process exit code; errors are printed
// once, with the exit code from api/status_map.
#include <string>
#include <vector>

#include "core/expected.hpp"

namespace pem::cli {

using Args = std::vector<std::string>;

// The whole command line after the program's name: the command and its arguments.
int pemrender_command(const Args& command_line);
int render_command(const Args& args);
// Many renders in one process: batch_command.cpp over api/batch_runner.hpp.
int batch_command(const Args& args);
int devices_command(const Args& args);
int probe_command(const Args& args);
int diff_command(const Args& args);
// Render tests against golden images: check_command.cpp over api/check_suite.
int check_command(const Args& args);
// The HTTP service: serve_command.cpp over server/.
int serve_command(const Args& args);

// Prints "pemrender: <message>" to stderr and returns the error's exit code.
int fail(const Error& error);

}  // namespace pem::cli
