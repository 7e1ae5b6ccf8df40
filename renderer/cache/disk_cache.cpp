#include "cache/disk_cache.hpp"

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>
#include <system_error>

#include <unistd.h>

#include "cache/content_hash.hpp"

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

// Unique within the machine: the pid separates processes, the counter threads and calls.
fs::path temporary_path(const fs::path& final_path) {
  static std::atomic<uint64_t> counter{0};
  return fs::path(final_path).concat(".tmp." + std::to_string(::getpid()) + "." +
                                     std::to_string(counter.fetch_add(1, std::memory_order_relaxed)));
}

}  // namespace

DiskCache::DiskCache(fs::path dir, uint32_t format_version)
    : dir_(std::move(dir)), format_version_(format_version), rejects_(std::make_unique<std::atomic<uint64_t>>(0)) {}

Expected<DiskCache> DiskCache::open(fs::path dir, uint32_t format_version) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return make_error(ErrorCode::Io, "cannot create cache directory " + dir.string() + ": " + ec.message());
  if (!fs::is_directory(dir, ec))
    return make_error(ErrorCode::Io, "cache path " + dir.string() + " is not a directory");
  return DiskCache(std::move(dir), format_version);
}

fs::path DiskCache::path_for(const std::string& key) const {
  return dir_ / (content_hash(bytes_of(key)).hex() + ".pemc");
}

void DiskCache::reject(const fs::path& path) {
  rejects_->fetch_add(1, std::memory_order_relaxed);
  // A failed delete is harmless: the next store for the key replaces the file.
  std::error_code ignored;
  fs::remove(path, ignored);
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
    reject(path);
    return Result{};
  }
  const uint64_t key_size = get_le(prefix, 8, 4);
  if (key_size != key.size() || file_size < kPrefixSize + key_size + kSuffixSize) {
    reject(path);
    return Result{};
  }
  std::vector<std::byte> stored_key(key_size);
  std::array<std::byte, kSuffixSize> suffix;
  if (!read_exact(file.get(), stored_key) || !std::equal(stored_key.begin(), stored_key.end(), bytes_of(key).begin()) ||
      !read_exact(file.get(), suffix) || get_le(suffix, 0, 8) != file_size - kPrefixSize - key_size - kSuffixSize) {
    reject(path);
    return Result{};
  }
  std::vector<std::byte> payload(get_le(suffix, 0, 8));
  const ContentHash checksum{get_le(suffix, 8, 8), get_le(suffix, 16, 8)};
  if (!read_exact(file.get(), payload)) {
    if (std::ferror(file.get())) return io_error("cannot read", path, errno);
    reject(path);  // shortened since it was measured
    return Result{};
  }
  if (content_hash(payload) != checksum) {
    reject(path);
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
  bool written = write_all(file.get(), header) && write_all(file.get(), payload);
  int err = errno;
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
