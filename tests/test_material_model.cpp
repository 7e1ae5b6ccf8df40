#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "frame/gbuffer_pass.hpp"
#include "frame/lit_shading_pass.hpp"
#include "frame/shadow_pass.hpp"
#include "gpu_test.hpp"
#include "test_scenes.hpp"
#include "lighting/probe_lighting.hpp"
#include "pem/pem_stack.hpp"
#include "shading/material_model.hpp"

namespace {

using pem::testing::GpuTest;

// The angle holding half the energy (f cos) of GGX's reflection lobe at normal incidence,
// with the height-correlated Smith masking, by a fine midpoint sum.
double ggx_half_energy_angle(double perceptual_roughness) {
  const double a2 = std::pow(perceptual_roughness, 4);
  const int n = 100000;
  std::vector<double> cumulative(n + 1, 0.0);
  for (int i = 0; i < n; ++i) {
    const double theta = (i + 0.5) / n * std::numbers::pi / 2, c = std::cos(theta), s = std::sin(theta);
    const double ch = std::cos(theta / 2);  // the half vector sits halfway to the normal
    const double d = a2 / (std::numbers::pi * std::pow(ch * ch * (a2 - 1) + 1, 2));
    const double lambda = (-1 + std::sqrt(1 + a2 * s * s / (c * c))) / 2;
    cumulative[size_t(i) + 1] = cumulative[size_t(i)] + d / (1 + lambda) * s;
  }
  for (int i = 0; i < n; ++i)
    if (cumulative[size_t(i) + 1] >= 0.5 * cumulative[size_t(n)]) return (i + 0.5) / n * std::numbers::pi / 2;
  return std::numbers::pi / 2;
}

// The same for the normalised cos^s lobe: 1 - cos^(s+1) = 1/2.
double lobe_half_energy_angle(pem::Glossiness g) {
  const double s = 1.0 / (1.0 - g.value);
  return std::acos(std::pow(0.5, 1.0 / (s + 1.0)));
}

TEST(MaterialModel, RoughnessZeroIsTheMirrorAndRoughnessOneIsLambertian) {
  EXPECT_EQ(pem::glossiness_from_roughness(0.0).value, 1.0);
  EXPECT_EQ(pem::glossiness_from_roughness(1.0).value, 0.0);
  EXPECT_EQ(pem::glossiness_from_roughness(-3.0).value, 1.0);
  EXPECT_EQ(pem::glossiness_from_roughness(7.0).value, 0.0);
}

TEST(MaterialModel, GlossinessFallsMonotonicallyWithRoughness) {
  double previous = 1.0;
  for (int i = 0; i <= 1000; ++i) {
    const double g = pem::glossiness_from_roughness(i / 1000.0).value;
    EXPECT_LE(g, previous) << "roughness " << i / 1000.0;
    EXPECT_GE(g, 0.0);
    previous = g;
  }
}

TEST(MaterialModel, LobeHalfEnergyAngleMatchesGgxWithinTwoPercent) {
  // Above roughness ~0.83 GGX is wider than the Lambert lobe and g clamps to 0.
  for (double r = 0.05; r <= 0.8001; r += 0.05) {
    const double ggx = ggx_half_energy_angle(r);
    const double lobe = lobe_half_energy_angle(pem::glossiness_from_roughness(r));
    EXPECT_NEAR(lobe / ggx, 1.0, 0.02) << "roughness " << r;
  }
}

TEST(MaterialModel, SmoothMetalReflectsItsBaseColourAtNormalIncidence) {
  const auto t = pem::metallic_roughness_terms({1.0, 0.5, 0.25}, 1.0, 0.0, 1.0);
  EXPECT_EQ(t.diffuse, glm::dvec3(0.0));
  EXPECT_NEAR(t.specular.x, 1.0, 0.01);
  EXPECT_NEAR(t.specular.y, 0.5, 0.01);
  EXPECT_NEAR(t.specular.z, 0.25, 0.01);
  EXPECT_EQ(t.glossiness.value, 1.0);
}

// fresnel_mix leaves the diffuse what the specular layer does not reflect: F ≥ 0.04 in every
// direction, and only a little more seen head-on.
TEST(MaterialModel, DielectricKeepsItsDiffuseColourUnderFourPercentSpecular) {
  const auto t = pem::metallic_roughness_terms({0.8, 0.6, 0.4}, 0.0, 0.0, 1.0);
  const double share = t.diffuse.x / 0.8;
  EXPECT_NEAR(t.diffuse.y, 0.6 * share, 1e-12);
  EXPECT_NEAR(t.diffuse.z, 0.4 * share, 1e-12);
  EXPECT_LE(share, 0.96);
  EXPECT_GT(share, 0.95);
  EXPECT_NEAR(t.specular.x, 0.04, 0.01);
  EXPECT_EQ(t.specular.x, t.specular.z);  // F0 of a dielectric is grey
}

TEST(MaterialModel, FresnelRaisesSmoothSpecularTowardGrazingViews) {
  const auto normal = pem::metallic_roughness_terms({0.5, 0.5, 0.5}, 0.0, 0.1, 1.0);
  const auto grazing = pem::metallic_roughness_terms({0.5, 0.5, 0.5}, 0.0, 0.1, 0.02);
  EXPECT_GT(grazing.specular.x, 5.0 * normal.specular.x);
  EXPECT_LE(grazing.specular.x, 1.0);
}

// A square facing the camera (+Z) at z = 0, one material; camera on +Z looking at it.
pem::Scene facing_square(const pem::Material& material) {
  pem::Scene s;
  const glm::vec3 corners[4] = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  const glm::vec2 uvs[4] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  for (int i = 0; i < 4; ++i) {
    s.positions.push_back(corners[i]);
    s.normals.emplace_back(0, 0, 1);
    s.uv0.push_back(uvs[i]);
    s.tangents.emplace_back(1, 0, 0, 1);
  }
  s.indices = {0, 1, 2, 0, 2, 3};
  s.colors.assign(4, glm::vec4(1));
  s.uv1 = s.uv0;
  s.materials = {material};
  s.primitives = {{0, 6, 0}};
  s.bounds = pem::triangle_bounds(s);
  return s;
}

struct Shaded {
  pem::Image frame, normal;
  pem::CameraBasis camera;
};

// The whole path with the metallic-roughness inputs: G-buffer, lights, shadow maps, shading.
Shaded shade_model(pem::gpu::Context& ctx, const pem::Scene& scene, const pem::Image& probe,
                   uint32_t base_width = 64) {
  auto mesh = pem::upload_mesh(ctx, scene);
  auto pass = pem::GBufferPass::create(ctx);
  auto basis = pem::make_camera_basis({{0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 30}, 32, 32);
  auto gbuffer = pass->render(*mesh, *basis, pem::SurfaceInputs::MetallicRoughness);
  EXPECT_TRUE(gbuffer.ok());
  pem::ProbeLightingParams params;
  params.lights = 8;
  params.pem.base_width = base_width;
  params.pem.min_glossiness = 0.0;
  params.pem.max_glossiness = 1.0;
  auto lighting = pem::build_probe_lighting(ctx, probe, params);
  EXPECT_TRUE(lighting.ok()) << lighting.error().message;
  std::vector<glm::dvec3> toward;
  for (const auto& l : lighting->lights.lights) toward.push_back(l.direction);
  auto maps = pem::render_shadow_maps(ctx, *mesh, toward, 128, pem::SurfaceInputs::MetallicRoughness);
  EXPECT_TRUE(maps.ok()) << maps.error().message;
  pem::ShadingOptions shading;
  shading.inputs = pem::SurfaceInputs::MetallicRoughness;
  shading.background = pem::Background::Transparent;
  auto frame = pem::shade_lit(ctx, *gbuffer, *basis, probe, *lighting, *maps, shading);
  EXPECT_TRUE(frame.ok()) << frame.error().message;
  return {*frame, *pem::download_target(gbuffer->targets.colors[1]), *basis};
}

// Under a constant probe every term's lookups sum to the probe's radiance over the
// hemisphere the square faces, so a pixel is c x (diffuse weight + specular weight).
TEST_F(GpuTest, MetallicRoughnessUnderAConstantProbeIsTheSumOfTheTermWeights) {
  const float c = 2.0f;
  const auto probe = pem::Image::make(64, 32, 3, c);
  pem::Material m;
  m.base_color_factor = {0.8f, 0.5f, 0.2f, 1.0f};
  m.metallic_factor = 0.3f;
  m.roughness_factor = 0.4f;
  const auto shaded = shade_model(gpu(), facing_square(m), probe);
  // The centre pixel looks straight at the square: n . v = 1.
  const float* p = shaded.frame.at(16, 16);
  const auto t = pem::metallic_roughness_terms({0.8, 0.5, 0.2}, 0.3, 0.4, 1.0);
  for (int ch = 0; ch < 3; ++ch) {
    const double expected = c * (t.diffuse[ch] + t.specular[ch]);
    // Regions below the square's horizon are shadowed; their lobes hold little.
    EXPECT_NEAR(p[ch] / expected, 1.0, 0.03) << "channel " << ch;
  }
  EXPECT_EQ(p[3], 1.0f);
}

TEST_F(GpuTest, EmissionAddsToTheLitSurface) {
  const auto probe = pem::Image::make(64, 32, 3, 0.0f);
  pem::Material m;
  m.emissive_factor = {3.0f, 2.0f, 1.0f};
  const auto shaded = shade_model(gpu(), facing_square(m), probe);
  const float* p = shaded.frame.at(16, 16);
  EXPECT_FLOAT_EQ(p[0], 3.0f);
  EXPECT_FLOAT_EQ(p[1], 2.0f);
  EXPECT_FLOAT_EQ(p[2], 1.0f);
}

TEST_F(GpuTest, UnlitMaterialShowsItsBaseColour) {
  const auto probe = pem::Image::make(64, 32, 3, 5.0f);
  pem::Material m;
  m.base_color_factor = {0.25f, 0.5f, 0.75f, 1.0f};
  m.unlit = true;
  const auto shaded = shade_model(gpu(), facing_square(m), probe);
  const float* p = shaded.frame.at(16, 16);
  EXPECT_FLOAT_EQ(p[0], 0.25f);
  EXPECT_FLOAT_EQ(p[1], 0.5f);
  EXPECT_FLOAT_EQ(p[2], 0.75f);
}

TEST_F(GpuTest, AlphaMaskCutsTheSurfaceOutWhereAlphaIsBelowTheCutoff) {
  auto probe = pem::Image::make(64, 32, 3, 1.0f);
  pem::Material m;
  m.alpha_mode = pem::AlphaMode::Mask;
  m.base_color_texture.texture = 0;
  auto scene = facing_square(m);
  scene.textures = {pem::testing::half_transparent_texture()};
  const auto shaded = shade_model(gpu(), scene, probe);
  EXPECT_EQ(shaded.frame.at(8, 16)[3], 1.0f);   // left half: opaque
  EXPECT_EQ(shaded.frame.at(24, 16)[3], 0.0f);  // right half: cut out
}

TEST_F(GpuTest, OpaqueMaterialIgnoresTextureAlpha) {
  auto probe = pem::Image::make(64, 32, 3, 1.0f);
  pem::Material m;
  m.base_color_texture.texture = 0;
  auto scene = facing_square(m);
  scene.textures = {pem::testing::half_transparent_texture()};
  const auto shaded = shade_model(gpu(), scene, probe);
  EXPECT_EQ(shaded.frame.at(24, 16)[3], 1.0f);
}

// A smooth metal square (roughness 0.106: s = 2700, between the mirror level and level 1 at
// base 256) reflecting one very bright texel: the shading pass's near-mirror lookups (the
// mirror level's cloud of taps, docs/pem.md "Near-mirror lookups") are their CPU twin's,
// pem_lookup, times the specular weight. Against the lobe integral itself the 16-tap cloud
// leaves 96 % here (it undersamples a one-texel source's tails; printed, not asserted).
TEST_F(GpuTest, NearMirrorMetalReflectingABrightTexelIsTheCpuLookupTimesItsWeight) {
  auto probe = pem::Image::make(256, 128, 3, 0.1f);
  for (int c = 0; c < 3; ++c) probe.at(192, 63)[c] = 3000.0f;  // just above +Z, toward the camera
  pem::Material m;
  m.metallic_factor = 1.0f;
  m.roughness_factor = 0.106f;
  const auto shaded = shade_model(gpu(), facing_square(m), probe, 256);
  const auto g = pem::glossiness_from_roughness(0.106);
  const pem::TexelRect all{0, 0, 256, 128};
  pem::Light whole;
  whole.rect = all;
  pem::PemBuildParams bp;
  bp.base_width = 256;
  const pem::PemSet cpu = pem::build_pem_set_cpu(probe, {whole}, bp);
  double squared = 0.0, squared_exact = 0.0, sum = 0.0, sum_exact = 0.0;
  int n = 0;
  for (uint32_t y = 0; y < 32; ++y)
    for (uint32_t x = 0; x < 32; ++x) {
      const float* nn = shaded.normal.at(x, y);
      const pem::Direction normal = glm::normalize(glm::dvec3(nn[0], nn[1], nn[2]));
      const pem::Direction d = pem::camera_ray(shaded.camera, x, y);
      const pem::Direction r = d - 2.0 * glm::dot(d, normal) * normal;
      const pem::Direction axis = glm::normalize(normal * (1.0 - g.value) + r * g.value);
      const auto t = pem::metallic_roughness_terms({1, 1, 1}, 1.0, 0.106, -glm::dot(d, normal));
      const double expected = t.specular.x * pem::pem_lookup(cpu.stacks[0], axis, g).x;
      const double exact = t.specular.x * pem::exact_lobe_integral(probe, all, axis, g).x;
      const double got = shaded.frame.at(x, y)[0];
      squared += (got - expected) * (got - expected);
      squared_exact += (got - exact) * (got - exact);
      sum += expected;
      sum_exact += exact;
      ++n;
    }
  const double rel = std::sqrt(squared / n) / (sum / n);
  std::printf("near-mirror metal beside a bright texel: %.4f from the CPU lookups, %.3f from the lobe integral\n", rel,
              std::sqrt(squared_exact / n) / (sum_exact / n));
  EXPECT_LT(rel, 0.01);
}

TEST_F(GpuTest, NormalMapTiltsTheShadingNormalInTangentSpace) {
  auto probe = pem::Image::make(64, 32, 3, 1.0f);
  pem::Material m;
  m.normal_texture.texture = 0;
  pem::Texture t;
  t.width = t.height = 1;
  // Tangent-space (0.6, 0, 0.8): toward the tangent (+X), 36.9 degrees off the normal.
  t.rgba8 = {uint8_t(std::lround((0.6 + 1) / 2 * 255)), 128, uint8_t(std::lround((0.8 + 1) / 2 * 255)), 255};
  auto scene = facing_square(m);
  scene.textures = {t};
  const auto shaded = shade_model(gpu(), scene, probe);
  const float* n = shaded.normal.at(16, 16);
  EXPECT_NEAR(n[0], 0.6, 0.01);
  EXPECT_NEAR(n[1], 0.0, 0.01);
  EXPECT_NEAR(n[2], 0.8, 0.01);
}

}  // namespace
