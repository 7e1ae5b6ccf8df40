#pragma once
// A render request at "quality": "reference": the same probe, scene, camera and material
// rules as the PEM render, computed by the CPU reference tracer (reference/), so the two
// can be compared pixel for pixel. Needs no GPU.
#include "core/expected.hpp"
#include "render_job.hpp"
#include "render_request.hpp"

namespace pem::api {

// Paths in `request` must already be resolved (resolve_paths). `samples` defaults to 256.
Expected<RenderResult> render_reference_job(const RenderRequest& request);

}  // namespace pem::api
