#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cache/content_hash.hpp"
#include "cache/disk_cache.hpp"
#include "cache/lru_cache.hpp"

namespace {

namespace fs = std::filesystem;
using pem::CacheStats;
using pem::ContentHash;
using pem::DiskCache;
using pem::DiskTier;
using pem::Expected;
using pem::LruCache;
using Cache = LruCache<std::string>;
using Value = Cache::Value;

std::span<const std::byte> bytes_of(const std::string& text) { return std::as_bytes(std::span(text.data(), text.size())); }

// A fresh directory per test, unique across processes running the suite at once.
struct TempDir {
  fs::path path;
  TempDir() {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    path = fs::temp_directory_path() /
           ("pem-cache-" + std::string(test->name()) + "-" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
};

// A build that counts its calls and returns "value:<key>" charged `bytes`.
struct CountingBuild {
  std::atomic<int> calls{0};
  Cache::BuildFn for_key(const std::string& key, size_t bytes = 10) {
    return [this, key, bytes]() -> Expected<std::pair<Value, size_t>> {
      ++calls;
      return std::pair{std::make_shared<const std::string>("value:" + key), bytes};
    };
  }
};

DiskTier<std::string> disk_tier(const fs::path& dir, uint32_t version = 1) {
  auto store = DiskCache::open(dir, version);
  EXPECT_TRUE(store.ok()) << store.error().message;
  return DiskTier<std::string>{
      std::move(store).value(),
      [](const std::string& v) {
        const auto b = bytes_of(v);
        return std::vector<std::byte>(b.begin(), b.end());
      },
      [](std::span<const std::byte> b) -> Expected<std::shared_ptr<const std::string>> {
        return std::make_shared<const std::string>(reinterpret_cast<const char*>(b.data()), b.size());
      }};
}

std::vector<std::byte> read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> chars((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto b = std::as_bytes(std::span(chars));
  return {b.begin(), b.end()};
}

void write_file(const fs::path& path, std::span<const std::byte> bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

// Fills `dir` through one cache instance, lets `damage` alter the file, then asks a second
// instance: it must build afresh and count the bad file as a reject.
void expect_rebuilt_after(const std::function<void(const fs::path&)>& damage, uint32_t second_version = 1) {
  TempDir dir;
  CountingBuild build;
  {
    Cache first(1000, disk_tier(dir.path));
    ASSERT_TRUE(first.get_or_build("probe", build.for_key("probe")).ok());
    ASSERT_EQ(first.stats().disk_writes, 1u);
  }
  damage(disk_tier(dir.path).store.path_for("probe"));
  Cache second(1000, disk_tier(dir.path, second_version));
  auto value = second.get_or_build("probe", build.for_key("probe"));
  ASSERT_TRUE(value.ok());
  EXPECT_EQ(**value, "value:probe");
  EXPECT_EQ(build.calls, 2);
  EXPECT_EQ(second.stats().disk_hits, 0u);
  EXPECT_EQ(second.stats().disk_rejects, 1u);
}

TEST(Hash, MatchesMurmur3ReferenceVerificationValue) {
  // SMHasher's check: hash keys {}, {0}, {0,1}, ... with seed 256 - length, then hash the
  // concatenated little-endian digests; the low 32 bits must be 0x6384BA69.
  std::vector<std::byte> key(256), digests;
  for (size_t i = 0; i < 256; ++i) {
    key[i] = std::byte(i);
    pem::Hasher hasher(uint32_t(256 - i));
    hasher.update(std::span(key.data(), i));
    const ContentHash h = hasher.finish();
    for (uint64_t word : {h.hi, h.lo})
      for (int b = 0; b < 8; ++b) digests.push_back(static_cast<std::byte>((word >> (8 * b)) & 0xffu));
  }
  EXPECT_EQ(pem::content_hash(digests).hi & 0xffffffffu, 0x6384ba69u);
}

TEST(Hash, IsDeterministicAndIndependentOfHowInputIsSplit) {
  std::vector<std::byte> data(100);
  for (size_t i = 0; i < data.size(); ++i) data[i] = std::byte(i * 7 + 3);
  const ContentHash whole = pem::content_hash(data);
  EXPECT_EQ(whole, pem::content_hash(data));
  for (size_t split = 0; split <= data.size(); ++split) {
    pem::Hasher hasher;
    hasher.update(std::span(data).first(split));
    hasher.update(std::span(data).subspan(split));
    EXPECT_EQ(hasher.finish(), whole) << "split at " << split;
  }
  EXPECT_EQ(pem::content_hash(bytes_of("hello")).hex(), "cbd8a7b341bd9b025b1e906a48ae1d19");
}

TEST(Hash, DiffersOnOneChangedByte) {
  std::vector<std::byte> data(100, std::byte{0x5a});
  const ContentHash base = pem::content_hash(data);
  for (size_t i = 0; i < data.size(); ++i) {
    data[i] ^= std::byte{1};
    EXPECT_NE(pem::content_hash(data), base) << "byte " << i;
    data[i] ^= std::byte{1};
  }
}

TEST(Hash, StringsAreLengthPrefixed) {
  pem::Hasher a, b;
  a.update_string("ab"), a.update_string("c");
  b.update_string("a"), b.update_string("bc");
  EXPECT_NE(a.finish(), b.finish());
}

TEST(Cache, HitReturnsTheSameObjectAndCountsAHit) {
  Cache cache(1000);
  CountingBuild build;
  auto first = cache.get_or_build("a", build.for_key("a"));
  auto second = cache.get_or_build("a", build.for_key("a"));
  ASSERT_TRUE(first.ok() && second.ok());
  EXPECT_EQ(first->get(), second->get());
  EXPECT_EQ(build.calls, 1);
  const CacheStats s = cache.stats();
  EXPECT_EQ(s.hits, 1u);
  EXPECT_EQ(s.misses, 1u);
  EXPECT_EQ(s.builds, 1u);
  EXPECT_EQ(s.entries, 1u);
  EXPECT_EQ(s.bytes, 10u);
}

TEST(Cache, EvictsLeastRecentlyUsedWithinTheByteBudget) {
  Cache cache(100);
  CountingBuild build;
  ASSERT_TRUE(cache.get_or_build("a", build.for_key("a", 40)).ok());
  ASSERT_TRUE(cache.get_or_build("b", build.for_key("b", 40)).ok());
  ASSERT_TRUE(cache.get_or_build("a", build.for_key("a", 40)).ok());  // a is now more recent than b
  ASSERT_TRUE(cache.get_or_build("c", build.for_key("c", 40)).ok());
  EXPECT_TRUE(cache.contains("a"));
  EXPECT_FALSE(cache.contains("b"));
  EXPECT_TRUE(cache.contains("c"));
  EXPECT_EQ(cache.stats().evictions, 1u);
  EXPECT_EQ(cache.stats().bytes, 80u);
}

TEST(Cache, BytesNeverExceedTheBudget) {
  Cache cache(100);
  CountingBuild build;
  for (size_t i = 0; i < 200; ++i) {
    const std::string key = std::string("k").append(std::to_string(i % 37));
    ASSERT_TRUE(cache.get_or_build(key, build.for_key(key, (i * 13) % 60 + 1)).ok());
    ASSERT_LE(cache.stats().bytes, 100u) << "after insert " << i;
  }
  EXPECT_GT(cache.stats().evictions, 0u);
}

TEST(Cache, OversizeEntryIsReturnedButNotKept) {
  Cache cache(100);
  CountingBuild build;
  ASSERT_TRUE(cache.get_or_build("small", build.for_key("small", 50)).ok());
  auto big = cache.get_or_build("big", build.for_key("big", 101));
  ASSERT_TRUE(big.ok());
  EXPECT_EQ(**big, "value:big");
  EXPECT_FALSE(cache.contains("big"));
  EXPECT_TRUE(cache.contains("small"));  // nothing was evicted for an entry that cannot fit
  EXPECT_EQ(cache.stats().bytes, 50u);
  EXPECT_EQ(cache.stats().evictions, 0u);
}

// The build holds until all callers have arrived (each counts a miss on arrival), so every
// one of them is in flight at once whatever the scheduler does.
Cache::BuildFn build_after_all_arrive(Cache& cache, std::atomic<int>& calls, uint64_t callers, bool fail) {
  return [&cache, &calls, callers, fail]() -> Expected<std::pair<Value, size_t>> {
    ++calls;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (cache.stats().misses < callers && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (fail) return pem::make_error(pem::ErrorCode::Gpu, "build failed");
    return std::pair{std::make_shared<const std::string>("shared"), size_t(10)};
  };
}

std::vector<Expected<Value>> ask_concurrently(Cache& cache, const Cache::BuildFn& build, int callers) {
  std::vector<std::future<Expected<Value>>> futures;
  for (int i = 0; i < callers; ++i)
    futures.push_back(std::async(std::launch::async, [&] { return cache.get_or_build("key", build); }));
  std::vector<Expected<Value>> results;
  for (auto& f : futures) results.push_back(f.get());
  return results;
}

TEST(Cache, SingleFlightConcurrentCallersShareOneBuild) {
  Cache cache(1000);
  std::atomic<int> calls{0};
  const auto results = ask_concurrently(cache, build_after_all_arrive(cache, calls, 8, false), 8);
  EXPECT_EQ(calls, 1);
  for (const auto& r : results) {
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->get(), results[0]->get());
  }
  EXPECT_EQ(cache.stats().builds, 1u);
}

TEST(Cache, FailedBuildIsReportedToAllWaitersAndRetried) {
  Cache cache(1000);
  std::atomic<int> calls{0};
  const auto results = ask_concurrently(cache, build_after_all_arrive(cache, calls, 8, true), 8);
  EXPECT_EQ(calls, 1);
  for (const auto& r : results) {
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, pem::ErrorCode::Gpu);
    EXPECT_EQ(r.error().message, "build failed");
  }
  EXPECT_FALSE(cache.contains("key"));
  CountingBuild retry;
  auto value = cache.get_or_build("key", retry.for_key("key"));
  ASSERT_TRUE(value.ok());
  EXPECT_EQ(retry.calls, 1);
  EXPECT_TRUE(cache.contains("key"));
}

TEST(Cache, ThrowingBuildReachesWaitersAndFreesTheKey) {
  Cache cache(1000);
  const Cache::BuildFn throwing = []() -> Expected<std::pair<Value, size_t>> { throw std::runtime_error("boom"); };
  EXPECT_THROW((void)cache.get_or_build("key", throwing), std::runtime_error);
  CountingBuild retry;
  EXPECT_TRUE(cache.get_or_build("key", retry.for_key("key")).ok());
  EXPECT_EQ(retry.calls, 1);
}

TEST(Disk, RoundTripAcrossTwoCacheInstances) {
  TempDir dir;
  CountingBuild build;
  {
    Cache first(1000, disk_tier(dir.path));
    ASSERT_TRUE(first.get_or_build("probe", build.for_key("probe")).ok());
    EXPECT_EQ(first.stats().disk_writes, 1u);
  }
  Cache second(1000, disk_tier(dir.path));
  auto value = second.get_or_build("probe", build.for_key("probe"));
  ASSERT_TRUE(value.ok());
  EXPECT_EQ(**value, "value:probe");
  EXPECT_EQ(build.calls, 1);
  EXPECT_EQ(second.stats().disk_hits, 1u);
  EXPECT_EQ(second.stats().builds, 0u);
  EXPECT_TRUE(second.contains("probe"));
}

TEST(Disk, CorruptedPayloadIsRebuiltNotUsed) {
  expect_rebuilt_after([](const fs::path& file) {
    auto bytes = read_file(file);
    ASSERT_FALSE(bytes.empty());
    bytes.back() ^= std::byte{0x01};  // the payload is the file's tail
    write_file(file, bytes);
  });
}

TEST(Disk, TruncatedFileIsRebuilt) {
  expect_rebuilt_after([](const fs::path& file) { fs::resize_file(file, fs::file_size(file) - 1); });
}

TEST(Disk, OtherFormatVersionIsRebuilt) {
  expect_rebuilt_after([](const fs::path&) {}, 2);
}

TEST(Disk, KeyCollisionIsNotReturned) {
  // Another key's valid file under this key's name, as a hash collision would leave it.
  TempDir dir;
  CountingBuild build;
  {
    Cache first(1000, disk_tier(dir.path));
    ASSERT_TRUE(first.get_or_build("alpha", build.for_key("alpha")).ok());
  }
  const DiskCache store = disk_tier(dir.path).store;
  fs::copy_file(store.path_for("alpha"), store.path_for("beta"));
  Cache second(1000, disk_tier(dir.path));
  auto value = second.get_or_build("beta", build.for_key("beta"));
  ASSERT_TRUE(value.ok());
  EXPECT_EQ(**value, "value:beta");
  EXPECT_EQ(build.calls, 2);
  EXPECT_EQ(second.stats().disk_rejects, 1u);
}

TEST(Disk, LoadRejectsEveryTruncationAndByteFlip) {
  TempDir dir;
  auto store = DiskCache::open(dir.path, 7);
  ASSERT_TRUE(store.ok());
  const std::string payload = "payload bytes";
  const fs::path file = store->path_for("key");
  ASSERT_TRUE(store->store("key", bytes_of(payload)).ok());
  const auto good = read_file(file);
  uint64_t rejects = 0;
  auto expect_rejected = [&](std::span<const std::byte> bytes, const std::string& what) {
    write_file(file, bytes);
    auto loaded = store->load("key");
    ASSERT_TRUE(loaded.ok()) << what;
    EXPECT_FALSE(loaded->has_value()) << what;
    EXPECT_EQ(store->rejects(), ++rejects) << what;
    EXPECT_FALSE(fs::exists(file)) << what << ": bad file not deleted";
  };
  for (size_t size = 0; size < good.size(); ++size) expect_rejected(std::span(good).first(size), "truncated to " + std::to_string(size));
  for (size_t i = 0; i < good.size(); ++i) {
    auto flipped = good;
    flipped[i] ^= std::byte{0x80};
    expect_rejected(flipped, "flipped byte " + std::to_string(i));
  }
  write_file(file, good);
  auto loaded = store->load("key");
  ASSERT_TRUE(loaded.ok() && loaded->has_value());
  EXPECT_EQ(std::string(reinterpret_cast<const char*>((*loaded)->data()), (*loaded)->size()), payload);
}

TEST(Disk, MissingFileIsAMissNotAReject) {
  TempDir dir;
  auto store = DiskCache::open(dir.path, 1);
  ASSERT_TRUE(store.ok());
  auto loaded = store->load("absent");
  ASSERT_TRUE(loaded.ok());
  EXPECT_FALSE(loaded->has_value());
  EXPECT_EQ(store->rejects(), 0u);
}

TEST(Disk, StoreIntoMissingDirectoryIsAnIoErrorNamingThePath) {
  TempDir dir;
  auto store = DiskCache::open(dir.path / "sub", 1);
  ASSERT_TRUE(store.ok());
  fs::remove_all(dir.path / "sub");
  const pem::Status stored = store->store("key", bytes_of("x"));
  ASSERT_FALSE(stored.ok());
  EXPECT_EQ(stored.error().code, pem::ErrorCode::Io);
  EXPECT_NE(stored.error().message.find((dir.path / "sub").string()), std::string::npos) << stored.error().message;
}

// Every line a cache logs, for the tests of what it cannot return as a value.
struct LogLines {
  std::vector<std::string> lines;
  pem::LogSink sink() {
    return [this](pem::LogLevel, std::string_view text) { lines.emplace_back(text); };
  }
  bool any_has(const std::string& part) const {
    for (const auto& l : lines)
      if (l.find(part) != std::string::npos) return true;
    return false;
  }
};

// The pid of a process that has exited and been reaped: what a killed writer's pid is.
pid_t dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  return child;
}

TEST(Disk, OpeningRemovesPartialFilesOfWritersThatAreGoneAndKeepsLiveOnes) {
  TempDir dir;
  const fs::path stale = dir.path / ("ab.pemc.tmp." + std::to_string(dead_pid()) + ".0");
  const fs::path live = dir.path / ("cd.pemc.tmp." + std::to_string(::getpid()) + ".3");
  write_file(stale, bytes_of("half an entry"));
  write_file(live, bytes_of("being written"));
  LogLines log;
  auto store = DiskCache::open(dir.path, 1, log.sink());
  ASSERT_TRUE(store.ok());
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(log.any_has("removed 1 partial file")) << (log.lines.empty() ? "" : log.lines[0]);
}

TEST(Disk, ARejectedFileIsLoggedWithWhyItWasRemoved) {
  TempDir dir;
  LogLines log;
  auto store = DiskCache::open(dir.path, 1, log.sink());
  ASSERT_TRUE(store.ok());
  ASSERT_TRUE(store->store("key", bytes_of("payload bytes")).ok());
  auto bytes = read_file(store->path_for("key"));
  bytes.back() ^= std::byte{1};
  write_file(store->path_for("key"), bytes);
  auto loaded = store->load("key");
  ASSERT_TRUE(loaded.ok());
  EXPECT_FALSE(loaded->has_value());
  EXPECT_TRUE(log.any_has("checksum mismatch"));
  EXPECT_TRUE(log.any_has(store->path_for("key").string()));
}

TEST(Disk, AFailedWriteIsCountedAndLoggedAndTheValueStillReturned) {
  TempDir dir;
  LogLines log;
  auto store = DiskCache::open(dir.path / "sub", 1, log.sink());
  ASSERT_TRUE(store.ok());
  auto tier = disk_tier(dir.path);
  tier.store = std::move(store).value();
  Cache cache(1000, std::move(tier));
  fs::remove_all(dir.path / "sub");
  CountingBuild build;
  auto value = cache.get_or_build("probe", build.for_key("probe"));
  ASSERT_TRUE(value.ok());
  EXPECT_EQ(**value, "value:probe");
  EXPECT_EQ(cache.stats().disk_write_failures, 1u);
  EXPECT_EQ(cache.stats().disk_errors, 1u);
  EXPECT_NE(cache.last_disk_error().find("cannot create"), std::string::npos) << cache.last_disk_error();
  EXPECT_TRUE(log.any_has("disk cache write failed"));
}

TEST(Cache, ClearDropsEntriesAndKeepsCounters) {
  Cache cache(1000);
  CountingBuild build;
  ASSERT_TRUE(cache.get_or_build("a", build.for_key("a")).ok());
  cache.clear();
  EXPECT_EQ(cache.stats().entries, 0u);
  EXPECT_EQ(cache.stats().bytes, 0u);
  EXPECT_EQ(cache.stats().builds, 1u);
  ASSERT_TRUE(cache.get_or_build("a", build.for_key("a")).ok());
  EXPECT_EQ(build.calls, 2);
}

}  // namespace
