#include "atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <fstream>

namespace pem::api {

std::filesystem::path staging_path(const std::filesystem::path& final_path) {
  static std::atomic<uint64_t> counter{0};
  return final_path.parent_path() / (kStagingPrefix + std::to_string(::getpid()) + "-" + std::to_string(counter++) +
                                     "-" + final_path.filename().string());
}

bool is_staging_name(const std::string& file_name) { return file_name.rfind(kStagingPrefix, 0) == 0; }

Status write_file_atomically(const std::filesystem::path& path, std::span<const uint8_t> bytes) {
  const std::filesystem::path temp = staging_path(path);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(temp, ec);
      return make_error(ErrorCode::Io, "cannot write " + temp.string());
    }
  }
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    std::filesystem::remove(temp, ec);
    return make_error(ErrorCode::Io, "cannot rename into " + path.string());
  }
  return ok_status();
}

}  // namespace pem::api
