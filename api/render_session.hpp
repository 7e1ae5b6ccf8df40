#pragma once
// What stays between renders in one process (the service, batch jobs, orbits): decoded
// probes, a probe's lights and PEM stacks, scenes on the device, shadow maps and the
// G-buffer pipeline. Shadow maps depend on the
// scene, the lights and their parameters but not on the camera, so a further view of a
// scene under the same probe costs only its G-buffer and shading pass.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "cache/content_hash.hpp"
#include "cache/lru_cache.hpp"
#include "core/expected.hpp"
#include "frame/device_lighting.hpp"
#include "frame/gbuffer_pass.hpp"
#include "frame/gpu_mesh.hpp"
#include "frame/shadow_pass.hpp"
#include "gpu/context.hpp"
#include "image/image.hpp"
#include "image/image_io.hpp"
#include "lighting/probe_lighting.hpp"
#include "probe/median_cut.hpp"
#include "probe/probe_validation.hpp"
#include "scene/scene.hpp"

namespace pem::api {

struct SessionOptions {
  size_t probe_bytes = size_t(512) << 20;
  size_t lighting_bytes = size_t(512) << 20;
  size_t scene_bytes = size_t(1) << 30;
  size_t shadow_bytes = size_t(1) << 30;
  // Probes and packed PEM stacks on the device, per lighting and glossiness range.
  size_t device_lighting_bytes = size_t(512) << 20;
  size_t light_set_bytes = size_t(16) << 20;
  std::optional<std::filesystem::path> disk_cache;  // the lighting cache's disk tier
  LogSink log;  // what the disk tier cannot return: bad files removed, failed writes
  // Build every glossiness level of a probe's stacks, not only those the frame's materials
  // reach, so that one build serves every scene lit by that probe (batches of many scenes).
  bool every_pem_level = false;
  // Shadow maps with depth pyramids, and shading that skips the receivers they decide
  // (frame/depth_bounds.hpp): the same frames. Off by default: on lavapipe the pyramid's
  // test costs about what the taps it saves do, and most receivers of curved scenes stay
  // undecided (docs/performance.md); bench_render --depth-bounds measures it.
  bool depth_bounds = false;
};

// A scene as imported (material override applied) and uploaded.
struct DeviceScene {
  Scene scene;
  GpuMesh mesh;  // empty for a scene without triangles
};

// A probe as decoded and validated (session_probes.hpp), with what decoding and
// validation did to it and the hash of its pixels that keys its lighting.
struct LoadedProbe {
  Image image;                     // validated: RGB, finite, >= 0, width == 2 * height
  ProbeFileInfo info;              // as decoded: size, luminance statistics, notes
  ProbeReport report;              // what validation changed
  std::vector<std::string> notes;  // both of those as lines for the log
  ContentHash pixel_hash;
};

struct SessionStats {
  CacheStats probes, lighting, scenes, shadows, light_sets, device_lighting;
};

class RenderSession {
 public:
  static Expected<std::unique_ptr<RenderSession>> create(gpu::Context& ctx, const SessionOptions& options = {});

  gpu::Context& gpu() const { return *ctx_; }
  // Renders on `fresh` from now on, after a device loss: drops what lives on the old device
  // (scenes, shadow maps, packed stacks, the G-buffer pipeline) while that device is still open, and keeps
  // the host data (decoded probes, lights and PEM stacks). No render may be running.
  void replace_device(gpu::Context& fresh);
  // Keyed by the probe file's path, size and modification time, or by the caller's key
  // for a probe given as bytes (session_probes.hpp).
  LruCache<LoadedProbe>& probes() { return probes_; }
  // A probe's median-cut lights without stacks (probe queries), keyed by pixel hash and cut.
  LruCache<LightSet>& light_sets() { return light_sets_; }
  LightingCache& lighting() { return *lighting_; }
  // Keyed by the scene file's path, size and modification time (external buffers and
  // images a .gltf names are not checked) and the material override.
  LruCache<DeviceScene>& scenes() { return scenes_; }
  LruCache<ShadowMaps>& shadows() { return shadows_; }
  LruCache<DeviceLighting>& device_lighting() { return device_lighting_; }
  // Made on first use: its pipeline's compilation is a large part of a small frame.
  Expected<const GBufferPass*> gbuffer_pass();
  bool builds_every_pem_level() const { return every_pem_level_; }
  bool uses_depth_bounds() const { return depth_bounds_; }
  SessionStats stats() const {
    return {probes_.stats(),      lighting_->stats(), scenes_.stats(), shadows_.stats(), light_sets_.stats(),
            device_lighting_.stats()};
  }

 private:
  RenderSession(gpu::Context& ctx, std::unique_ptr<LightingCache> lighting, const SessionOptions& options)
      : ctx_(&ctx),
        probes_(options.probe_bytes),
        lighting_(std::move(lighting)),
        scenes_(options.scene_bytes),
        shadows_(options.shadow_bytes),
        light_sets_(options.light_set_bytes),
        device_lighting_(options.device_lighting_bytes),
        every_pem_level_(options.every_pem_level),
        depth_bounds_(options.depth_bounds) {}
  gpu::Context* ctx_;
  LruCache<LoadedProbe> probes_;
  std::unique_ptr<LightingCache> lighting_;
  LruCache<DeviceScene> scenes_;
  LruCache<ShadowMaps> shadows_;
  LruCache<LightSet> light_sets_;
  LruCache<DeviceLighting> device_lighting_;
  bool every_pem_level_;
  bool depth_bounds_;
  std::mutex gbuffer_mutex_;
  std::optional<GBufferPass> gbuffer_;
};

}  // namespace pem::api
