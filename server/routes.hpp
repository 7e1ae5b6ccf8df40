#pragma once
// The service's routes, one file per resource (api/openapi.yaml documents each).
#include <vector>

#include "route_support.hpp"

namespace pem::server {

std::vector<Route> health_routes(ServiceState& state);  // /healthz, /readyz, /metrics
std::vector<Route> probe_routes(ServiceState& state);   // /v1/probes...
std::vector<Route> scene_routes(ServiceState& state);   // /v1/scenes...
std::vector<Route> render_routes(ServiceState& state);  // /v1/renders, /v1/render
std::vector<Route> batch_routes(ServiceState& state);   // /v1/batch...
std::vector<Route> diff_routes(ServiceState& state);    // /v1/diff
std::vector<Route> status_routes(ServiceState& state);  // /v1/status
std::vector<Route> page_routes(ServiceState& state);    // /, /web/{file}: the page (server/web/)

// The scene files of a multipart body, each named by the URI the glTF uses (the part's
// field name, else its file name); fields in `skip` are not scene files.
Expected<std::vector<ScenePart>> multipart_scene_parts(const httplib::Request& req,
                                                       const std::vector<std::string>& skip);

}  // namespace pem::server
