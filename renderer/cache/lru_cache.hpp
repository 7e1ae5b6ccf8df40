#pragma once
// An in-memory cache of immutable values under a byte budget, least recently used out first,
// optionally backed by a DiskCache. Thread-safe. Single flight: concurrent callers for one key
// share one build, because builds (PEM stacks) are far more expensive than waiting.
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <future>
#include <list>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "cache/disk_cache.hpp"
#include "core/expected.hpp"

namespace pem {

struct CacheStats {
  uint64_t hits = 0;          // calls served from memory
  uint64_t misses = 0;        // calls not served from memory: disk load, build, or waiting for one
  uint64_t builds = 0;        // calls of a build function
  uint64_t evictions = 0;     // entries dropped to stay within the byte budget
  uint64_t bytes = 0;         // charged size of the entries held, never above the budget
  uint64_t entries = 0;
  uint64_t disk_hits = 0;     // values decoded from disk instead of built
  uint64_t disk_writes = 0;
  uint64_t disk_rejects = 0;  // disk files found bad (and deleted) or that failed to decode
  uint64_t disk_errors = 0;   // disk reads or writes that failed; the cache carried on without
  uint64_t disk_write_failures = 0;  // of those, writes (a full disk): the value was still returned
};

// Encodes values for, and decodes them from, the disk. decode sees only checksum-verified
// bytes written by encode under the same format version; an Error makes the cache rebuild.
template <class V>
struct DiskTier {
  DiskCache store;
  std::function<std::vector<std::byte>(const V&)> encode;
  std::function<Expected<std::shared_ptr<const V>>(std::span<const std::byte>)> decode;
};

template <class V>
class LruCache {
 public:
  using Value = std::shared_ptr<const V>;
  // A build returns the value and the bytes it is charged against the budget.
  using BuildFn = std::function<Expected<std::pair<Value, size_t>>()>;

  explicit LruCache(size_t byte_budget, std::optional<DiskTier<V>> disk = std::nullopt)
      : budget_(byte_budget), disk_(std::move(disk)) {}
  LruCache(const LruCache&) = delete;
  LruCache& operator=(const LruCache&) = delete;

  // The cached value, else one loaded from disk, else build()'s. Callers that arrive while the
  // key is loading or building wait for that result, success or Error; an Error is not cached.
  // build runs without the lock held, so it may use this cache for other keys (not its own).
  Expected<Value> get_or_build(const std::string& key, const BuildFn& build);

  // The value held in memory under `key` (a hit), or null; never builds or reads the disk.
  Value find(const std::string& key);
  // Whether the key is held in memory; touches neither recency nor counters.
  bool contains(const std::string& key) const;
  // The keys held in memory, most recently used first.
  std::vector<std::string> keys() const;
  size_t budget() const { return budget_; }
  // Drops every entry held in memory (counters stay); no build may be in flight.
  void clear();
  CacheStats stats() const;
  // The message of the latest failed disk read or write, empty if none.
  std::string last_disk_error() const;

 private:
  struct Entry {
    std::string key;
    Value value;
    size_t bytes = 0;
  };
  using Result = Expected<Value>;

  std::optional<std::pair<Value, size_t>> load_from_disk(const std::string& key);
  Expected<std::pair<Value, size_t>> load_or_build(const std::string& key, const BuildFn& build);
  void insert_locked(const std::string& key, Value value, size_t bytes);
  void count(uint64_t CacheStats::*counter);
  void disk_failed(const Error& error, bool writing);

  const size_t budget_;
  std::optional<DiskTier<V>> disk_;
  mutable std::mutex mutex_;  // guards everything below
  std::list<Entry> order_;    // most recently used first
  std::unordered_map<std::string, typename std::list<Entry>::iterator> index_;
  std::unordered_map<std::string, std::shared_future<Result>> in_flight_;
  CacheStats stats_;
  std::string last_disk_error_;
};

template <class V>
typename LruCache<V>::Value LruCache<V>::find(const std::string& key) {
  std::lock_guard lock(mutex_);
  const auto it = index_.find(key);
  if (it == index_.end()) return nullptr;
  ++stats_.hits;
  order_.splice(order_.begin(), order_, it->second);
  return it->second->value;
}

template <class V>
Expected<typename LruCache<V>::Value> LruCache<V>::get_or_build(const std::string& key, const BuildFn& build) {
  std::unique_lock lock(mutex_);
  if (auto it = index_.find(key); it != index_.end()) {
    ++stats_.hits;
    order_.splice(order_.begin(), order_, it->second);
    return it->second->value;
  }
  ++stats_.misses;
  if (auto it = in_flight_.find(key); it != in_flight_.end()) {
    std::shared_future<Result> pending = it->second;
    lock.unlock();
    return pending.get();
  }
  std::promise<Result> promise;
  in_flight_.emplace(key, promise.get_future().share());
  lock.unlock();

  std::optional<Expected<std::pair<Value, size_t>>> made;
  try {
    made.emplace(load_or_build(key, build));
  } catch (...) {
    // Waiters rethrow the same exception, and the key is free for the next caller.
    lock.lock();
    in_flight_.erase(key);
    lock.unlock();
    promise.set_exception(std::current_exception());
    throw;
  }
  Result result = made->ok() ? Result(made->value().first) : Result(made->error());
  lock.lock();
  in_flight_.erase(key);
  if (made->ok()) insert_locked(key, made->value().first, made->value().second);
  lock.unlock();
  promise.set_value(result);
  return result;
}

template <class V>
std::optional<std::pair<typename LruCache<V>::Value, size_t>> LruCache<V>::load_from_disk(const std::string& key) {
  auto bytes = disk_->store.load(key);
  if (!bytes.ok()) {
    disk_failed(bytes.error(), false);
    return std::nullopt;
  }
  if (!bytes->has_value()) return std::nullopt;
  auto value = disk_->decode(**bytes);
  if (!value.ok() || !*value) {
    count(&CacheStats::disk_rejects);
    return std::nullopt;
  }
  count(&CacheStats::disk_hits);
  // The encoded size stands in for the decoded value's footprint.
  return std::pair{std::move(value).value(), (*bytes)->size()};
}

template <class V>
Expected<std::pair<typename LruCache<V>::Value, size_t>> LruCache<V>::load_or_build(const std::string& key,
                                                                                  const BuildFn& build) {
  if (disk_) {
    if (auto loaded = load_from_disk(key)) return *std::move(loaded);
  }
  count(&CacheStats::builds);
  auto built = build();
  if (!built.ok()) return built;
  if (!built->first) return make_error(ErrorCode::Internal, "cache build for " + key + " returned no value");
  if (disk_) {
    // The disk is an optimisation: failing to write it does not fail the caller.
    const Status stored = disk_->store.store(key, disk_->encode(*built->first));
    if (stored.ok())
      count(&CacheStats::disk_writes);
    else
      disk_failed(stored.error(), true);
  }
  return built;
}

template <class V>
void LruCache<V>::insert_locked(const std::string& key, Value value, size_t bytes) {
  assert(!index_.contains(key) && "only the single in-flight builder inserts a key");
  if (bytes > budget_) return;  // would evict everything and still not fit
  while (stats_.bytes + bytes > budget_) {
    const Entry& oldest = order_.back();
    stats_.bytes -= oldest.bytes;
    index_.erase(oldest.key);
    order_.pop_back();
    ++stats_.evictions;
  }
  order_.push_front(Entry{key, std::move(value), bytes});
  index_.emplace(key, order_.begin());
  stats_.bytes += bytes;
}

template <class V>
void LruCache<V>::clear() {
  std::lock_guard lock(mutex_);
  assert(in_flight_.empty() && "a build in flight would insert into the cleared cache");
  order_.clear();
  index_.clear();
  stats_.bytes = 0;
}

template <class V>
bool LruCache<V>::contains(const std::string& key) const {
  std::lock_guard lock(mutex_);
  return index_.contains(key);
}

template <class V>
std::vector<std::string> LruCache<V>::keys() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> out;
  out.reserve(order_.size());
  for (const Entry& e : order_) out.push_back(e.key);
  return out;
}

template <class V>
CacheStats LruCache<V>::stats() const {
  std::lock_guard lock(mutex_);
  CacheStats out = stats_;
  out.entries = index_.size();
  if (disk_) out.disk_rejects += disk_->store.rejects();
  return out;
}

template <class V>
std::string LruCache<V>::last_disk_error() const {
  std::lock_guard lock(mutex_);
  return last_disk_error_;
}

template <class V>
void LruCache<V>::count(uint64_t CacheStats::*counter) {
  std::lock_guard lock(mutex_);
  ++(stats_.*counter);
}

template <class V>
void LruCache<V>::disk_failed(const Error& error, bool writing) {
  {
    std::lock_guard lock(mutex_);
    ++stats_.disk_errors;
    if (writing) ++stats_.disk_write_failures;
    last_disk_error_ = error.message;
  }
  // Swallowed here, so this is the only place an operator can hear of it.
  if (const LogSink& log = disk_->store.log())
    log(LogLevel::Warning, "disk cache " + std::string(writing ? "write" : "read") + " failed, served without it: " +
                               error.message);
}

}  // namespace pem
