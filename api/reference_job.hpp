#pragma once
// A render request at "quality": "reference": the same probe, scene, camera and material
// rules as the PEM render, computed by the CPU reference tracer (reference/), so the two
// can be compared pixel for pixel. Needs no GPU.
#include "core/expected.hpp"
#include "material_rule.hpp"
#include "render_job.hpp"
#include "render_request.hpp"
#include "render_session.hpp"
#include "scene/scene.hpp"

namespace pem::api {

// The request traced with the probe and scene as the session holds them (render_job.hpp
// gets both). `samples` defaults to 256.
Expected<RenderResult> render_reference_job(const RenderRequest& request, const LoadedProbe& probe, const Scene& scene,
                                            const MaterialShading& material);
// The same without a session or a GPU: the probe and scene are read for this call alone.
Expected<RenderResult> render_reference_job(const RenderRequest& request);

}  // namespace pem::api
