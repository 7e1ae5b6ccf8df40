#include <httplib.h>

#include "problem.hpp"
#include "resource_json.hpp"
#include "routes.hpp"

namespace pem::server {
namespace {

// Radiance and OpenEXR files, by their registered and common media types; the bytes' magic
// decides which one it is.
bool is_probe_media_type(const std::string& type) {
  return type == "application/octet-stream" || type == "image/vnd.radiance" || type == "image/x-hdr" ||
         type == "image/x-exr" || type == "image/aces";
}

}  // namespace

std::vector<Route> probe_routes(ServiceState& state) {
  return {
      {"POST", "/v1/probes", "POST /v1/probes",
       [&state](const httplib::Request& req, httplib::Response& res, RequestContext& ctx) {
         const std::string type = media_type(req);
         if (!is_probe_media_type(type))
           return send_problem(res, problem(415, "a probe is sent as image/vnd.radiance, image/x-exr or "
                                                 "application/octet-stream, not \"" + type + "\""));
         if (req.body.empty()) return send_problem(res, problem(400, "the body is empty: send the .hdr or .exr bytes"));
         auto stored = state.probes->put(std::span(reinterpret_cast<const uint8_t*>(req.body.data()), req.body.size()),
                                         state.options.limits);
         if (!stored.ok()) return send_problem(res, problem_from_input_error(stored.error(), "probe"));
         ctx.log["probe"] = stored->record->id;
         res.set_header("Location", "/v1/probes/" + stored->record->id);
         send_json(res, stored->created ? 201 : 200, probe_json(*stored->record));
       }},
      {"GET", R"(/v1/probes/([^/]+))", "GET /v1/probes/{id}",
       [&state](const httplib::Request& req, httplib::Response& res, RequestContext&) {
         const auto record = state.find_probe(req.matches[1]);
         if (!record) return send_problem(res, problem(404, "no probe with id \"" + std::string(req.matches[1]) + "\""));
         nlohmann::json body = probe_json(*record);
         body["cached_light_counts"] = state.cached_light_counts(*record);
         send_json(res, 200, body);
       }},
      {"DELETE", R"(/v1/probes/([^/]+))", "DELETE /v1/probes/{id}",
       [&state](const httplib::Request& req, httplib::Response& res, RequestContext&) {
         const std::string id = req.matches[1];
         if (id == "default") return send_problem(res, problem(405, "the built-in probe cannot be deleted"));
         if (!state.probes->remove(id)) return send_problem(res, problem(404, "no probe with id \"" + id + "\""));
         res.status = 204;
       }},
  };
}

}  // namespace pem::server
