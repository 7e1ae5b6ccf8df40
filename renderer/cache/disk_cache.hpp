#pragma once
// A directory of byte blobs that outlives the process, so expensive results survive restarts.
// One file per key, named by the key's content hash. File layout, integers little-endian:
//   "PEMC" | u32 format_version | u32 key length | key | u64 payload length |
//   u64 checksum hi | u64 checksum lo | payload          (checksum = content_hash(payload))
// A file is only trusted when every field checks out, including the full key, so a damaged,
// stale or hash-colliding file reads as a miss, never as wrong data.
// What the cache cannot return as a value (a bad file removed, partial files of killed
// writers swept) goes to the LogSink it is opened with.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/expected.hpp"
#include "core/log.hpp"

namespace pem {

class DiskCache {
 public:
  // Creates `dir` if needed. Files written under another format_version are misses.
  // Removes the partial files of writers that are no longer running (a kill mid-store).
  static Expected<DiskCache> open(std::filesystem::path dir, uint32_t format_version, LogSink log = {});

  // nullopt when there is no file, or when the file is truncated, corrupt, of another format
  // version or holds another key; such a bad file counts as a reject and is deleted.
  // Errors only when an existing file cannot be read (ErrorCode::Io).
  Expected<std::optional<std::vector<std::byte>>> load(const std::string& key);

  // Writes a temporary file in the same directory, then renames it over the entry, so readers
  // (in any process) see the old file or the new one, never a partial one. No fsync: a file
  // torn by a power cut fails its checksum and is rebuilt.
  Status store(const std::string& key, std::span<const std::byte> payload);

  // dir / (content_hash(key bytes).hex() + ".pemc"). A crash mid-store can leave a
  // "<that name>.tmp.<pid>.<n>" file behind; nothing reads those, and open() removes them.
  std::filesystem::path path_for(const std::string& key) const;
  uint64_t rejects() const { return rejects_->load(std::memory_order_relaxed); }
  const LogSink& log() const { return log_; }

 private:
  DiskCache(std::filesystem::path dir, uint32_t format_version, LogSink log);
  void reject(const std::filesystem::path& path, const char* why);
  void sweep_partial_files();

  std::filesystem::path dir_;
  uint32_t format_version_ = 0;
  LogSink log_;
  // Boxed so that DiskCache stays movable out of open(); load and store may run concurrently.
  std::unique_ptr<std::atomic<uint64_t>> rejects_;
};

}  // namespace pem
