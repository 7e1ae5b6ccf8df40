#include <cmath>
#include <numbers>
#include <vector>
#include <utility>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "frame/camera.hpp"
#include "frame/depth_bounds.hpp"
#include "frame/gbuffer_pass.hpp"
#include "frame/gpu_mesh.hpp"
#include "frame/lit_shading_pass.hpp"
#include "frame/shadow_pass.hpp"
#include "gpu_test.hpp"
#include "test_inputs.hpp"
#include "lighting/probe_lighting.hpp"
#include "probe/equirect.hpp"
#include "probe/light_spread.hpp"
#include "test_lit_frame.hpp"
#include "test_scenes.hpp"

namespace {

using pem::testing::add_quad;
using pem::testing::GpuTest;

// A ground square of half-size 4 at y = 0 and, optionally, a unit sphere resting on it.
pem::Scene ground_and_sphere(bool sphere, float scale) {
  pem::Scene s;
  add_quad(s, {-4, 0, 4}, {4, 0, 4}, {4, 0, -4}, {-4, 0, -4}, {0, 1, 0});
  if (sphere) {
    const uint32_t rings = 32, segments = 64, base = uint32_t(s.positions.size());
    for (uint32_t r = 0; r <= rings; ++r)
      for (uint32_t k = 0; k <= segments; ++k) {
        const double theta = std::numbers::pi * r / rings, phi = 2 * std::numbers::pi * k / segments;
        const glm::vec3 n(float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)),
                          float(std::sin(theta) * std::sin(phi)));
        s.positions.push_back(n + glm::vec3(0, 1, 0));
        s.normals.push_back(n);
      }
    for (uint32_t r = 0; r < rings; ++r)
      for (uint32_t k = 0; k < segments; ++k) {
        const uint32_t i = base + r * (segments + 1) + k, j = i + segments + 1;
        for (uint32_t v : {i, j, i + 1, i + 1, j, j + 1}) s.indices.push_back(v);
      }
  }
  for (auto& p : s.positions) p *= scale;
  return pem::testing::finish_scene(std::move(s));
}

struct Lit {
  pem::Image frame, position;
  pem::CameraBasis basis;
};

Lit render_lit(pem::gpu::Context& ctx, const pem::Scene& scene, const pem::Image& probe, const pem::Camera& camera,
               uint32_t lights) {
  auto lit = pem::testing::render_with_shadow_maps(ctx, scene, probe, camera, lights);
  return {lit.frame, *pem::download_target(lit.gbuffer.targets.colors[0]), lit.basis};
}

TEST_F(GpuTest, SphereShadowOnThePlaneFallsWhereTheGeometrySays) {
  // Low enough that the shadow reaches past the sphere's own outline seen from above.
  const glm::dvec3 sun = glm::normalize(glm::dvec3(1, 0.6, 0.3));
  const auto lit = render_lit(gpu(), ground_and_sphere(true, 1.0f), pem::testing::sun_probe(256, sun),
                              {{0, 9, 0.01}, {0, 0, 0}, {0, 1, 0}, 60}, 16);
  // Where the ray from the sphere's centre away from the sun meets the ground.
  const glm::dvec3 centre(0, 1, 0);
  const glm::dvec3 shadow = centre - sun * (centre.y / sun.y);
  const glm::dvec3 lit_point = centre + glm::dvec3(sun.x, 0, sun.z) * 2.5 - glm::dvec3(0, 1, 0);
  double in_shadow = -1, in_sun = -1, best_shadow = 1e9, best_sun = 1e9;
  for (uint32_t y = 0; y < 64; ++y)
    for (uint32_t x = 0; x < 64; ++x) {
      const float* p = lit.position.at(x, y);
      if (p[3] == 0.0f || std::abs(p[1]) > 1e-3f) continue;  // ground pixels only
      const glm::dvec3 q(p[0], p[1], p[2]);
      if (glm::length(q - shadow) < best_shadow) {
        best_shadow = glm::length(q - shadow);
        in_shadow = lit.frame.at(x, y)[0];
      }
      if (glm::length(q - lit_point) < best_sun) {
        best_sun = glm::length(q - lit_point);
        in_sun = lit.frame.at(x, y)[0];
      }
    }
  ASSERT_LT(best_shadow, 0.2);
  ASSERT_LT(best_sun, 0.2);
  // The sun carries nearly all the power: its shadow keeps only sky light.
  EXPECT_LT(in_shadow, 0.05 * in_sun) << in_shadow << " vs " << in_sun;
}

TEST_F(GpuTest, UnoccludedGroundIsFullyLitWithoutAcneAtEveryScale) {
  const glm::dvec3 sun = glm::normalize(glm::dvec3(0.3, 1, 0.2));
  for (float scale : {1e-3f, 1.0f, 1e3f}) {
    const auto lit = render_lit(gpu(), ground_and_sphere(false, scale), pem::testing::sun_probe(256, sun),
                                {{0, 6.0 * scale, 1e-2 * scale}, {0, 0, 0}, {0, 1, 0}, 50}, 8);
    double lo = 1e30, hi = 0;
    for (uint32_t y = 0; y < 64; ++y)
      for (uint32_t x = 0; x < 64; ++x) {
        if (lit.frame.at(x, y)[3] == 0.0f) continue;
        lo = std::min(lo, double(lit.frame.at(x, y)[0]));
        hi = std::max(hi, double(lit.frame.at(x, y)[0]));
      }
    // A flat Lambert plane under a distant probe is uniform; a shadowed texel would drop
    // to the sky's level, two orders of magnitude below.
    EXPECT_GT(lo, 0.98 * hi) << "scale " << scale;
  }
}

TEST_F(GpuTest, BlackProbeGivesBlackFiniteShading) {
  const auto probe = pem::Image::make(64, 32, 3, 0.0f);
  const auto lit = render_lit(gpu(), ground_and_sphere(true, 1.0f), probe, {{0, 3, 6}, {0, 1, 0}, {0, 1, 0}, 50}, 4);
  for (float v : lit.frame.pixels) ASSERT_TRUE(std::isfinite(v));
  EXPECT_EQ(lit.frame.at(32, 40)[0], 0.0f);
}

// A ground square at y = 0 and above it, at y = 1, a square whose left half (x < 0) is an
// opaque texel and whose right half is a transparent one, under `mode`.
pem::Scene ground_under_half_transparent_square(pem::AlphaMode mode) {
  pem::Scene s;
  add_quad(s, {-2, 0, 2}, {2, 0, 2}, {2, 0, -2}, {-2, 0, -2}, {0, 1, 0});
  add_quad(s, {-1, 1, 1}, {1, 1, 1}, {1, 1, -1}, {-1, 1, -1}, {0, 1, 0});
  s = pem::testing::finish_scene(std::move(s));
  for (size_t i = 4; i < 8; ++i) s.uv0[i] = {s.positions[i].x > 0 ? 1.0f : 0.0f, 0.0f};
  s.uv1 = s.uv0;
  s.textures = {pem::testing::half_transparent_texture()};
  s.materials.resize(2);
  s.materials[1].alpha_mode = mode;
  s.materials[1].base_color_texture.texture = 0;
  s.primitives = {{0, 6, 0}, {6, 6, 1}};
  return s;
}

std::vector<float> map_depths(const pem::ShadowMaps& maps, size_t map) {
  const size_t texels = size_t(maps.size) * maps.size;
  std::vector<float> depths(texels);
  const auto offset = VkDeviceSize(map % maps.maps_per_buffer) * texels * sizeof(float);
  EXPECT_TRUE(maps.depths[map / maps.maps_per_buffer].download(std::as_writable_bytes(std::span(depths)), offset).ok());
  return depths;
}

// The depth map `map` holds where the light's ray through world point `p` is first blocked.
float map_depth_at(const pem::ShadowMaps& maps, size_t map, const glm::dvec3& p) {
  const pem::ShadowFrame& f = maps.frames[map];
  const glm::dvec3 d = p - f.origin;
  const double u = 0.5 * (glm::dot(d, f.right) / f.half_width + 1), v = 0.5 * (glm::dot(d, f.up) / f.half_height + 1);
  const auto x = uint32_t(u * maps.size), y = uint32_t(v * maps.size);
  return map_depths(maps, map)[size_t(y) * maps.size + x];
}

pem::ShadowMaps maps_of(pem::gpu::Context& ctx, const pem::Scene& scene, const std::vector<glm::dvec3>& toward,
                        pem::SurfaceInputs inputs, uint32_t size = 64) {
  auto mesh = pem::upload_mesh(ctx, scene);
  EXPECT_TRUE(mesh.ok()) << mesh.error().message;
  auto maps = pem::render_shadow_maps(ctx, *mesh, toward, size, inputs, /*depth_bounds=*/true);
  EXPECT_TRUE(maps.ok()) << maps.error().message;
  return std::move(*maps);
}

TEST_F(GpuTest, AlphaCutOutTexelsCastNoShadowWithTheMaterialsInputs) {
  const auto maps = maps_of(gpu(), ground_under_half_transparent_square(pem::AlphaMode::Mask), {{0, 1, 0}},
                            pem::SurfaceInputs::MetallicRoughness);
  const float under_opaque = map_depth_at(maps, 0, {-0.5, 0, 0.3}), under_clear = map_depth_at(maps, 0, {0.5, 0, 0.3});
  // The map spans the scene's height: the square at y = 1 is nearer the light than the ground.
  EXPECT_LT(under_opaque, 0.1f);
  EXPECT_GT(under_clear, 0.9f);
  EXPECT_LT(under_clear, 1.0f);
}

TEST_F(GpuTest, UnderAMaterialOverrideEveryTexelCastsAShadow) {
  const auto maps = maps_of(gpu(), ground_under_half_transparent_square(pem::AlphaMode::Mask), {{0, 1, 0}},
                            pem::SurfaceInputs::BaseColour);
  EXPECT_LT(map_depth_at(maps, 0, {-0.5, 0, 0.3}), 0.1f);
  EXPECT_LT(map_depth_at(maps, 0, {0.5, 0, 0.3}), 0.1f);
}

// Opaque scenes take the depth-only pipeline, scenes that may cut out the fragment stage:
// where nothing is cut out (a mask material whose alpha is 1 everywhere) both write the same maps.
TEST_F(GpuTest, DepthOnlyMapsEqualTheCutOutPipelinesWhereNothingIsCutOut) {
  const std::vector<glm::dvec3> toward{glm::normalize(glm::dvec3(0.3, 1, 0.2)), glm::normalize(glm::dvec3(-1, 0.4, 0.5))};
  auto scene = ground_and_sphere(true, 1.0f);
  const auto opaque = maps_of(gpu(), scene, toward, pem::SurfaceInputs::MetallicRoughness);
  scene.materials[0].alpha_mode = pem::AlphaMode::Mask;
  const auto masked = maps_of(gpu(), scene, toward, pem::SurfaceInputs::MetallicRoughness);
  for (size_t i = 0; i < toward.size(); ++i) {
    const auto a = map_depths(opaque, i), b = map_depths(masked, i);
    size_t blocked = 0;
    for (float d : a) blocked += d < 1.0f;
    EXPECT_GT(blocked, a.size() / 10) << "map " << i;
    EXPECT_EQ(a, b) << "map " << i;
  }
}

// Maps are rendered many to a submission: each must be the map its light gets alone.
TEST_F(GpuTest, EveryMapOfABatchedSubmissionEqualsTheMapRenderedAlone) {
  std::vector<glm::dvec3> toward;
  for (int i = 0; i < 70; ++i) {
    const double phi = 0.37 * i, y = 0.2 + 0.8 * i / 70.0;
    toward.push_back(glm::normalize(glm::dvec3(std::cos(phi), y, std::sin(phi))));
  }
  const auto scene = ground_and_sphere(true, 1.0f);
  const auto all = maps_of(gpu(), scene, toward, pem::SurfaceInputs::BaseColour, 32);
  ASSERT_EQ(all.frames.size(), toward.size());
  for (size_t i : {size_t(0), size_t(63), size_t(64), size_t(69)}) {
    const auto alone = maps_of(gpu(), scene, {toward[i]}, pem::SurfaceInputs::BaseColour, 32);
    EXPECT_EQ(map_depths(all, i), map_depths(alone, 0)) << "map " << i;
  }
}

// Each texel of a map's depth pyramid bounds every depth of its block: within its plane's
// deviations, between its least and greatest depth (those exact), also for a map size
// that does not halve evenly; and on a tilted plane (the ground seen aslant) the plane
// fits, so its deviations are near zero.
TEST_F(GpuTest, EveryDepthPyramidTexelBoundsTheDepthsOfItsBlock) {
  const std::vector<glm::dvec3> toward{glm::normalize(glm::dvec3(0.3, 1, 0.2)), glm::normalize(glm::dvec3(-1, 0.4, 0.5)),
                                       glm::normalize(glm::dvec3(0.2, 0.3, -1))};
  const uint32_t size = 100;
  const auto maps = maps_of(gpu(), ground_and_sphere(true, 0.3f), toward, pem::SurfaceInputs::BaseColour, size);
  ASSERT_EQ(maps.bounds.size(), maps.depths.size());
  const pem::DepthBoundsLayout layout = pem::depth_bounds_layout(size);
  ASSERT_EQ(layout.first_level, 3u);
  ASSERT_EQ(layout.levels, 7u);  // 13, 7, 4, 2, 1 texels a side
  for (size_t m = 0; m < toward.size(); ++m) {
    const auto depths = map_depths(maps, m);
    std::vector<pem::DepthPlane> pyramid(layout.pyramid_texels);
    const auto offset = VkDeviceSize(m % maps.maps_per_buffer) * layout.pyramid_texels * sizeof(pem::DepthPlane);
    ASSERT_TRUE(maps.bounds[m / maps.maps_per_buffer].download(std::as_writable_bytes(std::span(pyramid)), offset).ok());
    size_t covered_blocks = 0, flat_blocks = 0;
    for (uint32_t k = layout.first_level; k <= layout.levels; ++k) {
      const uint32_t n = layout.level[k].y, block = 1u << k;
      for (uint32_t y = 0; y < n; ++y)
        for (uint32_t x = 0; x < n; ++x) {
          const pem::DepthPlane b = pyramid[layout.level[k].x + y * n + x];
          const glm::dvec2 centre(x * block + 0.5 * (block - 1), y * block + 0.5 * (block - 1));
          float lo = 2.0f, hi = -1.0f;
          for (uint32_t v = y * block; v < std::min((y + 1) * block, size); ++v)
            for (uint32_t u = x * block; u < std::min((x + 1) * block, size); ++u) {
              const float d = depths[size_t(v) * size + u];
              lo = std::min(lo, d);
              hi = std::max(hi, d);
              const double fit = b.plane.x + b.plane.y * (u - centre.x) + b.plane.z * (v - centre.y);
              ASSERT_GE(d, fit - b.spread.x - 1e-6) << "map " << m << " level " << k << " texel " << u << "," << v;
              ASSERT_LE(d, fit + b.spread.y + 1e-6) << "map " << m << " level " << k << " texel " << u << "," << v;
            }
          ASSERT_EQ(b.plane.w, lo) << "map " << m << " level " << k;
          ASSERT_EQ(b.spread.z, hi) << "map " << m << " level " << k;
          if (k == layout.first_level && hi < 1.0f) {
            ++covered_blocks;
            flat_blocks += b.spread.x + b.spread.y < 1e-4f;
          }
        }
    }
    // The sphere is small: most of the covered first-level blocks see the ground alone.
    EXPECT_GT(2 * flat_blocks, covered_blocks) << "map " << m;
    EXPECT_GT(covered_blocks, 10u) << "map " << m;
  }
}

// Skipping the filter where the depth bounds decide it is exact: soft shadows (lights with
// spread, both material inputs) shade the same frame with and without the pyramids.
TEST_F(GpuTest, SoftShadowsShadedWithDepthBoundsEqualTheFilterAtEveryReceiver) {
  auto& ctx = gpu();
  const pem::Scene scene = ground_and_sphere(true, 1.0f);
  const pem::Image probe = pem::testing::sun_probe(256, glm::normalize(glm::dvec3(1, 0.6, 0.3)));
  auto mesh = pem::upload_mesh(ctx, scene);
  ASSERT_TRUE(mesh.ok()) << mesh.error().message;
  auto pass = pem::GBufferPass::create(ctx);
  ASSERT_TRUE(pass.ok()) << pass.error().message;
  auto basis = pem::make_camera_basis({{4, 5, 6}, {0, 0.5, 0}, {0, 1, 0}, 50}, 128, 128);
  ASSERT_TRUE(basis.ok()) << basis.error().message;
  pem::ProbeLightingParams params;
  params.lights = 16;
  params.pem.base_width = 64;
  auto lighting = pem::build_probe_lighting(ctx, probe, params);
  ASSERT_TRUE(lighting.ok()) << lighting.error().message;
  std::vector<glm::dvec3> toward;
  for (const auto& l : lighting->lights.lights) toward.push_back(l.direction);
  for (const pem::SurfaceInputs inputs : {pem::SurfaceInputs::BaseColour, pem::SurfaceInputs::MetallicRoughness}) {
    auto gbuffer = pass->render(*mesh, *basis, inputs);
    ASSERT_TRUE(gbuffer.ok()) << gbuffer.error().message;
    auto maps = pem::render_shadow_maps(ctx, *mesh, toward, 256, inputs, /*depth_bounds=*/true);
    ASSERT_TRUE(maps.ok()) << maps.error().message;
    maps->spread = pem::radiance_weighted_spreads(probe, lighting->lights.lights);
    pem::ShadingOptions shading;
    shading.inputs = inputs;
    shading.glossiness = pem::Glossiness{0.3};
    auto decided = pem::shade_lit(ctx, *gbuffer, *basis, probe, *lighting, *maps, shading);
    shading.depth_bounds = false;
    auto filtered = pem::shade_lit(ctx, *gbuffer, *basis, probe, *lighting, *maps, shading);
    ASSERT_TRUE(decided.ok()) << decided.error().message;
    ASSERT_TRUE(filtered.ok()) << filtered.error().message;
    // The sun's shadow is in the frame, so lit, shadowed and penumbra receivers all occur.
    float darkest = 1e30f, brightest = 0.0f;
    for (size_t i = 0; i < filtered->pixels.size(); i += 4)
      if (filtered->pixels[i + 3] > 0.0f) {
        darkest = std::min(darkest, filtered->pixels[i]);
        brightest = std::max(brightest, filtered->pixels[i]);
      }
    EXPECT_LT(darkest, 0.2f * brightest);
    EXPECT_EQ(decided->pixels, filtered->pixels) << "inputs " << int(inputs);
  }
}

}  // namespace
