#include "frame/light_culling.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

namespace pem {

std::vector<bool> lights_reaching_surfaces(const Image& positions, const Image& normals, const glm::dvec3& eye,
                                           const std::vector<LightCone>& lights) {
  std::vector<bool> reaches(lights.size(), false);
  std::vector<double> threshold;
  for (const LightCone& l : lights)
    threshold.push_back(l.half_angle >= std::numbers::pi / 2 ? -2.0 : -std::sin(l.half_angle));
  size_t remaining = lights.size();
  const size_t pixels = size_t(positions.width) * positions.height;
  for (size_t i = 0; i < pixels && remaining > 0; ++i) {
    const float* p = positions.pixels.data() + i * 4;
    if (p[3] == 0.0f) continue;
    const float* nf = normals.pixels.data() + i * 4;
    const glm::dvec3 n(nf[0], nf[1], nf[2]);
    const glm::dvec3 view = glm::dvec3(p[0], p[1], p[2]) - eye;
    const glm::dvec3 r = view - 2.0 * glm::dot(view, n) * n;  // unnormalised: only signs count
    const double r_len = glm::length(r);
    for (size_t k = 0; k < lights.size(); ++k) {
      if (reaches[k]) continue;
      const double best = std::max(glm::dot(n, lights[k].toward_light),
                                   r_len > 0 ? glm::dot(r, lights[k].toward_light) / r_len : -1.0);
      if (best > threshold[k]) {
        reaches[k] = true;
        --remaining;
      }
    }
  }
  return reaches;
}

}  // namespace pem
