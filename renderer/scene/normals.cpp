#include "scene/normals.hpp"

#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

namespace pem {
namespace {

bool usable(const glm::vec3& n) {
  const float length2 = glm::dot(n, n);
  return std::isfinite(length2) && length2 > 1e-30f;
}

}  // namespace

glm::vec3 face_normal(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  const glm::vec3 n = glm::cross(b - a, c - a);
  return usable(n) ? glm::normalize(n) : glm::vec3(0.0f, 1.0f, 0.0f);
}

size_t repair_normals(Scene& scene, std::span<const uint32_t> triangles, size_t first, size_t count) {
  std::vector<bool> bad(count, false);
  size_t replaced = 0;
  for (size_t v = 0; v < count; ++v) {
    glm::vec3& n = scene.normals[first + v];
    if (usable(n))
      n = glm::normalize(n);
    else
      bad[v] = true, ++replaced;
  }
  if (replaced == 0) return 0;

  std::vector<glm::vec3> sum(count, glm::vec3(0.0f));
  for (size_t t = 0; t + 2 < triangles.size(); t += 3) {
    const glm::vec3& a = scene.positions[triangles[t]];
    const glm::vec3 weighted = glm::cross(scene.positions[triangles[t + 1]] - a, scene.positions[triangles[t + 2]] - a);
    if (!usable(weighted)) continue;
    for (size_t k = 0; k < 3; ++k) sum[triangles[t + k] - first] += weighted;
  }
  for (size_t v = 0; v < count; ++v)
    if (bad[v]) scene.normals[first + v] = usable(sum[v]) ? glm::normalize(sum[v]) : glm::vec3(0.0f, 1.0f, 0.0f);
  return replaced;
}

}  // namespace pem
