// Light culling on the device: which lights reach the visible surfaces, in all and per
// tile, and that skipping what a tile does not need leaves the frame as it was.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "frame/camera.hpp"
#include "frame/gbuffer_pass.hpp"
#include "frame/gpu_mesh.hpp"
#include "frame/light_culling.hpp"
#include "frame/lit_shading_pass.hpp"
#include "frame/shadow_pass.hpp"
#include "gpu_test.hpp"
#include "lighting/probe_lighting.hpp"
#include "probe/light_spread.hpp"
#include "test_inputs.hpp"
#include "test_scenes.hpp"

namespace {

using pem::testing::GpuTest;

// A ground square of half-size 4 at y = 0 and, optionally, a unit cube on it: the ground
// faces up and the cube's sides four ways, so a light low in the sky reaches some tiles and
// not others; over the ground alone, lights well under the horizon reach nothing.
pem::Scene ground_and_cube(bool cube = true) {
  pem::Scene s;
  pem::testing::add_quad(s, {-4, 0, 4}, {4, 0, 4}, {4, 0, -4}, {-4, 0, -4}, {0, 1, 0});
  if (!cube) return pem::testing::finish_scene(std::move(s));
  pem::testing::add_quad(s, {-0.5f, 1, 0.5f}, {0.5f, 1, 0.5f}, {0.5f, 1, -0.5f}, {-0.5f, 1, -0.5f}, {0, 1, 0});
  pem::testing::add_quad(s, {-0.5f, 0, 0.5f}, {0.5f, 0, 0.5f}, {0.5f, 1, 0.5f}, {-0.5f, 1, 0.5f}, {0, 0, 1});
  pem::testing::add_quad(s, {0.5f, 0, -0.5f}, {-0.5f, 0, -0.5f}, {-0.5f, 1, -0.5f}, {0.5f, 1, -0.5f}, {0, 0, -1});
  pem::testing::add_quad(s, {0.5f, 0, 0.5f}, {0.5f, 0, -0.5f}, {0.5f, 1, -0.5f}, {0.5f, 1, 0.5f}, {1, 0, 0});
  pem::testing::add_quad(s, {-0.5f, 0, -0.5f}, {-0.5f, 0, 0.5f}, {-0.5f, 1, 0.5f}, {-0.5f, 1, -0.5f}, {-1, 0, 0});
  return pem::testing::finish_scene(std::move(s));
}

struct CulledFrame {
  pem::GBuffer gbuffer;
  pem::CameraBasis basis;
  pem::ProbeLighting lighting;
  std::vector<pem::LightCone> cones;
};

CulledFrame make_culled_frame(pem::gpu::Context& ctx, const pem::Scene& scene, pem::SurfaceInputs inputs,
                              const pem::Camera& camera, uint32_t size, uint32_t lights) {
  auto mesh = pem::upload_mesh(ctx, scene);
  EXPECT_TRUE(mesh.ok()) << mesh.error().message;
  auto pass = pem::GBufferPass::create(ctx);
  EXPECT_TRUE(pass.ok()) << pass.error().message;
  auto basis = pem::make_camera_basis(camera, size, size);
  EXPECT_TRUE(basis.ok()) << basis.error().message;
  auto gbuffer = pass->render(*mesh, *basis, inputs);
  EXPECT_TRUE(gbuffer.ok()) << gbuffer.error().message;
  pem::ProbeLightingParams params;
  params.lights = lights;
  params.pem.base_width = 64;
  auto lighting = pem::build_probe_lighting(ctx, pem::testing::smooth_probe(256), params);
  EXPECT_TRUE(lighting.ok()) << lighting.error().message;
  std::vector<pem::LightCone> cones = pem::light_cones(lighting->lights.lights, 64);
  return {std::move(*gbuffer), *basis, std::move(*lighting), std::move(cones)};
}

// `n` cones of half-angle `half` (radians) spread evenly over the sphere (a Fibonacci
// lattice): some well under the ground's horizon, some above it.
std::vector<pem::LightCone> spread_cones(uint32_t n, double half) {
  std::vector<pem::LightCone> cones;
  for (uint32_t i = 0; i < n; ++i) {
    const double y = 1.0 - (2.0 * i + 1.0) / n, radius = std::sqrt(1.0 - y * y);
    const double phi = 2.39996322972865332 * i;
    cones.push_back({glm::vec3(float(radius * std::cos(phi)), float(y), float(radius * std::sin(phi))),
                     float(-std::sin(half))});
  }
  return cones;
}

// How far inside light k's cone pixel i's normal or mirror direction lies (> 0: inside),
// in double, from the G-buffer on the host.
double reach_margin(const pem::Image& positions, const pem::Image& normals, const glm::dvec3& eye, size_t i,
                    const pem::LightCone& c) {
  const float* p = positions.pixels.data() + i * 4;
  const float* nf = normals.pixels.data() + i * 4;
  const glm::dvec3 n = glm::normalize(glm::dvec3(nf[0], nf[1], nf[2]));
  const glm::dvec3 r = glm::reflect(glm::normalize(glm::dvec3(p[0], p[1], p[2]) - eye), n);
  const glm::dvec3 l(c.toward_light);
  return std::max(glm::dot(n, l), glm::dot(r, l)) - double(c.min_dot);
}

TEST_F(GpuTest, ALightReachesTheFrameWhereItsConeHoldsSomePixelsNormalOrMirrorDirection) {
  auto& ctx = gpu();
  CulledFrame s = make_culled_frame(ctx, ground_and_cube(), pem::SurfaceInputs::BaseColour,
                                    {{0, 6, 0.01}, {0, 0, 0}, {0, 1, 0}, 60}, 64, 8);
  s.cones = spread_cones(64, 0.1);
  auto tiles = pem::lights_reaching_surfaces(ctx, s.gbuffer, s.basis, pem::Degrees{0.0}, s.cones);
  ASSERT_TRUE(tiles.ok()) << tiles.error().message;
  ASSERT_EQ(tiles->reaches.size(), s.cones.size());
  auto positions = pem::download_target(s.gbuffer.targets.colors[0]);
  auto normals = pem::download_target(s.gbuffer.targets.colors[1]);
  ASSERT_TRUE(positions.ok() && normals.ok());
  size_t reaching = 0;
  for (size_t k = 0; k < s.cones.size(); ++k) {
    double best = -1e9;
    for (size_t i = 0; i < size_t(64) * 64; ++i)
      if (positions->pixels[i * 4 + 3] != 0.0f)
        best = std::max(best, reach_margin(*positions, *normals, s.basis.position, i, s.cones[k]));
    // Float rounding may decide a pixel on the cone's very edge either way.
    if (std::abs(best) > 1e-5) {
      EXPECT_EQ(tiles->reaches[k], best > 0.0) << "light " << k << ", margin " << best;
    }
    reaching += tiles->reaches[k] ? 1 : 0;
  }
  // Both kinds occur: the sky above reaches the ground, the sky well below reaches nothing.
  EXPECT_GT(reaching, 0u);
  EXPECT_LT(reaching, s.cones.size());
}

TEST_F(GpuTest, ATileMaskSkipsLightsItsPixelsCannotTakeEnergyFromAndTheFrameIsTheSame) {
  auto& ctx = gpu();
  for (const pem::SurfaceInputs inputs : {pem::SurfaceInputs::BaseColour, pem::SurfaceInputs::MetallicRoughness}) {
    CulledFrame s = make_culled_frame(ctx, ground_and_cube(), inputs, {{3, 4, 5}, {0, 0.5, 0}, {0, 1, 0}, 50}, 96, 32);
    auto tiles = pem::lights_reaching_surfaces(ctx, s.gbuffer, s.basis, pem::Degrees{0.0}, s.cones);
    ASSERT_TRUE(tiles.ok()) << tiles.error().message;
    std::vector<uint32_t> every(s.cones.size());
    std::iota(every.begin(), every.end(), 0u);
    ASSERT_TRUE(pem::name_frame_lights(*tiles, every).ok());
    // Some covered tile must skip some light, or the comparison below shows nothing.
    const uint32_t words = uint32_t((s.cones.size() + 31) / 32), tiles_x = 12;
    auto mask = tiles->buffer.download_as<uint32_t>(2 + s.cones.size() + size_t(tiles_x) * 12 * words);
    ASSERT_TRUE(mask.ok()) << mask.error().message;
    size_t tiles_that_skip = 0;
    for (size_t t = 0; t < size_t(tiles_x) * 12; ++t) {
      size_t needed = 0;
      for (size_t k = 0; k < s.cones.size(); ++k) needed += (*mask)[2 + s.cones.size() + t * words + k / 32] >> (k % 32) & 1u;
      tiles_that_skip += needed > 0 && needed < s.cones.size() ? 1 : 0;
    }
    EXPECT_GT(tiles_that_skip, 0u);

    std::vector<glm::dvec3> toward;
    for (const auto& l : s.lighting.lights.lights) toward.push_back(l.direction);
    auto mesh = pem::upload_mesh(ctx, ground_and_cube());
    ASSERT_TRUE(mesh.ok());
    auto maps = pem::render_shadow_maps(ctx, *mesh, toward, 256, inputs);
    ASSERT_TRUE(maps.ok()) << maps.error().message;
    maps->spread = pem::radiance_weighted_spreads(pem::testing::smooth_probe(256), s.lighting.lights.lights);
    pem::ShadingOptions shading;
    shading.inputs = inputs;
    shading.glossiness = pem::Glossiness{0.6};
    const pem::Image probe = pem::testing::smooth_probe(256);
    auto culled = pem::shade_lit(ctx, s.gbuffer, s.basis, probe, s.lighting, *maps, shading, nullptr, &tiles->buffer);
    auto whole = pem::shade_lit(ctx, s.gbuffer, s.basis, probe, s.lighting, *maps, shading);
    ASSERT_TRUE(culled.ok()) << culled.error().message;
    ASSERT_TRUE(whole.ok()) << whole.error().message;
    double lit = 0.0;
    for (size_t i = 0; i < whole->pixels.size(); ++i) {
      EXPECT_EQ(culled->pixels[i], whole->pixels[i]) << "value " << i;
      lit += whole->pixels[i];
    }
    EXPECT_GT(lit, 0.0);
  }
}

TEST_F(GpuTest, TheFramesLightsMustBeAnAscendingSubsetOfTheCulledSet) {
  auto& ctx = gpu();
  const CulledFrame s = make_culled_frame(ctx, ground_and_cube(false), pem::SurfaceInputs::BaseColour,
                                          {{0, 6, 0.01}, {0, 0, 0}, {0, 1, 0}, 60}, 16, 8);
  auto tiles = pem::lights_reaching_surfaces(ctx, s.gbuffer, s.basis, pem::Degrees{0.0}, s.cones);
  ASSERT_TRUE(tiles.ok()) << tiles.error().message;
  EXPECT_EQ(pem::name_frame_lights(*tiles, {2, 1}).error().code, pem::ErrorCode::Internal);
  EXPECT_EQ(pem::name_frame_lights(*tiles, {0, 8}).error().code, pem::ErrorCode::Internal);
  EXPECT_TRUE(pem::name_frame_lights(*tiles, {0, 3, 7}).ok());
}

}  // namespace
