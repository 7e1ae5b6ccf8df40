#include "render_request.hpp"

#include <cmath>
#include <cstdint>
#include <set>

#include <nlohmann/json.hpp>

#include "core/json_text.hpp"

namespace pem::api {
namespace {

using nlohmann::json;

Error field_error(const std::string& path, const std::string& reason) {
  return make_error(ErrorCode::InvalidArgument, "request" + path + ": " + reason);
}

bool is_metadata(const std::string& key) {
  return key == "name" || key == "reference" || key == "pose" || key.rfind("x-", 0) == 0;
}

Status check_fields(const json& object, const std::string& path, const std::set<std::string>& known) {
  if (!object.is_object()) return field_error(path, "must be an object");
  for (const auto& [key, value] : object.items()) {
    if (known.count(key) || (path.empty() && is_metadata(key))) continue;
    return field_error(path + "." + key, "unknown field");
  }
  return ok_status();
}

Expected<double> number(const json& v, const std::string& path) {
  if (!v.is_number()) return field_error(path, "must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) return field_error(path, "must be finite");
  return d;
}

Expected<uint32_t> integer_in(const json& v, const std::string& path, uint32_t min, uint32_t max) {
  if (!v.is_number_integer() && !(v.is_number_float() && std::floor(v.get<double>()) == v.get<double>()))
    return field_error(path, "must be an integer");
  const double d = v.get<double>();
  if (d < min || d > max)
    return field_error(path, "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " + v.dump());
  return uint32_t(d);
}

Expected<uint32_t> positive_integer(const json& v, const std::string& path, uint32_t max) {
  return integer_in(v, path, 1, max);
}

Expected<glm::dvec3> vec3(const json& v, const std::string& path) {
  if (!v.is_array() || v.size() != 3) return field_error(path, "must be an array of 3 numbers");
  glm::dvec3 out(0.0);
  for (int i = 0; i < 3; ++i) {
    PEM_TRY(c, number(v[size_t(i)], path + "[" + std::to_string(i) + "]"));
    out[i] = c;
  }
  return out;
}

Expected<std::string> string(const json& v, const std::string& path) {
  if (!v.is_string()) return field_error(path, "must be a string");
  return v.get<std::string>();
}

template <class E>
Expected<E> choice(const json& v, const std::string& path, std::initializer_list<std::pair<const char*, E>> options) {
  PEM_TRY(s, string(v, path));
  std::string names;
  for (const auto& [name, value] : options) {
    if (s == name) return value;
    names += std::string(names.empty() ? "" : ", ") + "\"" + name + "\"";
  }
  return field_error(path, "must be one of " + names + ", got \"" + s + "\"");
}

Expected<Camera> parse_camera(const json& j) {
  PEM_CHECK(check_fields(j, ".camera", {"position", "target", "up", "yfov_deg"}));
  Camera c;
  if (!j.contains("position")) return field_error(".camera.position", "is required");
  if (!j.contains("target")) return field_error(".camera.target", "is required");
  PEM_TRY(position, vec3(j["position"], ".camera.position"));
  PEM_TRY(target, vec3(j["target"], ".camera.target"));
  c.position = position;
  c.target = target;
  if (j.contains("up")) {
    PEM_TRY(up, vec3(j["up"], ".camera.up"));
    c.up = up;
  }
  if (j.contains("yfov_deg")) {
    PEM_TRY(fov, number(j["yfov_deg"], ".camera.yfov_deg"));
    if (!(fov > 0 && fov < 180)) return field_error(".camera.yfov_deg", "must be in (0, 180)");
    c.yfov_deg = fov;
  }
  return c;
}

Expected<OutputOptions> parse_output(const json& j) {
  PEM_CHECK(check_fields(j, ".output", {"format", "exposure", "tonemap", "bit_depth", "half"}));
  OutputOptions out;
  if (j.contains("format")) {
    PEM_TRY(f, choice<ImageFormat>(j["format"], ".output.format", {{"png", ImageFormat::Png}, {"exr", ImageFormat::Exr}}));
    out.format = f;
  }
  if (j.contains("exposure")) {
    PEM_TRY(e, number(j["exposure"], ".output.exposure"));
    if (!(e >= 0)) return field_error(".output.exposure", "must be >= 0");
    out.display.exposure = float(e);
  }
  if (j.contains("tonemap")) {
    PEM_TRY(s, string(j["tonemap"], ".output.tonemap"));
    auto tone = parse_tone_curve(s);
    if (!tone.ok()) return field_error(".output.tonemap", tone.error().message);
    out.display.tone = *tone;
  }
  if (j.contains("bit_depth")) {
    const auto& b = j["bit_depth"];
    if (!b.is_number_integer() || (b.get<int>() != 8 && b.get<int>() != 16))
      return field_error(".output.bit_depth", "must be 8 or 16");
    out.bit_depth = b.get<int>();
  }
  if (j.contains("half")) {
    if (!j["half"].is_boolean()) return field_error(".output.half", "must be true or false");
    out.half = j["half"].get<bool>();
  }
  return out;
}

}  // namespace

Expected<RenderRequest> parse_render_request(const json& j, const RequestLimits& limits) {
  PEM_CHECK(check_fields(j, "", {"scene", "probe", "probe_rotation_deg", "camera", "width", "height", "quality",
                                 "lights", "light_split", "shadow_map_size", "pem_width", "pem_filter", "samples",
                                 "seed", "reference_model", "visibility", "visibility_samples", "material_override", "glossiness", "background",
                                 "output"}));
  RenderRequest r;
  if (j.contains("scene")) {
    PEM_TRY(s, string(j["scene"], ".scene"));
    if (s.empty()) return field_error(".scene", "must not be empty");
    r.scene = s;
  }
  if (j.contains("probe")) {
    PEM_TRY(s, string(j["probe"], ".probe"));
    if (s.empty()) return field_error(".probe", "must not be empty");
    r.probe = s;
  }
  if (j.contains("probe_rotation_deg")) {
    PEM_TRY(d, number(j["probe_rotation_deg"], ".probe_rotation_deg"));
    r.probe_rotation_deg = d;
  }
  if (j.contains("camera")) {
    PEM_TRY(c, parse_camera(j["camera"]));
    r.camera = c;
  }
  if (j.contains("width")) {
    PEM_TRY(w, positive_integer(j["width"], ".width", limits.max_width));
    r.width = w;
  }
  if (j.contains("height")) {
    PEM_TRY(h, positive_integer(j["height"], ".height", limits.max_height));
    r.height = h;
  }
  if (uint64_t(r.width) * r.height > limits.max_pixels)
    return make_error(ErrorCode::LimitExceeded, "request: " + std::to_string(r.width) + "x" + std::to_string(r.height) +
                                                    " exceeds the limit of " + std::to_string(limits.max_pixels) +
                                                    " pixels");
  if (j.contains("quality")) {
    PEM_TRY(q, choice<Quality>(j["quality"], ".quality",
                               {{"draft", Quality::Draft}, {"balanced", Quality::Balanced}, {"high", Quality::High},
                                {"reference", Quality::Reference}}));
    r.quality = q;
  }
  if (j.contains("lights")) {
    // Shading loops over lights; lavapipe caps a shader invocation at 65535 loop iterations.
    PEM_TRY(n, positive_integer(j["lights"], ".lights", 1024));
    r.lights = n;
  }
  if (j.contains("shadow_map_size")) {
    PEM_TRY(n, positive_integer(j["shadow_map_size"], ".shadow_map_size", 8192));
    r.shadow_map_size = n;
  }
  if (j.contains("pem_width")) {
    PEM_TRY(n, positive_integer(j["pem_width"], ".pem_width", 8192));
    r.pem_width = n;
  }
  if (j.contains("light_split")) {
    PEM_TRY(m, choice<SplitMethod>(j["light_split"], ".light_split",
                                   {{"median_energy", SplitMethod::MedianEnergy}, {"min_variance", SplitMethod::MinVariance}}));
    r.light_split = m;
  }
  if (j.contains("pem_filter")) {
    PEM_TRY(f, choice<PemFilter>(j["pem_filter"], ".pem_filter", {{"fast", PemFilter::Fast}, {"exact", PemFilter::Exact}}));
    r.pem_filter = f;
  }
  if (j.contains("samples")) {
    PEM_TRY(n, positive_integer(j["samples"], ".samples", 1u << 20));
    r.samples = n;
  }
  if (j.contains("seed")) {
    PEM_TRY(n, integer_in(j["seed"], ".seed", 0, UINT32_MAX));
    r.seed = n;
  }
  if (j.contains("reference_model")) {
    PEM_TRY(m, choice<ReferenceModel>(j["reference_model"], ".reference_model",
                                      {{"gltf", ReferenceModel::Gltf},
                                       {"gltf_averaged_diffuse", ReferenceModel::GltfAveragedDiffuse},
                                       {"pem", ReferenceModel::Pem}}));
    r.reference_model = m;
  }
  if (j.contains("visibility")) {
    PEM_TRY(v, choice<VisibilitySource>(j["visibility"], ".visibility",
                                        {{"shadow_maps", VisibilitySource::ShadowMaps},
                                         {"ray_traced", VisibilitySource::RayTraced}}));
    r.visibility = v;
  }
  if (j.contains("visibility_samples")) {
    PEM_TRY(n, positive_integer(j["visibility_samples"], ".visibility_samples", 4096));
    r.visibility_samples = n;
  }
  if (j.contains("material_override")) {
    PEM_TRY(m, choice<MaterialOverride>(j["material_override"], ".material_override",
                                        {{"none", MaterialOverride::None}, {"lambert", MaterialOverride::Lambert},
                                         {"mirror", MaterialOverride::Mirror}}));
    r.material_override = m;
  }
  if (j.contains("glossiness")) {
    PEM_TRY(g, number(j["glossiness"], ".glossiness"));
    if (g < 0 || g > 1) return field_error(".glossiness", "must be in [0, 1]");
    r.glossiness = g;
  }
  if (j.contains("background")) {
    const auto& b = j["background"];
    if (b.is_array()) {
      PEM_TRY(c, vec3(b, ".background"));
      if (c.x < 0 || c.y < 0 || c.z < 0) return field_error(".background", "colour components must be >= 0");
      r.background = Background::Colour;
      r.background_colour = {float(c.x), float(c.y), float(c.z)};
    } else {
      PEM_TRY(m, choice<Background>(b, ".background",
                                    {{"probe", Background::Probe}, {"transparent", Background::Transparent}}));
      r.background = m;
    }
  }
  if (j.contains("output")) {
    PEM_TRY(o, parse_output(j["output"]));
    r.output = o;
  }
  return r;
}

Expected<RenderRequest> parse_render_request_text(const std::string& text, const RequestLimits& limits) {
  PEM_TRY(j, parse_json(text, "request"));
  return parse_render_request(j, limits);
}

RenderRequest resolve_paths(RenderRequest request, const std::filesystem::path& base) {
  const auto resolve = [&](std::string& p) {
    if (p != "default" && std::filesystem::path(p).is_relative()) p = (base / p).lexically_normal().string();
  };
  resolve(request.scene);
  resolve(request.probe);
  return request;
}

Expected<std::filesystem::path> resolve_path_within(const std::string& path, const std::filesystem::path& base,
                                                    const std::filesystem::path& root, const std::string& field) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path inside = fs::weakly_canonical(fs::absolute(root), ec);
  if (ec) return make_error(ErrorCode::Internal, "cannot resolve the root " + root.string() + ": " + ec.message());
  const fs::path resolved = fs::weakly_canonical(fs::absolute(base / path), ec);
  const fs::path relative = resolved.lexically_relative(inside);
  if (ec || path.empty() || relative.empty() || *relative.begin() == "..")
    return make_error(ErrorCode::InvalidArgument,
                      field + ": '" + path + "' is outside the directory " + inside.string() + " it may name");
  return resolved;
}

Expected<RenderRequest> resolve_paths_within(RenderRequest request, const std::filesystem::path& base,
                                             const std::filesystem::path& root) {
  const auto confine = [&](std::string& p, const char* field) -> Status {
    if (p == "default") return ok_status();
    PEM_TRY(resolved, resolve_path_within(p, base, root, std::string("request.") + field));
    p = resolved.string();
    return ok_status();
  };
  PEM_CHECK(confine(request.scene, "scene"));
  PEM_CHECK(confine(request.probe, "probe"));
  return request;
}

}  // namespace pem::api
