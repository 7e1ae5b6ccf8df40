#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "image/display_transform.hpp"

namespace {

using pem::ToneCurve;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// One RGB pixel through to_display.
glm::vec3 display(glm::vec3 rgb, ToneCurve tone, float exposure = 1.0f) {
  pem::Image image = pem::Image::make(1, 1, 3);
  image.pixels = {rgb.r, rgb.g, rgb.b};
  const pem::Image out = pem::to_display(image, {exposure, tone});
  return out.rgb(0, 0);
}

TEST(SrgbEncode, IsZeroAtZeroAndOneAtOne) {
  EXPECT_EQ(pem::srgb_encode(0.0f), 0.0f);
  EXPECT_EQ(pem::srgb_encode(1.0f), 1.0f);
}

TEST(SrgbEncode, IsLinearUpToAndIncludingTheBreakpoint) {
  EXPECT_EQ(pem::srgb_encode(0.0031308f), float(12.92 * 0.0031308f));
  EXPECT_EQ(pem::srgb_encode(0.001f), float(12.92 * 0.001f));
}

TEST(SrgbEncode, IsThePowerCurveJustAboveTheBreakpoint) {
  const float x = std::nextafter(0.0031308f, 1.0f);
  EXPECT_EQ(pem::srgb_encode(x), float(1.055 * std::pow(double(x), 1.0 / 2.4) - 0.055));
  // Both branches meet at 0.04045 to within the standard's rounding of its constants.
  EXPECT_NEAR(pem::srgb_encode(x), 0.04045f, 1e-6f);
  EXPECT_NEAR(pem::srgb_encode(0.0031308f), 0.04045f, 1e-6f);
}

TEST(SrgbEncode, MatchesKnownValues) {
  EXPECT_NEAR(pem::srgb_encode(0.5f), 0.7353570f, 1e-7f);
  EXPECT_NEAR(pem::srgb_encode(0.18f), 0.4613561f, 1e-7f);
}

TEST(SrgbDecode, IsLinearUpToAndIncludingTheBreakpoint) {
  EXPECT_EQ(pem::srgb_decode(0.04045f), float(0.04045f / 12.92));
  EXPECT_EQ(pem::srgb_decode(0.0f), 0.0f);
}

TEST(SrgbDecode, IsThePowerCurveAboveTheBreakpointAndOneAtOne) {
  const float x = std::nextafter(0.04045f, 1.0f);
  EXPECT_EQ(pem::srgb_decode(x), float(std::pow((double(x) + 0.055) / 1.055, 2.4)));
  EXPECT_EQ(pem::srgb_decode(1.0f), 1.0f);
}

TEST(SrgbDecode, InvertsEncode) {
  for (int i = 0; i <= 1000; ++i) {
    const float x = float(i) / 1000.0f;
    EXPECT_NEAR(pem::srgb_decode(pem::srgb_encode(x)), x, 1e-6f) << x;
  }
}

TEST(ToneMapLinear, ClampsToUnitRange) {
  const glm::vec3 out = pem::tone_map({-0.5f, 0.25f, 3.0f}, ToneCurve::Linear);
  EXPECT_EQ(out, glm::vec3(0.0f, 0.25f, 1.0f));
}

TEST(ToneMapAces, MatchesTheNarkowiczFit) {
  const glm::vec3 out = pem::tone_map({0.0f, 0.18f, 1.0f}, ToneCurve::Aces);
  EXPECT_EQ(out.r, 0.0f);
  EXPECT_NEAR(out.g, 0.2668989f, 1e-6f);
  EXPECT_NEAR(out.b, 2.54f / 3.16f, 1e-6f);
  // The fit exceeds 1 from about x = 4.5; the result saturates.
  EXPECT_EQ(pem::tone_map(glm::vec3(10.0f), ToneCurve::Aces), glm::vec3(1.0f));
}

TEST(ToneMapAces, TreatsNegativeInputAsBlack) {
  // The raw fit maps x = -1 to 1.25; negative light must not become white.
  EXPECT_EQ(pem::tone_map(glm::vec3(-1.0f), ToneCurve::Aces), glm::vec3(0.0f));
}

TEST(ToneMapNeutral, BelowCompressionStartOnlySubtractsTheOffset) {
  // Darkest channel >= 0.08: the offset is 0.04 and nothing else changes while peak < 0.76.
  const glm::vec3 out = pem::tone_map({0.75f, 0.3f, 0.2f}, ToneCurve::Neutral);
  EXPECT_FLOAT_EQ(out.r, 0.75f - 0.04f);
  EXPECT_FLOAT_EQ(out.g, 0.3f - 0.04f);
  EXPECT_FLOAT_EQ(out.b, 0.2f - 0.04f);
}

TEST(ToneMapNeutral, DarkestChannelBelowPointZeroEightGetsTheQuadraticToe) {
  // offset = x - 6.25 x^2 = 0.05 - 0.015625.
  const glm::vec3 out = pem::tone_map({0.5f, 0.05f, 0.05f}, ToneCurve::Neutral);
  EXPECT_FLOAT_EQ(out.r, 0.5f - 0.034375f);
  EXPECT_FLOAT_EQ(out.g, 0.015625f);
  EXPECT_FLOAT_EQ(out.b, 0.015625f);
}

TEST(ToneMapNeutral, CompressesGreyOneToTheReferenceValue) {
  // peak 0.96, newPeak = 1 - 0.24^2 / (0.96 + 0.24 - 0.76); grey stays grey.
  const glm::vec3 out = pem::tone_map(glm::vec3(1.0f), ToneCurve::Neutral);
  EXPECT_NEAR(out.r, 1.0f - 0.0576f / 0.44f, 1e-6f);
  EXPECT_EQ(out.r, out.g);
  EXPECT_EQ(out.r, out.b);
}

TEST(ToneMapNeutral, DesaturatesBrightColoursTowardWhite) {
  const glm::vec3 out = pem::tone_map({100.0f, 1.0f, 1.0f}, ToneCurve::Neutral);
  EXPECT_LE(out.r, 1.0f);
  EXPECT_GT(out.g, 0.9f);  // mostly mixed toward newPeak
  EXPECT_LT(out.g, out.r);
}

TEST(ToneMapNeutral, IsMonotonicAndBelowOneForGrey) {
  float previous = -1.0f;
  for (float x = 0.0f; x < 1000.0f; x = x * 1.1f + 0.001f) {
    const float y = pem::tone_map(glm::vec3(x), ToneCurve::Neutral).r;
    EXPECT_GE(y, previous) << x;
    EXPECT_LT(y, 1.0f) << x;
    previous = y;
  }
}

TEST(ToDisplay, MultipliesByExposureBeforeTheToneCurve) {
  const glm::vec3 out = display(glm::vec3(0.25f), ToneCurve::Linear, 2.0f);
  EXPECT_EQ(out.r, pem::srgb_encode(0.5f));
}

TEST(ToDisplay, EncodesTheToneMappedValueAsSrgb) {
  const glm::vec3 out = display({0.75f, 0.3f, 0.2f}, ToneCurve::Neutral);
  EXPECT_EQ(out.g, pem::srgb_encode(pem::tone_map({0.75f, 0.3f, 0.2f}, ToneCurve::Neutral).g));
}

TEST(ToDisplay, MapsNanToZeroAndInfinityToOneForEveryCurve) {
  for (ToneCurve tone : {ToneCurve::Linear, ToneCurve::Aces, ToneCurve::Neutral}) {
    EXPECT_EQ(display(glm::vec3(kNaN), tone), glm::vec3(0.0f)) << pem::to_string(tone);
    EXPECT_EQ(display(glm::vec3(kInf), tone), glm::vec3(1.0f)) << pem::to_string(tone);
    EXPECT_EQ(display(glm::vec3(-kInf), tone), glm::vec3(0.0f)) << pem::to_string(tone);
  }
}

TEST(ToDisplay, GivesFiniteUnitValuesForMixedNonFiniteInput) {
  for (ToneCurve tone : {ToneCurve::Linear, ToneCurve::Aces, ToneCurve::Neutral}) {
    for (float exposure : {1.0f, 0.0f, kInf, kNaN}) {
      const glm::vec3 out = display({kNaN, kInf, 3e38f}, tone, exposure);
      for (int c = 0; c < 3; ++c) {
        EXPECT_TRUE(std::isfinite(out[c])) << pem::to_string(tone) << " exposure " << exposure;
        EXPECT_GE(out[c], 0.0f);
        EXPECT_LE(out[c], 1.0f);
      }
    }
  }
}

TEST(ToDisplay, PassesAlphaThroughClamped) {
  pem::Image image = pem::Image::make(4, 1, 4);
  const float alphas[] = {0.3f, 1.5f, -1.0f, kNaN};
  for (uint32_t x = 0; x < 4; ++x) image.at(x, 0)[3] = alphas[x];
  const pem::Image out = pem::to_display(image, {4.0f, ToneCurve::Aces});
  EXPECT_EQ(out.at(0, 0)[3], 0.3f);
  EXPECT_EQ(out.at(1, 0)[3], 1.0f);
  EXPECT_EQ(out.at(2, 0)[3], 0.0f);
  EXPECT_EQ(out.at(3, 0)[3], 0.0f);
}

TEST(ToDisplay, TreatsOneChannelImagesAsGrey) {
  pem::Image image = pem::Image::make(1, 1, 1, 0.5f);
  const pem::Image out = pem::to_display(image, {1.0f, ToneCurve::Neutral});
  ASSERT_EQ(out.channels, 1u);
  EXPECT_EQ(out.pixels[0], pem::srgb_encode(pem::tone_map(glm::vec3(0.5f), ToneCurve::Neutral).r));
}

TEST(DisplayOptions, DefaultToNeutralAtExposureOne) {
  const pem::DisplayOptions options;
  EXPECT_EQ(options.exposure, 1.0f);
  EXPECT_EQ(options.tone, ToneCurve::Neutral);
}

TEST(ParseToneCurve, AcceptsEveryNameItPrints) {
  for (ToneCurve tone : {ToneCurve::Linear, ToneCurve::Aces, ToneCurve::Neutral}) {
    const auto parsed = pem::parse_tone_curve(pem::to_string(tone));
    ASSERT_TRUE(parsed.ok()) << pem::to_string(tone);
    EXPECT_EQ(*parsed, tone);
  }
  EXPECT_EQ(*pem::parse_tone_curve("aces"), ToneCurve::Aces);
}

TEST(ParseToneCurve, RejectsAnUnknownNameNamingIt) {
  const auto parsed = pem::parse_tone_curve("filmic");
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.error().code, pem::ErrorCode::InvalidArgument);
  EXPECT_NE(parsed.error().message.find("filmic"), std::string::npos);
}

}  // namespace
