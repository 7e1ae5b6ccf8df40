#include <httplib.h>

#include "problem.hpp"
#include "routes.hpp"

namespace pem::server {

std::vector<Route> health_routes(ServiceState& state) {
  return {
      {"GET", "/healthz", "GET /healthz",
       [](const httplib::Request&, httplib::Response& res, RequestContext&) {
         send_json(res, 200, {{"status", "alive"}});
       }},
      // Ready: the device answered at start-up, the service is not draining and a render
      // would be queued rather than refused.
      {"GET", "/readyz", "GET /readyz",
       [&state](const httplib::Request&, httplib::Response& res, RequestContext&) {
         if (state.draining) return send_problem(res, problem(503, "the service is shutting down"));
         if (state.queue->full()) {
           res.set_header("Retry-After", "1");
           return send_problem(res, problem(503, "the render queue is full"));
         }
         send_json(res, 200,
                   {{"status", "ready"},
                    {"device", state.gpu->info().name},
                    {"queue_depth", state.queue->depth()},
                    {"queue_capacity", state.queue->capacity()}});
       }},
      {"GET", "/metrics", "GET /metrics",
       [&state](const httplib::Request&, httplib::Response& res, RequestContext&) {
         res.status = 200;
         res.set_content(state.metrics.exposition(state.snapshot()), "text/plain; version=0.0.4; charset=utf-8");
       }},
  };
}

}  // namespace pem::server
