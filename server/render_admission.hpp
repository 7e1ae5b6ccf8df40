#pragma once
// Everything decided about a render before it is queued: the request parsed by the one
// request parser, its ids resolved to what the service holds, its predicted work checked
// against the limits, the output format negotiated, and the ETag that names its result.
#include <string>

#include <nlohmann/json.hpp>

#include "problem.hpp"
#include "render_request.hpp"
#include "service_state.hpp"

namespace pem::server {

struct AdmittedRender {
  api::RenderRequest request;  // scene and probe are file paths the service owns, or "default"
  std::string scene_id, probe_id;
  std::string etag;            // quoted, as sent in the header
  std::string content_type;    // image/png or image/x-exr
};

struct Admission {
  std::optional<AdmittedRender> render;
  std::optional<Problem> refusal;
};

// `body` is the render request JSON; `accept` the Accept header (used when the request
// names no output format).
Admission admit_render(const ServiceState& state, const std::string& body, const std::string& accept);

}  // namespace pem::server
