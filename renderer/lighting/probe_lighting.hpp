#pragma once
// What a render needs from a probe: its median-cut lights and their PEM stacks, built
// once per probe content and parameters and kept in a cache (memory, optionally disk).
//
// The key is the hash of the decoded pixels (so the same image in .hdr and float .exr
// shares an entry) plus every build parameter and the format version. Probe rotation is
// not in the key: it is applied to lookup directions, so a turned probe reuses its stacks.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cache/content_hash.hpp"
#include "cache/lru_cache.hpp"
#include "core/expected.hpp"
#include "gpu/context.hpp"
#include "image/image.hpp"
#include "pem/pem_stack.hpp"
#include "probe/median_cut.hpp"

namespace pem {

inline constexpr uint32_t kLightingFormatVersion = 1;

struct ProbeLightingParams {
  uint32_t lights = 16;
  SplitMethod split = SplitMethod::MedianEnergy;
  PemBuildParams pem;
};

struct ProbeLighting {
  LightSet lights;
  PemSet pems;
  size_t bytes() const;
};

ContentHash hash_probe_pixels(const Image& probe);
std::string lighting_cache_key(const ContentHash& probe, const ProbeLightingParams& params);

Expected<ProbeLighting> build_probe_lighting(gpu::Context& ctx, const Image& probe, const ProbeLightingParams& params);

// Binary form for the disk cache; decode checks every length against the bytes it has.
std::vector<std::byte> encode_lighting(const ProbeLighting& lighting);
Expected<std::shared_ptr<const ProbeLighting>> decode_lighting(std::span<const std::byte> bytes);

class LightingCache {
 public:
  // `disk_dir` empty: memory only. `log` hears what the disk tier swallows (disk_cache.hpp).
  static Expected<std::unique_ptr<LightingCache>> create(size_t byte_budget,
                                                         const std::optional<std::filesystem::path>& disk_dir,
                                                         LogSink log = {});
  Expected<std::shared_ptr<const ProbeLighting>> get(gpu::Context& ctx, const Image& probe,
                                                     const ProbeLightingParams& params);
  // The same with the key already made (lighting_cache_key), for callers that key more on it.
  // `built`, when given, says whether this call built the stacks (false: memory or disk).
  Expected<std::shared_ptr<const ProbeLighting>> get(gpu::Context& ctx, const Image& probe, const std::string& key,
                                                     const ProbeLightingParams& params, bool* built = nullptr);
  CacheStats stats() const { return cache_.stats(); }
  std::string last_disk_error() const { return cache_.last_disk_error(); }
  std::vector<std::string> keys() const { return cache_.keys(); }
  size_t budget() const { return cache_.budget(); }

 private:
  LightingCache(size_t byte_budget, std::optional<DiskTier<ProbeLighting>> disk)
      : cache_(byte_budget, std::move(disk)) {}
  LruCache<ProbeLighting> cache_;
};

}  // namespace pem
