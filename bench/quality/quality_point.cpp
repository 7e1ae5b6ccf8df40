#include "quality_point.hpp"

#include <chrono>
#include <cstdio>

#include "process_memory.hpp"
#include "json_file.hpp"
#include "render_job.hpp"
#include "render_request.hpp"
#include "render_session.hpp"

namespace pem::bench {
namespace {

using nlohmann::json;

json point_request(const Case& c, const Point& p) {
  json j = c.request;
  for (const char* k : {"lights", "shadow_map_size", "pem_filter", "samples", "seed", "reference_model"}) j.erase(k);
  if (p.reference) {
    j["quality"] = "reference";
    j["samples"] = p.samples;
    if (p.model) j["reference_model"] = model_name(*p.model);
  } else {
    j["quality"] = p.preset.empty() ? "balanced" : p.preset;
    if (p.preset.empty()) {
      j["lights"] = p.lights;
      j["shadow_map_size"] = p.map;
      j["pem_filter"] = filter_name(p.filter);
    }
  }
  return j;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void fail_point(Point& p, const Error& e) {
  p.failure = e.message;
  p.failure_code = e.code;
}

}  // namespace

const char* filter_name(PemFilter f) { return f == PemFilter::Exact ? "exact" : "fast"; }

const char* model_name(api::ReferenceModel m) {
  switch (m) {
    case api::ReferenceModel::Gltf: return "gltf";
    case api::ReferenceModel::GltfAveragedDiffuse: return "gltf_averaged_diffuse";
    case api::ReferenceModel::Pem: return "pem";
  }
  return "";
}

std::vector<Point> sweep_points(const Sweep& sweep, bool both_models) {
  std::vector<Point> points;
  for (const char* name : {"draft", "balanced", "high"}) {
    Point preset;
    preset.preset = name;
    points.push_back(preset);
  }
  for (PemFilter f : sweep.filters)
    for (uint32_t map : sweep.maps)
      for (uint32_t lights : sweep.lights) {
        Point p;
        p.lights = lights;
        p.map = map;
        p.filter = f;
        points.push_back(p);
      }
  const std::vector<std::optional<api::ReferenceModel>> models =
      both_models ? std::vector<std::optional<api::ReferenceModel>>{api::ReferenceModel::Gltf, api::ReferenceModel::Pem}
                  : std::vector<std::optional<api::ReferenceModel>>{std::nullopt};
  for (const auto& model : models)
    for (uint32_t s : sweep.samples) {
      Point p;
      p.reference = true;
      p.samples = s;
      p.model = model;
      points.push_back(p);
    }
  return points;
}

void run_point(gpu::Context& ctx, const Case& c, Point& p) {
  auto request = api::parse_render_request(point_request(c, p));
  if (!request.ok()) return fail_point(p, request.error());
  const auto resolved = api::resolve_paths(*request, c.base);
  const uint64_t lifetime_peak = lifetime_peak_rss();
  const PeakWindow window = open_peak_window();
  auto t0 = std::chrono::steady_clock::now();
  // Room for the largest point's maps (256 lights at 2048^2: 4 GiB), so every warm frame
  // measures a further view that reuses them; the session's default keeps 1 GiB.
  api::SessionOptions session_options;
  session_options.shadow_bytes = size_t(8) << 30;
  auto session = api::RenderSession::create(ctx, session_options);
  if (!session.ok()) return fail_point(p, session.error());
  auto cold = api::render(**session, resolved);
  p.cold_s = seconds_since(t0);
  if (!cold.ok()) return fail_point(p, cold.error());
  t0 = std::chrono::steady_clock::now();
  auto warm = api::render(**session, resolved);
  p.warm_s = seconds_since(t0);
  p.peak_bytes = peak_increase(window, lifetime_peak);
  if (!warm.ok()) return fail_point(p, warm.error());
  auto diff = api::compare_images(warm->frame, c.reference, c.mask);
  if (!diff.ok()) return fail_point(p, diff.error());
  p.error = diff->rel_rmse;
  p.error_squashed = diff->rel_rmse_squashed;
  p.coverage_mismatch = diff->coverage_mismatch;
  p.flip = diff->flip_mean;
  p.noise = warm->noise_rel_rms;
}

std::string describe(const Point& p) {
  char text[96];
  if (p.reference)
    std::snprintf(text, sizeof text, "reference %u spp%s%s%s", p.samples, p.model ? ", " : "",
                  p.model ? model_name(*p.model) : "", p.model ? " model" : "");
  else if (!p.preset.empty()) std::snprintf(text, sizeof text, "%s preset", p.preset.c_str());
  else std::snprintf(text, sizeof text, "pem %u lights, %u maps, %s", p.lights, p.map, filter_name(p.filter));
  return text;
}

json point_json(const Point& p) {
  json j = {{"renderer", p.reference ? "reference" : "pem"}};
  if (!p.preset.empty()) j["preset"] = p.preset;
  if (p.reference) j["samples"] = p.samples;
  if (p.model) j["reference_model"] = model_name(*p.model);
  if (!p.reference && p.preset.empty()) {
    j["lights"] = p.lights;
    j["shadow_map_size"] = p.map;
    j["pem_filter"] = filter_name(p.filter);
  }
  j["cold_s"] = finite_or_null(p.cold_s);
  j["warm_s"] = finite_or_null(p.warm_s);
  j["peak_rss_increase_mib"] = double(p.peak_bytes) / (1024.0 * 1024.0);
  j["rel_rmse"] = finite_or_null(p.error);
  j["rel_rmse_squashed"] = finite_or_null(p.error_squashed);
  j["coverage_mismatch"] = finite_or_null(p.coverage_mismatch);
  j["flip"] = finite_or_null(p.flip);
  if (p.noise) j["noise_rel_rms"] = *p.noise;
  if (!p.failure.empty()) j["failed"] = p.failure;
  return j;
}

}  // namespace pem::bench
