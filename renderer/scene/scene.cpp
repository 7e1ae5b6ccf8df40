#include "scene/scene.hpp"

#include <glm/common.hpp>

namespace pem {

void resize_vertices(Scene& scene, size_t count) {
  scene.positions.resize(count, glm::vec3(0.0f));
  scene.normals.resize(count, glm::vec3(0.0f, 1.0f, 0.0f));
  scene.tangents.resize(count, glm::vec4(0.0f));
  scene.uv0.resize(count, glm::vec2(0.0f));
  scene.uv1.resize(count, glm::vec2(0.0f));
  scene.colors.resize(count, glm::vec4(1.0f));
}

Bounds triangle_bounds(const Scene& scene) {
  Bounds bounds;
  for (const uint32_t index : scene.indices) {
    bounds.min = glm::min(bounds.min, scene.positions[index]);
    bounds.max = glm::max(bounds.max, scene.positions[index]);
  }
  return bounds;
}

}  // namespace pem
