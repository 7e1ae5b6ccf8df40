#include "service_state.hpp"

#include "batch_jobs.hpp"

#include <fstream>
#include <set>

namespace pem::server {
namespace {

// VmRSS of /proc/self/status, in bytes; 0 where it cannot be read.
uint64_t resident_bytes() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stoull(line.substr(6)) * 1024;
  return 0;
}

}  // namespace

ServiceState::ServiceState() = default;
ServiceState::~ServiceState() = default;

std::shared_ptr<const ProbeRecord> ServiceState::find_probe(const std::string& id) const {
  return id == "default" ? default_probe : probes->find(id);
}

std::shared_ptr<const SceneRecord> ServiceState::find_scene(const std::string& id) const {
  return id == "default" ? default_scene : scenes->find(id);
}

std::vector<uint32_t> ServiceState::cached_light_counts(const ProbeRecord& probe) const {
  const std::string marker = "/probe=" + probe.pixel_hash + "/lights=";
  std::set<uint32_t> counts;
  for (const std::string& key : device->session().lighting().keys()) {
    const auto at = key.find(marker);
    if (at == std::string::npos) continue;
    counts.insert(uint32_t(std::stoul(key.substr(at + marker.size()))));
  }
  return {counts.begin(), counts.end()};
}

Snapshot ServiceState::snapshot() const {
  Snapshot s;
  s.queue_depth = queue->depth();
  s.queue_capacity = queue->capacity();
  s.renders_in_flight = queue->running();
  const gpu::DeviceInfo device_info = device->info();
  s.device_name = device_info.name;
  s.device_type = device_info.type;
  s.device_recreations = device->recreations();
  const api::SessionStats stats = device->session().stats();
  s.caches = {{"probes", stats.probes, options.budgets.probe_bytes},
              {"lighting", stats.lighting, options.budgets.lighting_bytes},
              {"scenes", stats.scenes, options.budgets.scene_bytes},
              {"shadow_maps", stats.shadows, options.budgets.shadow_bytes},
              {"results", results->stats(), options.budgets.result_bytes}};
  s.resident_bytes = resident_bytes();
  return s;
}

}  // namespace pem::server
