#include "render_work.hpp"

#include <chrono>

#include "render_job.hpp"

namespace pem::server {

Problem render_problem(const Error& error) {
  if (error.code == ErrorCode::DeviceLost)
    return problem(503, "the device was lost during the render (" + error.message +
                            "); the service reopens it for the next request: retry");
  if (error.code == ErrorCode::Timeout)
    return problem(503, "the render timed out on the device (" + error.message +
                            "); the service reopens the device for the next request: retry");
  if (error.code == ErrorCode::Gpu || error.code == ErrorCode::OutOfMemory)
    return problem(503, "the render failed on the device: " + error.message);
  return problem_from_error(error);
}

namespace {

// The lease ends with the GPU work: encoding needs no device, so a recreation need not wait for it.
Expected<api::RenderResult> render_on_device(ServiceState& state, const api::RenderRequest& request) {
  PEM_TRY(lease, state.device->acquire());
  auto rendered = api::render(lease.session(), request);
  if (!rendered.ok()) state.device->report(lease, rendered.error());
  return rendered;
}

}  // namespace

Expected<EncodedRender> run_render(ServiceState& state, const AdmittedRender& admitted) {
  const auto start = std::chrono::steady_clock::now();
  PEM_TRY(result, render_on_device(state, admitted.request));
  for (const auto& m : result.validation)
    state.log.event("vulkan_validation", {{"severity", m.severity}, {"text", m.text}});
  const auto encode_start = std::chrono::steady_clock::now();
  PEM_TRY(bytes, api::encode_output(result.frame, admitted.request.output, admitted.request.background));
  const auto end = std::chrono::steady_clock::now();
  EncodedRender out;
  out.bytes = std::move(bytes);
  out.content_type = admitted.content_type;
  out.stages = std::move(result.stages);
  out.stages.push_back({"encode", std::chrono::duration<double>(end - encode_start).count()});
  out.pem_cache_hit = result.pem_cache_hit;
  out.render_ms = std::chrono::duration<double, std::milli>(end - start).count();
  return out;
}

}  // namespace pem::server
