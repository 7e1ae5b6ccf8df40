#include "shell.hpp"

#include <cstdio>
#include <fstream>
#include <string>

namespace pem::cli {

std::optional<int> parse_command_line(CLI::App& app, const Args& args) {
  // CLI11 takes the arguments last first.
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return 0;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "pemrender: %s (see --help)\n", e.what());
    return 64;
  }
  return std::nullopt;
}

LogSink stderr_log() {
  return [](LogLevel, std::string_view text) {
    std::fprintf(stderr, "pemrender: %.*s\n", int(text.size()), text.data());
  };
}

Status write_bytes(const std::filesystem::path& path, std::span<const uint8_t> bytes) {
  if (path.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  if (!out.flush()) return make_error(ErrorCode::Io, "cannot write " + path.string());
  return ok_status();
}

}  // namespace pem::cli
