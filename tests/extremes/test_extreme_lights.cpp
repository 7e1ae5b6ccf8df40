// The light count at its ends: N = 1, and N far above the number of texels that hold any
// energy (probe/median_cut.hpp: fewer lights come back, the note says so, and the regions
// still partition the map exactly).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "extreme_support.hpp"
#include "lighting/probe_lighting.hpp"
#include "pem/pem_stack.hpp"
#include "probe/median_cut.hpp"

namespace {

using pem::Image;
using pem::RadiantEnergy;
namespace ex = pem::testing::extremes;

// Five lit texels, two of them side by side, one in a pole row, one on the u seam.
Image sparse_probe() {
  Image probe = Image::make(64, 32, 3, 0.0f);
  const std::pair<uint32_t, uint32_t> lit[] = {{3, 4}, {40, 9}, {41, 9}, {20, 30}, {63, 0}};
  for (auto [x, y] : lit)
    for (int c = 0; c < 3; ++c) probe.at(x, y)[c] = 2.0f + float(c);
  return probe;
}

RadiantEnergy probe_energy(const Image& probe) {
  RadiantEnergy e(0.0);
  for (uint32_t y = 0; y < probe.height; ++y)
    for (uint32_t x = 0; x < probe.width; ++x)
      e += glm::dvec3(probe.rgb(x, y)) * pem::texel_solid_angle(y, probe.width, probe.height);
  return e;
}

TEST(ExtremeLights, FarMoreLightsThanLitTexelsGivesFewerSaysSoAndStillPartitionsTheMapExactly) {
  const Image probe = sparse_probe();
  auto set = pem::median_cut(probe, {1024, pem::SplitMethod::MedianEnergy});
  ASSERT_TRUE(set.ok()) << set.error().message;
  EXPECT_EQ(set->requested, 1024u);
  EXPECT_LT(set->produced, 1024u);
  EXPECT_EQ(set->produced, set->lights.size());
  EXPECT_NE(set->note.find("requested 1024 lights, produced " + std::to_string(set->produced)), std::string::npos)
      << set->note;
  std::vector<int> owners(64 * 32, 0);
  RadiantEnergy sum(0.0);
  size_t lit = 0;
  for (const auto& l : set->lights) {
    ASSERT_LT(l.rect.x0, l.rect.x1);
    ASSERT_LT(l.rect.y0, l.rect.y1);
    for (uint32_t y = l.rect.y0; y < l.rect.y1; ++y)
      for (uint32_t x = l.rect.x0; x < l.rect.x1; ++x) ++owners[y * 64 + x];
    sum += l.energy;
    lit += l.energy.r > 0.0;
  }
  for (size_t i = 0; i < owners.size(); ++i) ASSERT_EQ(owners[i], 1) << "texel " << i % 64 << "," << i / 64;
  const RadiantEnergy total = probe_energy(probe);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(sum[c], total[c], 1e-12 * total[c]);
  EXPECT_EQ(lit, 5u);
}

class ExtremeLightsGpu : public ex::ExtremeGpuTest {};

// The request's upper bound (1024) on a probe with five lit texels: the render uses the
// lights that exist, says how many it got, and its frame is finite.
TEST_F(ExtremeLightsGpu, FarMoreLightsThanLitTexelsRenderWithTheLightsThatExistAndANote) {
  Image probe = sparse_probe();
  for (uint32_t x = 0; x < 64; ++x)
    for (int c = 0; c < 3; ++c) probe.at(x, 2)[c] = 0.5f;  // a lit ring near the zenith: every light there
  const std::string file = ex::write_probe(dir() / "sparse.exr", probe);
  const std::string scene =
      ex::write_gltf(dir() / "scene.gltf", {ex::ground(4.0f), ex::box({-0.5f, 0, -0.5f}, {0.5f, 1, 0.5f})});
  auto request = ex::small_request(scene, file, {{0.0, 3.0, 6.0}, {0.0, 0.5, 0.0}, {0.0, 1.0, 0.0}, 60.0});
  request.lights = 1024;
  const auto result = pem::api::render(gpu(), request);
  PEM_EXPECT_FINITE_FRAME(result, 32u, 32u);
  EXPECT_TRUE(ex::has_note(*result, "requested 1024 lights, produced")) << ex::notes_of(*result);
  float peak = 0.0f;
  for (uint32_t y = 0; y < 32; ++y)
    for (uint32_t x = 0; x < 32; ++x)
      if (result->frame.at(x, y)[3] > 0.5f) peak = std::max(peak, result->frame.at(x, y)[0]);
  EXPECT_GT(peak, 0.0f);
}

// One light is the whole probe: its stack holds all the energy at every level, and a plane
// with nothing above it is lit as by many lights (the stacks add up to the whole probe's).
// The sky is black below the horizon: a region reaching across it would take one shadow
// test from its mean direction, and the plane would shadow its upper part too.
TEST_F(ExtremeLightsGpu, OneLightHoldsTheWholeProbeAndLightsAnOpenPlaneLikeEight) {
  Image probe = ex::sun_probe(64, {0.4, 1.0, 0.2}, 500.0f, 0.2f);
  for (uint32_t y = 16; y < 32; ++y)
    for (uint32_t x = 0; x < 64; ++x)
      for (int c = 0; c < 3; ++c) probe.at(x, y)[c] = 0.0f;
  pem::ProbeLightingParams params;
  params.lights = 1;
  params.pem.base_width = 64;
  auto lighting = pem::build_probe_lighting(gpu(), probe, params);
  ASSERT_TRUE(lighting.ok()) << lighting.error().message;
  ASSERT_EQ(lighting->lights.lights.size(), 1u);
  EXPECT_EQ(lighting->lights.lights[0].rect, (pem::TexelRect{0, 0, 64, 32}));
  EXPECT_TRUE(lighting->lights.note.empty()) << lighting->lights.note;
  const RadiantEnergy total = probe_energy(probe);
  for (const auto& level : lighting->pems.stacks[0].levels)
    EXPECT_NEAR(pem::pem_level_energy(level).g, total.g, 5e-3 * total.g);

  const std::string file = ex::write_probe(dir() / "sun.exr", probe);
  const std::string scene = ex::write_gltf(dir() / "plane.gltf", {ex::ground(1.0f)});
  auto one = ex::small_request(scene, file, ex::top_down(4.0));
  one.lights = 1;
  auto eight = one;
  eight.lights = 8;
  const auto a = pem::api::render(gpu(), one);
  const auto b = pem::api::render(gpu(), eight);
  PEM_EXPECT_FINITE_FRAME(a, 32u, 32u);
  PEM_EXPECT_FINITE_FRAME(b, 32u, 32u);
  for (uint32_t y = 0; y < 32; ++y)
    for (uint32_t x = 0; x < 32; ++x)
      ASSERT_NEAR(a->frame.at(x, y)[1], b->frame.at(x, y)[1], 0.01f * b->frame.at(x, y)[1]);
}

}  // namespace
