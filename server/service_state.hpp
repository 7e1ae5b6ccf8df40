#pragma once
// What every route shares: the device and the render session with its caches, the uploaded
// probes and scenes, the render queue, recent results, metrics and the log.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "access_log.hpp"
#include "bearer_auth.hpp"
#include "cache/lru_cache.hpp"
#include "device_slot.hpp"
#include "metrics.hpp"
#include "probe_store.hpp"
#include "render_job.hpp"
#include "render_queue.hpp"
#include "render_session.hpp"
#include "scene_store.hpp"
#include "service_options.hpp"

namespace pem::server {

// A finished render as it is sent: the encoded image and what it cost.
struct EncodedRender {
  std::vector<uint8_t> bytes;
  std::string content_type;
  std::vector<api::StageTime> stages;  // the renderer's stages and the encode
  std::optional<bool> pem_cache_hit;
  double render_ms = 0.0;
};

class BatchJobs;

struct ServiceState {
  ServiceState();
  ~ServiceState();
  ServiceOptions options;
  std::unique_ptr<ProbeStore> probes;
  std::unique_ptr<SceneStore> scenes;
  std::unique_ptr<RenderQueue> queue;
  std::unique_ptr<LruCache<EncodedRender>> results;
  std::unique_ptr<BatchJobs> batches;  // POST /v1/batch
  BearerAuth auth = BearerAuth::open();
  Metrics metrics;
  AccessLog log;
  std::unique_ptr<DeviceSlot> device;  // after the log, which it writes to until it is gone
  std::atomic<bool> draining{false};
  // The built-in probe and scene, under the id "default".
  std::shared_ptr<const ProbeRecord> default_probe;
  std::shared_ptr<const SceneRecord> default_scene;

  std::shared_ptr<const ProbeRecord> find_probe(const std::string& id) const;
  std::shared_ptr<const SceneRecord> find_scene(const std::string& id) const;
  // The light counts whose PEM stacks for this probe are in the lighting cache's memory now.
  std::vector<uint32_t> cached_light_counts(const ProbeRecord& probe) const;
  Snapshot snapshot() const;
};

}  // namespace pem::server
