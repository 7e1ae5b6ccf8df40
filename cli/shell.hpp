#pragma once
// What the commands share as a shell over api/: command-line parsing (CLI11), the log
// sink that prints, and writing the bytes api/ returns.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "core/log.hpp"

namespace pem::cli {

// Parses `args` (without the command's name) into `app`. An exit code means the command
// is over: 0 after printing --help to stdout, 64 after a usage error on stderr.
std::optional<int> parse_command_line(CLI::App& app, const Args& args);

// Prints "pemrender: <text>" to stderr.
LogSink stderr_log();

Status write_bytes(const std::filesystem::path& path, std::span<const uint8_t> bytes);

}  // namespace pem::cli
