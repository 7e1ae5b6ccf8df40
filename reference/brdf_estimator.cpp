#include "brdf_estimator.hpp"

#include <algorithm>

#include <glm/geometric.hpp>

#include "lobe.hpp"
#include "sample_sequence.hpp"

namespace pem::reference {
namespace {

bool black(const glm::dvec3& c) { return !(c.x > 0.0 || c.y > 0.0 || c.z > 0.0); }

double mean(const glm::dvec3& c) { return (c.x + c.y + c.z) / 3.0; }

}  // namespace

double specular_sampling_share(const GltfSurface& s) {
  // The Fresnel weight at normal incidence against the diffuse albedo left under it.
  const double specular = mean(glm::mix(glm::dvec3(0.04), s.base_color, s.metallic));
  const double diffuse = mean(s.base_color) * (1.0 - s.metallic) * 0.96;
  if (!(diffuse > 0.0)) return 1.0;
  return std::clamp(specular / (specular + diffuse), 0.1, 0.9);
}

glm::dvec3 brdf_integral(const Lighting& lighting, const SurfacePoint& point, const GltfSurface& surface,
                         const Direction& view, uint32_t samples, Pcg32& rng) {
  const EnvironmentSampler& env = *lighting.environment;
  const double alpha = std::max(surface.roughness * surface.roughness, kGgxMirrorAlpha);
  const double share = specular_sampling_share(surface);
  const Direction& n = surface.normal;
  const auto brdf_pdf = [&](const Direction& l) {
    return share * ggx_visible_pdf(alpha, n, view, l) + (1.0 - share) * cosine_pdf(n, l);
  };
  const auto visible = [&](const Direction& l) { return !lighting.geometry->occluded(point.position, l); };
  const bool env_sampling = env.total_weight > 0.0;
  // The third uniform picks the BRDF strategy; one scrambled sequence per strategy.
  const SobolSequence2D brdf_points(rng.next(), rng.next()), env_points(rng.next(), rng.next());
  glm::dvec3 sum(0.0);
  for (uint32_t i = 0; i < samples; ++i) {
    glm::dvec2 xi = brdf_points.point(i);
    // Stratified choice: the first uniform, rescaled, drives the chosen strategy.
    const bool specular = xi.x < share;
    xi.x = specular ? xi.x / share : (xi.x - share) / (1.0 - share);
    xi.x = std::min(xi.x, std::nextafter(1.0, 0.0));
    const BrdfSample bs = specular ? sample_ggx_visible(alpha, n, view, xi) : sample_cosine(n, xi);
    if (bs.pdf > 0.0) {
      const double pdf = brdf_pdf(bs.direction);
      const glm::dvec3 f = gltf_brdf_cos(surface, view, bs.direction);
      if (pdf > 0.0 && !black(f)) {
        const EnvironmentLookup seen = environment_lookup(env, bs.direction);
        const double w = env_sampling ? power_heuristic(pdf, seen.pdf) : 1.0;
        if (w > 0.0 && !black(seen.radiance) && visible(bs.direction)) sum += seen.radiance * f * (w / pdf);
      }
    }
    if (!env_sampling) continue;
    const EnvironmentSample es = sample_environment(env, env_points.point(i));
    if (!(es.pdf > 0.0) || black(es.radiance)) continue;
    const glm::dvec3 f = gltf_brdf_cos(surface, view, es.direction);
    if (black(f)) continue;
    const double w = power_heuristic(es.pdf, brdf_pdf(es.direction));
    if (w > 0.0 && visible(es.direction)) sum += es.radiance * f * (w / es.pdf);
  }
  return sum / double(samples);
}

}  // namespace pem::reference
