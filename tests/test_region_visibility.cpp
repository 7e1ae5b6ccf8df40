// Ray-traced per-region visibility (reference/region_visibility.hpp), its request fields,
// and shade_lit with it in place of the shadow maps.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "embree_scene.hpp"
#include "frame/camera.hpp"
#include "frame/gbuffer_pass.hpp"
#include "frame/gpu_mesh.hpp"
#include "frame/lit_shading_pass.hpp"
#include "frame/shadow_pass.hpp"
#include "gpu_test.hpp"
#include "lighting/probe_lighting.hpp"
#include "probe/equirect.hpp"
#include "probe/median_cut.hpp"
#include "region_visibility.hpp"
#include "render_job.hpp"
#include "render_request.hpp"
#include "render_session.hpp"
#include "surface.hpp"
#include "test_inputs.hpp"
#include "test_lit_frame.hpp"
#include "test_scenes.hpp"

namespace {

using pem::testing::add_quad;
using pem::testing::GpuTest;

pem::Scene finish(pem::Scene s) { return pem::testing::finish_scene(std::move(s)); }

// A unit cube about the origin with flat normals: convex, so no ray that leaves a face
// on its outer side meets the cube again.
pem::Scene cube() {
  pem::Scene s;
  const float h = 0.5f;
  add_quad(s, {h, -h, h}, {h, -h, -h}, {h, h, -h}, {h, h, h}, {1, 0, 0});
  add_quad(s, {-h, -h, -h}, {-h, -h, h}, {-h, h, h}, {-h, h, -h}, {-1, 0, 0});
  add_quad(s, {-h, h, h}, {h, h, h}, {h, h, -h}, {-h, h, -h}, {0, 1, 0});
  add_quad(s, {-h, -h, -h}, {h, -h, -h}, {h, -h, h}, {-h, -h, h}, {0, -1, 0});
  add_quad(s, {-h, -h, h}, {h, -h, h}, {h, h, h}, {-h, h, h}, {0, 0, 1});
  add_quad(s, {h, -h, -h}, {-h, -h, -h}, {-h, h, -h}, {h, h, -h}, {0, 0, -1});
  return finish(s);
}

// A ground of half-size 4 at y = 0 and a square roof of half-size 1 at y = 1 above it.
pem::Scene ground_under_roof() {
  pem::Scene s;
  add_quad(s, {-4, 0, 4}, {4, 0, 4}, {4, 0, -4}, {-4, 0, -4}, {0, 1, 0});
  add_quad(s, {-1, 1, 1}, {1, 1, 1}, {1, 1, -1}, {-1, 1, -1}, {0, 1, 0});
  return finish(s);
}

std::vector<pem::Light> lights_of(const pem::Image& probe, uint32_t n) {
  auto set = pem::median_cut(probe, {n, pem::SplitMethod::MinVariance});
  EXPECT_TRUE(set.ok()) << set.error().message;
  return set.ok() ? set->lights : std::vector<pem::Light>{};
}

struct HostGBuffer {
  pem::Image positions, normals;
  pem::reference::GBufferImages images() const { return {&positions, &normals}; }
};

// What the G-buffer holds, from camera rays on the CPU: the hit on the triangle and the
// shading normal on the viewer's side.
HostGBuffer gbuffer_by_rays(const pem::Scene& scene, const pem::reference::EmbreeScene& geometry,
                            const pem::Camera& camera, uint32_t size) {
  const auto basis = *pem::make_camera_basis(camera, size, size);
  HostGBuffer g{pem::Image::make(size, size, 4), pem::Image::make(size, size, 4)};
  for (uint32_t y = 0; y < size; ++y)
    for (uint32_t x = 0; x < size; ++x) {
      const pem::Direction d = pem::camera_ray(basis, x, y);
      const auto hit = geometry.intersect(basis.position, d);
      if (!hit) continue;
      const auto point = pem::reference::surface_point(scene, hit->triangle, hit->material, hit->u, hit->v, d);
      float* p = g.positions.at(x, y);
      float* n = g.normals.at(x, y);
      for (int c = 0; c < 3; ++c) {
        p[c] = float(point.position[c]);
        n[c] = float(point.normal[c]);
      }
      p[3] = 1.0f;
    }
  return g;
}

// The ground alone as a G-buffer: an n x n grid of points over x, z in [-4, 4], normal up.
HostGBuffer ground_grid(uint32_t n) {
  HostGBuffer g{pem::Image::make(n, n, 4), pem::Image::make(n, n, 4)};
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x) {
      float* p = g.positions.at(x, y);
      p[0] = -4.0f + 8.0f * (float(x) + 0.5f) / float(n);
      p[2] = -4.0f + 8.0f * (float(y) + 0.5f) / float(n);
      p[3] = 1.0f;
      g.normals.at(x, y)[1] = 1.0f;
    }
  return g;
}

pem::reference::EmbreeScene embree(const pem::Scene& scene) {
  auto built = pem::reference::EmbreeScene::build(scene, false);
  EXPECT_TRUE(built.ok()) << built.error().message;
  return *built;
}

std::vector<float> traced(const pem::reference::EmbreeScene& geometry, const pem::Image& probe,
                          const std::vector<pem::Light>& lights, const HostGBuffer& g, uint32_t samples,
                          uint64_t seed = 1, uint32_t threads = 0) {
  pem::reference::RegionVisibilityOptions options;
  options.samples = samples;
  options.seed = seed;
  options.threads = threads;
  auto out = pem::reference::region_visibility(geometry, probe, pem::Degrees{0.0}, lights, g.images(), options);
  EXPECT_TRUE(out.ok()) << out.error().message;
  return out.ok() ? *out : std::vector<float>{};
}

TEST(RegionVisibility, UnoccludedConvexObjectSeesEveryRegionWhole) {
  const pem::Scene scene = cube();
  const auto geometry = embree(scene);
  const auto g = gbuffer_by_rays(scene, geometry, {{2.0, 1.6, 2.6}, {0, 0, 0}, {0, 1, 0}, 40}, 32);
  const pem::Image probe = pem::testing::smooth_probe(64);
  const auto lights = lights_of(probe, 16);
  const auto vis = traced(geometry, probe, lights, g, 32);
  ASSERT_EQ(vis.size(), size_t(32 * 32) * lights.size());
  size_t covered = 0;
  for (uint32_t i = 0; i < 32 * 32; ++i) {
    covered += g.positions.pixels[i * 4 + 3] > 0.0f;
    for (size_t l = 0; l < lights.size(); ++l) ASSERT_EQ(vis[i * lights.size() + l], 1.0f) << i << ", light " << l;
  }
  EXPECT_GT(covered, 100u);
}

TEST(RegionVisibility, PlaneUnderARoofIsDarkBelowItAndLitFarOutside) {
  const pem::Scene scene = ground_under_roof();
  const auto geometry = embree(scene);
  const auto g = ground_grid(32);
  const pem::Image probe = pem::testing::sun_probe(128, {0.1, 1.0, 0.0});
  const auto lights = lights_of(probe, 8);
  const auto vis = traced(geometry, probe, lights, g, 64);
  ASSERT_FALSE(lights.empty());
  // The brightest region holds the sun.
  size_t under = 0, outside = 0;
  for (uint32_t y = 0; y < 32; ++y)
    for (uint32_t x = 0; x < 32; ++x) {
      const float* p = g.positions.at(x, y);
      const float sun = vis[(size_t(y) * 32 + x) * lights.size()];
      if (std::abs(p[0] - 0.1f) < 0.7f && std::abs(p[2]) < 0.7f) {
        EXPECT_LT(sun, 0.01f) << p[0] << ", " << p[2];
        ++under;
      } else if (std::abs(p[0]) > 3.0f || std::abs(p[2]) > 3.0f) {
        EXPECT_GT(sun, 0.99f) << p[0] << ", " << p[2];
        ++outside;
      }
    }
  EXPECT_GT(under, 10u);
  EXPECT_GT(outside, 100u);
}

// The ground under the roof in a smooth sky of few lights: wide penumbrae.
struct SoftShadow {
  pem::Scene scene = ground_under_roof();
  pem::reference::EmbreeScene geometry = embree(scene);
  HostGBuffer g = ground_grid(24);
  pem::Image probe = pem::testing::smooth_probe(64);
  std::vector<pem::Light> lights = lights_of(probe, 4);
};

TEST(RegionVisibility, TheSameSeedGivesIdenticalValuesWhateverTheThreadsAndAnotherSeedDiffers) {
  const SoftShadow s;
  const auto one = traced(s.geometry, s.probe, s.lights, s.g, 16, 7, 1);
  const auto three = traced(s.geometry, s.probe, s.lights, s.g, 16, 7, 3);
  const auto other = traced(s.geometry, s.probe, s.lights, s.g, 16, 8, 3);
  ASSERT_FALSE(one.empty());
  EXPECT_EQ(one, three);
  size_t differing = 0, soft = 0;
  for (size_t i = 0; i < one.size(); ++i) {
    soft += one[i] > 0.0f && one[i] < 1.0f;
    differing += one[i] != other[i];
  }
  ASSERT_GT(soft, 50u);
  EXPECT_GT(differing, soft / 2);
}

TEST(RegionVisibility, SoftShadowConvergesAsTheSamplesGrow) {
  const SoftShadow s;
  const auto truth = traced(s.geometry, s.probe, s.lights, s.g, 4096, 99);
  const auto rms = [&](uint32_t samples) {
    double sum = 0.0;
    for (uint64_t seed = 1; seed <= 4; ++seed) {
      const auto v = traced(s.geometry, s.probe, s.lights, s.g, samples, seed);
      for (size_t i = 0; i < v.size(); ++i) sum += (v[i] - truth[i]) * (v[i] - truth[i]);
    }
    return std::sqrt(sum / double(4 * truth.size()));
  };
  const double at16 = rms(16), at256 = rms(256);
  ASSERT_GT(at16, 1e-3);  // the shadow is soft: 16 rays do not resolve it
  EXPECT_LT(at256, at16 / 3.0) << at16 << " -> " << at256;
}

TEST(RegionVisibility, BadInputIsAnErrorNamingIt) {
  const SoftShadow s;
  pem::reference::RegionVisibilityOptions options;
  options.samples = 0;
  auto zero = pem::reference::region_visibility(s.geometry, s.probe, pem::Degrees{0.0}, s.lights, s.g.images(),
                                                options);
  ASSERT_FALSE(zero.ok());
  EXPECT_NE(zero.error().message.find("samples"), std::string::npos) << zero.error().message;
  options.samples = 4;
  auto lights = s.lights;
  lights[0].rect.x1 = s.probe.width + 1;
  auto outside = pem::reference::region_visibility(s.geometry, s.probe, pem::Degrees{0.0}, lights, s.g.images(), options);
  ASSERT_FALSE(outside.ok());
  EXPECT_NE(outside.error().message.find("light 0"), std::string::npos) << outside.error().message;
  const pem::Image small = pem::Image::make(2, 2, 4);
  auto sizes = pem::reference::region_visibility(s.geometry, s.probe, pem::Degrees{0.0}, s.lights,
                                                 {&s.g.positions, &small}, options);
  ASSERT_FALSE(sizes.ok());
  EXPECT_NE(sizes.error().message.find("normals"), std::string::npos) << sizes.error().message;
}

TEST(RenderRequest, VisibilityFieldsParseWithDefaultsAndRejectBadValuesNamingTheField) {
  auto defaults = pem::api::parse_render_request_text("{}");
  ASSERT_TRUE(defaults.ok());
  EXPECT_EQ(defaults->visibility, pem::api::VisibilitySource::ShadowMaps);
  EXPECT_EQ(defaults->visibility_samples, 64u);
  auto traced_request = pem::api::parse_render_request_text(R"({"visibility": "ray_traced", "visibility_samples": 256})");
  ASSERT_TRUE(traced_request.ok()) << traced_request.error().message;
  EXPECT_EQ(traced_request->visibility, pem::api::VisibilitySource::RayTraced);
  EXPECT_EQ(traced_request->visibility_samples, 256u);
  for (const char* bad : {R"({"visibility": "rays"})", R"({"visibility": 1})"}) {
    auto r = pem::api::parse_render_request_text(bad);
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_EQ(r.error().code, pem::ErrorCode::InvalidArgument);
    EXPECT_NE(r.error().message.find(".visibility:"), std::string::npos) << r.error().message;
  }
  for (const char* bad : {R"({"visibility_samples": 0})", R"({"visibility_samples": 4097})",
                          R"({"visibility_samples": 1.5})", R"({"visibility_samples": "64"})"}) {
    auto r = pem::api::parse_render_request_text(bad);
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_NE(r.error().message.find(".visibility_samples"), std::string::npos) << r.error().message;
  }
}

struct ShadedBothWays {
  pem::Image maps, rays;
  pem::Image positions;  // the G-buffer's
};

// shade_lit over the rasterised scene, once with shadow maps, once with traced VIS.
ShadedBothWays shade_both_ways(pem::gpu::Context& ctx, const pem::Scene& scene, const pem::Image& probe,
                               const pem::Camera& camera, uint32_t lights,
                               const pem::testing::LitFrameOptions& frame = {}, uint32_t samples = 16) {
  const auto lit = pem::testing::render_with_shadow_maps(ctx, scene, probe, camera, lights, frame);
  auto positions = pem::download_target(lit.gbuffer.targets.colors[0]);
  auto normals = pem::download_target(lit.gbuffer.targets.colors[1]);
  const auto geometry = embree(scene);
  pem::reference::RegionVisibilityOptions options;
  options.samples = samples;
  auto vis = pem::reference::region_visibility(geometry, probe, pem::Degrees{0.0}, lit.lighting.lights.lights,
                                               {&*positions, &*normals}, options);
  EXPECT_TRUE(vis.ok()) << vis.error().message;
  auto with_rays = pem::shade_lit(ctx, lit.gbuffer, lit.basis, probe, lit.lighting, pem::ShadowMaps{}, {}, &*vis);
  EXPECT_TRUE(with_rays.ok()) << with_rays.error().message;
  return {lit.frame, *with_rays, *positions};
}

// How far the maps' shading departs from the rays' in shape over the ground (y = 0): the
// difference less its median (a uniform offset is not a shape), averaged over blocks of
// `block` x `block` pixels, which averages the rays' noise and any fine noise of the
// filter's away but keeps a shadow's copies; RMS over the blocks, relative to the rays'
// mean. Green channel.
double shape_difference(const ShadedBothWays& shaded, uint32_t block) {
  const uint32_t w = shaded.maps.width, h = shaded.maps.height;
  auto ground = [&](uint32_t x, uint32_t y) {
    return shaded.maps.at(x, y)[3] != 0.0f && std::abs(shaded.positions.at(x, y)[1]) < 1e-3f;
  };
  std::vector<double> d;
  double rays = 0.0;
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x)
      if (ground(x, y)) {
        d.push_back(shaded.maps.at(x, y)[1] - shaded.rays.at(x, y)[1]);
        rays += shaded.rays.at(x, y)[1];
      }
  if (d.empty()) return 0.0;
  rays /= double(d.size());
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  const double median = d[d.size() / 2];
  double sum = 0.0;
  size_t blocks = 0;
  for (uint32_t by = 0; by + block <= h; by += block)
    for (uint32_t bx = 0; bx + block <= w; bx += block) {
      double e = 0.0;
      bool all_ground = true;
      for (uint32_t y = by; y < by + block; ++y)
        for (uint32_t x = bx; x < bx + block; ++x) {
          all_ground = all_ground && ground(x, y);
          e += shaded.maps.at(x, y)[1] - shaded.rays.at(x, y)[1] - median;
        }
      if (!all_ground) continue;
      e /= double(block * block);
      sum += e * e;
      ++blocks;
    }
  return blocks == 0 ? 0.0 : std::sqrt(sum / double(blocks)) / rays;
}

// A ground with a thin pole (0.1 wide, 1.5 high) standing on it.
pem::Scene ground_with_pole() {
  pem::Scene s;
  add_quad(s, {-4, 0, 4}, {4, 0, 4}, {4, 0, -4}, {-4, 0, -4}, {0, 1, 0});
  const float h = 0.05f, top = 1.5f;
  add_quad(s, {h, 0, h}, {h, 0, -h}, {h, top, -h}, {h, top, h}, {1, 0, 0});
  add_quad(s, {-h, 0, -h}, {-h, 0, h}, {-h, top, h}, {-h, top, -h}, {-1, 0, 0});
  add_quad(s, {-h, top, h}, {h, top, h}, {h, top, -h}, {-h, top, -h}, {0, 1, 0});
  add_quad(s, {-h, 0, h}, {h, 0, h}, {h, top, h}, {-h, top, h}, {0, 0, 1});
  add_quad(s, {h, 0, -h}, {-h, 0, -h}, {-h, top, -h}, {h, top, -h}, {0, 0, -1});
  return finish(s);
}

struct CoveredError {
  double rel_rmse = 0.0;
  size_t covered = 0;
};

// The maps' shading against the rays' over the pixels the maps cover, RGB.
CoveredError rel_rmse_over_covered(const ShadedBothWays& shaded) {
  double diff = 0.0, sum = 0.0;
  CoveredError e;
  for (size_t i = 0; i < shaded.maps.pixels.size(); i += 4) {
    if (shaded.maps.pixels[i + 3] == 0.0f) continue;
    ++e.covered;
    for (size_t c = 0; c < 3; ++c) {
      const double d = shaded.rays.pixels[i + c] - shaded.maps.pixels[i + c];
      diff += d * d;
      sum += shaded.maps.pixels[i + c];
    }
  }
  if (e.covered > 0) e.rel_rmse = std::sqrt(diff / double(3 * e.covered)) / (sum / double(3 * e.covered));
  return e;
}

// The ground alone: nothing is in the way, so the rays give VIS = 1 and the maps nearly so
// (0.6 % less here: the filter's taps miss the part above the horizon of a region that
// straddles it).
TEST_F(GpuTest, RayTracedShadingOfAnUnoccludedObjectEqualsTheShadowMapShading) {
  pem::Scene ground;
  add_quad(ground, {-4, 0, 4}, {4, 0, 4}, {4, 0, -4}, {-4, 0, -4}, {0, 1, 0});
  const auto shaded = shade_both_ways(gpu(), finish(ground), pem::testing::smooth_probe(64),
                                      {{0, 3.0, 3.0}, {0, 0, 0}, {0, 1, 0}, 60}, 16);
  const auto e = rel_rmse_over_covered(shaded);
  ASSERT_GT(e.covered, 1000u);
  EXPECT_LT(e.rel_rmse, 0.01);
}

// Under few lights a region whose centre is below a face's horizon still lights the face
// with its part above it, and nothing of a convex cube can block that part. The map, seen
// from behind the face, holds the cube's far side nearer than the face's plane; those
// depths must not shadow it (measured against the rays: 0.29, 0.27 and 0.33 % under 2, 4
// and 8 lights; 17.5, 15.2 and 3.1 % when they did).
TEST_F(GpuTest, AConvexCubeUnderFewLightsIsLitOnEveryFaceAsTheRaysSay) {
  const pem::Camera camera{{2.2, 1.8, 2.6}, {0, 0, 0}, {0, 1, 0}, 40};
  for (uint32_t lights : {2u, 4u, 8u}) {
    const auto shaded = shade_both_ways(gpu(), cube(), pem::testing::smooth_probe(128), camera, lights,
                                        {.size = 128, .map_size = 512, .soft = true}, 64);
    const auto e = rel_rmse_over_covered(shaded);
    ASSERT_GT(e.covered, 1000u) << lights << " lights";
    EXPECT_LT(e.rel_rmse, 0.01) << lights << " lights";
  }
}

// The roof's shadow in a low sun: each pixel must read its own lights' values for the
// traced shadow to lie where the maps put it (only pixels on its edge may differ by more
// than a tenth of the sunlit level; the residual sky light in the shadow differs more).
TEST_F(GpuTest, RayTracedShadingPutsTheSunsShadowWhereTheMapsDo) {
  const auto shaded = shade_both_ways(gpu(), ground_under_roof(), pem::testing::sun_probe(128, {1.2, 1.0, 0.3}),
                                      {{0, 6.0, 4.0}, {0, 0, 0}, {0, 1, 0}, 60}, 8);
  size_t covered = 0, differing = 0, dark = 0;
  float brightest = 0.0f;
  for (size_t i = 0; i < shaded.maps.pixels.size(); i += 4) brightest = std::max(brightest, shaded.maps.pixels[i + 1]);
  for (size_t i = 0; i < shaded.maps.pixels.size(); i += 4) {
    if (shaded.maps.pixels[i + 3] == 0.0f) continue;
    ++covered;
    const float maps = shaded.maps.pixels[i + 1], rays = shaded.rays.pixels[i + 1];
    dark += rays < 0.1f * brightest;
    differing += std::abs(rays - maps) > 0.1f * brightest;
  }
  ASSERT_GT(covered, 1000u);
  EXPECT_GT(dark, 50u);  // the part of the roof's shadow the camera sees past its edge
  EXPECT_LT(differing, covered / 50);
}

// Under two and four lights each region is a half or a quarter of the sky, and a thin
// pole's shadow spreads over dozens of map texels, wider than the filter's taps are apart
// and capped at its widest width. Its shape must still follow the traced one (measured:
// 3.6 and 2.0 %; 4.0 and 2.3 % with one tap pattern for every pixel, which draws copies).
TEST_F(GpuTest, AThinPolesSoftShadowUnderFewLightsFollowsTheTracedShape) {
  const pem::Camera camera{{0, 2.2, 0.6}, {0, 0, 0.3}, {0, 1, 0}, 50};
  for (const auto& [lights, bound] : {std::pair{2u, 0.045}, std::pair{4u, 0.025}}) {
    const auto shaded = shade_both_ways(gpu(), ground_with_pole(), pem::testing::smooth_probe(128), camera, lights,
                                        {.size = 256, .map_size = 512, .soft = true}, 128);
    EXPECT_LT(shape_difference(shaded, 4), bound) << lights << " lights";
  }
}

TEST_F(GpuTest, RenderJobWithRayTracedVisibilityBuildsNoShadowMapsAndSaysSo) {
  pem::api::RenderRequest request;
  request.width = 48;
  request.height = 32;
  request.quality = pem::api::Quality::Draft;
  request.visibility = pem::api::VisibilitySource::RayTraced;
  request.visibility_samples = 8;
  auto session = pem::api::RenderSession::create(gpu());
  ASSERT_TRUE(session.ok()) << session.error().message;
  auto result = pem::api::render(**session, request);
  ASSERT_TRUE(result.ok()) << result.error().message;
  EXPECT_EQ((*session)->stats().shadows.builds, 0u);
  bool noted = false;
  for (const auto& note : result->notes) noted |= note.find("ray-traced visibility, 8 rays") != std::string::npos;
  EXPECT_TRUE(noted);
  double sum = 0.0;
  for (float v : result->frame.pixels) {
    ASSERT_TRUE(std::isfinite(v));
    sum += v;
  }
  EXPECT_GT(sum, 0.0);
}

}  // namespace
