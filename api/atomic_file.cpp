#include "atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace pem::api {
namespace {

namespace fs = std::filesystem;

constexpr const char* kPartial = ".partial-";

Error io_error(const std::string& what, const fs::path& path, int error) {
  return make_error(ErrorCode::Io, what + " " + path.string() + ": " + std::strerror(error));
}

Status write_all(int fd, std::span<const uint8_t> bytes, const fs::path& path) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return io_error("cannot write", path, errno);
    done += size_t(n);
  }
  // On disk before the rename, so not even a power cut leaves the file truncated.
  if (::fsync(fd) != 0) return io_error("cannot flush", path, errno);
  return ok_status();
}

}  // namespace

fs::path staging_path(const fs::path& final_path) {
  static std::atomic<uint64_t> counter{0};
  return final_path.parent_path() / ("." + final_path.filename().string() + kPartial + std::to_string(::getpid()) +
                                     "-" + std::to_string(counter++));
}

std::optional<std::string> staged_for(const std::string& file_name) {
  const size_t mark = file_name.rfind(kPartial);
  if (file_name.size() < 2 || file_name[0] != '.' || mark == std::string::npos || mark < 2) return std::nullopt;
  return file_name.substr(1, mark - 1);
}

Status write_file_atomically(const fs::path& path, std::span<const uint8_t> bytes) {
  const fs::path partial = staging_path(path);
  const int fd = ::open(partial.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return io_error("cannot create", partial, errno);
  Status written = write_all(fd, bytes, partial);
  if (::close(fd) != 0 && written.ok()) written = io_error("cannot close", partial, errno);
  if (written.ok() && std::rename(partial.c_str(), path.c_str()) != 0)
    written = io_error("cannot rename the finished file to", path, errno);
  std::error_code ec;
  if (!written.ok()) fs::remove(partial, ec);
  return written;
}

}  // namespace pem::api
