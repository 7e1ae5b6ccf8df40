#include "lighting/probe_lighting.hpp"

#include <cstring>
#include <type_traits>

#include "pem/pem_build.hpp"

namespace pem {
namespace {

class Writer {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const std::byte*>(&value);
    bytes.insert(bytes.end(), p, p + sizeof(T));
  }
  void put_floats(const std::vector<float>& values) {
    put<uint64_t>(values.size());
    const auto* p = reinterpret_cast<const std::byte*>(values.data());
    bytes.insert(bytes.end(), p, p + values.size() * sizeof(float));
  }
  void put_string(const std::string& s) {
    put<uint64_t>(s.size());
    const auto* p = reinterpret_cast<const std::byte*>(s.data());
    bytes.insert(bytes.end(), p, p + s.size());
  }
  std::vector<std::byte> bytes;
};

class Reader {
 public:
  explicit Reader(std::span<const std::byte> bytes) : bytes_(bytes) {}
  template <class T>
  bool get(T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (bytes_.size() - at_ < sizeof(T)) return false;
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return true;
  }
  bool get_floats(std::vector<float>& values) {
    uint64_t n = 0;
    if (!get(n) || n > (bytes_.size() - at_) / sizeof(float)) return false;
    values.resize(n);
    std::memcpy(values.data(), bytes_.data() + at_, n * sizeof(float));
    at_ += n * sizeof(float);
    return true;
  }
  bool get_string(std::string& s) {
    uint64_t n = 0;
    if (!get(n) || n > bytes_.size() - at_) return false;
    s.assign(reinterpret_cast<const char*>(bytes_.data() + at_), n);
    at_ += n;
    return true;
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  std::span<const std::byte> bytes_;
  size_t at_ = 0;
};

// A count read from a file is trusted only as far as the bytes left could hold it.
constexpr uint64_t kMaxCount = 1u << 24;

}  // namespace

size_t ProbeLighting::bytes() const { return pems.bytes() + lights.lights.size() * sizeof(Light); }

ContentHash hash_probe_pixels(const Image& probe) {
  Hasher h;
  h.update_scalar(probe.width);
  h.update_scalar(probe.height);
  h.update_scalar(probe.channels);
  h.update(std::as_bytes(std::span<const float>(probe.pixels)));
  return h.finish();
}

std::string lighting_cache_key(const ContentHash& probe, const ProbeLightingParams& p) {
  return "lighting/v" + std::to_string(kLightingFormatVersion) + "/probe=" + probe.hex() +
         "/lights=" + std::to_string(p.lights) + "/split=" + std::to_string(int(p.split)) +
         "/pem_width=" + std::to_string(p.pem.base_width) + "/filter=" + std::to_string(int(p.pem.filter)) +
         "/g=" + std::to_string(p.pem.min_glossiness) + ".." + std::to_string(p.pem.max_glossiness);
}

Expected<ProbeLighting> build_probe_lighting(gpu::Context& ctx, const Image& probe, const ProbeLightingParams& params) {
  PEM_TRY(lights, median_cut(probe, MedianCutOptions{params.lights, params.split}));
  PEM_TRY(pems, build_pem_set_gpu(ctx, probe, lights.lights, params.pem));
  return ProbeLighting{std::move(lights), std::move(pems)};
}

std::vector<std::byte> encode_lighting(const ProbeLighting& l) {
  Writer w;
  w.put(kLightingFormatVersion);
  w.put(l.lights.requested);
  w.put(l.lights.produced);
  w.put_string(l.lights.note);
  w.put<uint64_t>(l.lights.lights.size());
  for (const Light& light : l.lights.lights) w.put(light);
  w.put(l.pems.params);
  w.put<uint64_t>(l.pems.stacks.size());
  for (const PemStack& stack : l.pems.stacks) {
    w.put<uint64_t>(stack.levels.size());
    for (const PemLevel& level : stack.levels) {
      w.put(level.width);
      w.put(level.height);
      w.put(level.glossiness);
      w.put(level.footprint);
      w.put_floats(level.rgb);
    }
  }
  return std::move(w.bytes);
}

Expected<std::shared_ptr<const ProbeLighting>> decode_lighting(std::span<const std::byte> bytes) {
  const Error bad = make_error(ErrorCode::Io, "cached probe lighting is malformed");
  Reader r(bytes);
  auto out = std::make_shared<ProbeLighting>();
  uint32_t version = 0;
  uint64_t count = 0;
  if (!r.get(version) || version != kLightingFormatVersion) return bad;
  if (!r.get(out->lights.requested) || !r.get(out->lights.produced) || !r.get_string(out->lights.note)) return bad;
  if (!r.get(count) || count > kMaxCount) return bad;
  out->lights.lights.resize(count);
  for (Light& light : out->lights.lights)
    if (!r.get(light)) return bad;
  if (!r.get(out->pems.params) || !r.get(count) || count > kMaxCount) return bad;
  out->pems.stacks.resize(count);
  for (PemStack& stack : out->pems.stacks) {
    if (!r.get(count) || count > 64) return bad;
    stack.levels.resize(count);
    for (PemLevel& level : stack.levels) {
      if (!r.get(level.width) || !r.get(level.height) || !r.get(level.glossiness) || !r.get(level.footprint) ||
          !r.get_floats(level.rgb))
        return bad;
      const uint64_t texels = uint64_t(level.footprint.x1 - level.footprint.x0) * (level.footprint.y1 - level.footprint.y0);
      if (level.footprint.x1 < level.footprint.x0 || level.footprint.y1 < level.footprint.y0 ||
          level.footprint.y1 > level.height || level.footprint.x0 >= std::max(level.width, 1u) ||
          (!level.rgb.empty() && level.rgb.size() != texels * 3))
        return bad;
    }
  }
  if (!r.done() || out->pems.stacks.size() != out->lights.lights.size()) return bad;
  return std::shared_ptr<const ProbeLighting>(std::move(out));
}

Expected<std::unique_ptr<LightingCache>> LightingCache::create(size_t byte_budget,
                                                               const std::optional<std::filesystem::path>& disk_dir,
                                                               LogSink log) {
  std::optional<DiskTier<ProbeLighting>> tier;
  if (disk_dir) {
    PEM_TRY(store, DiskCache::open(*disk_dir, kLightingFormatVersion, std::move(log)));
    tier = DiskTier<ProbeLighting>{std::move(store), encode_lighting, decode_lighting};
  }
  return std::unique_ptr<LightingCache>(new LightingCache(byte_budget, std::move(tier)));
}

Expected<std::shared_ptr<const ProbeLighting>> LightingCache::get(gpu::Context& ctx, const Image& probe,
                                                                  const ProbeLightingParams& params) {
  return get(ctx, probe, lighting_cache_key(hash_probe_pixels(probe), params), params);
}

Expected<std::shared_ptr<const ProbeLighting>> LightingCache::get(gpu::Context& ctx, const Image& probe,
                                                                  const std::string& key,
                                                                  const ProbeLightingParams& params, bool* built) {
  if (built) *built = false;
  return cache_.get_or_build(key, [&]() -> Expected<std::pair<std::shared_ptr<const ProbeLighting>, size_t>> {
    if (built) *built = true;
    PEM_TRY(lighting, build_probe_lighting(ctx, probe, params));
    auto value = std::make_shared<const ProbeLighting>(std::move(lighting));
    return std::pair{std::shared_ptr<const ProbeLighting>(value), value->bytes()};
  });
}

}  // namespace pem
