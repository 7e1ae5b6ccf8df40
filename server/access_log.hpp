#pragma once
// One JSON object a line for every request (id, route, status, milliseconds per stage,
// cache state) and for the service's own events, written whole so lines never interleave.
#include <cstdio>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>

namespace pem::server {

class AccessLog {
 public:
  explicit AccessLog(std::FILE* out = stderr) : out_(out) {}
  void write(nlohmann::json line);
  void event(const std::string& what, nlohmann::json fields = nlohmann::json::object());

 private:
  std::FILE* out_;
  std::mutex mutex_;
};

}  // namespace pem::server
