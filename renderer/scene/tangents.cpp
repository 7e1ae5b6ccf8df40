#include "scene/tangents.hpp"

#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

namespace pem {
namespace {

bool usable(const glm::vec3& v) {
  const float length2 = glm::dot(v, v);
  return std::isfinite(length2) && length2 > 1e-30f;
}

// Any unit vector perpendicular to the unit vector n.
glm::vec3 perpendicular(const glm::vec3& n) {
  const glm::vec3 axis = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  return glm::normalize(glm::cross(axis, n));
}

}  // namespace

void generate_tangents(Scene& scene, std::span<const uint32_t> triangles, size_t first, size_t count,
                       uint32_t texcoord) {
  const std::vector<glm::vec2>& uv = texcoord == 1 ? scene.uv1 : scene.uv0;
  std::vector<glm::vec3> tangent(count, glm::vec3(0.0f)), bitangent(count, glm::vec3(0.0f));
  for (size_t t = 0; t + 2 < triangles.size(); t += 3) {
    const uint32_t i0 = triangles[t], i1 = triangles[t + 1], i2 = triangles[t + 2];
    const glm::vec3 e1 = scene.positions[i1] - scene.positions[i0];
    const glm::vec3 e2 = scene.positions[i2] - scene.positions[i0];
    // v is negated so that the bitangent points up the image, as normal maps expect.
    const glm::vec2 d1 = (uv[i1] - uv[i0]) * glm::vec2(1, -1);
    const glm::vec2 d2 = (uv[i2] - uv[i0]) * glm::vec2(1, -1);
    const float det = d1.x * d2.y - d2.x * d1.y;
    const float area = glm::length(glm::cross(e1, e2));
    if (!(std::abs(det) > 1e-20f) || !std::isfinite(area) || area <= 0.0f) continue;
    const glm::vec3 dp_du = (e1 * d2.y - e2 * d1.y) / det;
    const glm::vec3 dp_dv = (e2 * d1.x - e1 * d2.x) / det;
    if (!usable(dp_du) || !usable(dp_dv)) continue;
    for (const uint32_t i : {i0, i1, i2}) {
      tangent[i - first] += glm::normalize(dp_du) * area;
      bitangent[i - first] += glm::normalize(dp_dv) * area;
    }
  }
  for (size_t v = 0; v < count; ++v) {
    const glm::vec3& n = scene.normals[first + v];
    glm::vec3 t = tangent[v] - n * glm::dot(n, tangent[v]);
    t = usable(t) ? glm::normalize(t) : perpendicular(n);
    const float w = glm::dot(glm::cross(n, t), bitangent[v]) < 0.0f ? -1.0f : 1.0f;
    scene.tangents[first + v] = glm::vec4(t, w);
  }
}

}  // namespace pem
