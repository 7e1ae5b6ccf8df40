#include "decomposition.hpp"

#include <chrono>

#include "render_job.hpp"
#include "render_request.hpp"
#include "render_session.hpp"

namespace pem::bench {
namespace {

using nlohmann::json;

// A measurement and the frame it was measured on, until the tracer's frame is there to
// compare it with.
struct Rendered {
  Measured m;
  Image frame;
};

Rendered measure(gpu::Context& ctx, const Case& c, const json& j) {
  Rendered r;
  const auto fail_with = [&r](const Error& e) {
    r.m.failure = e.message;
    r.m.failure_code = e.code;
    return std::move(r);
  };
  auto request = api::parse_render_request(j);
  if (!request.ok()) return fail_with(request.error());
  const auto t0 = std::chrono::steady_clock::now();
  auto session = api::RenderSession::create(ctx);
  if (!session.ok()) return fail_with(session.error());
  auto rendered = api::render(**session, api::resolve_paths(*request, c.base));
  r.m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!rendered.ok()) return fail_with(rendered.error());
  auto diff = api::compare_images(rendered->frame, c.reference, c.mask);
  if (!diff.ok()) return fail_with(diff.error());
  r.m.error = diff->rel_rmse;
  r.m.noise = rendered->noise_rel_rms;
  r.frame = std::move(rendered->frame);
  return r;
}

json variant_request(const Case& c, const char* preset, const Variant& v, uint32_t visibility_samples) {
  json j = c.request;
  for (const char* k : {"lights", "shadow_map_size", "pem_filter", "samples", "visibility", "visibility_samples"})
    j.erase(k);
  j["quality"] = preset;
  if (v.exact_filter) j["pem_filter"] = "exact";
  if (v.ray_traced) {
    j["visibility"] = "ray_traced";
    j["visibility_samples"] = visibility_samples;
  }
  return j;
}

json tracer_request(const Case& c, uint32_t samples) {
  json j = c.request;
  j.erase("visibility");
  j.erase("visibility_samples");
  j["quality"] = "reference";
  j["samples"] = samples;
  return j;
}

}  // namespace

Decomposition decompose_case(gpu::Context& ctx, const Case& c, const DecompositionOptions& options,
                             const std::function<void(const std::string& what, const Measured&)>& report) {
  Decomposition row;
  row.c = &c;
  std::array<std::array<Image, kVariants.size()>, kDecomposedPresets.size()> frames;
  for (size_t p = 0; p < kDecomposedPresets.size(); ++p)
    for (size_t v = 0; v < kVariants.size(); ++v) {
      Rendered r = measure(ctx, c, variant_request(c, kDecomposedPresets[p], kVariants[v], options.visibility_samples));
      report(std::string(kDecomposedPresets[p]) + " " + kVariants[v].name, r.m);
      row.variants[p][v] = r.m;
      frames[p][v] = std::move(r.frame);
    }
  Rendered traced = measure(ctx, c, tracer_request(c, options.reference_samples));
  report("reference tracer", traced.m);
  row.reference = traced.m;
  if (!traced.m.failure.empty()) return row;
  for (size_t p = 0; p < kDecomposedPresets.size(); ++p)
    for (size_t v = 0; v < kVariants.size(); ++v) {
      Measured& m = row.variants[p][v];
      if (!m.failure.empty()) continue;
      if (auto diff = api::compare_images(frames[p][v], traced.frame, c.mask); diff.ok()) m.error_vs_tracer = diff->rel_rmse;
    }
  return row;
}

}  // namespace pem::bench
