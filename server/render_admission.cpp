#include "render_admission.hpp"

#include "cache/content_hash.hpp"
#include "core/json_text.hpp"
#include "presets.hpp"

namespace pem::server {
namespace {

Admission refuse(int status, std::string detail, std::string field = {}) {
  return Admission{std::nullopt, problem(status, std::move(detail), std::move(field))};
}

// The first of PNG and EXR the Accept header allows, in the order listed; PNG when it
// allows anything. nullopt when it allows neither.
std::optional<ImageFormat> negotiated_format(const std::string& accept) {
  if (accept.empty()) return ImageFormat::Png;
  size_t start = 0;
  while (start <= accept.size()) {
    const size_t end = std::min(accept.find(',', start), accept.size());
    std::string item = accept.substr(start, end - start);
    item = item.substr(0, item.find(';'));
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (item == "image/png" || item == "image/*" || item == "*/*") return ImageFormat::Png;
    if (item == "image/x-exr" || item == "image/exr") return ImageFormat::Exr;
    start = end + 1;
  }
  return std::nullopt;
}

// Shading (pixels × lights), shadow maps (lights × texels) and the tracer (pixels × samples).
uint64_t predicted_work(const api::RenderRequest& r) {
  const uint64_t pixels = uint64_t(r.width) * r.height;
  if (r.quality == api::Quality::Reference) return pixels * r.samples.value_or(api::kDefaultReferenceSamples);
  const uint64_t lights = api::request_lights(r);
  const uint64_t map = api::request_shadow_map_size(r);
  const uint64_t visibility = r.visibility == api::VisibilitySource::RayTraced ? r.visibility_samples : 1;
  return pixels * lights * visibility + lights * map * map;
}

std::optional<Problem> over_limits(const api::RenderRequest& r, const ServiceLimits& limits) {
  if (uint64_t(r.width) * r.height > limits.output_pixels)
    return problem(413, std::to_string(r.width) + "x" + std::to_string(r.height) + " is more than the limit of " +
                            std::to_string(limits.output_pixels) + " output pixels", "width");
  if (api::request_lights(r) > limits.lights)
    return problem(413, std::to_string(api::request_lights(r)) + " lights are more than the limit of " +
                            std::to_string(limits.lights), "lights");
  if (api::request_shadow_map_size(r) > limits.shadow_map_size)
    return problem(413, "shadow maps of " + std::to_string(api::request_shadow_map_size(r)) +
                            "^2 are larger than the limit of " + std::to_string(limits.shadow_map_size) + "^2",
                   "shadow_map_size");
  if (r.quality == api::Quality::Reference && r.samples.value_or(api::kDefaultReferenceSamples) > limits.reference_samples)
    return problem(413, std::to_string(*r.samples) + " samples per pixel are more than the limit of " +
                            std::to_string(limits.reference_samples), "samples");
  if (const uint64_t work = predicted_work(r); work > limits.work_units)
    return problem(413, "the render's predicted work (" + std::to_string(work) + " units: pixels x lights + lights x "
                        "map texels, or pixels x samples) is more than the limit of " +
                        std::to_string(limits.work_units) + "; lower the size, lights, map size or samples");
  return std::nullopt;
}

}  // namespace

Admission admit_render(const ServiceState& state, const std::string& body, const std::string& accept) {
  auto parsed_body = parse_json(body, "the body");
  if (!parsed_body.ok()) return refuse(400, parsed_body.error().message);
  nlohmann::json json = std::move(*parsed_body);
  if (!json.is_object()) return refuse(400, "the render request must be a JSON object");
  api::RequestLimits request_limits;
  auto parsed = api::parse_render_request(json, request_limits);
  if (!parsed.ok()) return Admission{std::nullopt, problem_from_error(parsed.error())};

  AdmittedRender admitted;
  admitted.request = std::move(*parsed);
  admitted.scene_id = admitted.request.scene;
  admitted.probe_id = admitted.request.probe;
  const auto scene = state.find_scene(admitted.scene_id);
  if (!scene) return refuse(404, "no scene with id \"" + admitted.scene_id + "\" (upload it to /v1/scenes)", "scene");
  const auto probe = state.find_probe(admitted.probe_id);
  if (!probe) return refuse(404, "no probe with id \"" + admitted.probe_id + "\" (upload it to /v1/probes)", "probe");
  admitted.request.scene = scene->file.string();
  admitted.request.probe = probe->file.string();
  if (auto refusal = over_limits(admitted.request, state.options.limits)) return Admission{std::nullopt, refusal};

  const bool format_given = json.contains("output") && json["output"].is_object() && json["output"].contains("format");
  if (!format_given) {
    const auto format = negotiated_format(accept);
    if (!format) return refuse(406, "Accept allows neither image/png nor image/x-exr");
    admitted.request.output.format = *format;
  }
  const bool exr = admitted.request.output.format == ImageFormat::Exr;
  admitted.content_type = exr ? "image/x-exr" : "image/png";

  // The request as parsed (keys sorted), the format it gets, and the renderer's version:
  // ids are content hashes, so equal ETags mean equal images.
  Hasher h;
  const std::string canonical = json.dump() + "|format=" + (exr ? "exr" : "png") + "|version=" PEM_VERSION;
  h.update(std::as_bytes(std::span(canonical)));
  admitted.etag = "\"" + h.finish().hex() + "\"";
  return Admission{std::move(admitted), std::nullopt};
}

}  // namespace pem::server
