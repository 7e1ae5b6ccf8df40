#include "shading/material_model.hpp"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>

#include "shading/split_sum_table.hpp"

namespace pem {

Glossiness glossiness_from_roughness(double perceptual_roughness) {
  const double r = std::clamp(perceptual_roughness, 0.0, 1.0);
  const double a2 = r * r * r * r;
  return Glossiness{std::clamp(1.0 - a2 / (kGgxFitScale + kGgxFitOffset * a2), 0.0, 1.0)};
}

namespace {

// Linear interpolation position between the table's nodes i/31.
struct NodeSpan {
  int first;
  double toward_next;
};

NodeSpan node_span(double x) {
  const double at = std::clamp(x, 0.0, 1.0) * (kSplitSumNodes - 1);
  const int first = std::min(int(at), kSplitSumNodes - 2);
  return {first, at - first};
}

}  // namespace

glm::dvec2 specular_albedo_terms(double perceptual_roughness, double n_dot_v) {
  const NodeSpan r = node_span(perceptual_roughness), v = node_span(n_dot_v);
  const auto node = [](int j, int i) {
    const SplitSumEntry& e = kSplitSumTable[j][i];
    return glm::dvec2(e.scale, e.bias);
  };
  const glm::dvec2 low = glm::mix(node(r.first, v.first), node(r.first, v.first + 1), v.toward_next);
  const glm::dvec2 high = glm::mix(node(r.first + 1, v.first), node(r.first + 1, v.first + 1), v.toward_next);
  return glm::mix(low, high, r.toward_next);
}

double diffuse_under_fresnel(double n_dot_v) {
  const NodeSpan v = node_span(n_dot_v);
  return glm::mix(double(kDiffuseUnderFresnel[v.first]), double(kDiffuseUnderFresnel[v.first + 1]), v.toward_next);
}

MaterialTerms metallic_roughness_terms(const glm::dvec3& base_color, double metallic, double perceptual_roughness,
                                       double n_dot_v) {
  const glm::dvec3 c = glm::clamp(base_color, 0.0, 1.0);
  const double m = std::clamp(metallic, 0.0, 1.0);
  const glm::dvec3 f0 = glm::mix(glm::dvec3(kDielectricF0), c, m);
  const glm::dvec2 ab = specular_albedo_terms(perceptual_roughness, n_dot_v);
  MaterialTerms t;
  t.diffuse = c * ((1.0 - m) * diffuse_under_fresnel(n_dot_v));
  t.specular = glm::max(f0 * ab.x + ab.y, glm::dvec3(0.0));
  t.glossiness = glossiness_from_roughness(perceptual_roughness);
  return t;
}

}  // namespace pem
