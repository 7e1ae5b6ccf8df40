// LDR-FLIP (api/flip.hpp) and the perceptual error of compare_images.
// Expected values are derived here from the paper's formulas with separate arithmetic.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "flip.hpp"
#include "image/display_transform.hpp"
#include "image_metrics.hpp"
#include "test_inputs.hpp"

namespace {

using pem::Image;

Image random_image(uint32_t w, uint32_t h, unsigned seed) { return pem::testing::random_rgb(w, h, seed); }

Image flat(uint32_t w, uint32_t h, float r, float g, float b) {
  Image img = Image::make(w, h, 3);
  for (size_t i = 0; i < img.pixels.size(); i += 3) {
    img.pixels[i] = r;
    img.pixels[i + 1] = g;
    img.pixels[i + 2] = b;
  }
  return img;
}

double mean(const Image& map) {
  double sum = 0;
  for (float v : map.pixels) sum += v;
  return sum / double(map.pixels.size());
}

// The colour term of FLIP for two flat sRGB colours, from the paper's formulas: sRGB ->
// linear -> XYZ (D65) -> CIELAB -> Hunt-adjusted -> HyAB -> ^0.7 -> remapped by cmax.
struct HandLab {
  double l, a, b;
};

double decode(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }

HandLab hunt_lab_of_linear(double r, double g, double b) {
  // FLIP's sRGB-to-XYZ matrix (D65), whose row sums are the white point.
  const double m[3][3] = {{10135552.0 / 24577794, 8788810.0 / 24577794, 4435075.0 / 24577794},
                          {2613072.0 / 12288897, 8788810.0 / 12288897, 887015.0 / 12288897},
                          {1425312.0 / 73733382, 8788810.0 / 73733382, 70074185.0 / 73733382}};
  const double x = m[0][0] * r + m[0][1] * g + m[0][2] * b;
  const double y = m[1][0] * r + m[1][1] * g + m[1][2] * b;
  const double z = m[2][0] * r + m[2][1] * g + m[2][2] * b;
  const double xn = m[0][0] + m[0][1] + m[0][2], yn = m[1][0] + m[1][1] + m[1][2], zn = m[2][0] + m[2][1] + m[2][2];
  const auto f = [](double t) {
    const double d = 6.0 / 29.0;
    return t > d * d * d ? std::cbrt(t) : t / (3 * d * d) + 4.0 / 29.0;
  };
  const double l = 116 * f(y / yn) - 16;
  const double a = 500 * (f(x / xn) - f(y / yn)), bb = 200 * (f(y / yn) - f(z / zn));
  return {l, 0.01 * l * a, 0.01 * l * bb};
}

double hand_hyab(HandLab p, HandLab q) { return std::abs(p.l - q.l) + std::hypot(p.a - q.a, p.b - q.b); }

double hand_colour_term(double hyab_distance) {
  const double cmax = std::pow(hand_hyab(hunt_lab_of_linear(0, 1, 0), hunt_lab_of_linear(0, 0, 1)), 0.7);
  const double e = std::pow(hyab_distance, 0.7);
  return e < 0.4 * cmax ? 0.95 * e / (0.4 * cmax) : 0.95 + 0.05 * (e - 0.4 * cmax) / (0.6 * cmax);
}

TEST(Flip, IdenticalImagesGiveExactlyZeroEverywhere) {
  const Image img = random_image(37, 29, 1);
  auto map = pem::api::ldr_flip(img, img);
  ASSERT_TRUE(map.ok()) << map.error().message;
  ASSERT_EQ(map->channels, 1u);
  ASSERT_EQ(map->pixels.size(), size_t(37 * 29));
  for (float v : map->pixels) ASSERT_EQ(v, 0.0f);
}

TEST(Flip, ErrorStaysWithinZeroAndOneForRandomImages) {
  // Uniform noise, and the extremes of the cube (the largest colour differences).
  std::mt19937 rng(7);
  std::bernoulli_distribution coin;
  Image a = Image::make(48, 40, 3), b = a;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    a.pixels[i] = coin(rng) ? 1.0f : 0.0f;
    b.pixels[i] = coin(rng) ? 1.0f : 0.0f;
  }
  for (const auto& [test, ref] : {std::pair{random_image(48, 40, 2), random_image(48, 40, 3)}, std::pair{a, b}}) {
    auto map = pem::api::ldr_flip(test, ref);
    ASSERT_TRUE(map.ok());
    const auto [lo, hi] = std::minmax_element(map->pixels.begin(), map->pixels.end());
    EXPECT_GE(*lo, 0.0f);
    EXPECT_LE(*hi, 1.0f);
    EXPECT_GT(*hi, 0.5f);  // and the images do differ
  }
}

TEST(Flip, BlackAgainstWhiteIsTheRemappedLightnessDifferenceOf100) {
  // Flat images have no features, so FLIP is the colour term: black is L* 0, white L* 100
  // with a* = b* = 0, a HyAB distance of exactly 100.
  const double expected = hand_colour_term(100.0);
  EXPECT_NEAR(expected, 0.96738, 1e-5);  // (100^0.7 - 0.4 cmax) / (0.6 cmax) above 0.95
  auto map = pem::api::ldr_flip(flat(12, 9, 0, 0, 0), flat(12, 9, 1, 1, 1));
  ASSERT_TRUE(map.ok());
  for (float v : map->pixels) ASSERT_NEAR(v, expected, 1e-7);  // a float ulp
}

TEST(Flip, TwoFlatColoursGiveTheHyabColourTermAlone) {
  const float t[3] = {0.2f, 0.5f, 0.8f}, r[3] = {0.3f, 0.4f, 0.6f};
  const HandLab lt = hunt_lab_of_linear(decode(t[0]), decode(t[1]), decode(t[2]));
  const HandLab lr = hunt_lab_of_linear(decode(r[0]), decode(r[1]), decode(r[2]));
  const double expected = hand_colour_term(hand_hyab(lt, lr));
  auto map = pem::api::ldr_flip(flat(16, 16, t[0], t[1], t[2]), flat(16, 16, r[0], r[1], r[2]));
  ASSERT_TRUE(map.ok());
  EXPECT_GT(expected, 0.1);
  EXPECT_LT(expected, 0.95);  // the linear part of the remapping
  for (float v : map->pixels) ASSERT_NEAR(v, expected, 1e-6 * expected);  // float output, float sRGB decoding
}

TEST(Flip, ErrorGrowsMonotonicallyWithTheAmplitudeOfAddedNoise) {
  const Image grey = flat(64, 64, 0.5f, 0.5f, 0.5f);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> noise(grey.pixels.size());
  for (float& v : noise) v = u(rng);
  double previous = 0;
  for (float amplitude : {0.005f, 0.01f, 0.02f, 0.05f, 0.1f, 0.2f, 0.4f}) {
    Image test = grey;
    for (size_t i = 0; i < test.pixels.size(); ++i) test.pixels[i] += amplitude * noise[i];
    auto map = pem::api::ldr_flip(test, grey);
    ASSERT_TRUE(map.ok());
    const double m = mean(*map);
    EXPECT_GT(m, previous) << "amplitude " << amplitude;
    previous = m;
  }
}

TEST(Flip, OnePixelChangeGivesASmallErrorThatFallsOffWithDistance) {
  const Image ref = flat(41, 41, 0.5f, 0.5f, 0.5f);
  Image test = ref;
  for (int c = 0; c < 3; ++c) test.at(20, 20)[c] = 0.52f;
  auto map = pem::api::ldr_flip(test, ref);
  ASSERT_TRUE(map.ok());
  const auto e = [&](uint32_t x, uint32_t y) { return map->at(x, y)[0]; };
  EXPECT_GT(e(20, 20), 0.0f);
  EXPECT_LT(e(20, 20), 0.1f);
  // Along a row and a diagonal, each step further away sees less, until the pixel is out
  // of every filter's reach.
  for (uint32_t d = 1; d <= 6; ++d) {
    EXPECT_LT(e(20 + d, 20), e(20 + d - 1, 20)) << d;
    EXPECT_LT(e(20 + d, 20 + d), e(20 + d - 1, 20 + d - 1)) << d;
    EXPECT_GT(e(20 + d, 20), 0.0f) << d;
  }
  // The spatial filters reach 10 pixels (at 67 ppd), the feature filters 9.
  for (uint32_t y = 0; y < 41; ++y)
    for (uint32_t x = 0; x < 41; ++x)
      if (std::max(std::abs(int(x) - 20), std::abs(int(y) - 20)) > 10) {
        ASSERT_EQ(e(x, y), 0.0f) << x << "," << y;
      }
  // Symmetric about the changed pixel.
  EXPECT_EQ(e(17, 20), e(23, 20));
  EXPECT_EQ(e(20, 17), e(20, 23));
}

TEST(Flip, OnePixelChangeMatchesTheHandComputedColourAndPointTerms) {
  // A grey pixel brightened by delta in linear luminance Y (the normalised lightness the
  // detectors see). At that pixel the blurred test is the grey plus w delta, w the
  // achromatic kernel's centre weight (grey stays grey: no chroma). The edge detector is 0
  // at its centre; the point detector answers p g delta along x and along y, p and g the
  // centre taps of the second derivative and of the Gaussian, so the feature term is
  // (sqrt(2) |p g| delta / sqrt(2))^0.5.
  const float base = 0.5f, bright = 0.52f;
  const Image ref = flat(41, 41, base, base, base);
  Image test = ref;
  for (int c = 0; c < 3; ++c) test.at(20, 20)[c] = bright;
  auto map = pem::api::ldr_flip(test, ref);
  ASSERT_TRUE(map.ok());

  const auto spatial = pem::api::flip_spatial_filters(pem::api::kFlipDefaultPpd);
  const auto features = pem::api::flip_feature_filters(pem::api::kFlipDefaultPpd);
  const double w = std::pow(spatial.channels[0].terms[0][size_t(spatial.radius)], 2);
  const double p = features.point[size_t(features.radius)], g = features.gaussian[size_t(features.radius)];
  const double y0 = decode(base), delta = decode(bright) - y0;
  const auto lightness = [](double y) { return 116 * std::cbrt(y) - 16; };  // y above (6/29)^3
  const double colour = hand_colour_term(std::abs(lightness(y0 + w * delta) - lightness(y0)));
  const double feature = std::sqrt(std::abs(p * g) * delta);
  const double expected = std::pow(colour, 1 - feature);
  EXPECT_GT(feature, 0.01);  // the feature term matters here
  EXPECT_NEAR(map->at(20, 20)[0], expected, 2e-6 * expected);  // float sRGB decoding in delta
}

double sum(const std::vector<double>& k) {
  double s = 0;
  for (double v : k) s += v;
  return s;
}

TEST(Flip, ColourFiltersHaveUnitSumAndThePapersGaussians) {
  for (double ppd : {pem::api::kFlipDefaultPpd, 30.0, 150.0}) {
    const auto f = pem::api::flip_spatial_filters(ppd);
    // Three standard deviations of the widest Gaussian (b = 0.04).
    EXPECT_EQ(f.radius, int(std::ceil(3 * std::sqrt(0.04 / (2 * std::numbers::pi * std::numbers::pi)) * ppd)));
    for (const auto& channel : f.channels) {
      double total = 0;  // the 2D kernel sums to sum_k (sum of term k)^2
      for (const auto& term : channel.terms) {
        ASSERT_EQ(term.size(), size_t(2 * f.radius + 1));
        total += sum(term) * sum(term);
      }
      EXPECT_NEAR(total, 1.0, 1e-12) << ppd;
    }
  }
  const auto f = pem::api::flip_spatial_filters(pem::api::kFlipDefaultPpd);
  EXPECT_EQ(f.radius, 10);
  ASSERT_EQ(f.channels[0].terms.size(), 1u);
  ASSERT_EQ(f.channels[1].terms.size(), 1u);
  ASSERT_EQ(f.channels[2].terms.size(), 2u);
  // exp(-pi^2 x^2 / b) between the centre tap and its neighbour, 1/ppd degrees away; the
  // 1D factor of a 2D Gaussian exp(-pi^2 r^2 / b) is exp(-pi^2 x^2 / b) itself.
  const double dx = 1.0 / pem::api::kFlipDefaultPpd, pi2 = std::numbers::pi * std::numbers::pi;
  const auto ratio = [&](const std::vector<double>& k) { return k[size_t(f.radius + 1)] / k[size_t(f.radius)]; };
  EXPECT_NEAR(ratio(f.channels[0].terms[0]), std::exp(-pi2 * dx * dx / 0.0047), 1e-12);
  EXPECT_NEAR(ratio(f.channels[1].terms[0]), std::exp(-pi2 * dx * dx / 0.0053), 1e-12);
  EXPECT_NEAR(ratio(f.channels[2].terms[0]), std::exp(-pi2 * dx * dx / 0.04), 1e-12);
  EXPECT_NEAR(ratio(f.channels[2].terms[1]), std::exp(-pi2 * dx * dx / 0.025), 1e-12);
  // Blue-yellow's two Gaussians weigh a sqrt(pi / b): 34.1 at b = 0.04 against 13.5 at 0.025.
  const double c0 = f.channels[2].terms[0][size_t(f.radius)], c1 = f.channels[2].terms[1][size_t(f.radius)];
  EXPECT_NEAR(c0 * c0 / (c1 * c1), 34.1 * std::sqrt(1 / 0.04) / (13.5 * std::sqrt(1 / 0.025)), 1e-12);
}

TEST(Flip, FeatureFiltersHaveUnitLobesAndSigmaOf0041DegreesTimesPpd) {
  const auto f = pem::api::flip_feature_filters(pem::api::kFlipDefaultPpd);
  const double sigma = 0.5 * 0.082 * pem::api::kFlipDefaultPpd;  // 2.748 pixels
  EXPECT_EQ(f.radius, int(std::ceil(3 * sigma)));
  EXPECT_EQ(f.radius, 9);
  EXPECT_NEAR(sum(f.gaussian), 1.0, 1e-14);
  EXPECT_NEAR(f.gaussian[size_t(f.radius + 1)] / f.gaussian[size_t(f.radius)], std::exp(-1 / (2 * sigma * sigma)),
              1e-14);
  for (const auto* k : {&f.edge, &f.point}) {
    double positive = 0, negative = 0;
    for (double v : *k) (v > 0 ? positive : negative) += v;
    EXPECT_NEAR(positive, 1.0, 1e-14);
    EXPECT_NEAR(negative, -1.0, 1e-14);
  }
  // The edge detector is odd and falls toward +x; the point detector is even, negative at the centre.
  EXPECT_GT(f.edge[0], 0.0);
  EXPECT_EQ(f.edge[size_t(f.radius)], 0.0);
  EXPECT_DOUBLE_EQ(f.edge[0], -f.edge.back());
  EXPECT_LT(f.point[size_t(f.radius)], 0.0);
  EXPECT_DOUBLE_EQ(f.point[0], f.point.back());
}

TEST(Flip, RefusesMismatchedSizesTooFewChannelsAndPpdOutOfRange) {
  const Image a = flat(4, 4, 0.5f, 0.5f, 0.5f);
  EXPECT_FALSE(pem::api::ldr_flip(a, flat(4, 5, 0.5f, 0.5f, 0.5f)).ok());
  EXPECT_FALSE(pem::api::ldr_flip(a, Image::make(4, 4, 1)).ok());
  EXPECT_FALSE(pem::api::ldr_flip(a, a, 0.5).ok());
  EXPECT_FALSE(pem::api::ldr_flip(a, a, 2000.0).ok());
  EXPECT_FALSE(pem::api::ldr_flip(a, a, NAN).ok());
  EXPECT_EQ(pem::api::ldr_flip(a, a, 0.5).error().code, pem::ErrorCode::InvalidArgument);
  EXPECT_TRUE(pem::api::ldr_flip(a, a, 1.0).ok());
}

TEST(Flip, EmptyImagesGiveAnEmptyMap) {
  auto map = pem::api::ldr_flip(Image::make(0, 3, 3), Image::make(0, 3, 3));
  ASSERT_TRUE(map.ok());
  EXPECT_EQ(map->height, 3u);
  EXPECT_TRUE(map->pixels.empty());
}

TEST(Flip, CompareImagesShowsLinearFramesThroughTheNeutralToneCurve) {
  // Linear radiance above 1: the neutral curve compresses it, a linear clamp would not.
  Image test = random_image(24, 20, 4), ref = random_image(24, 20, 5);
  for (float& v : test.pixels) v *= 3.0f;
  for (float& v : ref.pixels) v *= 3.0f;
  auto diff = pem::api::compare_images(test, ref, pem::api::CompareMask::All);
  ASSERT_TRUE(diff.ok());
  auto neutral = pem::api::ldr_flip(pem::to_display(test, {1.0f, pem::ToneCurve::Neutral}),
                                    pem::to_display(ref, {1.0f, pem::ToneCurve::Neutral}));
  ASSERT_TRUE(neutral.ok());
  EXPECT_NEAR(diff->flip_mean, mean(*neutral), 1e-9);
  EXPECT_EQ(diff->flip_map.pixels, neutral->pixels);
  pem::api::FlipOptions linear;
  linear.display.tone = pem::ToneCurve::Linear;
  auto clamped = pem::api::compare_images(test, ref, pem::api::CompareMask::All, linear);
  ASSERT_TRUE(clamped.ok());
  EXPECT_GT(std::abs(clamped->flip_mean - diff->flip_mean), 0.01);
}

TEST(Flip, MaskExcludesUncoveredPixels) {
  // RGBA frames that differ only in the left 20 columns, which the reference leaves
  // uncovered; the covered right half is more than the filters' 10-pixel reach away.
  Image ref = Image::make(60, 16, 4, 0.4f), test = ref;
  for (uint32_t y = 0; y < 16; ++y)
    for (uint32_t x = 0; x < 60; ++x) {
      ref.at(x, y)[3] = test.at(x, y)[3] = x < 30 ? 0.0f : 1.0f;
      if (x < 20) test.at(x, y)[0] = 5.0f;
    }
  auto covered = pem::api::compare_images(test, ref);
  ASSERT_TRUE(covered.ok());
  EXPECT_EQ(covered->pixels, 30u * 16u);
  EXPECT_EQ(covered->flip_mean, 0.0);
  auto all = pem::api::compare_images(test, ref, pem::api::CompareMask::All);
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(all->pixels, 60u * 16u);
  EXPECT_GT(all->flip_mean, 0.1);
  // The map itself covers every pixel either way.
  EXPECT_EQ(covered->flip_map.pixels, all->flip_map.pixels);
  EXPECT_GT(covered->flip_map.at(5, 5)[0], 0.5f);
}

}  // namespace
