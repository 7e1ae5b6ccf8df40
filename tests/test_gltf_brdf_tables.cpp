// The tracer's glTF BRDF, estimated by the tracer's own sampling (visible normals, cosine
// and the environment, by MIS) in a white furnace, against the directional albedos two
// other renderers publish for the same model: GGX with α = roughness², the height-correlated
// Smith visibility, Schlick's Fresnel on v·h.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "gltf_brdf.hpp"
#include "shading/material_model.hpp"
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

// Blender Cycles' table_ggx_E, E(μ, r) = ∫ f cos with F = 1 (Kulla & Conty 2017's E, the
// input of Cycles' multiple-scattering compensation): blender/blender
// intern/cycles/scene/shader.tables at 09cf4924cc65e989ffde4965b87302c0ec431c96, written by
// intern/cycles/app/cycles_precompute.cpp: row y is μ = y/31, column x is r = x/31 (α = r²),
// 2²³ Sobol samples of Cycles' GGX sampler each, printed to six digits.
struct CyclesEntry {
  int y, x;
  double e;
};
constexpr CyclesEntry kCyclesGgxE[] = {
    {3, 3, 0.994519},  {3, 8, 0.892271},  {3, 16, 0.893246},  {3, 23, 0.853766},  {3, 31, 0.765057},
    {9, 3, 0.999406},  {9, 8, 0.966203},  {9, 16, 0.831539},  {9, 23, 0.730264},  {9, 31, 0.566939},
    {16, 3, 0.999786}, {16, 8, 0.987348}, {16, 16, 0.847421}, {16, 23, 0.666934}, {16, 31, 0.443841},
    {22, 3, 0.999867}, {22, 8, 0.992336}, {22, 16, 0.873371}, {22, 23, 0.644547}, {22, 31, 0.376017},
    {28, 3, 0.999901}, {28, 8, 0.994452}, {28, 16, 0.895172}, {28, 23, 0.638020}, {28, 31, 0.326796},
    {31, 3, 0.999911}, {31, 8, 0.995072}, {31, 16, 0.903873}, {31, 23, 0.638454}, {31, 31, 0.306853},
};

// three.js's split-sum DFG LUT: mrdoob/three.js src/renderers/shaders/DFGLUTData.js at
// 17021301b9124ed32534a7e11f3a68ca2e55f0f6, 32 × 32 half floats (scale, bias) at texel
// centres μ = (y + ½)/32, r = (x + ½)/32, each from 4096 Hammersley samples of GGX's D with
// V_SmithGGXCorrelated: scale = ∫ (1 − Fc) f/F cos, bias = ∫ Fc f/F cos, Fc = (1 − v·h)⁵, so a
// metal of base colour c reflects c · scale + bias. The words as the file has them.
struct DfgTexel {
  int y, x;
  uint16_t scale, bias;
};
constexpr DfgTexel kThreeDfg[] = {
    {3, 3, 0x3720, 0x385f},  {3, 7, 0x3805, 0x3675},  {3, 15, 0x39f1, 0x30a1},  {3, 23, 0x3a52, 0x2ada},
    {3, 31, 0x39d5, 0x2611}, {9, 3, 0x3a9f, 0x317b},  {9, 7, 0x3a8d, 0x310c},   {9, 15, 0x3a30, 0x2c89},
    {9, 23, 0x39a9, 0x2638}, {9, 31, 0x3883, 0x20a8}, {15, 3, 0x3bb4, 0x28b2},  {15, 7, 0x3ba0, 0x28d1},
    {15, 15, 0x3ab9, 0x26a6}, {15, 23, 0x395a, 0x210b}, {15, 31, 0x3779, 0x1b1b}, {22, 3, 0x3bfb, 0x18da},
    {22, 7, 0x3bf0, 0x1a20}, {22, 15, 0x3b26, 0x1c96}, {22, 23, 0x3935, 0x1921}, {22, 31, 0x3644, 0x13b3},
    {28, 3, 0x3c00, 0x0145}, {28, 7, 0x3bf8, 0x0478}, {28, 15, 0x3b57, 0x0e69}, {28, 23, 0x392f, 0x0eac},
    {28, 31, 0x3585, 0x0a62}, {31, 3, 0x3c00, 0x0003}, {31, 7, 0x3bfa, 0x0050}, {31, 15, 0x3b67, 0x0303},
    {31, 23, 0x3931, 0x0502}, {31, 31, 0x3537, 0x0347},
};

// An IEEE binary16 word (non-negative, finite) as a double, exactly.
double half_to_double(uint16_t h) {
  const int exponent = (h >> 10) & 0x1f, mantissa = h & 0x3ff;
  return exponent == 0 ? std::ldexp(mantissa, -24) : std::ldexp(mantissa | 0x400, exponent - 25);
}

double texel_mu(const DfgTexel& t) { return (t.y + 0.5) / 32.0; }
double texel_roughness(const DfgTexel& t) { return (t.x + 0.5) / 32.0; }

// How far the LUT's terms may lie from the exact integrals (MetalScaleAndBiasAreThreeJsDfgLut).
double scale_precision(double mu) { return mu < 0.2 ? 0.005 : 0.001; }
constexpr double kBiasPrecision = 3e-4;

// Independent scrambles per point; their spread is the estimate's standard error.
constexpr uint32_t kSamples = 4096, kReplicates = 16;

Estimate furnace_albedo(const Furnace& f, const GltfSurface& s, double mu) {
  return f.estimate(s, view_at(mu), kSamples, kReplicates);
}

// The worst |tracer − table| over a test's points, and the largest share of its bound used.
struct Worst {
  double deviation = 0.0, of_bound = 0.0;
  void add(double got, double expected, double bound) {
    deviation = std::max(deviation, std::abs(got - expected));
    of_bound = std::max(of_bound, std::abs(got - expected) / bound);
  }
  void report(const char* what) const {
    std::printf("%s: max |tracer - table| = %.5f, %.0f%% of its bound\n", what, deviation, 100.0 * of_bound);
  }
};

TEST(GltfBrdfTables, WhiteMetalAlbedoIsCyclesGgxE) {
  // Cycles' table holds 1 − ln 2 = 0.306853 to all six digits at r = μ = 1, the closed form
  // there, and 0.999911 at μ = 1, r = 0.1, where E rounds to 1.000000: it is good to 1e-4.
  const Furnace f(pem::Image::make(64, 32, 3, 1.0f));
  Worst worst;
  for (const CyclesEntry& c : kCyclesGgxE) {
    const double mu = c.y / 31.0, roughness = c.x / 31.0;
    const Estimate e = furnace_albedo(f, metal(roughness), mu);
    const double bound = 2e-4 + 4.0 * e.standard_error.x;
    worst.add(e.mean.x, c.e, bound);
    EXPECT_NEAR(e.mean.x, c.e, bound) << "mu " << mu << " roughness " << roughness;
  }
  worst.report("Cycles table_ggx_E");
}

TEST(GltfBrdfTables, MetalScaleAndBiasAreThreeJsDfgLut) {
  // A white metal reflects scale + bias, a black one (F = (1 − v·h)⁵) the bias alone. The
  // half floats round by at most 2.4e-4 below 1, but the LUT's 4096 samples per texel cost
  // more: against converged quadratures of the same closed form (done apart) its scale is
  // off by up to 0.0044 at μ = 0.11 and 0.0008 at μ ≥ 0.3, its bias by at most 2.2e-4.
  const Furnace f(pem::Image::make(64, 32, 3, 1.0f));
  Worst worst_scale, worst_bias;
  for (const DfgTexel& t : kThreeDfg) {
    const double mu = texel_mu(t), roughness = texel_roughness(t);
    const double scale = half_to_double(t.scale), bias = half_to_double(t.bias);
    const Estimate white = furnace_albedo(f, metal(roughness, 1.0), mu);
    const Estimate black = furnace_albedo(f, metal(roughness, 0.0), mu);
    const double scale_bound =
        scale_precision(mu) + 4.0 * std::hypot(white.standard_error.x, black.standard_error.x);
    const double bias_bound = kBiasPrecision + 4.0 * black.standard_error.x;
    worst_scale.add(white.mean.x - black.mean.x, scale, scale_bound);
    worst_bias.add(black.mean.x, bias, bias_bound);
    EXPECT_NEAR(white.mean.x - black.mean.x, scale, scale_bound) << "mu " << mu << " roughness " << roughness;
    EXPECT_NEAR(black.mean.x, bias, bias_bound) << "mu " << mu << " roughness " << roughness;
  }
  worst_scale.report("three.js DFG scale");
  worst_bias.report("three.js DFG bias");
}

// ∫ (1 − F(v·h)) cos/π over the hemisphere, F = 0.04 + 0.96 (1 − v·h)⁵: the diffuse layer
// under glTF's fresnel_mix, which does not depend on roughness. A midpoint sum in (cos θ, φ)
// of a smooth integrand.
double diffuse_under_fresnel(double mu) {
  const Direction v = view_at(mu);
  const int n = 400;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double c = (i + 0.5) / n, s = std::sqrt(1.0 - c * c);
    for (int j = 0; j < n; ++j) {
      const double phi = (j + 0.5) / n * 2.0 * kPi;
      const Direction l{s * std::cos(phi), s * std::sin(phi), c};
      const double v_dot_h = std::sqrt(0.5 * (1.0 + v.x * l.x + v.y * l.y + v.z * l.z));
      sum += (1.0 - (0.04 + 0.96 * std::pow(1.0 - v_dot_h, 5.0))) * c / kPi;
    }
  }
  return sum * 2.0 * kPi / (double(n) * n);
}

TEST(GltfBrdfTables, WhiteDielectricIsItsDiffuseUnderFresnelPlusTheLutsSpecular) {
  // The dielectric's specular layer reflects 0.04 · scale + bias (F0 = 0.04); the diffuse
  // layer under it keeps 1 − F(v·h) of the half vector between v and each l, so at grazing
  // views, where the specular reflects most, the sum exceeds 1 (1.50 at μ = 0.11, r = 0.11):
  // glTF's model does not conserve energy there, the tracer integrates it as it stands.
  const Furnace f(pem::Image::make(64, 32, 3, 1.0f));
  Worst worst;
  double most = 0.0;
  for (const DfgTexel& t : kThreeDfg) {
    const double mu = texel_mu(t), roughness = texel_roughness(t);
    const double expected = diffuse_under_fresnel(mu) + 0.04 * half_to_double(t.scale) + half_to_double(t.bias);
    const Estimate e = furnace_albedo(f, GltfSurface{glm::dvec3(1.0), 0.0, roughness, {0, 0, 1}}, mu);
    const double bound = 0.04 * scale_precision(mu) + kBiasPrecision + 4.0 * e.standard_error.x;
    worst.add(e.mean.x, expected, bound);
    most = std::max(most, e.mean.x);
    EXPECT_NEAR(e.mean.x, expected, bound) << "mu " << mu << " roughness " << roughness;
  }
  worst.report("white dielectric, diffuse + three.js specular");
  std::printf("white dielectric: albedo up to %.4f\n", most);
}

TEST(GltfBrdfTables, NoMetalAndNoDielectricSpecularLayerReflectsMoreThanItReceives) {
  // Drawn by its visible normals, each direction of the specular lobe carries F G₂/G₁ of a
  // white furnace's light (D cancels against the density), at most 1 wherever F ≤ 1: for any
  // metal (F0 = base colour) and for the dielectric's specular layer (F0 = 0.04), so their
  // albedo E, the mean of those weights, never exceeds 1. Checked sample by sample, which
  // the MIS estimate's noise (rare environment samples in the lobe's tails) would blur.
  const pem::reference::SobolSequence2D points(1, 2);
  const GltfSurface black_dielectric{glm::dvec3(0.0), 0.0, 0.0, {0, 0, 1}};
  for (double mu : {0.02, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0})
    for (double roughness : {0.0, 0.02, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0}) {
      const Direction v = view_at(mu);
      const double alpha = std::max(roughness * roughness, pem::reference::kGgxMirrorAlpha);
      GltfSurface dielectric = black_dielectric;
      dielectric.roughness = roughness;
      for (uint32_t i = 0; i < 256; ++i) {
        const auto bs = pem::reference::sample_ggx_visible(alpha, {0, 0, 1}, v, points.point(i));
        if (!(bs.pdf > 0.0)) continue;
        ASSERT_LE(pem::reference::gltf_brdf_cos(metal(roughness), v, bs.direction).x / bs.pdf, 1.0 + 1e-12)
            << "mu " << mu << " roughness " << roughness;
        ASSERT_LE(pem::reference::gltf_brdf_cos(dielectric, v, bs.direction).x / bs.pdf, 1.0 + 1e-12)
            << "mu " << mu << " roughness " << roughness;
      }
    }
}

// The renderer's weights (renderer/shading/split_sum_table.cpp, made by
// scripts/make_split_sum_table.py): the specular terms' sum is Cycles' E, the terms apart
// three.js's LUT, each within the table's own precision plus the renderer's quadrature
// (1e-4) and its bilinear interpolation between 32 × 32 nodes; the diffuse's share under
// Fresnel is the midpoint sum above.
constexpr double kRendererTablePrecision = 1e-3;

TEST(RendererSplitSum, SpecularAlbedoIsCyclesGgxE) {
  Worst worst;
  for (const CyclesEntry& c : kCyclesGgxE) {
    const double mu = c.y / 31.0, roughness = c.x / 31.0;
    const glm::dvec2 ab = pem::specular_albedo_terms(roughness, mu);
    worst.add(ab.x + ab.y, c.e, 1e-4 + kRendererTablePrecision);
    EXPECT_NEAR(ab.x + ab.y, c.e, 1e-4 + kRendererTablePrecision) << "mu " << mu << " roughness " << roughness;
  }
  worst.report("renderer split sum against Cycles E");
}

TEST(RendererSplitSum, SpecularTermsAreThreeJsDfgLut) {
  Worst worst_scale, worst_bias;
  for (const DfgTexel& t : kThreeDfg) {
    const double mu = texel_mu(t), roughness = texel_roughness(t);
    const glm::dvec2 ab = pem::specular_albedo_terms(roughness, mu);
    const double scale_bound = scale_precision(mu) + kRendererTablePrecision;
    const double bias_bound = kBiasPrecision + kRendererTablePrecision;
    worst_scale.add(ab.x, half_to_double(t.scale), scale_bound);
    worst_bias.add(ab.y, half_to_double(t.bias), bias_bound);
    EXPECT_NEAR(ab.x, half_to_double(t.scale), scale_bound) << "mu " << mu << " roughness " << roughness;
    EXPECT_NEAR(ab.y, half_to_double(t.bias), bias_bound) << "mu " << mu << " roughness " << roughness;
  }
  worst_scale.report("renderer split sum scale against three.js");
  worst_bias.report("renderer split sum bias against three.js");
}

TEST(RendererSplitSum, DiffuseShareIsTheQuadratureOfOneMinusFresnel) {
  for (double mu : {0.02, 0.11, 0.3, 0.5, 0.77, 1.0})
    EXPECT_NEAR(pem::diffuse_under_fresnel(mu), diffuse_under_fresnel(mu), 5e-4) << "mu " << mu;
}

}  // namespace
