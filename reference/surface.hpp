#pragma once
// A ray's hit on a scene triangle turned into what shading needs: the point on the
// triangle, the vertex attributes interpolated there, and the shading normal as
// spec/conventions.md defines it (interpolated NORMAL, the flat face normal where that
// vanishes, flipped toward the viewer on a back face).
#include <cstdint>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "core/units.hpp"
#include "scene/scene.hpp"
#include "scene/texture_sampler.hpp"

namespace pem::reference {

struct SurfacePoint {
  glm::dvec3 position{0.0};  // on the triangle itself (barycentric interpolation)
  Direction normal{0.0, 1.0, 0.0};  // shading normal, on the viewer's side
  bool back_face = false;           // the geometric triangle faces away from the viewer
  glm::vec4 tangent{0.0f};          // interpolated xyz, handedness w; 0 where the primitive has none
  glm::vec2 uv0{0.0f}, uv1{0.0f};
  glm::vec4 color{1.0f};            // COLOR_0
  uint32_t material = 0;
};

// `triangle` indexes Scene::indices / 3; (u, v) are the barycentric weights of its second
// and third vertex; `view` is the unit direction of the incoming ray.
SurfacePoint surface_point(const Scene& scene, uint32_t triangle, uint32_t material, float u, float v,
                           const Direction& view);

// Base colour factor × base colour texture × COLOR_0, alpha included.
glm::vec4 base_color(const Scene& scene, const Material& material, glm::vec2 uv0, glm::vec2 uv1,
                     const glm::vec4& color, SrgbDecode decode = SrgbDecode::BeforeFiltering);

// Whether alpha cuts the surface out: MASK below its cutoff, BLEND (which has no
// order-independent answer) below 0.5, as the GPU G-buffer does.
bool cut_out(const Material& material, float alpha);

// The alpha test at barycentrics (u, v) of `triangle`, for the ray filters.
bool cut_out_at(const Scene& scene, const Material& material, uint32_t triangle, float u, float v);

// The tangent-space normal map applied to `point.normal` (before the viewer flip, as the
// GPU applies it, and flipped again on a back face); unchanged where the material has no
// normal map or the tangent frame degenerates.
Direction mapped_normal(const Scene& scene, const Material& material, const SurfacePoint& point);

}  // namespace pem::reference
