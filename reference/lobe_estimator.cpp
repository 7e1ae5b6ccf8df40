#include "lobe_estimator.hpp"

#include "lobe.hpp"
#include "sample_sequence.hpp"

namespace pem::reference {
namespace {

bool black(const glm::dvec3& c) { return !(c.x > 0.0 || c.y > 0.0 || c.z > 0.0); }

bool visible(const Lighting& lighting, const SurfacePoint& point, const Direction& d) {
  return !lighting.geometry->occluded(point.position, d);
}

}  // namespace

glm::dvec3 lobe_integral(const Lighting& lighting, const SurfacePoint& point, const WeightedLobe& lobe,
                         uint32_t samples, Pcg32& rng) {
  const EnvironmentSampler& env = *lighting.environment;
  if (lobe.glossiness >= 1.0) {
    const glm::dvec3 l = environment_radiance(env, lobe.reflected);
    return black(l) || !visible(lighting, point, lobe.reflected) ? glm::dvec3(0.0) : l;
  }
  const Lobe shape = glossy_lobe(lobe.normal, lobe.reflected, lobe.glossiness);
  const bool env_sampling = env.total_weight > 0.0;
  // One scrambled sequence per strategy: each is stratified on its own.
  const SobolSequence2D lobe_points(rng.next(), rng.next()), env_points(rng.next(), rng.next());
  glm::dvec3 sum(0.0);
  for (uint32_t i = 0; i < samples; ++i) {
    // The lobe's own density cancels its value: the estimate is L · V · weight.
    const LobeSample ls = sample_lobe(shape, lobe_points.point(i));
    const EnvironmentLookup seen = environment_lookup(env, ls.direction);
    const double w_lobe = env_sampling ? power_heuristic(ls.pdf, seen.pdf) : 1.0;
    if (w_lobe > 0.0 && !black(seen.radiance) && visible(lighting, point, ls.direction)) sum += seen.radiance * w_lobe;
    if (!env_sampling) continue;
    const EnvironmentSample es = sample_environment(env, env_points.point(i));
    if (!(es.pdf > 0.0)) continue;
    const double value = lobe_pdf(shape, es.direction);
    if (!(value > 0.0) || black(es.radiance)) continue;
    // (value / pdf) × the power heuristic pdf² / (pdf² + value²) = r / (1 + r²), r = value / pdf,
    // written so that an overflowing r gives 0, not Inf × 0.
    const double r = value / es.pdf;
    const double weight = 1.0 / (1.0 / r + r);
    if (weight > 0.0 && visible(lighting, point, es.direction)) sum += es.radiance * weight;
  }
  return sum / double(samples);
}

}  // namespace pem::reference
