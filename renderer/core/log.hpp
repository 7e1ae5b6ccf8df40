#pragma once
// The library never writes to stderr: what it cannot return as a value (messages raised
// while tearing a device down) goes to a sink the shell provides. The command line prints
// the lines; the service logs them structured.
#include <functional>
#include <string_view>

namespace pem {

enum class LogLevel { Info, Warning, Error };

using LogSink = std::function<void(LogLevel, std::string_view)>;

inline const char* log_level_name(LogLevel level) {
  switch (level) {
    case LogLevel::Info: return "info";
    case LogLevel::Warning: return "warning";
    case LogLevel::Error: return "error";
  }
  return "error";
}

}  // namespace pem
