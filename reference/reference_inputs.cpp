#include "reference_inputs.hpp"

#include <cmath>
#include <string>

namespace pem::reference {
namespace {

constexpr uint32_t kMaxSamples = 1u << 30;

Error invalid(const std::string& message) { return make_error(ErrorCode::InvalidArgument, "reference: " + message); }

template <class T>
bool per_vertex_or_empty(const std::vector<T>& values, size_t vertices) {
  return values.empty() || values.size() == vertices;
}

Status check_texture_ref(const Scene& scene, const TextureRef& ref, size_t material, const char* slot) {
  if (ref.texture >= 0 && size_t(ref.texture) >= scene.textures.size())
    return invalid("material " + std::to_string(material) + " " + slot + " names texture " +
                   std::to_string(ref.texture) + " of " + std::to_string(scene.textures.size()));
  return ok_status();
}

}  // namespace

Status check_probe(const Image& probe) {
  if (probe.empty()) return invalid("the probe is empty");
  if (probe.channels != 3 && probe.channels != 4)
    return invalid("the probe must be RGB or RGBA, got " + std::to_string(probe.channels) + " channels");
  if (probe.pixels.size() != size_t(probe.width) * probe.height * probe.channels)
    return invalid("the probe's pixel buffer does not match its size");
  for (size_t i = 0; i < probe.pixels.size(); ++i) {
    if (i % probe.channels == 3) continue;
    if (!std::isfinite(probe.pixels[i]) || probe.pixels[i] < 0.0f)
      return invalid("probe texel " + std::to_string(i / probe.channels) + " is negative or not finite");
  }
  return ok_status();
}

Status check_scene(const Scene& scene) {
  const size_t n = scene.positions.size();
  if (scene.normals.size() != n) return invalid("the scene needs one normal per position");
  if (!per_vertex_or_empty(scene.uv0, n) || !per_vertex_or_empty(scene.uv1, n) ||
      !per_vertex_or_empty(scene.colors, n) || !per_vertex_or_empty(scene.tangents, n))
    return invalid("uv0, uv1, colors and tangents must each be empty or hold one entry per position");
  for (const glm::vec3& p : scene.positions)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      return invalid("a vertex position is not finite");
  if (scene.indices.size() % 3 != 0) return invalid("the index count is not a multiple of 3");
  for (uint32_t i : scene.indices)
    if (i >= n) return invalid("index " + std::to_string(i) + " is past the " + std::to_string(n) + " vertices");
  for (size_t p = 0; p < scene.primitives.size(); ++p) {
    const Primitive& prim = scene.primitives[p];
    const std::string name = "primitive " + std::to_string(p);
    if (prim.first_index % 3 != 0 || prim.index_count % 3 != 0)
      return invalid(name + " does not start and end on whole triangles");
    if (size_t(prim.first_index) + prim.index_count > scene.indices.size())
      return invalid(name + " runs past the index array");
    if (prim.material >= scene.materials.size())
      return invalid(name + " names material " + std::to_string(prim.material) + " of " +
                     std::to_string(scene.materials.size()));
  }
  for (size_t t = 0; t < scene.textures.size(); ++t) {
    const Texture& tex = scene.textures[t];
    if (tex.width == 0 || tex.height == 0 || tex.rgba8.size() != size_t(tex.width) * tex.height * 4)
      return invalid("texture " + std::to_string(t) + " is empty or its texels do not match its size");
  }
  for (size_t m = 0; m < scene.materials.size(); ++m) {
    const Material& mat = scene.materials[m];
    PEM_CHECK(check_texture_ref(scene, mat.base_color_texture, m, "base colour"));
    PEM_CHECK(check_texture_ref(scene, mat.metallic_roughness_texture, m, "metallic-roughness"));
    PEM_CHECK(check_texture_ref(scene, mat.normal_texture, m, "normal"));
    PEM_CHECK(check_texture_ref(scene, mat.emissive_texture, m, "emissive"));
  }
  return ok_status();
}

Status check_settings(const CameraBasis& camera, const ReferenceShading& shading, const ReferenceOptions& options) {
  if (camera.width == 0 || camera.height == 0) return invalid("the camera has no pixels");
  if (options.samples < 2 || options.samples > kMaxSamples)
    return invalid("samples must be in [2, " + std::to_string(kMaxSamples) +
                   "] (two independent halves estimate the noise), got " + std::to_string(options.samples));
  const double g = shading.glossiness.value;
  if (shading.material == ReferenceMaterial::Uniform && !(g >= 0.0 && g <= 1.0))
    return invalid("glossiness must be in [0, 1], got " + std::to_string(g));
  return ok_status();
}

}  // namespace pem::reference
