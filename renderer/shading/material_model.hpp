#pragma once
// How glTF metallic-roughness maps onto the method: two terms, each a PEM lookup.
//   diffuse:  weight baseColor · (1 − metallic) · D(n·v), at g = 0 (the Lambert level);
//   specular: weight F0 · A + B, F0 = mix(0.04, baseColor, metallic), at g = g(roughness),
// where (A, B) is the split-sum directional albedo of glTF's GGX with Schlick's Fresnel and
// D the share of the diffuse that fresnel_mix leaves under the specular layer, both from
// tables computed for this BRDF (shading/split_sum_table.hpp), and g(roughness) matches the
// lobe's half-energy angle to GGX's (docs/materials.md: within 1.7 % for roughness 0.05–1).
// Emission adds unlit. shaders/material_model.glsl is the GPU twin of these functions.
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/units.hpp"

namespace pem {

// The lobe exponent whose cos^s lobe has GGX's half-energy angle at normal incidence:
// s = kGgxFitScale / alpha^2 + kGgxFitOffset, alpha = roughness^2 (bench_material_fit).
inline constexpr double kGgxFitScale = 0.33515;
inline constexpr double kGgxFitOffset = 0.29380;
// Dielectric reflectance at normal incidence (index of refraction 1.5).
inline constexpr double kDielectricF0 = 0.04;

// g = 1 − 1/s, written as 1 − alpha²/(scale + offset·alpha²) so roughness 0 gives the mirror
// without a division by zero; clamped to [0, 1] (roughness ≳ 0.83 is Lambertian).
Glossiness glossiness_from_roughness(double perceptual_roughness);

// (A, B) with specular albedo = F0 · A + B, for n·v in [0, 1]; bilinear between the nodes.
glm::dvec2 specular_albedo_terms(double perceptual_roughness, double n_dot_v);

// ∫ (1 − F(v·h)) cos/π over the hemisphere, F Schlick's with F0 = 0.04; linear between nodes.
double diffuse_under_fresnel(double n_dot_v);

struct MaterialTerms {
  glm::dvec3 diffuse{0.0};   // weight of the g = 0 lookup
  glm::dvec3 specular{0.0};  // weight of the lookup at `glossiness`
  Glossiness glossiness{0.0};
};

// The two terms of a metallic-roughness surface point (inputs clamped to [0, 1]).
MaterialTerms metallic_roughness_terms(const glm::dvec3& base_color, double metallic, double perceptual_roughness,
                                       double n_dot_v);

}  // namespace pem
