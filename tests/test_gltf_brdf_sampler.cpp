// The tracer's estimator for the glTF BRDF (reference/brdf_estimator.hpp: GGX's visible
// normals, Heitz 2018, and the cosine, combined with the environment's samples by MIS) is
// unbiased: under a probe with one bright patch it gives what sampling the environment
// alone gives (rough lobes) and what a quadrature over GGX's normals gives (near-mirror
// lobes, where the environment's samples alone almost never land), within the standard
// errors of independent scrambles.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "env_sampler.hpp"
#include "gltf_brdf.hpp"
#include "probe/equirect.hpp"
#include "random.hpp"
#include "sample_sequence.hpp"
#include "test_furnace.hpp"

namespace {

using pem::Direction;
using pem::reference::GltfSurface;
using pem::testing::Estimate;
using pem::testing::Furnace;
using pem::testing::metal;
using pem::testing::view_at;

constexpr double kPi = std::numbers::pi;

// A dim, coloured gradient and a 6 × 4-texel patch 100 times brighter whose corner lies
// next to the mirror direction of the view at n·v = 0.9, so a near-mirror lobe straddles
// its edge there and sees only the gradient at n·v = 0.4.
pem::Image patch_probe() {
  pem::Image probe = pem::Image::make(256, 128, 3);
  for (uint32_t y = 0; y < probe.height; ++y)
    for (uint32_t x = 0; x < probe.width; ++x) {
      const Direction d = pem::uv_to_direction({(x + 0.5) / probe.width, (y + 0.5) / probe.height});
      float* p = probe.at(x, y);
      p[0] = float(0.3 + 0.1 * d.x);
      p[1] = float(0.3 + 0.2 * d.y);
      p[2] = float(0.3 + 0.1 * d.z);
    }
  const Direction v = view_at(0.9);
  const glm::dvec2 uv = pem::direction_to_uv(Direction{-v.x, -v.y, v.z});
  const auto cx = uint32_t(uv.x * probe.width), cy = uint32_t(uv.y * probe.height);
  for (uint32_t y = cy - 2; y < cy + 2; ++y)
    for (uint32_t x = cx - 1; x < cx + 5; ++x) {
      float* p = probe.at(x, y);
      p[0] = 30.0f;
      p[1] = 20.0f;
      p[2] = 10.0f;
    }
  return probe;
}

// ∫ L f cos from the environment's samples alone, each weighted by its density; nothing
// occludes the upper hemisphere and f is 0 below it.
glm::dvec3 environment_only(const Furnace& f, const GltfSurface& s, const Direction& v, uint32_t samples,
                            uint64_t seed) {
  pem::reference::Pcg32 rng(seed, 0, 1);
  const pem::reference::SobolSequence2D points(rng.next(), rng.next());
  glm::dvec3 sum(0.0);
  for (uint32_t i = 0; i < samples; ++i) {
    const pem::reference::EnvironmentSample es = pem::reference::sample_environment(f.env, points.point(i));
    if (es.pdf > 0.0) sum += es.radiance * pem::reference::gltf_brdf_cos(s, v, es.direction) / es.pdf;
  }
  return sum / double(samples);
}

// ∫ L f cos for a metal by a midpoint sum over n × n cells of GGX's normal distribution,
// h drawn by inverting D · (n·h) (not the visible normals), l = reflect(−v, h), each cell
// weighted by the inverse of that density of l, D (n·h) / (4 v·h).
glm::dvec3 lobe_quadrature(const Furnace& f, const GltfSurface& s, const Direction& v, int n) {
  const double alpha = std::max(s.roughness * s.roughness, pem::reference::kGgxMirrorAlpha), a2 = alpha * alpha;
  glm::dvec3 sum(0.0);
  for (int i = 0; i < n; ++i) {
    const double u = (i + 0.5) / n;
    const double c2 = (1.0 - u) / (1.0 + (a2 - 1.0) * u), c = std::sqrt(c2), sn = std::sqrt(std::max(0.0, 1.0 - c2));
    for (int j = 0; j < n; ++j) {
      const double phi = (j + 0.5) / n * 2.0 * kPi;
      const Direction h{sn * std::cos(phi), sn * std::sin(phi), c};
      const double v_dot_h = glm::dot(v, h);
      if (!(v_dot_h > 0.0)) continue;
      const Direction l = glm::normalize(2.0 * v_dot_h * h - v);
      if (!(l.z > 0.0)) continue;
      const double density = pem::reference::ggx_distribution(alpha, c) * c / (4.0 * v_dot_h);
      sum += pem::reference::environment_radiance(f.env, l) * pem::reference::gltf_brdf_cos(s, v, l) / density;
    }
  }
  return sum / (double(n) * n);
}

constexpr uint32_t kSamples = 1024, kReplicates = 16;
constexpr double kStandardErrors = 4.0;

TEST(GltfBrdfSampler, MisMatchesEnvironmentSamplingAloneForRoughLobes) {
  const Furnace f(patch_probe());
  double worst = 0.0;  // in standard errors
  const GltfSurface surfaces[] = {
      metal(0.3), metal(0.6), metal(1.0),
      GltfSurface{{0.8, 0.5, 0.2}, 0.0, 0.3, {0, 0, 1}},  // the cosine and the lobe mixed
      GltfSurface{{0.8, 0.5, 0.2}, 0.0, 1.0, {0, 0, 1}},
      GltfSurface{{0.9, 0.6, 0.3}, 0.5, 0.5, {0, 0, 1}},
  };
  for (const GltfSurface& s : surfaces)
    for (double mu : {0.9, 0.4}) {
      const Direction v = view_at(mu);
      const Estimate mis = f.estimate(s, v, kSamples, kReplicates);
      const Estimate env = pem::testing::replicate(
          kReplicates, [&](uint64_t seed) { return environment_only(f, s, v, 4 * kSamples, seed); });
      for (int c = 0; c < 3; ++c) {
        const double se = std::hypot(mis.standard_error[c], env.standard_error[c]);
        worst = std::max(worst, std::abs(mis.mean[c] - env.mean[c]) / se);
        EXPECT_NEAR(mis.mean[c], env.mean[c], kStandardErrors * se)
            << "metallic " << s.metallic << " roughness " << s.roughness << " mu " << mu << " channel " << c;
      }
    }
  std::printf("MIS against the environment alone: worst %.2f standard errors\n", worst);
}

TEST(GltfBrdfSampler, MisMatchesAQuadratureOverTheNormalsForNearMirrorLobes) {
  const Furnace f(patch_probe());
  double worst = 0.0;  // relative
  for (double roughness : {0.02, 0.05, 0.1, 0.2})
    for (double mu : {0.9, 0.4}) {
      const Direction v = view_at(mu);
      const GltfSurface s = metal(roughness);
      const Estimate mis = f.estimate(s, v, kSamples, kReplicates);
      // The quadrature's own error, from halving its cells in each dimension.
      const glm::dvec3 fine = lobe_quadrature(f, s, v, 1024), coarse = lobe_quadrature(f, s, v, 512);
      for (int c = 0; c < 3; ++c) {
        const double bound = kStandardErrors * mis.standard_error[c] + 2.0 * std::abs(fine[c] - coarse[c]);
        worst = std::max(worst, std::abs(mis.mean[c] - fine[c]) / fine[c]);
        EXPECT_NEAR(mis.mean[c], fine[c], bound) << "roughness " << roughness << " mu " << mu << " channel " << c;
      }
    }
  std::printf("MIS against the quadrature: worst %.2e relative\n", worst);
}

}  // namespace
