#include <httplib.h>

#include "problem.hpp"
#include "routes.hpp"

namespace pem::server {
namespace {

// The lighting cache's disk tier: whether its writes succeed, and the latest failure.
nlohmann::json disk_cache_json(const ServiceState& state) {
  const LightingCache& lighting = state.device->session().lighting();
  const CacheStats stats = lighting.stats();
  nlohmann::json out{{"writes", stats.disk_writes},
                     {"write_failures", stats.disk_write_failures},
                     {"rejects", stats.disk_rejects}};
  if (const std::string error = lighting.last_disk_error(); !error.empty()) out["last_error"] = error;
  return out;
}

}  // namespace

std::vector<Route> health_routes(ServiceState& state) {
  return {
      {"GET", "/healthz", "GET /healthz",
       [](const httplib::Request&, httplib::Response& res, RequestContext&) {
         send_json(res, 200, {{"status", "alive"}});
       }},
      // Ready: the device is open (not being recreated), the service is not draining and a
      // render would be queued rather than refused. A disk cache that fails to write does
      // not make it unready (renders go on without it), but is said here.
      {"GET", "/readyz", "GET /readyz",
       [&state](const httplib::Request&, httplib::Response& res, RequestContext&) {
         if (state.draining) return send_problem(res, problem(503, "the service is shutting down"));
         if (const std::string why = state.device->unavailable(); !why.empty()) {
           res.set_header("Retry-After", "1");
           return send_problem(res, problem(503, why));
         }
         if (state.queue->full()) {
           res.set_header("Retry-After", "1");
           return send_problem(res, problem(503, "the render queue is full"));
         }
         nlohmann::json body{{"status", "ready"},
                             {"device", state.device->info().name},
                             {"queue_depth", state.queue->depth()},
                             {"queue_capacity", state.queue->capacity()}};
         if (state.options.cache_dir) body["disk_cache"] = disk_cache_json(state);
         send_json(res, 200, body);
       }},
      {"GET", "/metrics", "GET /metrics",
       [&state](const httplib::Request&, httplib::Response& res, RequestContext&) {
         res.status = 200;
         res.set_content(state.metrics.exposition(state.snapshot()), "text/plain; version=0.0.4; charset=utf-8");
       }},
  };
}

}  // namespace pem::server
