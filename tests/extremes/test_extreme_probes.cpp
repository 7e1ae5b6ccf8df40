// Probes at the ends of what they can hold: black, one texel of 1e6, a sun above half
// float's range, radiance near 1e-30, a few texels in all, the wrong shape, and texels that
// are NaN, infinite or negative (probe/probe_validation.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "extreme_support.hpp"
#include "lighting/probe_lighting.hpp"
#include "pem/pem_stack.hpp"
#include "probe/median_cut.hpp"
#include "probe/probe_validation.hpp"

namespace {

using pem::Direction;
using pem::ErrorCode;
using pem::Glossiness;
using pem::Image;
using pem::RadiantEnergy;
namespace ex = pem::testing::extremes;

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

RadiantEnergy probe_energy(const Image& probe) {
  RadiantEnergy e(0.0);
  for (uint32_t y = 0; y < probe.height; ++y) {
    glm::dvec3 row(0.0);
    for (uint32_t x = 0; x < probe.width; ++x) row += glm::dvec3(probe.rgb(x, y));
    e += row * pem::texel_solid_angle(y, probe.width, probe.height);
  }
  return e;
}

// Level k of every stack, energies added up.
RadiantEnergy level_energy(const pem::PemSet& set, size_t k) {
  RadiantEnergy e(0.0);
  for (const auto& stack : set.stacks) e += pem::pem_level_energy(stack.levels[k]);
  return e;
}

// ---- CPU ------------------------------------------------------------------------------------

// -Inf is non-finite, not negative; -0.0 is neither (it compares equal to 0).
TEST(ExtremeProbes, SanitizingCountsNonFiniteAndNegativeValuesApartAndLeavesAFiniteNonNegativeProbe) {
  Image probe = Image::make(16, 8, 3, 1.0f);
  probe.at(1, 0)[0] = kNan;
  probe.at(2, 3)[1] = kInf;
  probe.at(15, 7)[2] = -kInf;
  probe.at(4, 4)[0] = -3.0f;
  probe.at(5, 4)[2] = -1e-30f;
  probe.at(6, 4)[1] = -0.0f;
  pem::ProbeValidationOptions options;
  options.sanitize_non_finite = true;
  const auto result = pem::validate_probe(probe, options);
  ASSERT_TRUE(result.ok()) << result.error().message;
  EXPECT_EQ(result->report.non_finite, 3u);
  EXPECT_EQ(result->report.negative_clamped, 2u);
  for (float v : result->image.pixels) {
    ASSERT_TRUE(std::isfinite(v));
    ASSERT_GE(v, 0.0f);
  }
  // What validation lets through, the rest of the pipeline takes.
  auto lights = pem::median_cut(result->image, {4, pem::SplitMethod::MedianEnergy});
  ASSERT_TRUE(lights.ok()) << lights.error().message;
  pem::PemBuildParams params;
  params.base_width = 16;
  const pem::PemSet set = pem::build_pem_set_cpu(result->image, lights->lights, params);
  for (const auto& stack : set.stacks)
    for (const auto& level : stack.levels)
      for (float v : level.rgb) ASSERT_TRUE(std::isfinite(v));
}

// A probe narrower than the PEM base width is its own base, and a base must be a power of
// two >= 8 (docs/pem.md): 8 x 4 builds; 2 x 1 and 4 x 2 are refused naming their size.
TEST(ExtremeProbes, TinyProbesBuildCpuStacksFrom8x4AndAreRefusedNamingTheirSizeBelow) {
  for (uint32_t w : {2u, 4u}) {
    const Image probe = Image::make(w, w / 2, 3, 1.0f);
    auto lights = pem::median_cut(probe, {1, pem::SplitMethod::MedianEnergy});
    ASSERT_TRUE(lights.ok()) << lights.error().message;
    const auto check = pem::validate_pem_inputs(probe, lights->lights, {});
    ASSERT_FALSE(check.ok()) << w;
    EXPECT_EQ(check.error().code, ErrorCode::InvalidArgument);
    const std::string size = std::to_string(w) + "x" + std::to_string(w / 2);
    EXPECT_TRUE(contains(check.error().message, size)) << check.error().message;
    EXPECT_THROW(pem::build_pem_set_cpu(probe, lights->lights, {}), std::invalid_argument) << size;
  }
  const Image probe = Image::make(8, 4, 3, 2.0f);
  auto lights = pem::median_cut(probe, {2, pem::SplitMethod::MedianEnergy});
  ASSERT_TRUE(lights.ok());
  for (pem::PemFilter f : {pem::PemFilter::Fast, pem::PemFilter::Exact}) {
    pem::PemBuildParams params;
    params.filter = f;
    const pem::PemSet set = pem::build_pem_set_cpu(probe, lights->lights, params);
    EXPECT_EQ(set.params.base_width, 8u);
    for (const Direction& r : {Direction{0, 1, 0}, Direction{0.6, 0, 0.8}, Direction{-1, 0, 0}})
      for (double g : {0.0, 0.5, 1.0}) {
        glm::dvec3 v(0.0);
        for (const auto& stack : set.stacks) v += pem::pem_lookup(stack, r, Glossiness{g});
        EXPECT_NEAR(v.g, 2.0, 2e-3 * 2.0) << "g " << g;
      }
  }
}

// ---- Through api::render ------------------------------------------------------------------

class ExtremeProbesGpu : public ex::ExtremeGpuTest {
 protected:
  // A white ground with a box on it, seen from above at an angle (some sky in view).
  std::string ground_and_box() {
    return ex::write_gltf(dir() / "scene.gltf", {ex::ground(4.0f), ex::box({-0.5f, 0, -0.5f}, {0.5f, 1, 0.5f})});
  }
  static pem::Camera oblique() { return pem::Camera{{0.0, 3.0, 6.0}, {0.0, 0.5, 0.0}, {0.0, 1.0, 0.0}, 60.0}; }
};

TEST_F(ExtremeProbesGpu, AllBlackProbeRendersBlackWithANoteAndNoLights) {
  const std::string probe = ex::write_probe(dir() / "black.exr", Image::make(64, 32, 3, 0.0f));
  const auto result = pem::api::render(gpu(), ex::small_request(ground_and_box(), probe, oblique()));
  PEM_EXPECT_FINITE_FRAME(result, 32u, 32u);
  EXPECT_GT(ex::covered_pixels(result->frame), 0u);
  EXPECT_LT(ex::covered_pixels(result->frame), 32u * 32u);
  for (uint32_t y = 0; y < 32; ++y)
    for (uint32_t x = 0; x < 32; ++x)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(result->frame.at(x, y)[c], 0.0f) << x << "," << y;
  EXPECT_TRUE(ex::has_note(*result, "no energy")) << ex::notes_of(*result);
  EXPECT_TRUE(ex::has_note(*result, "shading: 0 lights")) << ex::notes_of(*result);
}

// A point sun: median cut gives it a light holding all the probe's energy, every PEM level
// keeps it (docs/pem.md: 0.5 %), and the lit ground is finite and bright.
TEST_F(ExtremeProbesGpu, OneTexelOfAMillionKeepsItsEnergyInTheLightsAndEveryPemLevel) {
  Image probe = Image::make(64, 32, 3, 0.0f);
  for (int c = 0; c < 3; ++c) probe.at(37, 9)[c] = 1e6f;
  const double expected = 1e6 * pem::texel_solid_angle(9, 64, 32);
  pem::ProbeLightingParams params;
  params.lights = 8;
  params.pem.base_width = 64;
  auto lighting = pem::build_probe_lighting(gpu(), probe, params);
  ASSERT_TRUE(lighting.ok()) << lighting.error().message;
  RadiantEnergy lights(0.0);
  for (const auto& l : lighting->lights.lights) lights += l.energy;
  EXPECT_NEAR(lights.g, expected, 1e-9 * expected);
  EXPECT_NEAR(lighting->lights.lights.front().energy.g, expected, 1e-9 * expected);
  EXPECT_NEAR(glm::dot(lighting->lights.lights.front().direction, ex::texel_direction(probe, 37, 9)), 1.0, 1e-9);
  for (size_t k = 0; k < lighting->pems.stacks.front().levels.size(); ++k)
    EXPECT_NEAR(level_energy(lighting->pems, k).g, expected, 5e-3 * expected) << "level " << k;

  const std::string file = ex::write_probe(dir() / "point.exr", probe);
  const auto result = pem::api::render(gpu(), ex::small_request(ground_and_box(), file, ex::top_down(8.0, 40.0)));
  PEM_EXPECT_FINITE_FRAME(result, 32u, 32u);
  float peak = 0.0f;
  for (float v : result->frame.pixels) peak = std::max(peak, v);
  // A Lambert ground facing a point of energy E at 53 deg from the zenith: E cos / pi.
  EXPECT_GT(peak, 0.5 * expected * std::cos(9.5 / 32 * std::numbers::pi) / std::numbers::pi);
}

// 1.6e5 is above half float's 65504: level 0 (the probe's own resolution here) holds it as
// it is, every level keeps the probe's energy, and the frame shows the sun unclamped.
TEST_F(ExtremeProbesGpu, SunOf1p6e5SurvivesEveryPemLevelAndReachesTheFrameUnclamped) {
  const Direction sun = glm::normalize(Direction{0.5, 1.0, -0.3});
  const Image probe = ex::sun_probe(128, sun, 1.6e5f);
  pem::ProbeLightingParams params;
  params.lights = 8;
  params.pem.base_width = 128;
  auto lighting = pem::build_probe_lighting(gpu(), probe, params);
  ASSERT_TRUE(lighting.ok()) << lighting.error().message;
  const RadiantEnergy total = probe_energy(probe);
  float level0_peak = 0.0f;
  for (const auto& stack : lighting->pems.stacks)
    for (float v : stack.levels[0].rgb) level0_peak = std::max(level0_peak, v);
  EXPECT_EQ(level0_peak, 1.6e5f);
  for (size_t k = 0; k < lighting->pems.stacks.front().levels.size(); ++k)
    EXPECT_NEAR(level_energy(lighting->pems, k).r, total.r, 5e-3 * total.r) << "level " << k;

  // Looking straight at the 2x2 block's centre with a 0.5 deg field: every pixel lies
  // inside the bilinear plateau between the four sun texels (1.4 x 2.8 deg at 31 deg from
  // the zenith).
  const glm::dvec2 uv = pem::direction_to_uv(sun);
  const Direction at_sun =
      pem::uv_to_direction({(std::floor(uv.x * 128 - 0.5) + 1.0) / 128, (std::floor(uv.y * 64 - 0.5) + 1.0) / 64});
  const std::string file = ex::write_probe(dir() / "sun.exr", probe);
  const std::string scene = ex::write_gltf(dir() / "ground.gltf", {ex::ground(4.0f)});
  const pem::Camera camera{{0.0, 1.0, 0.0}, Direction{0.0, 1.0, 0.0} + at_sun, {0.0, 1.0, 0.0}, 0.5};
  const auto sky = pem::api::render(gpu(), ex::small_request(scene, file, camera, 9, 9));
  PEM_EXPECT_FINITE_FRAME(sky, 9u, 9u);
  for (uint32_t y = 0; y < 9; ++y)
    for (uint32_t x = 0; x < 9; ++x) {
      ASSERT_EQ(sky->frame.at(x, y)[3], 0.0f);
      ASSERT_NEAR(sky->frame.at(x, y)[0], 1.6e5f, 1.6e5f * 1e-5f) << x << "," << y;
    }

  // A Lambert square under it reads the cosine-weighted probe, within the Lambert level's
  // accuracy. It faces 17 deg off the zenith, clear of the polar row (see
  // ExtremeGlossinessGpu.GroundFacingTheZenithIsShadedAsTheCpuLookupAtThePole).
  const glm::vec3 n = glm::normalize(glm::vec3(0.3f, 1.0f, 0.1f));
  const std::string tilted = ex::write_gltf(dir() / "tilted.gltf", {ex::quad_facing(n, 1.0f)});
  const glm::dvec3 eye = 4.0 * glm::dvec3(n);
  const auto lit = pem::api::render(gpu(), ex::small_request(tilted, file, {eye, {0, 0, 0}, {0, 0, -1}, 20.0}));
  PEM_EXPECT_FINITE_FRAME(lit, 32u, 32u);
  const double expected = pem::exact_lobe_integral(probe, {0, 0, 128, 64}, glm::dvec3(n), Glossiness{0.0}).r;
  const double centre_pixel = lit->frame.at(16, 16)[0];
  std::printf("[ 1.6e5 sun ] lit square %.2f, cosine-weighted probe %.2f\n", centre_pixel, expected);
  EXPECT_NEAR(centre_pixel, expected, 0.02 * expected);
}

// Scaling by 2^-100 (about 7.9e-31) is exact in float, so the partition, the stacks and the
// frame must scale exactly too: any underflow to 0, denormal flush or NaN would show.
TEST_F(ExtremeProbesGpu, RadianceNear1eMinus30RendersFiniteAndInProportion) {
  Image probe = Image::make(64, 32, 3);
  for (uint32_t y = 0; y < 32; ++y)
    for (uint32_t x = 0; x < 64; ++x) {
      const Direction d = ex::texel_direction(probe, x, y);
      for (int c = 0; c < 3; ++c)
        probe.at(x, y)[c] = float(0.2 + std::exp(6.0 * (d.y - 1.0)) * (c + 1) + 0.3 * (d.x + 1));
    }
  Image tiny = probe;
  for (float& v : tiny.pixels) v = std::ldexp(v, -100);
  const std::string scene = ground_and_box();
  const auto a =
      pem::api::render(gpu(), ex::small_request(scene, ex::write_probe(dir() / "unit.exr", probe), oblique()));
  const auto b =
      pem::api::render(gpu(), ex::small_request(scene, ex::write_probe(dir() / "tiny.exr", tiny), oblique()));
  PEM_EXPECT_FINITE_FRAME(a, 32u, 32u);
  PEM_EXPECT_FINITE_FRAME(b, 32u, 32u);
  float peak = 0.0f;
  for (float v : a->frame.pixels) peak = std::max(peak, v);
  size_t compared = 0;
  for (uint32_t y = 0; y < 32; ++y)
    for (uint32_t x = 0; x < 32; ++x)
      for (int c = 0; c < 3; ++c) {
        const double big = a->frame.at(x, y)[c], small = std::ldexp(double(b->frame.at(x, y)[c]), 100);
        if (big < 1e-3 * peak) continue;
        ++compared;
        ASSERT_NEAR(small, big, 1e-4 * big) << x << "," << y << " channel " << c;
      }
  EXPECT_GT(compared, 32u * 32u);
}

TEST_F(ExtremeProbesGpu, TinyProbesRenderFrom8x4AndAreRefusedNamingTheirSizeBelow) {
  const std::string scene = ground_and_box();
  for (uint32_t w : {2u, 4u}) {
    const std::string size = std::to_string(w) + "x" + std::to_string(w / 2);
    const auto result = pem::api::render(
        gpu(),
        ex::small_request(scene, ex::write_probe(dir() / (size + ".exr"), Image::make(w, w / 2, 3, 1.0f)), oblique()));
    ASSERT_FALSE(result.ok()) << size << " rendered";
    EXPECT_EQ(result.error().code, ErrorCode::InvalidArgument);
    EXPECT_TRUE(contains(result.error().message, size)) << result.error().message;
  }
  // 8 x 4 with a sky of 1 above the horizon: the box's top face, nothing above it, reads
  // the cosine-weighted sky, 1.
  Image sky = Image::make(8, 4, 3, 0.0f);
  for (uint32_t y = 0; y < 2; ++y)
    for (uint32_t x = 0; x < 8; ++x)
      for (int c = 0; c < 3; ++c) sky.at(x, y)[c] = 1.0f;
  const auto result = pem::api::render(
      gpu(), ex::small_request(scene, ex::write_probe(dir() / "8x4.exr", sky), ex::top_down(4.0, 10.0)));
  PEM_EXPECT_FINITE_FRAME(result, 32u, 32u);
  EXPECT_EQ(ex::covered_pixels(result->frame), 32u * 32u);
  EXPECT_NEAR(result->frame.at(16, 16)[1], 1.0f, 0.02f);
}

TEST_F(ExtremeProbesGpu, NonTwoToOneProbeIsRefusedNamingItsAspectRatio) {
  const std::string probe = ex::write_probe(dir() / "square.exr", Image::make(64, 48, 3, 1.0f));
  const auto result = pem::api::render(gpu(), ex::small_request(ground_and_box(), probe, oblique()));
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, ErrorCode::InvalidArgument);
  EXPECT_TRUE(contains(result.error().message, "64x48")) << result.error().message;
  EXPECT_TRUE(contains(result.error().message, "width == 2 x height")) << result.error().message;
}

TEST_F(ExtremeProbesGpu, NanAndInfTexelsAreRefusedNamingTheFirstAndTheCount) {
  Image probe = Image::make(64, 32, 3, 1.0f);
  probe.at(10, 7)[0] = kInf;
  probe.at(5, 3)[1] = kNan;  // first in row order
  probe.at(2, 20)[2] = -kInf;
  const std::string file = ex::write_probe(dir() / "bad.exr", probe);
  const auto result = pem::api::render(gpu(), ex::small_request(ground_and_box(), file, oblique()));
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, ErrorCode::InvalidArgument);
  EXPECT_TRUE(contains(result.error().message, "3 non-finite values")) << result.error().message;
  EXPECT_TRUE(contains(result.error().message, "(x=5, y=3) channel 1")) << result.error().message;
}

TEST_F(ExtremeProbesGpu, NegativeTexelsAreClampedCountedAndNotedAndTheFrameIsNonNegative) {
  Image probe = Image::make(64, 32, 3, 1.0f);
  probe.at(3, 2)[0] = -5.0f;
  probe.at(40, 12)[1] = -1e-30f;
  probe.at(63, 31)[2] = -1e6f;
  const std::string file = ex::write_probe(dir() / "negative.exr", probe);
  const auto result = pem::api::render(gpu(), ex::small_request(ground_and_box(), file, oblique()));
  PEM_EXPECT_FINITE_FRAME(result, 32u, 32u);
  EXPECT_TRUE(ex::has_note(*result, "3 negative probe values clamped to 0")) << ex::notes_of(*result);
  for (float v : result->frame.pixels) ASSERT_GE(v, 0.0f);
}

}  // namespace
