#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "gpu_test.hpp"
#include "test_inputs.hpp"
#include "pem/pem_build.hpp"
#include "pem/pem_levels.hpp"
#include "pem/pem_stack.hpp"
#include "probe/equirect.hpp"
#include "probe/median_cut.hpp"

namespace {

using pem::testing::smooth_probe;

using pem::Direction;
using pem::Glossiness;
using pem::Image;
using pem::Light;
using pem::PemBuildParams;
using pem::PemFilter;
using pem::PemSet;
using pem::TexelRect;
using pem::testing::GpuTest;

constexpr double kPi = std::numbers::pi;
constexpr PemFilter kFilters[] = {PemFilter::Fast, PemFilter::Exact};

const char* name(PemFilter f) { return f == PemFilter::Fast ? "fast" : "exact"; }

Image random_probe(uint32_t width, uint32_t seed, float sigma = 1.0f) {
  std::mt19937 rng(seed);
  std::lognormal_distribution<float> radiance(0.0f, sigma);
  Image probe = Image::make(width, width / 2, 3);
  for (float& v : probe.pixels) v = radiance(rng);
  return probe;
}


std::vector<Light> regions(const Image& probe, uint32_t n) {
  auto set = pem::median_cut(probe, {n, pem::SplitMethod::MedianEnergy});
  EXPECT_TRUE(set.ok());
  return set.ok() ? set->lights : std::vector<Light>{};
}

std::vector<Light> whole(const Image& probe) {
  Light l;
  l.rect = {0, 0, probe.width, probe.height};
  return {l};
}

PemBuildParams params(PemFilter filter, uint32_t base, double gmin = 0.0, double gmax = 1.0) {
  PemBuildParams p;
  p.filter = filter;
  p.base_width = base;
  p.min_glossiness = gmin;
  p.max_glossiness = gmax;
  return p;
}

PemSet build(pem::gpu::Context& ctx, const Image& probe, const std::vector<Light>& lights, const PemBuildParams& p) {
  auto set = pem::build_pem_set_gpu(ctx, probe, lights, p);
  EXPECT_TRUE(set.ok()) << (set.ok() ? "" : set.error().message);
  return set.ok() ? std::move(set).value() : PemSet{};
}

// Level k of every stack added up, as a dense image.
Image level_sum(const PemSet& set, size_t k) {
  const auto& first = set.stacks.at(0).levels.at(k);
  Image sum = Image::make(first.width, first.height, 3);
  for (const auto& stack : set.stacks) {
    const Image img = pem::pem_level_image(stack.levels[k]);
    for (size_t i = 0; i < img.pixels.size(); ++i) sum.pixels[i] += img.pixels[i];
  }
  return sum;
}

glm::dvec3 lookup_sum(const PemSet& set, const Direction& r, double g) {
  glm::dvec3 v(0.0);
  for (const auto& stack : set.stacks) v += pem::pem_lookup(stack, r, Glossiness{g});
  return v;
}

pem::RadiantEnergy rect_energy(const Image& probe, const TexelRect& r) {
  pem::RadiantEnergy e(0.0);
  for (uint32_t y = r.y0; y < r.y1; ++y) {
    glm::dvec3 row(0.0);
    for (uint32_t x = r.x0; x < r.x1; ++x) row += glm::dvec3(probe.rgb(x, y));
    e += row * pem::texel_solid_angle(y, probe.width, probe.height);
  }
  return e;
}

std::vector<Direction> random_directions(int count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n;
  std::vector<Direction> dirs;
  while (int(dirs.size()) < count) {
    const Direction d{n(rng), n(rng), n(rng)};
    if (glm::length(d) > 1e-3) dirs.push_back(glm::normalize(d));
  }
  return dirs;
}

bool all_finite(const PemSet& set) {
  for (const auto& s : set.stacks)
    for (const auto& l : s.levels)
      for (float v : l.rgb)
        if (!std::isfinite(v)) return false;
  return true;
}

// ---- The level layout and the g mapping ------------------------------------------------

TEST(PemLevels, LayoutRunsFromTheMirrorToLambertWithFallingGlossiness) {
  for (uint32_t base : {8u, 16u, 32u, 64u, 128u, 256u, 512u, 1024u}) {
    SCOPED_TRACE(base);
    auto layout = pem::pem_layout(base);
    ASSERT_TRUE(layout.ok());
    const auto& lv = layout->levels;
    ASSERT_GE(lv.size(), 2u);
    EXPECT_EQ(lv.front().width, base);
    EXPECT_EQ(lv.front().glossiness, 1.0);
    EXPECT_EQ(lv.back().glossiness, 0.0);
    EXPECT_EQ(lv.back().exponent, 1.0);
    EXPECT_EQ(lv.back().width, std::min(32u, base));
    for (size_t k = 1; k < lv.size(); ++k) {
      EXPECT_LT(lv[k].glossiness, lv[k - 1].glossiness);
      EXPECT_EQ(lv[k].height * 2, lv[k].width);
      EXPECT_TRUE(lv[k].width == lv[k - 1].width / 2 || lv[k].width == lv[k - 1].width);
      EXPECT_GE(lv[k].width, std::min(32u, base));
      if (k + 1 < lv.size()) {
        EXPECT_NEAR(lv[k].exponent, 1.0 / (1.0 - lv[k].glossiness), 1e-9 * lv[k].exponent);
        EXPECT_NEAR(lv[k].exponent, pem::kPemFitScale / lv[k].variance - pem::kPemFitOffset, 1e-9 * lv[k].exponent);
        EXPECT_GE(lv[k].exponent, pem::kPemMinPyramidExponent);
      }
    }
  }
  const auto l256 = pem::pem_layout(256).value();
  std::vector<uint32_t> widths;
  for (const auto& l : l256.levels) widths.push_back(l.width);
  EXPECT_EQ(widths, (std::vector<uint32_t>{256, 128, 64, 32, 32, 32}));
  EXPECT_FALSE(pem::pem_layout(0).ok());
  EXPECT_FALSE(pem::pem_layout(4).ok());
  EXPECT_FALSE(pem::pem_layout(96).ok());
}

TEST(PemLevels, BlendWeightIsTheL2OptimalMixOfTwoGaussiansForAPointSource) {
  const std::vector<double> v = {1e-4, 0.01, 0.05, 1.0 / 3.0};
  const auto g_of = [](double var) { return (1.0 - 3.0 * var) / (1.0 - 2.0 * var); };  // inverse of v(g)
  const auto at = [&](double gloss) { return pem::pem_blend(v, Glossiness{gloss}); };
  EXPECT_EQ(at(1.0).lower, 0u);
  EXPECT_EQ(at(1.0).t, 0.0);
  EXPECT_EQ(at(0.0).lower, 3u);
  EXPECT_EQ(at(0.0).t, 0.0);
  EXPECT_EQ(at(-0.5).lower, 3u);
  EXPECT_NEAR(at(g_of(0.01)).t, 0.0, 1e-9);  // exactly level 1
  EXPECT_NEAR(at(g_of(0.01 + 1e-12)).t, 0.0, 1e-6);
  EXPECT_NEAR(at(g_of(0.05 - 1e-12)).t, 1.0, 1e-6);
  // The weight by hand at v = 0.02 between va = 0.01 and vb = 0.05.
  const auto A = [](double x, double y) { return 1.0 / (x + y); };
  const double t = (A(0.01, 0.01) - A(0.01, 0.05) - A(0.01, 0.02) + A(0.05, 0.02)) /
                   (A(0.01, 0.01) + A(0.05, 0.05) - 2 * A(0.01, 0.05));
  const auto b = at(g_of(0.02));
  EXPECT_EQ(b.lower, 1u);
  EXPECT_EQ(b.upper, 2u);
  EXPECT_NEAR(b.t, t, 1e-9);
  // Monotone in v, and near a mirror level the sharper level's weight falls fast.
  double prev = 0.0;
  for (int i = 1; i < 100; ++i) {
    const double t_i = at(g_of(1e-4 + (0.01 - 1e-4) * i / 100.0)).t;
    EXPECT_GE(t_i, prev);
    prev = t_i;
  }
  EXPECT_GT(at(g_of(0.005)).t, 0.9);
  EXPECT_EQ(pem::pem_exponent(Glossiness{1.0}), std::numeric_limits<double>::infinity());
  EXPECT_NEAR(pem::pem_exponent(Glossiness{0.5}), 2.0, 1e-15);
  EXPECT_NEAR(pem::pem_blend_variance(0.5, 64), 0.25, 1e-15);
  // The mirror level stands for its widest cloud of taps, one texel per axis.
  EXPECT_NEAR(pem::pem_blend_variance(1.0, 64), std::pow(kPi / 64, 2), 1e-15);
}

TEST(PemLevels, NeededLevelsAreTheRangeAndOneNeighbourOnEachSide) {
  const auto layout = pem::pem_layout(256).value();
  const auto& lv = layout.levels;
  ASSERT_EQ(lv.size(), 6u);
  std::vector<bool> all(6, true);
  EXPECT_EQ(pem::pem_needed_levels(layout, 0.0, 1.0), all);
  // [g_4, g_3]: levels 3 and 4 inside, 2 above, 5 below.
  EXPECT_EQ(pem::pem_needed_levels(layout, lv[4].glossiness, lv[3].glossiness),
            (std::vector<bool>{false, false, true, true, true, true}));
  // A single g between two levels needs those two.
  const double mid = 0.5 * (lv[1].glossiness + lv[2].glossiness);
  EXPECT_EQ(pem::pem_needed_levels(layout, mid, mid), (std::vector<bool>{false, true, true, false, false, false}));
  EXPECT_EQ(pem::pem_needed_levels(layout, 1.0, 1.0), (std::vector<bool>{true, true, false, false, false, false}));
}

// ---- The reference lobe integral ---------------------------------------------------------

// A near-mirror lobe (s = 1600 ... 2700 at base 256, between the mirror level and level 1 at
// s = 300) a few texels from a small, very bright light: blending in level 1 put its wide
// tails on the source (2.0x the lobe integral on a studio probe's light, docs/pem.md); the
// mirror level's cloud of taps reads the lobe itself.
TEST(PemLookup, NearMirrorLobeBesideABrightTexelMatchesTheLobeIntegral) {
  Image probe = Image::make(256, 128, 3, 0.1f);
  for (int c = 0; c < 3; ++c) probe.at(58, 33)[c] = 3000.0f;
  const PemSet set = pem::build_pem_set_cpu(probe, whole(probe), params(PemFilter::Fast, 256));
  const TexelRect all{0, 0, 256, 128};
  const double texel = 2.0 * kPi / 256.0;
  for (double s : {1600.0, 2700.0}) {
    const double g = 1.0 - 1.0 / s;
    double squared = 0.0, sum = 0.0;
    int n = 0;
    // Along the row through the source and across it, from its centre to 3 texels away.
    for (double du : {0.0, 0.5, 1.0, 1.5, 2.0, 3.0})
      for (double dv : {0.0, 1.0}) {
        const glm::dvec2 uv((58.5 + du) / 256.0, (33.5 + dv * du * 0.5) / 128.0);
        const Direction r = pem::uv_to_direction(uv);
        const double v = pem::pem_lookup(set.stacks[0], r, Glossiness{g}).x;
        const double x = pem::exact_lobe_integral(probe, all, r, Glossiness{g}).x;
        squared += (v - x) * (v - x);
        sum += x;
        ++n;
      }
    const double rel = std::sqrt(squared / n) / (sum / n);
    std::printf("s = %.0f: lookups beside a bright texel, relative RMS error %.3f\n", s, rel);
    EXPECT_LT(rel, 0.15) << "s = " << s << " (texel " << texel << " rad)";
  }
}

TEST(PemLobeIntegral, IsFiniteForEveryGlossinessAndTendsToTheMirror) {
  const Image probe = random_probe(64, 3);
  const TexelRect all{0, 0, 64, 32};
  const TexelRect part{10, 4, 30, 20};
  for (const Direction& r : random_directions(10, 5)) {
    for (double g : {0.0, 1e-7, 0.5, 1.0 - 1e-7, 1.0})
      for (const TexelRect& rect : {all, part}) {
        const glm::dvec3 v = pem::exact_lobe_integral(probe, rect, r, Glossiness{g});
        for (int c = 0; c < 3; ++c) {
          EXPECT_TRUE(std::isfinite(v[c])) << g;
          EXPECT_GE(v[c], 0.0);
        }
      }
    const glm::dvec3 mirror = pem::exact_lobe_integral(probe, all, r, Glossiness{1.0});
    const glm::dvec3 near_mirror = pem::exact_lobe_integral(probe, all, r, Glossiness{1.0 - 1e-7});
    EXPECT_NEAR(near_mirror.r, mirror.r, 1e-3 * mirror.r);
    EXPECT_NEAR(mirror.g, pem::sample_bilinear(probe, pem::direction_to_uv(r)).g, 1e-12);
  }
  const Image constant = Image::make(64, 32, 3, 3.0f);
  for (double g : {0.0, 1e-7, 0.5, 0.9, 0.99, 0.999, 1.0 - 1e-7, 1.0})
    EXPECT_NEAR(pem::exact_lobe_integral(constant, all, {0.6, 0.0, 0.8}, Glossiness{g}).b, 3.0, 1e-9) << g;
}

// ---- Builds -------------------------------------------------------------------------------

TEST_F(GpuTest, PemStacksOfAllRegionsAddUpToTheStackOfTheWholeProbe) {
  const Image probe = random_probe(128, 11);
  const auto lights = regions(probe, 16);
  for (PemFilter f : kFilters) {
    SCOPED_TRACE(name(f));
    const PemSet parts = build(gpu(), probe, lights, params(f, 64));
    const PemSet one = build(gpu(), probe, whole(probe), params(f, 64));
    ASSERT_FALSE(parts.stacks.empty());
    ASSERT_FALSE(one.stacks.empty());
    for (size_t k = 0; k < one.stacks[0].levels.size(); ++k) {
      const Image sum = level_sum(parts, k);
      const Image ref = pem::pem_level_image(one.stacks[0].levels[k]);
      float peak = 0.0f;
      for (float v : ref.pixels) peak = std::max(peak, v);
      for (size_t i = 0; i < ref.pixels.size(); ++i)
        ASSERT_NEAR(sum.pixels[i], ref.pixels[i], 1e-5 * peak + 1e-5 * ref.pixels[i]) << "level " << k << " at " << i;
    }
  }
}

TEST_F(GpuTest, PemEveryLevelKeepsTheEnergyOfItsRegion) {
  const Image probe = random_probe(128, 12);
  const auto lights = regions(probe, 16);
  for (PemFilter f : kFilters) {
    SCOPED_TRACE(name(f));
    const PemSet set = build(gpu(), probe, lights, params(f, 64));
    double worst = 0.0;
    for (size_t i = 0; i < lights.size(); ++i) {
      const auto expected = rect_energy(probe, lights[i].rect);
      for (size_t k = 0; k < set.stacks[i].levels.size(); ++k) {
        const auto e = pem::pem_level_energy(set.stacks[i].levels[k]);
        for (int c = 0; c < 3; ++c) {
          worst = std::max(worst, std::abs(e[c] / expected[c] - 1.0));
          EXPECT_NEAR(e[c], expected[c], 5e-3 * expected[c]) << "region " << i << " level " << k;
        }
      }
    }
    std::printf("[ %s ] largest energy error over 16 regions x every level: %.3g %%\n", name(f), 100.0 * worst);
  }
}

TEST_F(GpuTest, PemConstantProbeStaysConstantAtEveryLevelAndDirection) {
  const Image probe = Image::make(128, 64, 3, 2.0f);
  const auto lights = regions(probe, 8);
  for (PemFilter f : kFilters) {
    SCOPED_TRACE(name(f));
    const PemSet set = build(gpu(), probe, lights, params(f, 64));
    for (size_t k = 0; k < set.stacks[0].levels.size(); ++k) {
      const Image sum = level_sum(set, k);
      for (float v : sum.pixels) ASSERT_NEAR(v, 2.0f, 2e-3f) << "level " << k;
    }
    for (const Direction& r : random_directions(40, 2))
      for (double g : {0.0, 0.3, 0.6, 0.9, 0.97, 0.99, 0.999, 1.0}) {
        const glm::dvec3 v = lookup_sum(set, r, g);
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(v[c], 2.0, 2e-3) << "g " << g;
      }
  }
}

TEST_F(GpuTest, PemSingleTexelOfAMillionKeepsItsEnergyAtEveryLevel) {
  // Fast keeps a texel's energy to 0.16 % at its pyramid levels wherever it is, poles
  // included (its Lambert level, a lobe integral on 32 x 16, to 0.64 %: docs/pem.md). The
  // exact lobe integral is sampled at texel centres, whose midpoint sum is up to 3 % high
  // for a point within ~20 deg of a pole at the 32-wide levels, so it is checked at
  // 45..135 deg from the pole.
  struct Case {
    PemFilter filter;
    uint32_t row;
  };
  const uint32_t h = 64;
  for (const Case& c : {Case{PemFilter::Fast, 0}, Case{PemFilter::Fast, 1}, Case{PemFilter::Fast, 9},
                        Case{PemFilter::Fast, 20}, Case{PemFilter::Fast, 33}, Case{PemFilter::Exact, 17},
                        Case{PemFilter::Exact, 33}, Case{PemFilter::Exact, 46}}) {
    SCOPED_TRACE(std::string(name(c.filter)) + " row " + std::to_string(c.row));
    Image probe = Image::make(2 * h, h, 3, 0.0f);
    const uint32_t x = 37;
    probe.at(x, c.row)[0] = probe.at(x, c.row)[1] = probe.at(x, c.row)[2] = 1e6f;
    const PemSet set = build(gpu(), probe, whole(probe), params(c.filter, 64));
    ASSERT_TRUE(all_finite(set));
    const double expected = 1e6 * pem::texel_solid_angle(c.row, 2 * h, h);
    for (size_t k = 0; k < set.stacks[0].levels.size(); ++k)
      EXPECT_NEAR(pem::pem_level_energy(set.stacks[0].levels[k]).g, expected, 5e-3 * expected) << "level " << k;
  }
}

TEST_F(GpuTest, PemValuesNear1e30StayFiniteAndProportional) {
  const Image probe = random_probe(128, 13);
  Image tiny = probe;
  for (float& v : tiny.pixels) v *= 1e-30f;
  const auto lights = regions(probe, 8);
  for (PemFilter f : kFilters) {
    SCOPED_TRACE(name(f));
    const PemSet a = build(gpu(), probe, lights, params(f, 64));
    const PemSet b = build(gpu(), tiny, lights, params(f, 64));
    ASSERT_TRUE(all_finite(b));
    for (size_t i = 0; i < a.stacks.size(); ++i)
      for (size_t k = 0; k < a.stacks[i].levels.size(); ++k) {
        const auto& la = a.stacks[i].levels[k].rgb;
        const auto& lb = b.stacks[i].levels[k].rgb;
        ASSERT_EQ(la.size(), lb.size());
        float peak = 0.0f;
        for (float v : la) peak = std::max(peak, v);
        for (size_t t = 0; t < la.size(); ++t)
          if (la[t] > 1e-3f * peak) {
            ASSERT_NEAR(double(lb[t]) * 1e30, la[t], 1e-4 * la[t]);
          }
      }
  }
}

TEST_F(GpuTest, PemSunOf1p6e5SurvivesEveryLevelWithItsEnergy) {
  Image probe = smooth_probe(128);
  // A 2x2-texel sun at about 50 deg from the zenith.
  for (uint32_t y : {17u, 18u})
    for (uint32_t x : {90u, 91u}) probe.at(x, y)[0] = probe.at(x, y)[1] = probe.at(x, y)[2] = 1.6e5f;
  const auto lights = regions(probe, 16);
  size_t sun = lights.size();
  for (size_t i = 0; i < lights.size(); ++i) {
    const TexelRect& r = lights[i].rect;
    if (r.x0 <= 90 && r.x1 > 90 && r.y0 <= 17 && r.y1 > 17) sun = i;
  }
  ASSERT_LT(sun, lights.size());
  for (PemFilter f : kFilters) {
    SCOPED_TRACE(name(f));
    const PemSet set = build(gpu(), probe, lights, params(f, 128));
    ASSERT_TRUE(all_finite(set));
    EXPECT_EQ(set.stacks[sun].levels[0].texel(90, 17).r, 1.6e5);  // above half float's 65504, kept
    // Every region that holds sun texels keeps its energy at every level.
    for (size_t i = 0; i < lights.size(); ++i) {
      const auto expected = rect_energy(probe, lights[i].rect);
      if (expected.r < 1.6e5 * pem::texel_solid_angle(17, 128, 64)) continue;
      for (size_t k = 0; k < set.stacks[i].levels.size(); ++k) {
        const auto e = pem::pem_level_energy(set.stacks[i].levels[k]);
        EXPECT_NEAR(e.r, expected.r, 5e-3 * expected.r) << "region " << i << " level " << k;
      }
    }
  }
}

// The documented lookup error against exact_lobe_integral on a smooth probe (docs/pem.md):
// the largest over 24 directions, as a fraction of the probe's mean radiance.
struct LookupBound {
  double g, exact, fast;
};
constexpr LookupBound kLookupBounds[] = {
    {0.0, 0.02, 0.02},          // the Lambert level (the same in both modes), 32 x 16, bilinear
    {1e-7, 0.02, 0.02},         //
    {0.5, 0.03, 0.04},          // a blend of the last pyramid level (s = 3.6) and Lambert
    {1.0 - 1e-7, 1e-3, 1e-3},   // level 0 at the probe's resolution
    {1.0, 1e-6, 1e-6},          // the mirror: level 0 is the probe
};

TEST_F(GpuTest, PemLookupsAtExtremeGlossinessAreFiniteAndMatchTheLobeIntegral) {
  const Image probe = smooth_probe(128);
  const auto lights = regions(probe, 8);
  const double mean = pem::luminance(rect_energy(probe, {0, 0, 128, 64})) / (4.0 * kPi);
  const auto dirs = random_directions(24, 9);
  double total[2] = {0.0, 0.0};
  for (PemFilter f : kFilters) {
    const PemSet set = build(gpu(), probe, lights, params(f, 128));
    for (const LookupBound& bound : kLookupBounds) {
      double err = 0.0;
      for (const Direction& r : dirs) {
        const glm::dvec3 v = lookup_sum(set, r, bound.g);
        const glm::dvec3 x = pem::exact_lobe_integral(probe, {0, 0, 128, 64}, r, Glossiness{bound.g});
        for (int c = 0; c < 3; ++c) {
          ASSERT_TRUE(std::isfinite(v[c]));
          err = std::max(err, std::abs(v[c] - x[c]) / mean);
        }
      }
      std::printf("[ %s ] g = %-9.7g largest lookup error %.5f x mean radiance\n", name(f), bound.g, err);
      EXPECT_LE(err, f == PemFilter::Exact ? bound.exact : bound.fast) << name(f) << " g = " << bound.g;
      total[f == PemFilter::Fast ? 0 : 1] += err;
    }
  }
  EXPECT_LT(total[1], total[0]);  // exact is the tighter
}

// `channels`: 3, or 4 (RGBA: alpha is ignored).
void expect_gpu_matches_cpu(pem::gpu::Context& ctx, PemFilter filter, uint32_t channels) {
  Image probe = random_probe(128, 21, 2.0f);
  if (channels == 4) {
    Image rgba = Image::make(probe.width, probe.height, 4, 0.25f);
    for (uint32_t y = 0; y < probe.height; ++y)
      for (uint32_t x = 0; x < probe.width; ++x)
        for (int c = 0; c < 3; ++c) rgba.at(x, y)[c] = probe.at(x, y)[c];
    probe = rgba;
  }
  const auto lights = regions(probe, 8);
  const PemBuildParams p = params(filter, 64);
  const PemSet gpu_set = build(ctx, probe, lights, p);
  const PemSet cpu_set = pem::build_pem_set_cpu(probe, lights, p);
  ASSERT_EQ(gpu_set.stacks.size(), cpu_set.stacks.size());
  double worst = 0.0;
  for (size_t i = 0; i < cpu_set.stacks.size(); ++i)
    for (size_t k = 0; k < cpu_set.stacks[i].levels.size(); ++k) {
      const auto& a = gpu_set.stacks[i].levels[k];
      const auto& b = cpu_set.stacks[i].levels[k];
      ASSERT_EQ(a.footprint, b.footprint) << "stack " << i << " level " << k;
      ASSERT_EQ(a.rgb.size(), b.rgb.size());
      float peak = 0.0f;
      for (float v : b.rgb) peak = std::max(peak, v);
      for (size_t t = 0; t < b.rgb.size(); ++t)
        if (b.rgb[t] > 1e-3f * peak) {
          worst = std::max(worst, std::abs(double(a.rgb[t]) - b.rgb[t]) / b.rgb[t]);
          ASSERT_NEAR(a.rgb[t], b.rgb[t], 1e-4 * b.rgb[t]) << "stack " << i << " level " << k << " texel " << t / 3;
        }
    }
  std::printf("[ %s ] largest GPU vs CPU relative difference: %.3g\n", name(filter), worst);
}

TEST_F(GpuTest, PemFastBuildOnTheGpuMatchesTheCpuReference) { expect_gpu_matches_cpu(gpu(), PemFilter::Fast, 3); }

// The fast Lambert level's closed form reads moments that the device sums over its own
// level 0s (float per invocation, then a tree): on a sunny probe, where a wrong moment or a
// dropped group of texels shows at once, they agree with the double-precision reference to
// float rounding. N = 1: one region over the sphere (no closed form); N = 64: small ones.
TEST_F(GpuTest, PemFastLambertMomentsFromTheDeviceEqualTheHostsWithinFloatPrecision) {
  Image probe = smooth_probe(512);
  for (uint32_t y : {70u, 71u})
    for (uint32_t x : {300u, 301u}) probe.at(x, y)[0] = probe.at(x, y)[1] = probe.at(x, y)[2] = 1.6e5f;
  const PemBuildParams p = params(PemFilter::Fast, 256, 0.0, 0.0);
  for (uint32_t n : {1u, 64u}) {
    SCOPED_TRACE("N=" + std::to_string(n));
    const auto lights = regions(probe, n);
    const PemSet gpu_set = build(gpu(), probe, lights, p);
    const PemSet cpu_set = pem::build_pem_set_cpu(probe, lights, p);
    ASSERT_EQ(gpu_set.stacks.size(), lights.size());
    double worst = 0.0;
    for (size_t i = 0; i < lights.size(); ++i) {
      const auto& a = gpu_set.stacks[i].levels.back();
      const auto& b = cpu_set.stacks[i].levels.back();
      ASSERT_TRUE(a.built());
      ASSERT_EQ(a.rgb.size(), b.rgb.size());
      float peak = 0.0f;
      for (float v : b.rgb) peak = std::max(peak, v);
      for (size_t t = 0; t < b.rgb.size(); ++t) {
        const double d = std::abs(double(a.rgb[t]) - b.rgb[t]) / peak;
        worst = std::max(worst, d);
        ASSERT_LE(d, 1e-5) << "stack " << i << " texel " << t / 3;
      }
    }
    std::printf("[ fast N=%u ] Lambert level, largest GPU vs CPU difference / the stack's peak: %.3g\n", n, worst);
  }
}

TEST_F(GpuTest, PemExactBuildOnTheGpuMatchesTheCpuReferenceOnAnRgbaProbe) {
  expect_gpu_matches_cpu(gpu(), PemFilter::Exact, 4);
}

// A Lambert lobe over the whole of a 512 x 256 probe walks 65k source texels per output
// texel: more loop iterations than llvmpipe lets one invocation run (65535), so the exact
// kernel must spread each texel's work over its workgroup.
TEST_F(GpuTest, PemExactBuildMatchesTheCpuWhenOneLobeCoversHalfOfALargeProbe) {
  const Image probe = random_probe(512, 41);
  const auto lights = whole(probe);
  const PemBuildParams p = params(PemFilter::Exact, 256, 0.0, 0.0);
  const PemSet gpu_set = build(gpu(), probe, lights, p);
  const PemSet cpu_set = pem::build_pem_set_cpu(probe, lights, p);
  ASSERT_FALSE(gpu_set.stacks.empty());
  const auto& a = gpu_set.stacks[0].levels.back();
  const auto& b = cpu_set.stacks[0].levels.back();
  ASSERT_TRUE(a.built());
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  for (size_t t = 0; t < b.rgb.size(); ++t) ASSERT_NEAR(a.rgb[t], b.rgb[t], 1e-4 * b.rgb[t]) << "texel " << t / 3;
}

// Fast footprints from a GPU build; exact ones from the planning function the builder uses
// (the GPU-vs-CPU tests check that builds have exactly these footprints).
TEST_F(GpuTest, PemFootprintsOfAllStacksStayNearOneLevelArea) {
  const Image probe = random_probe(512, 31);
  const auto layout = pem::pem_layout(128).value();
  for (uint32_t n : {16u, 64u}) {
    const auto lights = regions(probe, n);
    const PemSet set = build(gpu(), probe, lights, params(PemFilter::Fast, 128));
    for (PemFilter f : kFilters) {
      std::printf("[ %s N=%u ] footprint area / level area:", name(f), n);
      for (size_t k = 0; k < layout.levels.size(); ++k) {
        const auto& spec = layout.levels[k];
        uint64_t area = 0;
        for (size_t i = 0; i < lights.size(); ++i) {
          if (f == PemFilter::Fast || k == 0) {
            area += set.stacks[i].levels[k].footprint.texels();
          } else {
            area += pem::pem_exact_footprint(lights[i].rect, probe.width, probe.height,
                                             pem::pem_lobe(spec.exponent).reach, spec.width, spec.height)
                        .texels();
          }
        }
        const double factor = double(area) / (double(spec.width) * spec.height);
        std::printf(" %.2f", factor);
        if (k == 0) {
          EXPECT_LE(factor, 1.5) << name(f) << " N=" << n;
        }
      }
      std::printf("\n");
    }
  }
}

TEST_F(GpuTest, PemStackMemoryGrowsWithTheProbeNotWithTheNumberOfRegions) {
  const Image probe = random_probe(512, 32);
  const PemSet one = build(gpu(), probe, regions(probe, 1), params(PemFilter::Fast, 256));
  const PemSet many = build(gpu(), probe, regions(probe, 64), params(PemFilter::Fast, 256));
  const double dense_per_stack = double(one.stacks[0].bytes());
  std::printf("[ fast ] bytes: N=1 %zu, N=64 %zu (%.2f x N=1; dense would be 64 x)\n", one.bytes(), many.bytes(),
              double(many.bytes()) / dense_per_stack);
  EXPECT_LT(double(many.bytes()), 4.0 * dense_per_stack);
}

// Per-level relative L2 error of fast against exact (summed over the stacks), on a smooth
// probe with a 2x2-texel sun, 256 x 128, base 128: the bounds of docs/pem.md.
TEST_F(GpuTest, PemFastMatchesExactPerLevelWithinTheDocumentedBounds) {
  Image probe = smooth_probe(256);
  for (uint32_t y : {33u, 34u})
    for (uint32_t x : {180u, 181u}) probe.at(x, y)[0] = probe.at(x, y)[1] = probe.at(x, y)[2] = 2e4f;
  const auto lights = regions(probe, 16);
  const PemSet fast = build(gpu(), probe, lights, params(PemFilter::Fast, 128));
  const PemSet exact = build(gpu(), probe, lights, params(PemFilter::Exact, 128));
  const double bounds[] = {0.0, 0.13, 0.08, 0.08, 0.005};
  ASSERT_EQ(fast.stacks[0].levels.size(), std::size(bounds));
  for (size_t k = 0; k < std::size(bounds); ++k) {
    const Image a = level_sum(fast, k), b = level_sum(exact, k);
    double err = 0.0, ref = 0.0;
    for (uint32_t y = 0; y < a.height; ++y) {
      const double omega = pem::texel_solid_angle(y, a.width, a.height);
      for (uint32_t x = 0; x < a.width; ++x)
        for (int c = 0; c < 3; ++c) {
          const double d = double(a.at(x, y)[c]) - b.at(x, y)[c];
          err += omega * d * d;
          ref += omega * double(b.at(x, y)[c]) * b.at(x, y)[c];
        }
    }
    const double rel = std::sqrt(err / ref);
    std::printf("[ fast vs exact ] level %zu (g = %.6f): relative L2 %.4f (bound %.2f)\n", k,
                fast.stacks[0].levels[k].glossiness, rel, bounds[k]);
    EXPECT_LE(rel, bounds[k] + 1e-6) << "level " << k;
  }
}

TEST_F(GpuTest, PemOnlyTheLevelsForTheGlossinessRangeAreBuilt) {
  const Image probe = smooth_probe(128);
  const auto lights = regions(probe, 4);
  for (PemFilter f : kFilters) {
    SCOPED_TRACE(name(f));
    const PemSet full = build(gpu(), probe, lights, params(f, 128));
    const PemSet part = build(gpu(), probe, lights, params(f, 128, 0.5, 0.5));
    const auto layout = pem::pem_layout(128).value();
    const auto needed = pem::pem_needed_levels(layout, 0.5, 0.5);
    size_t built = 0;
    for (size_t k = 0; k < layout.levels.size(); ++k) {
      EXPECT_EQ(part.stacks[0].levels[k].built(), bool(needed[k])) << "level " << k;
      built += part.stacks[0].levels[k].built();
    }
    EXPECT_EQ(built, 2u);
    EXPECT_LT(part.bytes(), full.bytes());
    for (const Direction& r : random_directions(10, 4)) {
      const glm::dvec3 a = lookup_sum(part, r, 0.5), b = lookup_sum(full, r, 0.5);
      EXPECT_NEAR(a.g, b.g, 1e-6 * b.g);
    }
  }
}

TEST_F(GpuTest, PemBuildRejectsInvalidInputs) {
  const Image probe = random_probe(64, 1);
  const auto lights = whole(probe);
  const auto code = [&](const Image& p, const std::vector<Light>& l, const PemBuildParams& bp) {
    auto r = pem::build_pem_set_gpu(gpu(), p, l, bp);
    return r.ok() ? std::string("ok") : std::string(pem::to_string(r.error().code));
  };
  const std::string invalid = pem::to_string(pem::ErrorCode::InvalidArgument);
  EXPECT_EQ(code(probe, lights, params(PemFilter::Fast, 48)), invalid);
  EXPECT_EQ(code(Image::make(64, 64, 3, 1.0f), lights, params(PemFilter::Fast, 64)), invalid);
  EXPECT_EQ(code(probe, {}, params(PemFilter::Fast, 64)), invalid);
  EXPECT_EQ(code(probe, lights, params(PemFilter::Fast, 64, 0.8, 0.2)), invalid);
  std::vector<Light> outside = lights;
  outside[0].rect.x1 = 65;
  EXPECT_EQ(code(probe, outside, params(PemFilter::Fast, 64)), invalid);
  EXPECT_EQ(code(probe, lights, params(PemFilter::Fast, 256)), "ok");  // base clamps to the probe's width
  const Image wide = Image::make(2048, 1024, 3, 1.0f);
  EXPECT_EQ(code(wide, whole(wide), params(PemFilter::Fast, 8)), pem::to_string(pem::ErrorCode::Unsupported));
  EXPECT_THROW(pem::build_pem_set_cpu(probe, {}, params(PemFilter::Fast, 64)), std::invalid_argument);
}

}  // namespace
