#include "surface.hpp"

#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

namespace pem::reference {
namespace {

template <class T>
T interpolate(const std::vector<T>& values, const uint32_t* v, float u, float w, T fallback) {
  if (values.empty()) return fallback;
  return values[v[0]] * (1.0f - u - w) + values[v[1]] * u + values[v[2]] * w;
}

}  // namespace

SurfacePoint surface_point(const Scene& scene, uint32_t triangle, uint32_t material, float u, float v,
                           const Direction& view) {
  const uint32_t* idx = scene.indices.data() + size_t(triangle) * 3;
  const glm::dvec3 p0(scene.positions[idx[0]]), p1(scene.positions[idx[1]]), p2(scene.positions[idx[2]]);
  const double bu = u, bv = v;
  SurfacePoint s;
  s.position = p0 * (1.0 - bu - bv) + p1 * bu + p2 * bv;
  const glm::dvec3 face = glm::cross(p1 - p0, p2 - p0);
  s.back_face = glm::dot(face, view) > 0.0;
  glm::dvec3 n = glm::dvec3(scene.normals[idx[0]]) * (1.0 - bu - bv) + glm::dvec3(scene.normals[idx[1]]) * bu +
                 glm::dvec3(scene.normals[idx[2]]) * bv;
  double length = glm::length(n);
  if (!(length > 0.0 && std::isfinite(length))) {
    n = face;
    length = glm::length(face);
  }
  // A zero-area triangle is never hit by Embree, so some normal always exists here.
  n = length > 0.0 ? n / length : glm::dvec3(0.0, 1.0, 0.0);
  s.normal = s.back_face ? -n : n;
  s.tangent = interpolate(scene.tangents, idx, u, v, glm::vec4(0.0f));
  s.uv0 = interpolate(scene.uv0, idx, u, v, glm::vec2(0.0f));
  s.uv1 = scene.uv1.empty() ? s.uv0 : interpolate(scene.uv1, idx, u, v, glm::vec2(0.0f));
  s.color = interpolate(scene.colors, idx, u, v, glm::vec4(1.0f));
  s.material = material;
  return s;
}

glm::vec4 base_color(const Scene& scene, const Material& material, glm::vec2 uv0, glm::vec2 uv1,
                     const glm::vec4& color, SrgbDecode decode) {
  return material.base_color_factor * color * sample_texture_ref(scene, material.base_color_texture, uv0, uv1, decode);
}

bool cut_out(const Material& material, float alpha) {
  if (material.alpha_mode == AlphaMode::Mask) return alpha < material.alpha_cutoff;
  if (material.alpha_mode == AlphaMode::Blend) return alpha < 0.5f;
  return false;
}

bool cut_out_at(const Scene& scene, const Material& material, uint32_t triangle, float u, float v) {
  const uint32_t* idx = scene.indices.data() + size_t(triangle) * 3;
  const glm::vec2 uv0 = interpolate(scene.uv0, idx, u, v, glm::vec2(0.0f));
  const glm::vec2 uv1 = scene.uv1.empty() ? uv0 : interpolate(scene.uv1, idx, u, v, glm::vec2(0.0f));
  const glm::vec4 color = interpolate(scene.colors, idx, u, v, glm::vec4(1.0f));
  return cut_out(material, base_color(scene, material, uv0, uv1, color).a);
}

Direction mapped_normal(const Scene& scene, const Material& material, const SurfacePoint& point) {
  if (!material.normal_texture.valid()) return point.normal;
  const Direction n = point.back_face ? -point.normal : point.normal;
  const glm::dvec3 tangent(point.tangent);
  glm::dvec3 t = tangent - n * glm::dot(n, tangent);
  if (glm::dot(t, t) < 1e-12) return point.normal;
  t = glm::normalize(t);
  const glm::dvec3 b = glm::cross(n, t) * (point.tangent.w < 0.0f ? -1.0 : 1.0);
  glm::dvec3 c = glm::dvec3(sample_texture_ref(scene, material.normal_texture, point.uv0, point.uv1)) * 2.0 - 1.0;
  c.x *= material.normal_scale;
  c.y *= material.normal_scale;
  const glm::dvec3 mapped = t * c.x + b * c.y + n * c.z;
  if (!(glm::dot(mapped, mapped) > 0.0)) return point.normal;
  const Direction m = glm::normalize(mapped);
  return point.back_face ? -m : m;
}

}  // namespace pem::reference
