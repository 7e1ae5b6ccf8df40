#pragma once
// Which lights can reach what the camera sees. Every lobe of the shading model lies in the
// hemisphere around its lookup direction r' = normalize(a n + b r), a, b >= 0, so a light
// whose whole region lies below both n's and r's horizons at every covered pixel adds
// nothing: it gets no shadow map and no lookups.
#include <vector>

#include <glm/vec3.hpp>

#include "image/image.hpp"

namespace pem {

struct LightCone {
  glm::dvec3 toward_light;  // unit, world space
  double half_angle = 0.0;  // radians: every direction of the region lies within it
};

// `positions` and `normals`: the G-buffer's position+coverage and shading-normal targets.
std::vector<bool> lights_reaching_surfaces(const Image& positions, const Image& normals, const glm::dvec3& eye,
                                           const std::vector<LightCone>& lights);

}  // namespace pem
