// The tracer's glTF BRDF (reference/gltf_brdf.hpp, brdf_estimator.hpp) against its own
// closed form: an independent quadrature of it, its integral by hand at roughness 1,
// reciprocity, the mirror limit. test_gltf_brdf_tables.cpp checks it against other
// renderers' published albedos.
#include <cmath>
#include <cstdio>
#include <numbers>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "gltf_brdf.hpp"
#include "shading/material_model.hpp"
#include "random.hpp"
#include "test_furnace.hpp"
#include "test_inputs.hpp"

namespace {

using pem::Direction;
using pem::reference::GltfSurface;
using pem::testing::Furnace;
using pem::testing::metal;
using pem::testing::view_at;

constexpr double kPi = std::numbers::pi;

// ∫ f cos over the hemisphere by a midpoint sum in (cos θ, φ), fine enough for α ≥ 0.2.
glm::dvec3 albedo_by_quadrature(const GltfSurface& s, const Direction& v) {
  const int nt = 1200, np = 720;
  glm::dvec3 sum(0.0);
  for (int i = 0; i < nt; ++i) {
    const double c = (i + 0.5) / nt, sn = std::sqrt(1.0 - c * c);
    for (int j = 0; j < np; ++j) {
      const double phi = (j + 0.5) / np * 2.0 * kPi;
      sum += pem::reference::gltf_brdf_cos(s, v, {sn * std::cos(phi), sn * std::sin(phi), c});
    }
  }
  return sum * (2.0 * kPi / (double(nt) * np));
}

TEST(GltfBrdf, IsReciprocal) {
  pem::reference::Pcg32 rng(5, 0, 0);
  const auto uniform = [&] { return rng.next() / 4294967296.0; };
  for (int k = 0; k < 200; ++k) {
    const auto uniform_dir = [&] {
      const double c = uniform(), phi = 2 * kPi * uniform(), s = std::sqrt(1 - c * c);
      return Direction{s * std::cos(phi), s * std::sin(phi), c};
    };
    const Direction v = uniform_dir(), l = uniform_dir();
    const GltfSurface s{{0.9, 0.5, 0.2}, uniform(), 0.05 + 0.95 * uniform(), {0, 0, 1}};
    const glm::dvec3 a = pem::reference::gltf_brdf_cos(s, v, l) / l.z, b = pem::reference::gltf_brdf_cos(s, l, v) / v.z;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], 1e-9 * std::max(1.0, std::abs(a[c])));
  }
}

// The renderer's split dims the diffuse by its mean share under Fresnel at the view
// (ReferenceModel::GltfAveragedDiffuse) instead of by 1 − F(v·h) per direction; the rest of
// the BRDF is the specification's.
TEST(GltfBrdf, AnAveragedDiffuseSwapsOnlyTheDiffusesFresnelShare) {
  pem::reference::Pcg32 rng(9, 0, 0);
  const auto uniform = [&] { return rng.next() / 4294967296.0; };
  for (int k = 0; k < 200; ++k) {
    const auto upper_dir = [&] {
      const double c = 0.02 + 0.98 * uniform(), phi = 2 * kPi * uniform(), s = std::sqrt(1 - c * c);
      return Direction{s * std::cos(phi), s * std::sin(phi), c};
    };
    const Direction v = upper_dir(), l = upper_dir();
    GltfSurface s{{0.9, 0.5, 0.2}, uniform(), 0.05 + 0.95 * uniform(), {0, 0, 1}};
    const glm::dvec3 per_direction = pem::reference::gltf_brdf_cos(s, v, l);
    s.averaged_diffuse = true;
    const glm::dvec3 averaged = pem::reference::gltf_brdf_cos(s, v, l);
    const double f = pem::reference::schlick_fresnel(glm::dvec3(0.04), glm::dot(v, glm::normalize(v + l))).x;
    const double share_change = pem::diffuse_under_fresnel(v.z) - (1.0 - f);
    const glm::dvec3 change = (1.0 - s.metallic) * s.base_color / kPi * share_change * l.z;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(averaged[c] - per_direction[c], change[c], 1e-12);
  }
}

// The estimator (GGX visible-normal and cosine sampling with the environment's, by MIS)
// against a plain quadrature of the same closed form; the closed form at roughness 1, where
// D = 1/π and V = 1/(2(n·l + n·v)), against its integral by hand, E(μ) = 1 − μ ln(1 + 1/μ)
// (0.307 at normal incidence: rough GGX loses most of its energy, Kulla & Conty 2017);
// a smooth metal keeps nearly all of it; never above 1. (Karis's split-sum fit, the
// renderer's specular_albedo_terms, is 0.45 at roughness 1: it is not this model's DFG.)
TEST(GltfBrdf, WhiteFurnaceAlbedoMatchesQuadratureAndTheClosedFormAndNeverExceedsOne) {
  const Furnace f(pem::Image::make(64, 32, 3, 1.0f));
  for (double roughness : {0.45, 0.7, 1.0})
    for (double mu : {1.0, 0.5, 0.15}) {
      const GltfSurface s = metal(roughness);
      const Direction v = view_at(mu);
      const double quadrature = albedo_by_quadrature(s, v).x;
      const double sampled = f.integral(s, v, 4096).x;
      std::printf("roughness %.2f mu %.2f: E sampled %.4f, quadrature %.4f\n", roughness, mu, sampled, quadrature);
      EXPECT_NEAR(sampled, quadrature, 0.01 * quadrature) << roughness << " " << mu;
      if (roughness == 1.0) {
        EXPECT_NEAR(quadrature, 1.0 - mu * std::log(1.0 + 1.0 / mu), 1e-3) << mu;
      }
      if (roughness < 0.5) {
        EXPECT_GT(quadrature, 0.85) << mu;
      }
      EXPECT_LE(quadrature, 1.0 + 1e-3);
    }
}

// Roughness 0: the visible-normal samples all land on the reflected direction, so the
// metal reads the environment there, as the mirror override does.
TEST(GltfBrdf, SmoothMetalIsTheMirror) {
  const Furnace f(pem::testing::smooth_probe(256));
  for (double mu : {0.9, 0.5, 0.2}) {
    const Direction v = view_at(mu);
    const Direction r{-v.x, -v.y, v.z};
    const glm::dvec3 got = f.integral(metal(0.0), v, 64);
    const glm::dvec3 mirror = pem::reference::environment_radiance(f.env, r);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], mirror[c], 0.01 * mirror[c]) << "mu " << mu;
  }
}

}  // namespace
