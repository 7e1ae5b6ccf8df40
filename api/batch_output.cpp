#include "batch_output.hpp"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <map>
#include <set>
#include <string>

#include <fcntl.h>
#include <unistd.h>

#include "image/image_io.hpp"

namespace pem::api {
namespace {

namespace fs = std::filesystem;

constexpr const char* kPartial = ".partial-";

bool newer_than(fs::file_time_type output_time, const std::string& input) {
  if (input == "default") return true;
  std::error_code ec;
  const auto input_time = fs::last_write_time(input, ec);
  return !ec && output_time > input_time;
}

fs::path partial_path(const fs::path& output) {
  static std::atomic<uint64_t> counter{0};
  return output.parent_path() / ("." + output.filename().string() + kPartial + std::to_string(::getpid()) + "-" +
                                 std::to_string(counter++));
}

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
  // On disk before the rename, so not even a power cut leaves the output truncated.
  if (::fsync(fd) != 0) return io_error("cannot flush", path, errno);
  return ok_status();
}

}  // namespace

bool output_up_to_date(const BatchItem& item) {
  std::error_code ec;
  const auto output_time = fs::last_write_time(item.output, ec);
  if (ec || !newer_than(output_time, item.request.scene) || !newer_than(output_time, item.request.probe)) return false;
  const auto stored = read_image_text(item.output, kRequestHashText);
  return stored.ok() && *stored == item.request_hash;
}

Status write_output_atomically(const fs::path& output, std::span<const uint8_t> bytes) {
  std::error_code ec;
  fs::create_directories(output.parent_path(), ec);
  if (ec) return make_error(ErrorCode::Io, "cannot create the folder " + output.parent_path().string() + ": " + ec.message());
  const fs::path partial = partial_path(output);
  const int fd = ::open(partial.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return io_error("cannot create", partial, errno);
  Status written = write_all(fd, bytes, partial);
  if (::close(fd) != 0 && written.ok()) written = io_error("cannot close", partial, errno);
  if (written.ok() && std::rename(partial.c_str(), output.c_str()) != 0)
    written = io_error("cannot rename the finished file to", output, errno);
  if (!written.ok()) fs::remove(partial, ec);
  return written;
}

size_t remove_partial_outputs(const std::vector<BatchItem>& items) {
  std::map<fs::path, std::set<std::string>> names_by_folder;
  for (const BatchItem& item : items) names_by_folder[item.output.parent_path()].insert(item.output.filename().string());
  size_t removed = 0;
  for (const auto& [folder, names] : names_by_folder) {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(folder, ec)) {
      const std::string name = entry.path().filename().string();
      const size_t mark = name.rfind(kPartial);
      if (name.size() < 2 || name[0] != '.' || mark == std::string::npos || !names.count(name.substr(1, mark - 1)))
        continue;
      if (fs::remove(entry.path(), ec)) ++removed;
    }
  }
  return removed;
}

}  // namespace pem::api
