#include <httplib.h>

#include "routes.hpp"

namespace pem::server {
namespace {

using nlohmann::json;

std::string vulkan_version(uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
         std::to_string(VK_API_VERSION_PATCH(v));
}

// What /metrics says about the device, queue and caches, as one JSON object a page can
// show without parsing the Prometheus text, with the uploads held and the request limits.
json status_json(const ServiceState& state) {
  const Snapshot s = state.snapshot();
  const gpu::DeviceInfo device = state.device->info();
  json caches = json::array();
  for (const NamedCacheStats& c : s.caches)
    caches.push_back({{"name", c.cache},
                      {"entries", c.stats.entries},
                      {"bytes", c.stats.bytes},
                      {"budget_bytes", c.budget_bytes},
                      {"hits", c.stats.hits},
                      {"misses", c.stats.misses},
                      {"evictions", c.stats.evictions}});
  const ServiceLimits& l = state.options.limits;
  return {{"version", PEM_VERSION},
          {"draining", state.draining.load()},
          {"device",
           {{"name", device.name}, {"type", device.type}, {"driver", device.driver},
            {"vulkan", vulkan_version(device.api_version)},
            {"unavailable", state.device->unavailable()},
            {"recreations", state.device->recreations()}}},
          {"queue",
           {{"depth", s.queue_depth},
            {"capacity", s.queue_capacity},
            {"running", s.renders_in_flight},
            {"workers", state.options.concurrent_renders}}},
          {"caches", caches},
          {"stored", {{"probes", state.probes->count()}, {"scenes", state.scenes->count()}}},
          {"resident_bytes", s.resident_bytes},
          {"limits",
           {{"body_bytes", l.body_bytes},
            {"output_pixels", l.output_pixels},
            {"lights", l.lights},
            {"shadow_map_size", l.shadow_map_size},
            {"reference_samples", l.reference_samples}}}};
}

}  // namespace

std::vector<Route> status_routes(ServiceState& state) {
  return {
      {"GET", "/v1/status", "GET /v1/status",
       [&state](const httplib::Request&, httplib::Response& res, RequestContext&) {
         res.set_header("Cache-Control", "no-store");
         send_json(res, 200, status_json(state));
       }},
  };
}

}  // namespace pem::server
