#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "probe/equirect.hpp"
#include "probe/median_cut.hpp"
#include "probe/summed_area_table.hpp"

namespace {

using pem::Image;
using pem::LightSet;
using pem::MedianCutOptions;
using pem::SplitMethod;
using pem::TexelRect;

// Reference sums in long double, independent of the table's compensated summation.
struct Totals {
  long double r = 0, g = 0, b = 0;
};

Totals direct_energy(const Image& probe, const TexelRect& rect) {
  Totals t;
  for (uint32_t y = rect.y0; y < rect.y1; ++y) {
    const long double omega = pem::texel_solid_angle(y, probe.width, probe.height);
    for (uint32_t x = rect.x0; x < rect.x1; ++x) {
      t.r += probe.at(x, y)[0] * omega, t.g += probe.at(x, y)[1] * omega, t.b += probe.at(x, y)[2] * omega;
    }
  }
  return t;
}

TexelRect whole(const Image& probe) { return {0, 0, probe.width, probe.height}; }

pem::Direction texel_direction(const Image& probe, uint32_t x, uint32_t y) {
  return pem::uv_to_direction({(x + 0.5) / probe.width, (y + 0.5) / probe.height});
}

enum class Kind { Noise, Smooth, Sparse, Hdr };

// A random probe of one of four kinds: white noise, a smooth gradient, a few lit texels on
// black, and noise with a handful of texels 1e5 times brighter.
Image random_probe(std::mt19937& rng, uint32_t height, Kind kind) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  Image probe = Image::make(2 * height, height, 3);
  const double a = unit(rng) * 6.0, b = unit(rng) * 3.0;
  for (uint32_t y = 0; y < probe.height; ++y)
    for (uint32_t x = 0; x < probe.width; ++x)
      for (uint32_t c = 0; c < 3; ++c) {
        float& v = probe.at(x, y)[c];
        if (kind == Kind::Smooth) v = float(std::exp(std::sin(a * x / probe.width + c) + b * y / probe.height));
        else if (kind != Kind::Sparse) v = unit(rng);
      }
  if (kind == Kind::Sparse || kind == Kind::Hdr) {
    std::uniform_int_distribution<uint32_t> count(1, 12), px(0, probe.width - 1), py(0, probe.height - 1);
    for (uint32_t n = count(rng); n > 0; --n) {
      float* p = probe.at(px(rng), py(rng));
      for (uint32_t c = 0; c < 3; ++c) p[c] = (kind == Kind::Hdr ? 1e5f : 1.0f) * (0.5f + unit(rng));
    }
  }
  return probe;
}

struct Case {
  Image probe;
  MedianCutOptions options;
};

// 50 probes, 2x1 to 256x128, N in 1..64, all four kinds, both split methods.
std::vector<Case> random_cases() {
  std::mt19937 rng(20240517);
  std::uniform_int_distribution<uint32_t> height(1, 128), lights(1, 64), kind(0, 3), method(0, 1);
  std::vector<Case> cases;
  for (int i = 0; i < 50; ++i) {
    const uint32_t h = i == 0 ? 1 : height(rng);
    const auto k = static_cast<Kind>(kind(rng));
    const auto m = method(rng) == 0 ? SplitMethod::MedianEnergy : SplitMethod::MinVariance;
    cases.push_back({random_probe(rng, h, k), {lights(rng), m}});
  }
  return cases;
}

LightSet cut(const Image& probe, uint32_t lights, SplitMethod method = SplitMethod::MedianEnergy) {
  auto result = pem::median_cut(probe, {lights, method});
  EXPECT_TRUE(result.ok()) << result.error().message;
  return result.ok() ? std::move(result).value() : LightSet{};
}

// 4x4 blobs of radiance 3 (columns 10..13) and 1 (columns 40..43) on the same rows.
Image two_blobs() {
  Image probe = Image::make(64, 32, 3);
  for (uint32_t y = 14; y < 18; ++y)
    for (uint32_t x = 0; x < 4; ++x)
      for (uint32_t c = 0; c < 3; ++c) probe.at(10 + x, y)[c] = 3.0f, probe.at(40 + x, y)[c] = 1.0f;
  return probe;
}

double balance_ratio(const LightSet& set) {
  double lo = std::numeric_limits<double>::max(), hi = 0;
  for (const auto& l : set.lights) lo = std::min(lo, pem::luminance(l.energy)), hi = std::max(hi, pem::luminance(l.energy));
  return hi / lo;
}

TEST(SummedAreaTable, RectEnergyMatchesDirectSum) {
  std::mt19937 rng(1);
  const Image probe = random_probe(rng, 64, Kind::Hdr);
  const auto sat = pem::build_summed_area_table(probe);
  std::uniform_int_distribution<uint32_t> px(0, probe.width), py(0, probe.height);
  for (int i = 0; i < 200; ++i) {
    const uint32_t xa = px(rng), xb = px(rng), ya = py(rng), yb = py(rng);
    const TexelRect rect{std::min(xa, xb), std::min(ya, yb), std::max(xa, xb), std::max(ya, yb)};
    const Totals want = direct_energy(probe, rect);
    const pem::RadiantEnergy got = pem::rect_energy(sat, rect);
    const double scale = double(direct_energy(probe, whole(probe)).g);
    ASSERT_NEAR(got.r, double(want.r), 1e-13 * scale);
    ASSERT_NEAR(got.g, double(want.g), 1e-13 * scale);
    ASSERT_NEAR(got.b, double(want.b), 1e-13 * scale);
  }
}

TEST(SummedAreaTable, RectWithoutLitTexelsIsExactlyZero) {
  Image probe = Image::make(64, 32, 3);
  probe.at(3, 3)[1] = 1e6f;
  probe.at(60, 30)[0] = 0.37f;
  const auto sat = pem::build_summed_area_table(probe);
  const pem::RadiantEnergy e = pem::rect_energy(sat, {10, 5, 64, 29});
  EXPECT_EQ(e, pem::RadiantEnergy(0.0));
  EXPECT_EQ(pem::rect_lit_texels(sat, {0, 0, 64, 32}), 2u);
}

TEST(SummedAreaTable, SolidAnglesOfRowsSumToTheSphere) {
  const auto sat = pem::build_summed_area_table(Image::make(256, 128, 3));
  EXPECT_NEAR(pem::rect_solid_angle(sat, {0, 0, 256, 128}), 4 * std::numbers::pi, 4 * std::numbers::pi * 1e-4);
  EXPECT_NEAR(pem::rect_solid_angle(sat, {0, 0, 256, 64}), 2 * std::numbers::pi, 2 * std::numbers::pi * 1e-4);
}

TEST(MedianCut, RandomProbesAreCoveredExactlyOnce) {
  for (const Case& c : random_cases()) {
    const LightSet set = cut(c.probe, c.options.lights, c.options.method);
    std::vector<int> cover(std::size_t(c.probe.width) * c.probe.height, 0);
    for (const auto& l : set.lights) {
      ASSERT_LT(l.rect.x0, l.rect.x1);
      ASSERT_LT(l.rect.y0, l.rect.y1);
      ASSERT_LE(l.rect.x1, c.probe.width);
      ASSERT_LE(l.rect.y1, c.probe.height);
      for (uint32_t y = l.rect.y0; y < l.rect.y1; ++y)
        for (uint32_t x = l.rect.x0; x < l.rect.x1; ++x) ++cover[std::size_t(y) * c.probe.width + x];
    }
    ASSERT_TRUE(std::all_of(cover.begin(), cover.end(), [](int n) { return n == 1; }))
        << c.probe.width << "x" << c.probe.height << " N=" << c.options.lights;
  }
}

TEST(MedianCut, RandomProbeEnergiesSumToTheTotal) {
  for (const Case& c : random_cases()) {
    const LightSet set = cut(c.probe, c.options.lights, c.options.method);
    const Totals total = direct_energy(c.probe, whole(c.probe));
    pem::RadiantEnergy sum(0.0);
    for (const auto& l : set.lights) sum += l.energy;
    EXPECT_NEAR(sum.r, double(total.r), 1e-9 * double(total.r));
    EXPECT_NEAR(sum.g, double(total.g), 1e-9 * double(total.g));
    EXPECT_NEAR(sum.b, double(total.b), 1e-9 * double(total.b));
  }
}

TEST(MedianCut, EachLightHoldsItsRegionsEnergyAndSolidAngle) {
  for (const Case& c : random_cases()) {
    const LightSet set = cut(c.probe, c.options.lights, c.options.method);
    const double scale = double(direct_energy(c.probe, whole(c.probe)).g) + 1e-300;
    for (const auto& l : set.lights) {
      ASSERT_NEAR(l.energy.g, double(direct_energy(c.probe, l.rect).g), 1e-12 * scale);
      double omega = 0;
      for (uint32_t y = l.rect.y0; y < l.rect.y1; ++y) omega += l.rect.width() * pem::texel_solid_angle(y, c.probe.width, c.probe.height);
      ASSERT_NEAR(l.solid_angle, omega, 1e-12);
    }
  }
}

TEST(MedianCut, FewerLightsOnlyWhenNoRegionCanSplit) {
  for (const Case& c : random_cases()) {
    const LightSet set = cut(c.probe, c.options.lights, c.options.method);
    ASSERT_EQ(set.requested, c.options.lights);
    ASSERT_EQ(set.produced, set.lights.size());
    ASSERT_LE(set.produced, set.requested);
    if (set.produced == set.requested) continue;
    EXPECT_FALSE(set.note.empty());
    for (const auto& l : set.lights) ASSERT_TRUE(l.rect.texels() == 1 || pem::luminance(l.energy) == 0.0);
  }
}

TEST(MedianCut, AngularRadiusReachesEveryTexelCentreOfTheRegion) {
  for (const Case& c : random_cases()) {
    for (const auto& l : cut(c.probe, c.options.lights, c.options.method).lights)
      for (uint32_t y = l.rect.y0; y < l.rect.y1; ++y)
        for (uint32_t x = l.rect.x0; x < l.rect.x1; ++x) {
          const pem::Direction d = texel_direction(c.probe, x, y);
          const double angle = std::atan2(glm::length(glm::cross(l.direction, d)), glm::dot(l.direction, d));
          ASSERT_LE(angle, l.angular_radius + 1e-9);
        }
  }
}

TEST(MedianCut, LightsComeLargestEnergyFirst) {
  std::mt19937 rng(2);
  const LightSet set = cut(random_probe(rng, 64, Kind::Noise), 23);
  for (std::size_t i = 1; i < set.lights.size(); ++i)
    EXPECT_GE(pem::luminance(set.lights[i - 1].energy), pem::luminance(set.lights[i].energy));
}

TEST(MedianCut, AnyCountIsProducedExactlyOnASmoothProbe) {
  std::mt19937 rng(3);
  const Image probe = random_probe(rng, 128, Kind::Smooth);
  for (uint32_t n : {1u, 2u, 3u, 5u, 7u, 13u, 24u, 37u, 64u, 100u}) {
    const LightSet set = cut(probe, n);
    EXPECT_EQ(set.produced, n);
    EXPECT_TRUE(set.note.empty()) << set.note;
  }
}

TEST(MedianCut, UniformProbeWithFourLightsGivesQuadrants) {
  // The whole map is wider than tall in angle (2pi x mean sin = 4 > pi): cut at the middle
  // column; each half is then taller than wide (2 < pi): cut at the equator.
  const Image probe = Image::make(64, 32, 3, 1.0f);
  const LightSet set = cut(probe, 4);
  std::vector<TexelRect> rects;
  for (const auto& l : set.lights) rects.push_back(l.rect);
  const std::vector<TexelRect> want{{0, 0, 32, 16}, {32, 0, 64, 16}, {0, 16, 32, 32}, {32, 16, 64, 32}};
  EXPECT_EQ(rects, want);
}

TEST(MedianCut, EnergyIsBalancedOnASmoothProbe) {
  // Measured max/min luminance energy on this 256x128 probe: 1.085 (N=16), 1.200 (N=64),
  // 1.597 (N=256): cuts fall on texel boundaries, so small regions balance less well.
  // Between powers of two the largest regions are halved first, so N=24 gives 2.05.
  std::mt19937 rng(4);
  const Image probe = random_probe(rng, 128, Kind::Smooth);
  EXPECT_LT(balance_ratio(cut(probe, 16)), 1.15);
  EXPECT_LT(balance_ratio(cut(probe, 64)), 1.3);
  EXPECT_LT(balance_ratio(cut(probe, 256)), 1.7);
  EXPECT_LT(balance_ratio(cut(probe, 24)), 2.2);
}

TEST(MedianCut, OneLightHoldsAllTheEnergyAtTheCentroid) {
  std::mt19937 rng(5);
  const Image probe = random_probe(rng, 32, Kind::Hdr);
  const LightSet set = cut(probe, 1);
  ASSERT_EQ(set.lights.size(), 1u);
  const Totals total = direct_energy(probe, whole(probe));
  EXPECT_NEAR(set.lights[0].energy.g, double(total.g), 1e-12 * double(total.g));
  EXPECT_EQ(set.lights[0].rect, whole(probe));
  glm::dvec3 centroid(0.0);
  for (uint32_t y = 0; y < probe.height; ++y)
    for (uint32_t x = 0; x < probe.width; ++x)
      centroid += pem::luminance(probe.rgb(x, y)) * pem::texel_solid_angle(y, probe.width, probe.height) *
                  texel_direction(probe, x, y);
  centroid = glm::normalize(centroid);
  EXPECT_NEAR(glm::dot(set.lights[0].direction, centroid), 1.0, 1e-12);
  EXPECT_NEAR(set.lights[0].solid_angle, 4 * std::numbers::pi, 1e-2);
}

TEST(MedianCut, MoreLightsThanLitTexelsGivesFewerWithANote) {
  Image probe = Image::make(64, 32, 3);
  const std::vector<std::pair<uint32_t, uint32_t>> lit{{3, 4}, {40, 9}, {41, 9}, {20, 30}, {63, 0}};
  for (auto [x, y] : lit) probe.at(x, y)[0] = 2.0f;
  const LightSet set = cut(probe, 1000);
  EXPECT_LT(set.produced, 1000u);
  EXPECT_FALSE(set.note.empty());
  // Every lit texel ends in a light of its own; the rest of the map is zero-energy lights.
  std::size_t with_energy = 0;
  for (const auto& l : set.lights) {
    if (pem::luminance(l.energy) == 0.0) continue;
    ++with_energy;
    EXPECT_EQ(l.rect.texels(), 1u);
    EXPECT_GT(l.energy.r, 0.0);
  }
  EXPECT_EQ(with_energy, lit.size());
}

TEST(MedianCut, BlackProbeGivesOneZeroLightOverTheMapWithANote) {
  const Image probe = Image::make(32, 16, 3);
  const LightSet set = cut(probe, 8);
  ASSERT_EQ(set.lights.size(), 1u);
  EXPECT_EQ(set.produced, 1u);
  EXPECT_EQ(set.lights[0].rect, whole(probe));
  EXPECT_EQ(set.lights[0].energy, pem::RadiantEnergy(0.0));
  EXPECT_FALSE(set.note.empty());
  const auto& d = set.lights[0].direction;
  EXPECT_TRUE(std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.z));
  EXPECT_NEAR(glm::length(d), 1.0, 1e-12);
  EXPECT_TRUE(std::isfinite(set.lights[0].angular_radius));
}

TEST(MedianCut, IsolatedBrightTexelGetsALightOfItsOwn) {
  Image probe = Image::make(256, 128, 3, 1.0f);
  const uint32_t sx = 77, sy = 40;
  for (uint32_t c = 0; c < 3; ++c) probe.at(sx, sy)[c] = 1e6f;
  const LightSet set = cut(probe, 16);
  const auto& brightest = set.lights.front();
  EXPECT_EQ(brightest.rect, (TexelRect{sx, sy, sx + 1, sy + 1}));
  EXPECT_NEAR(brightest.energy.g, 1e6 * pem::texel_solid_angle(sy, 256, 128), 1e-6);
  EXPECT_NEAR(glm::dot(brightest.direction, texel_direction(probe, sx, sy)), 1.0, 1e-12);
  EXPECT_NEAR(brightest.angular_radius, 0.0, 1e-12);
}

TEST(MedianCut, TinyRadiancePartitionsLikeUnitRadiance) {
  // Scaling by 2^-100 (about 8e-31) is exact in float and double, so any difference in
  // the partition would come from underflow or absolute thresholds.
  std::mt19937 rng(6);
  const Image probe = random_probe(rng, 64, Kind::Hdr);
  Image tiny = probe;
  for (float& v : tiny.pixels) v = std::ldexp(v, -100);
  const LightSet a = cut(probe, 40), b = cut(tiny, 40);
  ASSERT_EQ(a.lights.size(), b.lights.size());
  pem::RadiantEnergy sum(0.0);
  for (std::size_t i = 0; i < a.lights.size(); ++i) {
    EXPECT_EQ(a.lights[i].rect, b.lights[i].rect);
    sum += b.lights[i].energy;
  }
  const Totals total = direct_energy(tiny, whole(tiny));
  EXPECT_GT(total.g, 0.0L);
  EXPECT_NEAR(sum.g, double(total.g), 1e-9 * double(total.g));
}

TEST(MedianCut, SunInADimSkyIsIsolatedBySixteenLights) {
  // A 2x2-texel sun of 1.6e5 on a 512x256 sky of about 5: 56 % of the power in 0.003 % of
  // the texels, like the spiaggia probe of spec/accuracy-notes.md.
  Image probe = Image::make(512, 256, 3);
  for (uint32_t y = 0; y < probe.height; ++y)
    for (uint32_t x = 0; x < probe.width; ++x) {
      float* p = probe.at(x, y);
      p[0] = 3.0f, p[1] = 4.0f, p[2] = float(6.0 + 2.5 * y / probe.height);
    }
  const TexelRect sun{300, 60, 302, 62};
  for (uint32_t y = sun.y0; y < sun.y1; ++y)
    for (uint32_t x = sun.x0; x < sun.x1; ++x)
      for (uint32_t c = 0; c < 3; ++c) probe.at(x, y)[c] = 1.6e5f;
  const double sun_energy = double(direct_energy(probe, sun).g);
  double held = 0;
  for (const auto& l : cut(probe, 16).lights) {
    const bool has_sun = l.rect.x0 < sun.x1 && sun.x0 < l.rect.x1 && l.rect.y0 < sun.y1 && sun.y0 < l.rect.y1;
    if (!has_sun) continue;
    EXPECT_LE(l.rect.texels(), sun.texels());
    EXPECT_LT(l.angular_radius, 1.0 * std::numbers::pi / 180);
    held += l.energy.g;
  }
  EXPECT_NEAR(held, sun_energy, 1e-3 * sun_energy);
}

TEST(MedianCut, MedianEnergyCutsThroughTheBrighterOfTwoBlobs) {
  // Blobs of energy 3:1 on black: the balanced cut lies inside the brighter one.
  const Image probe = two_blobs();
  const LightSet set = cut(probe, 2);
  ASSERT_EQ(set.lights.size(), 2u);
  EXPECT_EQ(set.lights[0].rect, (TexelRect{0, 0, 13, 32}));  // 3 of the 4 bright columns: 56 %
}

TEST(MedianCut, MinVarianceCutsBetweenTwoBlobs) {
  // Each blob whole on its own side; the cut sits mid-gap (ties go to the middle).
  const Image probe = two_blobs();
  const LightSet set = cut(probe, 2, SplitMethod::MinVariance);
  ASSERT_EQ(set.lights.size(), 2u);
  EXPECT_EQ(set.lights[0].rect, (TexelRect{0, 0, 32, 32}));
  EXPECT_EQ(set.lights[1].rect, (TexelRect{32, 0, 64, 32}));
}

TEST(MedianCut, ZeroLightsIsInvalidArgument) {
  const auto result = pem::median_cut(Image::make(8, 4, 3, 1.0f), {0});
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, pem::ErrorCode::InvalidArgument);
}

TEST(MedianCut, NonFiniteProbeIsInvalidArgument) {
  Image probe = Image::make(8, 4, 3, 1.0f);
  probe.at(2, 1)[1] = std::numeric_limits<float>::quiet_NaN();
  const auto result = pem::median_cut(probe, {4});
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, pem::ErrorCode::InvalidArgument);
}

}  // namespace
