#include "file_key.hpp"

#include <filesystem>

namespace pem::api {

std::string file_key(const std::string& path) {
  if (path == "default") return "default";
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  const auto time = std::filesystem::last_write_time(path, ec);
  return "size=" + std::to_string(ec ? 0 : size) + "/time=" + std::to_string(ec ? 0 : time.time_since_epoch().count()) +
         "/" + std::filesystem::absolute(path).string();
}

}  // namespace pem::api
