// The diff gate's library side (api/image_diff.hpp): metrics, thresholds and verdicts,
// HDR-FLIP, the heatmap, the JSON report and the exit codes, and the agreement of our
// FLIP with the authors' implementation on the pairs in tests/data/flip.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "flip_stats.hpp"
#include "hdr_flip.hpp"
#include "image/image_io.hpp"
#include "image_diff.hpp"
#include "magma.hpp"
#include "status_map.hpp"
#include "test_inputs.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using pem::Image;
using pem::api::DiffInputKind;
using pem::api::DiffOptions;
using pem::api::DiffVerdict;

const fs::path kData = fs::path(PEM_SOURCE_DIR) / "tests" / "data" / "flip";

Image grey(uint32_t w, uint32_t h, float v, uint32_t channels = 3) { return Image::make(w, h, channels, v); }

pem::api::DiffReport diff(const Image& test, const Image& ref, const DiffOptions& options = {},
                          DiffInputKind kind = DiffInputKind::Ldr) {
  auto r = pem::api::diff_images(test, ref, kind, options);
  EXPECT_TRUE(r.ok()) << r.error().message;
  return r.ok() ? *r : pem::api::DiffReport{};
}

// A random image and a noisy copy: a mean LDR-FLIP well above the default gate's 0.05.
struct NoisyPair {
  Image test, ref;
};

NoisyPair noisy_pair() {
  NoisyPair p{pem::testing::random_rgb(32, 24, 7), pem::testing::random_rgb(32, 24, 7)};
  const Image noise = pem::testing::random_rgb(32, 24, 8);
  for (size_t i = 0; i < p.test.pixels.size(); ++i)
    p.test.pixels[i] = std::clamp(p.test.pixels[i] + 0.3f * (noise.pixels[i] - 0.5f), 0.0f, 1.0f);
  return p;
}

DiffOptions gate(std::optional<double> fail, std::optional<double> warn = std::nullopt) {
  DiffOptions o;
  o.thresholds.fail_mean = fail;
  o.thresholds.warn_mean = warn;
  o.thresholds.percentiles.clear();
  return o;
}

TEST(ImageDiff, IdenticalImagesGiveZeroEverywhereAndPass) {
  const Image img = pem::testing::random_rgb(40, 30, 1);
  for (DiffInputKind kind : {DiffInputKind::Ldr, DiffInputKind::Hdr}) {
    const auto r = diff(img, img, {}, kind);
    EXPECT_EQ(r.pixels, 40u * 30u);
    EXPECT_EQ(r.metrics.rmse, 0.0);
    EXPECT_EQ(r.metrics.rel_rmse, 0.0);
    EXPECT_EQ(r.metrics.max_abs_error, 0.0);
    EXPECT_TRUE(std::isinf(r.metrics.psnr));
    EXPECT_EQ(r.metrics.flip.mean, 0.0);
    EXPECT_EQ(r.metrics.flip.max, 0.0);
    for (const auto& p : r.metrics.flip.percentiles) EXPECT_EQ(p.value, 0.0) << p.percentile;
    EXPECT_EQ(r.metrics.hdr_flip.has_value(), kind == DiffInputKind::Hdr);
    if (r.metrics.hdr_flip) {
      EXPECT_EQ(r.metrics.hdr_flip->flip.max, 0.0);
    }
    EXPECT_EQ(r.verdict, DiffVerdict::Pass);
    EXPECT_TRUE(r.reasons.empty());
    EXPECT_EQ(pem::api::diff_exit_code(r.verdict), 0);
  }
}

TEST(ImageDiff, ConstantOffsetGivesTheKnownRmseAndPsnr) {
  const auto r = diff(grey(16, 8, 0.5f), grey(16, 8, 0.4f));
  EXPECT_NEAR(r.metrics.rmse, 0.1, 1e-6);
  EXPECT_NEAR(r.metrics.psnr, 20.0, 1e-4);  // 20 log10(1 / 0.1)
  EXPECT_NEAR(r.metrics.rel_rmse, 0.25, 1e-6);
  EXPECT_NEAR(r.metrics.max_abs_error, 0.1, 1e-6);
}

TEST(ImageDiff, SingleChangedPixelIsTheMaxErrorAndTheWorstPixel) {
  const Image ref = grey(30, 20, 0.5f);
  Image test = ref;
  test.at(17, 9)[1] = 0.8f;
  const auto r = diff(test, ref);
  EXPECT_NEAR(r.metrics.max_abs_error, 0.3, 1e-6);
  EXPECT_EQ(r.worst.x, 17u);
  EXPECT_EQ(r.worst.y, 9u);
  EXPECT_NEAR(r.worst.value, 0.3, 1e-6);
  EXPECT_NEAR(r.metrics.rmse, std::sqrt(0.09 / (3.0 * 600.0)), 1e-7);
  EXPECT_GT(r.metrics.flip.max, 0.0);
  EXPECT_EQ(r.flip_map.at(0, 0)[0], 0.0f);  // beyond the filters' reach
}

TEST(ImageDiff, SizeMismatchIsItsOwnErrorWithExitCode3) {
  auto r = pem::api::diff_images(grey(8, 8, 0.5f), grey(8, 9, 0.5f), DiffInputKind::Ldr, {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, pem::ErrorCode::SizeMismatch);
  EXPECT_EQ(pem::api::diff_exit_code(r), 3);
  EXPECT_EQ(pem::api::http_status(r.error().code), 422);
}

TEST(ImageDiff, MissingOrUndecodableFilesAreUnreadableWithExitCode4) {
  const fs::path dir = fs::temp_directory_path() / ("pem_image_diff_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "broken.png") << "not a png";
  const fs::path good = kData / "edge_ref.png";
  auto missing = pem::api::diff_files(dir / "missing.png", good, {});
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, pem::ErrorCode::NotFound);
  EXPECT_EQ(pem::api::diff_exit_code(missing), 4);
  auto broken = pem::api::diff_files(good, dir / "broken.png", {});
  ASSERT_FALSE(broken.ok());
  EXPECT_EQ(broken.error().code, pem::ErrorCode::Io);
  EXPECT_NE(broken.error().message.find("broken.png"), std::string::npos) << broken.error().message;
  EXPECT_EQ(pem::api::diff_exit_code(broken), 4);
  fs::remove_all(dir);
}

TEST(ImageDiff, GreyFilesCompareAsRgbWithEqualChannels) {
  const fs::path dir = fs::temp_directory_path() / ("pem_image_diff_grey_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  pem::EncodeOptions png;
  png.format = pem::ImageFormat::Png;
  ASSERT_TRUE(pem::write_image(dir / "grey.png", grey(8, 6, 0.6f, 1), png).ok());
  ASSERT_TRUE(pem::write_image(dir / "rgb.png", grey(8, 6, 0.6f, 3), png).ok());
  auto r = pem::api::diff_files(dir / "grey.png", dir / "rgb.png", {});
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->metrics.max_abs_error, 0.0);
  EXPECT_EQ(r->pixels, 48u);
  fs::remove_all(dir);
}

TEST(ImageDiff, AnHdrImageIsNotComparedWithAnLdrOne) {
  auto r = pem::api::diff_files(kData / "hdr_highlight_test.exr", kData / "edge_ref.png", {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, pem::ErrorCode::Unsupported);
}

TEST(ImageDiff, MeanThresholdsGiveFailAndWarnWithTheirExitCodes) {
  const auto [test, ref] = noisy_pair();
  const double mean = diff(test, ref, gate(std::nullopt)).metrics.flip.mean;
  ASSERT_GT(mean, 0.05);

  const auto failed = diff(test, ref, gate(mean - 0.01));
  EXPECT_EQ(failed.verdict, DiffVerdict::Fail);
  EXPECT_EQ(pem::api::diff_exit_code(failed.verdict), 2);
  ASSERT_EQ(failed.reasons.size(), 1u);
  EXPECT_NE(failed.reasons[0].find("mean FLIP"), std::string::npos) << failed.reasons[0];

  const auto warned = diff(test, ref, gate(mean + 0.01, mean - 0.01));
  EXPECT_EQ(warned.verdict, DiffVerdict::Warn);
  EXPECT_EQ(pem::api::diff_exit_code(warned.verdict), 1);
  ASSERT_EQ(warned.reasons.size(), 1u);
  EXPECT_NE(warned.reasons[0].find("warn threshold"), std::string::npos) << warned.reasons[0];

  // Both crossed: the failure decides, and both are said.
  const auto both = diff(test, ref, gate(mean - 0.01, mean - 0.02));
  EXPECT_EQ(both.verdict, DiffVerdict::Fail);
  EXPECT_EQ(both.reasons.size(), 2u);

  // A value equal to its threshold passes it.
  EXPECT_EQ(diff(test, ref, gate(mean, mean)).verdict, DiffVerdict::Pass);
}

TEST(ImageDiff, PercentileAndPercentGatesFail) {
  const auto [test, ref] = noisy_pair();
  DiffOptions o = gate(std::nullopt);
  o.thresholds.percentiles = {{90, 0.01}};
  const auto p90 = diff(test, ref, o);
  EXPECT_EQ(p90.verdict, DiffVerdict::Fail);
  ASSERT_EQ(p90.reasons.size(), 1u);
  EXPECT_NE(p90.reasons[0].find("P90 FLIP"), std::string::npos) << p90.reasons[0];
  o.thresholds.percentiles = {{90, 1.0}};
  EXPECT_EQ(diff(test, ref, o).verdict, DiffVerdict::Pass);

  o.thresholds.percentiles.clear();
  o.thresholds.pixel_threshold = 0.01;
  o.thresholds.fail_percent = 50;
  const auto percent = diff(test, ref, o);
  EXPECT_GT(percent.metrics.flip.percent_above, 50);
  EXPECT_EQ(percent.verdict, DiffVerdict::Fail);
  ASSERT_EQ(percent.reasons.size(), 1u);
  EXPECT_NE(percent.reasons[0].find("of pixels have FLIP above 0.01"), std::string::npos) << percent.reasons[0];
  o.thresholds.pixel_threshold = 1.0;
  EXPECT_EQ(diff(test, ref, o).verdict, DiffVerdict::Pass);
}

TEST(ImageDiff, DefaultGateIsWgpusMeanAndP99) {
  const pem::api::DiffThresholds t;
  ASSERT_TRUE(t.fail_mean.has_value());
  EXPECT_EQ(*t.fail_mean, 0.05);
  ASSERT_EQ(t.percentiles.size(), 1u);
  EXPECT_EQ(t.percentiles[0].percentile, 99);
  EXPECT_EQ(t.percentiles[0].max_flip, 0.37);
  EXPECT_FALSE(t.warn_mean.has_value());
  EXPECT_FALSE(t.fail_percent.has_value());
}

TEST(ImageDiff, PercentilesInterpolateBetweenSortedValues) {
  Image map = Image::make(101, 1, 1);
  for (uint32_t x = 0; x < 101; ++x) map.pixels[x] = float(100 - x) / 100.0f;  // 0, 0.01, ..., 1 unsorted
  pem::api::DiffThresholds t;
  t.percentiles = {{12.5, 1.0}};
  t.pixel_threshold = 0.895;
  const auto s = pem::api::flip_stats(map, pem::api::all_pixels(map), t);
  EXPECT_NEAR(s.mean, 0.5, 1e-6);
  EXPECT_NEAR(s.max, 1.0, 1e-6);
  EXPECT_NEAR(s.percent_above, 100.0 * 11 / 101, 1e-9);  // 0.90 .. 1.00
  const std::vector<double> expected_q = {12.5, 50, 90, 95, 99};
  ASSERT_EQ(s.percentiles.size(), expected_q.size());
  for (size_t i = 0; i < expected_q.size(); ++i) {
    EXPECT_EQ(s.percentiles[i].percentile, expected_q[i]);
    EXPECT_NEAR(s.percentiles[i].value, expected_q[i] / 100.0, 1e-6);
  }
}

TEST(ImageDiff, MaskAlphaExcludesPixelsWhoseReferenceAlphaIsZero) {
  // The frames differ only where the reference's alpha is 0; the compared right part is
  // beyond the filters' reach of the change.
  Image ref = grey(60, 16, 0.4f, 4), test = ref;
  for (uint32_t y = 0; y < 16; ++y)
    for (uint32_t x = 0; x < 60; ++x) {
      ref.at(x, y)[3] = x < 30 ? 0.0f : 1.0f;
      if (x < 20) test.at(x, y)[0] = 0.9f;
    }
  DiffOptions masked;
  masked.mask_alpha = true;
  const auto r = diff(test, ref, masked);
  EXPECT_EQ(r.pixels, 30u * 16u);
  EXPECT_EQ(r.metrics.rmse, 0.0);
  EXPECT_EQ(r.metrics.flip.max, 0.0);
  const auto all = diff(test, ref);
  EXPECT_EQ(all.pixels, 60u * 16u);
  EXPECT_GT(all.metrics.rmse, 0.1);
  EXPECT_GT(all.metrics.flip.mean, 0.1);

  auto no_alpha = pem::api::diff_images(grey(4, 4, 0.5f), grey(4, 4, 0.5f), DiffInputKind::Ldr, masked);
  ASSERT_FALSE(no_alpha.ok());
  EXPECT_EQ(no_alpha.error().code, pem::ErrorCode::InvalidArgument);
}

TEST(ImageDiff, HdrPairsAreJudgedByHdrFlip) {
  auto r = pem::api::diff_files(kData / "hdr_highlight_test.exr", kData / "hdr_highlight_ref.exr", {});
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->kind, DiffInputKind::Hdr);
  ASSERT_TRUE(r->metrics.hdr_flip.has_value());
  // Highlights up to 16 that the neutral display compresses: HDR-FLIP sees more of them.
  EXPECT_GT(r->metrics.hdr_flip->flip.mean, r->metrics.flip.mean);
  EXPECT_EQ(r->metrics.hdr_flip->exposures.count, 4);
  double map_max = 0;
  for (float v : r->flip_map.pixels) map_max = std::max(map_max, double(v));
  EXPECT_EQ(map_max, r->metrics.hdr_flip->flip.max);
  // A gate between the two means passes LDR-FLIP's and fails HDR-FLIP's.
  DiffOptions o = gate((r->metrics.flip.mean + r->metrics.hdr_flip->flip.mean) / 2);
  auto gated = pem::api::diff_files(kData / "hdr_highlight_test.exr", kData / "hdr_highlight_ref.exr", o);
  ASSERT_TRUE(gated.ok());
  EXPECT_EQ(gated->verdict, DiffVerdict::Fail);
  ASSERT_EQ(gated->reasons.size(), 1u);
  EXPECT_NE(gated->reasons[0].find("mean HDR-FLIP"), std::string::npos) << gated->reasons[0];
}

// Where the authors' ACES fit reaches 0.85, solved here in double.
double aces_085() {
  const double a = 0.36 * 2.51 - 0.85 * 0.36 * 2.43, b = 0.6 * 0.03 - 0.85 * 0.6 * 0.59, c = -0.85 * 0.14;
  return (-b + std::sqrt(b * b - 4 * a * c)) / (2 * a);
}

TEST(HdrFlip, ExposuresSpanTheReferencesMaximumToItsMedian) {
  Image ref = Image::make(4, 1, 3);
  const float greys[] = {2.0f, 0.25f, 1.0f, 0.5f};  // luminance = grey: max 2, upper median 1
  for (uint32_t x = 0; x < 4; ++x)
    for (int c = 0; c < 3; ++c) ref.at(x, 0)[c] = greys[x];
  const auto e = pem::api::hdr_flip_exposures(ref, pem::api::all_pixels(ref));
  EXPECT_NEAR(e.start, std::log2(aces_085() / 2.0), 1e-5);
  EXPECT_NEAR(e.stop, std::log2(aces_085()), 1e-5);
  EXPECT_EQ(e.count, 2);  // max(2, ceil(1))
}

TEST(HdrFlip, AMostlyBlackReferenceStillHasFiniteExposures) {
  Image ref = Image::make(5, 1, 3);
  for (int c = 0; c < 3; ++c) {
    ref.at(3, 0)[c] = 1.0f;
    ref.at(4, 0)[c] = 4.0f;
  }
  const auto e = pem::api::hdr_flip_exposures(ref, pem::api::all_pixels(ref));
  EXPECT_NEAR(e.start, std::log2(aces_085() / 4.0), 1e-5);
  EXPECT_NEAR(e.stop, e.start, 1e-6);  // the median of the positive luminances, 4
  const auto black = pem::api::hdr_flip_exposures(Image::make(3, 3, 3), pem::api::all_pixels(Image::make(3, 3, 3)));
  EXPECT_EQ(black.start, 0.0);
  EXPECT_EQ(black.stop, 0.0);
}

TEST(DiffThresholds, ParseKeepsDefaultsForAbsentKeys) {
  auto t = pem::api::parse_diff_thresholds(json::object());
  ASSERT_TRUE(t.ok()) << t.error().message;
  EXPECT_EQ(t->fail_mean, pem::api::DiffThresholds{}.fail_mean);
  EXPECT_EQ(t->percentiles.size(), 1u);
}

TEST(DiffThresholds, ParseReadsEveryKeyAndNullTurnsAThresholdOff) {
  auto t = pem::api::parse_diff_thresholds(json::parse(R"({"fail": null, "warn": 0.02, "fail_percent": 10,
      "pixel_threshold": 0.25, "percentiles": [{"percentile": 95, "max": 0.3}, {"percentile": 50, "max": 0.1}]})"));
  ASSERT_TRUE(t.ok()) << t.error().message;
  EXPECT_FALSE(t->fail_mean.has_value());
  EXPECT_EQ(t->warn_mean, 0.02);
  EXPECT_EQ(t->fail_percent, 10.0);
  EXPECT_EQ(t->pixel_threshold, 0.25);
  ASSERT_EQ(t->percentiles.size(), 2u);
  EXPECT_EQ(t->percentiles[1].percentile, 50);
  EXPECT_EQ(t->percentiles[1].max_flip, 0.1);
}

TEST(DiffThresholds, UnknownKeysAreErrorsNamingThem) {
  auto top = pem::api::parse_diff_thresholds(json::parse(R"({"fail": 0.1, "fial_percent": 3})"));
  ASSERT_FALSE(top.ok());
  EXPECT_EQ(top.error().code, pem::ErrorCode::InvalidArgument);
  EXPECT_NE(top.error().message.find("fial_percent"), std::string::npos) << top.error().message;
  auto nested = pem::api::parse_diff_thresholds(json::parse(R"({"percentiles": [{"percentile": 99, "mx": 1}]})"));
  ASSERT_FALSE(nested.ok());
  EXPECT_NE(nested.error().message.find("percentiles[0].mx"), std::string::npos) << nested.error().message;
}

TEST(DiffThresholds, WrongTypesAndOutOfRangeValuesAreErrors) {
  for (const char* text : {R"([])", R"({"fail": "0.1"})", R"({"fail": 1.5})", R"({"warn": -0.1})",
                           R"({"fail_percent": 101})", R"({"pixel_threshold": null})",
                           R"({"percentiles": {"percentile": 99, "max": 0.3}})",
                           R"({"percentiles": [{"percentile": 0, "max": 0.3}]})",
                           R"({"percentiles": [{"percentile": 99}]})"}) {
    auto t = pem::api::parse_diff_thresholds(json::parse(text));
    ASSERT_FALSE(t.ok()) << text;
    EXPECT_EQ(t.error().code, pem::ErrorCode::InvalidArgument) << text;
  }
}

TEST(DiffReportJson, HoldsTheMetricsVerdictAndThresholds) {
  const auto [test, ref] = noisy_pair();
  DiffOptions o;
  o.thresholds.warn_mean = 0.01;
  const auto r = diff(test, ref, o);
  const json j = json::parse(pem::api::diff_report_json(r).dump());
  EXPECT_EQ(j["verdict"], "fail");
  EXPECT_EQ(j["reasons"].size(), r.reasons.size());
  EXPECT_EQ(j["kind"], "ldr");
  EXPECT_EQ(j["pixels"], r.pixels);
  EXPECT_EQ(j["width"], 32);
  EXPECT_EQ(j["metrics"]["rmse"].get<double>(), r.metrics.rmse);
  EXPECT_EQ(j["metrics"]["psnr"].get<double>(), r.metrics.psnr);
  EXPECT_EQ(j["metrics"]["max_abs_error"].get<double>(), r.metrics.max_abs_error);
  EXPECT_EQ(j["metrics"]["flip"]["mean"].get<double>(), r.metrics.flip.mean);
  EXPECT_EQ(j["metrics"]["flip"]["percentiles"].size(), r.metrics.flip.percentiles.size());
  EXPECT_FALSE(j["metrics"].contains("hdr_flip"));
  EXPECT_EQ(j["worst_pixel"]["x"], r.worst.x);
  EXPECT_EQ(j["worst_pixel"]["value"].get<double>(), r.worst.value);
  // The thresholds used read back as the same gate.
  auto back = pem::api::parse_diff_thresholds(j["thresholds"]);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->warn_mean, 0.01);
  EXPECT_EQ(back->fail_mean, 0.05);
  EXPECT_FALSE(back->fail_percent.has_value());
}

TEST(DiffReportJson, IdenticalImagesHaveANullPsnrAndHdrPairsTheirExposures) {
  const Image img = pem::testing::random_rgb(12, 10, 3, 4.0f);
  const json j = pem::api::diff_report_json(diff(img, img, {}, DiffInputKind::Hdr));
  EXPECT_TRUE(j["metrics"]["psnr"].is_null());
  EXPECT_EQ(j["gated_on"], "hdr_flip");
  EXPECT_TRUE(j["metrics"]["hdr_flip"]["exposures"].contains("start"));
  EXPECT_GE(j["metrics"]["hdr_flip"]["exposures"]["count"].get<int>(), 2);
}

TEST(DiffHeatmap, IsTheMapInMagmaWithALegendStripUnderIt) {
  const auto [test, ref] = noisy_pair();
  const auto r = diff(test, ref);
  const Image h = pem::api::diff_heatmap(r);
  EXPECT_EQ(h.width, 32u);
  EXPECT_EQ(h.height, 24u + pem::api::kHeatmapLegendHeight);
  EXPECT_EQ(h.channels, 3u);
  const auto same = [](const float* p, glm::vec3 c) { return p[0] == c.r && p[1] == c.g && p[2] == c.b; };
  EXPECT_TRUE(same(h.at(5, 7), pem::api::magma(r.flip_map.at(5, 7)[0])));
  // The bar runs from magma(0) at its left end to magma(1) at its right.
  EXPECT_TRUE(same(h.at(2, 24 + 6), pem::api::magma(0.0f)));
  EXPECT_TRUE(same(h.at(29, 24 + 6), pem::api::magma(1.0f)));
  size_t label_pixels = 0;
  for (uint32_t y = 24 + 12; y < h.height; ++y)
    for (uint32_t x = 0; x < h.width; ++x) label_pixels += h.at(x, y)[0] == 0.0f;
  EXPECT_GT(label_pixels, 20u);  // "0", "0.5" and "1"
}

// Mean FLIP from the authors' tool (NVlabs/flip 1eb247c, flip-cli with its defaults:
// 67.02 pixels per degree, ACES and the automatic exposure range for EXR), as it prints
// them to 6 decimals; docs/diff.md has the commands.
struct AuthorsResult {
  const char* pair;
  const char* ext;
  double mean;
  double start = 0, stop = 0;
  int exposures = 0;
};

TEST(FlipReference, MeanFlipAgreesWithTheAuthorsImplementation) {
  const AuthorsResult results[] = {
      {"noise", "png", 0.082724},
      {"edge", "png", 0.085414},
      {"colour", "png", 0.232318},
      {"blur", "png", 0.459605},
      {"render", "png", 0.086533},
      {"hdr_render", "exr", 0.140227, -1.6068, 1.3821, 3},
      {"hdr_highlight", "exr", 0.036048, -2.8719, 0.7983, 4},
  };
  for (const auto& a : results) {
    const std::string base = std::string(a.pair) + "_";
    auto r = pem::api::diff_files(kData / (base + "test." + a.ext), kData / (base + "ref." + a.ext), {});
    ASSERT_TRUE(r.ok()) << a.pair << ": " << r.error().message;
    const bool hdr = std::string(a.ext) == "exr";
    ASSERT_EQ(r->metrics.hdr_flip.has_value(), hdr) << a.pair;
    const double ours = hdr ? r->metrics.hdr_flip->flip.mean : r->metrics.flip.mean;
    EXPECT_NEAR(ours, a.mean, 1e-3) << a.pair;
    if (!hdr) continue;
    const auto& e = r->metrics.hdr_flip->exposures;
    EXPECT_NEAR(e.start, a.start, 1e-4) << a.pair;
    EXPECT_NEAR(e.stop, a.stop, 1e-4) << a.pair;
    EXPECT_EQ(e.count, a.exposures) << a.pair;
  }
}

}  // namespace
