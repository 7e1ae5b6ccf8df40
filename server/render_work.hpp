#pragma once
// One admitted render carried out on a queue worker, shared by POST /v1/renders and the
// batch jobs.
#include "core/expected.hpp"
#include "problem.hpp"
#include "render_admission.hpp"
#include "service_state.hpp"

namespace pem::server {

// Renders and encodes; validation messages go to the log.
Expected<EncodedRender> run_render(ServiceState& state, const AdmittedRender& admitted);

// GPU-side failures say nothing about the request: the client may retry (503).
Problem render_problem(const Error& error);

}  // namespace pem::server
