#pragma once
// Importance sampling of the environment: a texel is drawn with probability proportional
// to its Rec. 709 luminance × texel solid angle (the weights median cut balances), then a
// point under its bilinear basis function (a tent reaching the neighbouring texel
// centres). So the density follows the bilinear radiance the integrand looks up: a sun of
// one texel, whose interpolated light spreads over its neighbours, is sampled where its
// light is, not only inside its own texel. The density is exact for that procedure.
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/units.hpp"
#include "image/image.hpp"

namespace pem::reference {

struct EnvironmentSampler {
  const Image* probe = nullptr;  // RGB or RGBA, finite, >= 0; must outlive the sampler
  Degrees rotation{0.0};
  double total_weight = 0.0;        // 0 for a black probe: nothing to sample
  std::vector<double> row_cdf;      // H + 1 entries, 0 … 1
  std::vector<double> column_cdf;   // H rows of W + 1 entries, each 0 … 1 (rows without weight stay 0)
  std::vector<double> row_weight;   // H: each row's share of total_weight
};

EnvironmentSampler make_environment_sampler(const Image& probe, Degrees rotation);

// The probe's bilinear radiance seen in world direction `d` (rotation applied).
glm::dvec3 environment_radiance(const EnvironmentSampler& env, const Direction& d);

struct EnvironmentSample {
  Direction direction{0.0};  // world space
  glm::dvec3 radiance{0.0};
  double pdf = 0.0;          // per steradian; 0 where the draw fell on a pole (discard it)
};

// `xi`: two uniforms in [0, 1). Needs total_weight > 0.
EnvironmentSample sample_environment(const EnvironmentSampler& env, const glm::dvec2& xi);

struct EnvironmentLookup {
  glm::dvec3 radiance{0.0};
  double pdf = 0.0;  // the density sample_environment draws the direction with, per steradian
};

// Radiance and density of world direction `d` (drawn by another strategy) at once.
EnvironmentLookup environment_lookup(const EnvironmentSampler& env, const Direction& d);

}  // namespace pem::reference
