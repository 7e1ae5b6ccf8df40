#include <httplib.h>

#include "probe_query.hpp"
#include "problem.hpp"
#include "session_probes.hpp"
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

// ?lights=N (default 16), within the service's light limit.
Expected<uint32_t> light_count(const httplib::Request& req, const ServiceLimits& limits) {
  if (!req.has_param("lights")) return 16u;
  const std::string text = req.get_param_value("lights");
  if (text.empty() || text.size() > 6 || text.find_first_not_of("0123456789") != std::string::npos)
    return make_error(ErrorCode::InvalidArgument, "lights: \"" + text + "\" is not a whole number");
  const uint32_t n = uint32_t(std::stoul(text));
  if (n == 0) return make_error(ErrorCode::InvalidArgument, "lights: at least 1");
  if (n > limits.lights)
    return make_error(ErrorCode::LimitExceeded, "lights: " + text + " is more than the limit of " +
                                                    std::to_string(limits.lights));
  return n;
}

// The probe and its median cut into `lights` regions, through the session's caches.
struct CutProbe {
  std::shared_ptr<const api::LoadedProbe> probe;
  api::ProbeSummary summary;
};

std::optional<CutProbe> cut_probe(ServiceState& state, const httplib::Request& req, httplib::Response& res) {
  const auto record = state.find_probe(req.matches[1]);
  if (!record) {
    send_problem(res, problem(404, "no probe with id \"" + std::string(req.matches[1]) + "\""));
    return std::nullopt;
  }
  auto lights = light_count(req, state.options.limits);
  if (!lights.ok()) {
    send_problem(res, problem(lights.error().code == ErrorCode::LimitExceeded ? 413 : 400, lights.error().message,
                              "lights"));
    return std::nullopt;
  }
  auto probe = api::session_probe(state.device->session(), record->file.string());
  if (!probe.ok()) {
    send_problem(res, problem_from_error(probe.error()));
    return std::nullopt;
  }
  auto summary = api::probe_summary(state.device->session(), **probe, api::LightQuery{*lights, SplitMethod::MedianEnergy});
  if (!summary.ok()) {
    send_problem(res, problem_from_error(summary.error()));
    return std::nullopt;
  }
  return CutProbe{*probe, std::move(*summary)};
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
      // The median-cut lights: the JSON of `pemrender probe info --json --lights N`.
      {"GET", R"(/v1/probes/([^/]+)/lights)", "GET /v1/probes/{id}/lights",
       [&state](const httplib::Request& req, httplib::Response& res, RequestContext&) {
         const auto cut = cut_probe(state, req, res);
         if (!cut) return;
         send_json(res, 200, api::probe_summary_json(cut->summary, req.matches[1]));
       }},
      {"GET", R"(/v1/probes/([^/]+)/partition\.png)", "GET /v1/probes/{id}/partition.png",
       [&state](const httplib::Request& req, httplib::Response& res, RequestContext&) {
         const auto cut = cut_probe(state, req, res);
         if (!cut) return;
         auto png = api::partition_png(*cut->probe, *cut->summary.lights);
         if (!png.ok()) return send_problem(res, problem_from_error(png.error()));
         res.status = 200;
         res.set_content(std::string(png->begin(), png->end()), "image/png");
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
