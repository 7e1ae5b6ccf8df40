#include "cache/disk_cache.hpp"

#include <array>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <limits>
#include <system_error>

#include <unistd.h>

#include "cache/content_hash.hpp"
#include "core/fault_injection.hpp"

namespace pem {
namespace {

namespace fs = std::filesystem;

constexpr std::array<std::byte, 4> kMagic{std::byte{'P'}, std::byte{'E'}, std::byte{'M'}, std::byte{'C'}};
// magic + version + key length, then (after the key) payload length + checksum.
constexpr size_t kPrefixSize = 4 + 4 + 4;
constexpr size_t kSuffixSize = 8 + 8 + 8;

struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

void put_le(std::vector<std::byte>& out, uint64_t value, size_t bytes) {
  for (size_t i = 0; i < bytes; ++i) out.push_back(static_cast<std::byte>((value >> (8 * i)) & 0xffu));
}

uint64_t get_le(std::span<const std::byte> in, size_t offset, size_t bytes) {
  uint64_t value = 0;
  for (size_t i = bytes; i-- > 0;) value = (value << 8) | std::to_integer<uint64_t>(in[offset + i]);
  return value;
}

std::span<const std::byte> bytes_of(const std::string& text) {
  return std::as_bytes(std::span(text.data(), text.size()));
}

// True when exactly out.size() bytes were read; false at end of file or on error.
bool read_exact(std::FILE* file, std::span<std::byte> out) {
  return out.empty() || std::fread(out.data(), 1, out.size(), file) == out.size();
}

bool write_all(std::FILE* file, std::span<const std::byte> bytes) {
  return bytes.empty() || std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
}

// Measured on the open file, not the path: a concurrent rename may replace the path.
bool measure(std::FILE* file, uint64_t& size) {
  if (std::fseek(file, 0, SEEK_END) != 0) return false;
  const long end = std::ftell(file);
  if (end < 0 || std::fseek(file, 0, SEEK_SET) != 0) return false;
  size = uint64_t(end);
  return true;
}

Error io_error(const std::string& what, const fs::path& path, int err) {
  return make_error(ErrorCode::Io, what + " " + path.string() + ": " + std::strerror(err));
}

constexpr const char* kTemporaryMark = ".pemc.tmp.";

// Unique within the machine: the pid separates processes, the counter threads and calls.
fs::path temporary_path(const fs::path& final_path) {
  static std::atomic<uint64_t> counter{0};
  return fs::path(final_path).concat(".tmp." + std::to_string(::getpid()) + "." +
                                     std::to_string(counter.fetch_add(1, std::memory_order_relaxed)));
}

// The writer's pid in a temporary file's name; 0 for any other name.
pid_t writer_of(const std::string& name) {
  const size_t mark = name.find(kTemporaryMark);
  if (mark == std::string::npos) return 0;
  const std::string rest = name.substr(mark + std::strlen(kTemporaryMark));
  char* end = nullptr;
  const long pid = std::strtol(rest.c_str(), &end, 10);
  return end != rest.c_str() && *end == '.' && pid > 0 ? pid_t(pid) : 0;
}

}  // namespace

DiskCache::DiskCache(fs::path dir, uint32_t format_version, LogSink log)
    : dir_(std::move(dir)),
      format_version_(format_version),
      log_(std::move(log)),
      rejects_(std::make_unique<std::atomic<uint64_t>>(0)) {}

Expected<DiskCache> DiskCache::open(fs::path dir, uint32_t format_version, LogSink log) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return make_error(ErrorCode::Io, "cannot create cache directory " + dir.string() + ": " + ec.message());
  if (!fs::is_directory(dir, ec))
    return make_error(ErrorCode::Io, "cache path " + dir.string() + " is not a directory");
  DiskCache cache(std::move(dir), format_version, std::move(log));
  cache.sweep_partial_files();
  return cache;
}

// A writer that is still running (this machine's pid) keeps its file; a reused pid only
// delays the sweep to the next open.
void DiskCache::sweep_partial_files() {
  uint64_t removed = 0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir_, ec)) {
    const pid_t writer = writer_of(entry.path().filename().string());
    if (writer == 0 || ::kill(writer, 0) == 0 || errno != ESRCH) continue;
    std::error_code ignored;
    if (fs::remove(entry.path(), ignored)) ++removed;
  }
  if (removed > 0 && log_)
    log_(LogLevel::Warning, "disk cache " + dir_.string() + ": removed " + std::to_string(removed) +
                                " partial file(s) left by writers that were stopped mid-write");
}

fs::path DiskCache::path_for(const std::string& key) const {
  return dir_ / (content_hash(bytes_of(key)).hex() + ".pemc");
}

void DiskCache::reject(const fs::path& path, const char* why) {
  rejects_->fetch_add(1, std::memory_order_relaxed);
  // A failed delete is harmless: the next store for the key replaces the file.
  std::error_code ignored;
  fs::remove(path, ignored);
  if (log_) log_(LogLevel::Warning, "disk cache: removed " + path.string() + " (" + why + "); it is built again");
}

Expected<std::optional<std::vector<std::byte>>> DiskCache::load(const std::string& key) {
  using Result = std::optional<std::vector<std::byte>>;
  const fs::path path = path_for(key);
  File file(std::fopen(path.c_str(), "rb"));
  if (!file) {
    if (errno == ENOENT) return Result{};
    return io_error("cannot open", path, errno);
  }
  uint64_t file_size = 0;
  if (!measure(file.get(), file_size)) return io_error("cannot seek", path, errno);

  // Each field is checked before the next is trusted; sizes are checked against the file
  // size before anything is allocated from them.
  std::array<std::byte, kPrefixSize> prefix;
  if (!read_exact(file.get(), prefix) || !std::equal(kMagic.begin(), kMagic.end(), prefix.begin()) ||
      get_le(prefix, 4, 4) != format_version_) {
    reject(path, "truncated, or not a cache file of this format version");
    return Result{};
  }
  const uint64_t key_size = get_le(prefix, 8, 4);
  if (key_size != key.size() || file_size < kPrefixSize + key_size + kSuffixSize) {
    reject(path, "truncated, or written for another key");
    return Result{};
  }
  std::vector<std::byte> stored_key(key_size);
  std::array<std::byte, kSuffixSize> suffix;
  if (!read_exact(file.get(), stored_key) || !std::equal(stored_key.begin(), stored_key.end(), bytes_of(key).begin()) ||
      !read_exact(file.get(), suffix) || get_le(suffix, 0, 8) != file_size - kPrefixSize - key_size - kSuffixSize) {
    reject(path, "truncated, or written for another key");
    return Result{};
  }
  std::vector<std::byte> payload(get_le(suffix, 0, 8));
  const ContentHash checksum{get_le(suffix, 8, 8), get_le(suffix, 16, 8)};
  if (!read_exact(file.get(), payload)) {
    if (std::ferror(file.get())) return io_error("cannot read", path, errno);
    reject(path, "shortened while read");
    return Result{};
  }
  if (content_hash(payload) != checksum) {
    reject(path, "checksum mismatch");
    return Result{};
  }
  return Result{std::move(payload)};
}

Status DiskCache::store(const std::string& key, std::span<const std::byte> payload) {
  if (key.size() > std::numeric_limits<uint32_t>::max())
    return make_error(ErrorCode::InvalidArgument, "disk cache key longer than 4 GiB");
  std::vector<std::byte> header(kMagic.begin(), kMagic.end());
  put_le(header, format_version_, 4);
  put_le(header, key.size(), 4);
  const auto key_bytes = bytes_of(key);
  header.insert(header.end(), key_bytes.begin(), key_bytes.end());
  put_le(header, payload.size(), 8);
  const ContentHash checksum = content_hash(payload);
  put_le(header, checksum.hi, 8);
  put_le(header, checksum.lo, 8);

  const fs::path path = path_for(key);
  const fs::path temporary = temporary_path(path);
  File file(std::fopen(temporary.c_str(), "wbx"));
  if (!file) return io_error("cannot create", temporary, errno);
  // In two halves so that an injected kill leaves what a real one would: a partial file.
  const size_t half = payload.size() / 2;
  bool written = write_all(file.get(), header) && write_all(file.get(), payload.first(half));
  if (written && inject_fault(Fault::CacheWriteKill) && std::fflush(file.get()) == 0) ::raise(SIGKILL);
  written = written && write_all(file.get(), payload.subspan(half));
  int err = errno;
  if (written && inject_fault(Fault::CacheWriteEnospc)) written = false, err = ENOSPC;
  // fclose flushes, so a full disk may only show here.
  if (std::fclose(file.release()) != 0 && written) written = false, err = errno;
  std::error_code ignored;
  if (!written) {
    fs::remove(temporary, ignored);
    return io_error("cannot write", temporary, err);
  }
  std::error_code ec;
  fs::rename(temporary, path, ec);
  if (ec) {
    fs::remove(temporary, ignored);
    return make_error(ErrorCode::Io, "cannot rename " + temporary.string() + " to " + path.string() + ": " + ec.message());
  }
  return ok_status();
}

}  // namespace pem
