#include "shading/material_model.hpp"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>

namespace pem {

Glossiness glossiness_from_roughness(double perceptual_roughness) {
  const double r = std::clamp(perceptual_roughness, 0.0, 1.0);
  const double a2 = r * r * r * r;
  return Glossiness{std::clamp(1.0 - a2 / (kGgxFitScale + kGgxFitOffset * a2), 0.0, 1.0)};
}

glm::dvec2 specular_albedo_terms(double perceptual_roughness, double n_dot_v) {
  const double r = std::clamp(perceptual_roughness, 0.0, 1.0);
  const double nv = std::clamp(n_dot_v, 0.0, 1.0);
  const double c0[4] = {-1.0, -0.0275, -0.572, 0.022};
  const double c1[4] = {1.0, 0.0425, 1.04, -0.04};
  double q[4];
  for (int i = 0; i < 4; ++i) q[i] = r * c0[i] + c1[i];
  const double a004 = std::min(q[0] * q[0], std::exp2(-9.28 * nv)) * q[0] + q[1];
  return {-1.04 * a004 + q[2], 1.04 * a004 + q[3]};
}

MaterialTerms metallic_roughness_terms(const glm::dvec3& base_color, double metallic, double perceptual_roughness,
                                       double n_dot_v) {
  const glm::dvec3 c = glm::clamp(base_color, 0.0, 1.0);
  const double m = std::clamp(metallic, 0.0, 1.0);
  const glm::dvec3 f0 = glm::mix(glm::dvec3(kDielectricF0), c, m);
  const glm::dvec2 ab = specular_albedo_terms(perceptual_roughness, n_dot_v);
  MaterialTerms t;
  t.diffuse = c * (1.0 - m);
  t.specular = glm::max(f0 * ab.x + ab.y, glm::dvec3(0.0));
  t.glossiness = glossiness_from_roughness(perceptual_roughness);
  return t;
}

}  // namespace pem
