#pragma once
// Small scenes built in code, one white material, for the tests that need geometry.
#include <cmath>
#include <cstdint>
#include <numbers>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "scene/scene.hpp"

namespace pem::testing {

// Appends a quad a-b-c-d with the flat normal `n` (counter-clockwise seen from its side).
inline void add_quad(Scene& s, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, glm::vec3 n) {
  const auto base = uint32_t(s.positions.size());
  for (const auto& p : {a, b, c, d}) {
    s.positions.push_back(p);
    s.normals.push_back(n);
  }
  for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) s.indices.push_back(base + i);
}

// Appends a UV sphere with exact normals: `rings` from +Y down, `segments` around.
inline void add_sphere(Scene& s, glm::vec3 centre, float radius, uint32_t rings = 32, uint32_t segments = 64) {
  const auto base = uint32_t(s.positions.size());
  for (uint32_t r = 0; r <= rings; ++r)
    for (uint32_t k = 0; k <= segments; ++k) {
      const double theta = std::numbers::pi * r / rings, phi = 2 * std::numbers::pi * k / segments;
      const glm::vec3 n(float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)),
                        float(-std::sin(theta) * std::sin(phi)));
      s.positions.push_back(centre + radius * n);
      s.normals.push_back(n);
    }
  for (uint32_t r = 0; r < rings; ++r)
    for (uint32_t k = 0; k < segments; ++k) {
      const uint32_t i = base + r * (segments + 1) + k, j = i + segments + 1;  // j: one ring lower
      // Counter-clockwise seen from outside (the tracer takes the winding for the front).
      for (uint32_t v : {i, j, i + 1, i + 1, j, j + 1}) s.indices.push_back(v);
    }
}

// The attributes a scene of positions, normals and indices still lacks: white vertex
// colours, zero UVs and tangents, one default material over every triangle, the bounds.
inline Scene finish_scene(Scene s) {
  const size_t n = s.positions.size();
  s.colors.assign(n, glm::vec4(1));
  s.uv0.assign(n, glm::vec2(0));
  s.uv1 = s.uv0;
  s.tangents.assign(n, glm::vec4(0));
  s.materials.resize(1);
  s.primitives = {{0, uint32_t(s.indices.size()), 0}};
  s.bounds = triangle_bounds(s);
  return s;
}

// A 2 x 1 texture, nearest-filtered and clamped: left texel opaque white, right texel
// transparent.
inline Texture half_transparent_texture() {
  Texture t;
  t.width = 2;
  t.height = 1;
  t.rgba8 = {255, 255, 255, 255, 255, 255, 255, 0};
  t.sampler.mag_filter = t.sampler.min_filter = Sampler::Filter::Nearest;
  t.sampler.wrap_s = t.sampler.wrap_t = Sampler::Wrap::Clamp;
  return t;
}

}  // namespace pem::testing
