// `pemrender diff` as a CI gate: its report, its outputs and idiff's exit codes.
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "image/image_io.hpp"
#include "image_diff.hpp"

namespace {

namespace fs = std::filesystem;
using pem::Image;

const fs::path kData = fs::path(PEM_SOURCE_DIR) / "tests" / "data" / "flip";

// The noise pair: mean LDR-FLIP 0.0827 (the authors' tool agrees), above the default 0.05.
const std::string kNoiseTest = (kData / "noise_test.png").string();
const std::string kNoiseRef = (kData / "noise_ref.png").string();

struct Scratch {
  fs::path root;
  explicit Scratch(const std::string& tag)
      : root(fs::temp_directory_path() / ("pem_diff_cmd_" + tag + "_" + std::to_string(::getpid()))) {
    fs::remove_all(root);
    fs::create_directories(root);
  }
  ~Scratch() { fs::remove_all(root); }
  std::string path(const std::string& name) const { return (root / name).string(); }
};

struct Outcome {
  int rc = -1;
  std::string out;
};

Outcome diff(const pem::cli::Args& args) {
  ::testing::internal::CaptureStdout();
  Outcome r;
  r.rc = pem::cli::diff_command(args);
  r.out = ::testing::internal::GetCapturedStdout();
  return r;
}

TEST(DiffCommand, IdenticalImagesPassWithExit0AndAReadableReport) {
  const Outcome r = diff({kNoiseRef, kNoiseRef});
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_EQ(r.out.rfind("PASS  ", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("96x80 LDR, 7680 pixels compared"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("RMSE 0.000000"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("PSNR inf"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("FLIP     mean 0.0000"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fail if mean > 0.05, fail if P99 > 0.37"), std::string::npos) << r.out;
}

TEST(DiffCommand, ThresholdsGivePassWarnAndFailExitCodes) {
  const Outcome failed = diff({kNoiseTest, kNoiseRef});
  EXPECT_EQ(failed.rc, 2) << failed.out;
  EXPECT_EQ(failed.out.rfind("FAIL  ", 0), 0u) << failed.out;
  EXPECT_NE(failed.out.find("  - mean FLIP 0.0827 exceeds the fail threshold 0.05\n"), std::string::npos)
      << failed.out;
  EXPECT_EQ(diff({"--fail", "0.1", kNoiseTest, kNoiseRef}).rc, 0);
  const Outcome warned = diff({"--fail", "0.1", "--warn", "0.05", kNoiseTest, kNoiseRef});
  EXPECT_EQ(warned.rc, 1) << warned.out;
  EXPECT_NE(warned.out.find("exceeds the warn threshold 0.05"), std::string::npos) << warned.out;
  EXPECT_EQ(diff({"--fail", "1", "--percentile", "50:0.01", kNoiseTest, kNoiseRef}).rc, 2);
  EXPECT_EQ(diff({"--fail", "1", "--percentile", "50:0.5", "--percentile", "99:0.9", kNoiseTest, kNoiseRef}).rc, 0);
  EXPECT_EQ(diff({"--fail", "1", "--fail-percent", "10", "--pixel-threshold", "0.01", kNoiseTest, kNoiseRef}).rc, 2);
  EXPECT_EQ(diff({"--fail", "1", "--fail-percent", "10", "--pixel-threshold", "0.9", kNoiseTest, kNoiseRef}).rc, 0);
}

TEST(DiffCommand, ImagesOfDifferentSizesExit3) {
  const Outcome r = diff({(kData / "edge_test.png").string(), kNoiseRef});
  EXPECT_EQ(r.rc, 3);
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(DiffCommand, MissingOrUnreadableImagesExit4) {
  Scratch s("unreadable");
  std::ofstream(s.path("broken.png")) << "not an image";
  EXPECT_EQ(diff({s.path("missing.png"), kNoiseRef}).rc, 4);
  EXPECT_EQ(diff({kNoiseTest, s.path("broken.png")}).rc, 4);
}

TEST(DiffCommand, JsonPrintsTheReportWithItsMetrics) {
  const Outcome r = diff({"--json", "--warn", "0.02", kNoiseTest, kNoiseRef});
  EXPECT_EQ(r.rc, 2);
  const auto j = nlohmann::json::parse(r.out);
  auto lib = pem::api::diff_files(kNoiseTest, kNoiseRef, {});
  ASSERT_TRUE(lib.ok());
  EXPECT_EQ(j["verdict"], "fail");
  EXPECT_EQ(j["reasons"].size(), 2u);
  EXPECT_EQ(j["pixels"], 7680);
  EXPECT_NEAR(j["metrics"]["flip"]["mean"].get<double>(), lib->metrics.flip.mean, 1e-12);
  EXPECT_NEAR(j["metrics"]["rmse"].get<double>(), lib->metrics.rmse, 1e-12);
  EXPECT_NEAR(j["metrics"]["psnr"].get<double>(), lib->metrics.psnr, 1e-9);
  EXPECT_EQ(j["thresholds"]["warn"], 0.02);
}

TEST(DiffCommand, HeatmapIsAPngOfTheImageSizePlusTheLegend) {
  Scratch s("heatmap");
  const Outcome r = diff({"--heatmap", s.path("heat.png"), "--flip-map", s.path("grey.png"), kNoiseTest, kNoiseRef});
  EXPECT_EQ(r.rc, 2);
  auto heat = pem::read_image(s.path("heat.png"));
  ASSERT_TRUE(heat.ok()) << heat.error().message;
  EXPECT_EQ(heat->width, 96u);
  EXPECT_EQ(heat->height, 80u + pem::api::kHeatmapLegendHeight);
  EXPECT_EQ(heat->channels, 3u);
  auto grey = pem::read_image(s.path("grey.png"));
  ASSERT_TRUE(grey.ok()) << grey.error().message;
  EXPECT_EQ(grey->width, 96u);
  EXPECT_EQ(grey->height, 80u);
  EXPECT_EQ(grey->channels, 1u);
}

TEST(DiffCommand, MaskAlphaLeavesOutTransparentReferencePixels) {
  Scratch s("mask");
  Image ref = Image::make(48, 16, 4, 0.3f);
  for (uint32_t y = 0; y < 16; ++y)
    for (uint32_t x = 0; x < 48; ++x) ref.at(x, y)[3] = x < 24 ? 0.0f : 1.0f;
  Image test = ref;
  for (uint32_t y = 0; y < 16; ++y)
    for (uint32_t x = 0; x < 12; ++x) test.at(x, y)[0] = 2.0f;
  ASSERT_TRUE(pem::write_image(s.path("test.exr"), test, {}).ok());
  ASSERT_TRUE(pem::write_image(s.path("ref.exr"), ref, {}).ok());
  const Outcome masked = diff({"--json", "--mask-alpha", s.path("test.exr"), s.path("ref.exr")});
  EXPECT_EQ(masked.rc, 0) << masked.out;
  const auto j = nlohmann::json::parse(masked.out);
  EXPECT_EQ(j["pixels"], 24 * 16);
  EXPECT_EQ(j["metrics"]["rmse"], 0.0);
  EXPECT_EQ(j["kind"], "hdr");
  EXPECT_EQ(diff({s.path("test.exr"), s.path("ref.exr")}).rc, 2);
}

TEST(DiffCommand, ExrPairsReportHdrFlip) {
  const Outcome r = diff({(kData / "hdr_highlight_test.exr").string(), (kData / "hdr_highlight_ref.exr").string()});
  // The moved highlight is a few percent of the pixels: a mean of 0.036 but P99 0.65.
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("96x64 HDR"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("HDR-FLIP mean 0.0360"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("HDR-FLIP exposures -2.8719 to 0.7983 stops, 4 of them"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("gate on HDR-FLIP"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  - P99 HDR-FLIP 0.6515 exceeds 0.37\n"), std::string::npos) << r.out;
}

TEST(DiffCommand, BadOptionsAreUsageErrors) {
  Scratch s("bad");
  const std::string t = kNoiseTest, r = kNoiseRef;
  EXPECT_EQ(diff({t}).rc, 64);
  EXPECT_EQ(diff({t, r, r}).rc, 64);
  EXPECT_EQ(diff({"--bogus", t, r}).rc, 64);
  EXPECT_EQ(diff({t, r, "--ppd"}).rc, 64);
  EXPECT_EQ(diff({"--ppd", "fast", t, r}).rc, 64);
  EXPECT_EQ(diff({"--ppd", "0", t, r}).rc, 64);
  EXPECT_EQ(diff({"--ppd", "1e9", t, r}).rc, 64);
  EXPECT_EQ(diff({"--fail", "2", t, r}).rc, 64);
  EXPECT_EQ(diff({"--fail-percent", "-1", t, r}).rc, 64);
  EXPECT_EQ(diff({"--percentile", "99", t, r}).rc, 64);
  EXPECT_EQ(diff({"--percentile", "99:0.3x", t, r}).rc, 64);
  EXPECT_EQ(diff({"--percentile", "0:0.3", t, r}).rc, 64);
  EXPECT_EQ(diff({"--heatmap", s.path("heat.jpg"), t, r}).rc, 64);
  EXPECT_EQ(diff({"--flip-map", s.path("flip.jpg"), t, r}).rc, 64);
  EXPECT_FALSE(fs::exists(s.path("heat.jpg")));
}

}  // namespace
