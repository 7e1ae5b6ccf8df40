#include "material_response.hpp"

#include <algorithm>

#include <glm/geometric.hpp>

#include "scene/texture_sampler.hpp"
#include "shading/material_model.hpp"

namespace pem::reference {
namespace {

Direction reflect(const Direction& view, const Direction& n) { return view - 2.0 * glm::dot(view, n) * n; }

void add_lobe(SurfaceResponse& r, const glm::dvec3& weight, const Direction& n, const Direction& view, double g) {
  r.lobes[r.lobe_count++] = WeightedLobe{weight, n, reflect(view, n), g};
}

}  // namespace

SurfaceResponse surface_response(const Scene& scene, const SurfacePoint& point, const Direction& view,
                                 const ReferenceShading& shading, SrgbDecode decode) {
  const ReferenceMaterial mode = shading.material;
  SurfaceResponse r;
  if (mode == ReferenceMaterial::Mirror) {
    add_lobe(r, glm::dvec3(1.0), point.normal, view, 1.0);
    return r;
  }
  const Material& m = scene.materials[point.material];
  const glm::dvec3 albedo(base_color(scene, m, point.uv0, point.uv1, point.color, decode));
  if (mode == ReferenceMaterial::Lambert) {
    add_lobe(r, albedo, point.normal, view, 0.0);
    return r;
  }
  if (mode == ReferenceMaterial::Uniform) {
    add_lobe(r, albedo, point.normal, view, shading.glossiness.value);
    return r;
  }
  if (m.unlit) {
    r.emitted = albedo;
    return r;
  }
  const Direction n = mapped_normal(scene, m, point);
  const glm::vec4 mr = sample_texture_ref(scene, m.metallic_roughness_texture, point.uv0, point.uv1);
  const double metallic = std::clamp(double(m.metallic_factor * mr.b), 0.0, 1.0);
  const double roughness = std::clamp(double(m.roughness_factor * mr.g), 0.0, 1.0);
  const MaterialTerms terms = metallic_roughness_terms(albedo, metallic, roughness, glm::dot(n, -view));
  r.has_gltf = true;
  r.gltf = GltfSurface{albedo, metallic, roughness, n, shading.model == ReferenceModel::GltfAveragedDiffuse};
  add_lobe(r, terms.diffuse, n, view, 0.0);
  add_lobe(r, terms.specular, n, view, terms.glossiness.value);
  r.emitted = glm::dvec3(m.emissive_factor) *
              glm::dvec3(sample_texture_ref(scene, m.emissive_texture, point.uv0, point.uv1, decode));
  return r;
}

}  // namespace pem::reference
