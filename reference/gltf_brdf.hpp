#pragma once
// The BRDF of glTF 2.0's metallic-roughness material (the specification's Appendix B):
// Lambert diffuse and GGX specular with α = roughness², height-correlated Smith visibility,
// Schlick's Fresnel on v·h; fresnel_mix over a dielectric with F0 = 0.04, mixed with the
// metal (F0 = baseColor) by metallic. What the tracer integrates for materials without an
// override; the PEM renderer approximates it with its own lobes (docs/materials.md).
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/units.hpp"

namespace pem::reference {

struct GltfSurface {
  glm::dvec3 base_color{1.0};
  double metallic = 1.0;
  double roughness = 1.0;            // perceptual, in [0, 1]; α = roughness²
  Direction normal{0.0, 0.0, 1.0};   // the shading normal (normal map applied)
  // fresnel_mix dims the diffuse by 1 − F(v·h) per direction; averaged, by that factor's
  // cosine-weighted mean at the view, as the renderer's diffuse weight is
  // (ReferenceModel::GltfAveragedDiffuse).
  bool averaged_diffuse = false;
};

// The least α: below roughness 0.01 the lobe stays this wide, about 1e-4 rad, which reads a
// probe as its mirror direction does; the estimator samples it like any other lobe.
inline constexpr double kGgxMirrorAlpha = 1e-4;

// f(v, l) · max(n·l, 0) per RGB channel; v and l point away from the surface. 0 where
// either lies below the shading normal's horizon.
glm::dvec3 gltf_brdf_cos(const GltfSurface& s, const Direction& v, const Direction& l);

// The parts of the BRDF apart, for tests: GGX's D, the height-correlated visibility
// V = G₂ / (4 |n·l| |n·v|), and Schlick's Fresnel.
double ggx_distribution(double alpha, double n_dot_h);
double smith_visibility(double alpha, double n_dot_v, double n_dot_l);
glm::dvec3 schlick_fresnel(const glm::dvec3& f0, double v_dot_h);

// Sampling the specular lobe by its visible normals (Heitz 2018, "Sampling the GGX
// Distribution of Visible Normals"): l = reflect(−v, h), density D_v(h) / (4 v·h) =
// G₁(v) D(h) / (4 n·v) per steradian of l.
struct BrdfSample {
  Direction direction{0.0};
  double pdf = 0.0;  // 0: no valid direction (below the horizon)
};
BrdfSample sample_ggx_visible(double alpha, const Direction& n, const Direction& v, const glm::dvec2& xi);
double ggx_visible_pdf(double alpha, const Direction& n, const Direction& v, const Direction& l);

// The cosine-weighted hemisphere about n, for the diffuse part.
BrdfSample sample_cosine(const Direction& n, const glm::dvec2& xi);
double cosine_pdf(const Direction& n, const Direction& l);

}  // namespace pem::reference
