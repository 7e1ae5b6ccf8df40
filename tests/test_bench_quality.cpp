// `pemrender bench quality` and its pieces: the Pareto front, the log-log reading of the
// tracer's error-time curve, the PNG plot, the image metric, and one tiny end-to-end run.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bitmap_font.hpp"
#include "commands.hpp"
#include "error_curve.hpp"
#include "image/image_io.hpp"
#include "image_metrics.hpp"
#include "pareto_front.hpp"
#include "plot_png.hpp"
#include "reference_job.hpp"
#include "render_request.hpp"

namespace {

namespace fs = std::filesystem;
using pem::cli::TimeAtError;
using pem::cli::TimeError;

TEST(BenchQuality, ParetoFrontKeepsOnlyUnbeatenPointsInTimeOrder) {
  const std::vector<TimeError> points = {
      {1.0, 0.10},  // 0: on the front
      {2.0, 0.05},  // 1: beaten by 4 (as fast, lower error)
      {3.0, 0.07},  // 2: beaten by 4
      {0.5, 0.20},  // 3: fastest: on the front
      {2.0, 0.04},  // 4: on the front
      {4.0, 0.01},  // 5: on the front
      {5.0, 0.01},  // 6: as accurate as 5 but slower
      {0.0, 0.001},  // 7: no time: left out
      {NAN, 0.001},  // 8: left out
      {8.0, 0.02},  // 9: beaten by 5
  };
  EXPECT_EQ(pem::cli::pareto_front(points), (std::vector<size_t>{3, 0, 4, 5}));
  EXPECT_TRUE(pem::cli::pareto_front({}).empty());
}

TEST(BenchQuality, TimeAtErrorInterpolatesLogLogAndSaysWhenOutsideTheCurve) {
  const std::vector<TimeError> curve = {{1.0, 0.08}, {4.0, 0.04}, {16.0, 0.02}};
  // Halfway between 4 s and 16 s in log error is halfway in log time: 8 s.
  auto mid = pem::cli::time_at_error(curve, 0.04 * std::sqrt(0.5));
  ASSERT_TRUE(mid);
  EXPECT_EQ(mid->kind, TimeAtError::Kind::Interpolated);
  EXPECT_NEAR(mid->time, 8.0, 1e-9);
  auto first = pem::cli::time_at_error(curve, 0.06);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->kind, TimeAtError::Kind::Interpolated);
  EXPECT_NEAR(first->time, std::pow(4.0, std::log(0.06 / 0.08) / std::log(0.5)), 1e-9);
  auto exact = pem::cli::time_at_error(curve, 0.02);
  ASSERT_TRUE(exact);
  EXPECT_NEAR(exact->time, 16.0, 1e-9);

  auto easy = pem::cli::time_at_error(curve, 0.1);
  ASSERT_TRUE(easy);
  EXPECT_EQ(easy->kind, TimeAtError::Kind::AtMost);
  EXPECT_EQ(easy->time, 1.0);
  auto hard = pem::cli::time_at_error(curve, 0.01);
  ASSERT_TRUE(hard);
  EXPECT_EQ(hard->kind, TimeAtError::Kind::NotReached);
  EXPECT_EQ(hard->time, 16.0);
  EXPECT_FALSE(pem::cli::time_at_error({}, 0.01));
  EXPECT_FALSE(pem::cli::time_at_error(curve, 0.0));
}

size_t pixels_near(const pem::Image& img, const pem::cli::Rgb& c) {
  size_t n = 0;
  for (size_t i = 0; i < img.pixels.size(); i += 3)
    n += std::abs(img.pixels[i] - c[0]) < 0.02f && std::abs(img.pixels[i + 1] - c[1]) < 0.02f &&
         std::abs(img.pixels[i + 2] - c[2]) < 0.02f;
  return n;
}

TEST(BenchQuality, PlotHasOnePanelPerCaseAndDrawsMarkersFrontAndLabels) {
  pem::cli::PlotPanel a{"case_a", {{0.1, 0.05}, {0.3, 0.02}, {1.0, 0.015}}, {{0.5, 0.1}, {2.0, 0.05}, {8.0, 0.01}}};
  pem::cli::PlotPanel b{"case_b", {{0.2, 0.03}}, {{1.0, 0.02}}};
  pem::cli::PlotLayout layout;
  layout.panel_width = 300;
  layout.panel_height = 200;
  const auto img = pem::cli::plot_error_time({a, b}, layout);
  EXPECT_EQ(img.width, 600u);
  EXPECT_EQ(img.height, 200u);
  EXPECT_EQ(img.channels, 3u);
  const size_t white = pixels_near(img, {1, 1, 1});
  EXPECT_GT(img.width * img.height - white, 2000u);         // axes, grid, text, markers
  EXPECT_GT(pixels_near(img, {0.10f, 0.35f, 0.80f}), 40u);  // PEM squares
  EXPECT_GT(pixels_near(img, {0.85f, 0.20f, 0.10f}), 40u);  // reference diamonds
  EXPECT_GT(pixels_near(img, {0.10f, 0.60f, 0.20f}), 40u);  // the front
  // Four panels in three columns: two rows.
  const auto grid = pem::cli::plot_error_time({a, b, a, b}, layout);
  EXPECT_EQ(grid.width, 900u);
  EXPECT_EQ(grid.height, 400u);
  // No points at all still draws axes.
  const auto empty = pem::cli::plot_error_time({}, layout);
  EXPECT_EQ(empty.width, 300u);
  EXPECT_LT(pixels_near(empty, {1, 1, 1}), size_t(300 * 200));
  // And it encodes.
  pem::EncodeOptions png;
  png.format = pem::ImageFormat::Png;
  EXPECT_TRUE(pem::encode_image(img, png).ok());
}

TEST(BenchQuality, BitmapFontDrawsDigitsInsideTheirBox) {
  auto img = pem::Image::make(40, 12, 3, 1.0f);
  pem::cli::draw_text(img, 1, 1, "0.5%", 2, {0, 0, 0});
  EXPECT_EQ(pem::cli::text_width("0.5%", 2), 30);
  size_t dark = 0;
  for (uint32_t y = 0; y < img.height; ++y)
    for (uint32_t x = 0; x < img.width; ++x) {
      const bool ink = img.at(x, y)[0] < 0.5f;
      dark += ink;
      if (ink) {
        EXPECT_TRUE(x >= 1 && x < 31 && y >= 1 && y < 11) << x << "," << y;
      }
    }
  EXPECT_GT(dark, 40u);
}

TEST(BenchQuality, CompareImagesUsesCoveredPixelsOrAll) {
  auto ref = pem::Image::make(2, 1, 4, 1.0f);
  auto test = ref;
  ref.at(1, 0)[3] = 0.0f;  // background in the reference
  test.at(1, 0)[0] = 3.0f;
  test.at(1, 0)[3] = 0.0f;
  auto covered = pem::api::compare_images(test, ref);
  ASSERT_TRUE(covered.ok());
  EXPECT_EQ(covered->rel_rmse, 0.0);
  EXPECT_EQ(covered->pixels, 1u);
  auto all = pem::api::compare_images(test, ref, pem::api::CompareMask::All);
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(all->pixels, 2u);
  EXPECT_GT(all->rel_rmse, 0.1);
  EXPECT_FALSE(pem::api::compare_images(pem::Image::make(3, 1, 4), ref).ok());
}

// A case folder laid out like ../shared: ROOT/assets/probe.exr, ROOT/reference/cases/.
struct TinyCase {
  fs::path root, cases, out;
  nlohmann::json json;
};

TinyCase tiny_case(const std::string& tag) {
  TinyCase t;
  t.root = fs::temp_directory_path() / ("pem_bench_quality_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(t.root);
  t.cases = t.root / "reference" / "cases";
  t.out = t.root / "out";
  fs::create_directories(t.cases);
  fs::create_directories(t.root / "assets");
  // A sky brighter toward +Y with a warm blob: enough structure for shadows.
  auto probe = pem::Image::make(32, 16, 3);
  for (uint32_t y = 0; y < 16; ++y)
    for (uint32_t x = 0; x < 32; ++x) {
      float* p = probe.at(x, y);
      const float sky = y < 8 ? 1.0f - float(y) / 10.0f : 0.2f;
      const bool sun = x >= 10 && x < 13 && y >= 3 && y < 5;
      p[0] = sky + (sun ? 30.0f : 0.0f);
      p[1] = sky + (sun ? 25.0f : 0.0f);
      p[2] = sky * 1.2f + (sun ? 20.0f : 0.0f);
    }
  EXPECT_TRUE(pem::write_image(t.root / "assets" / "probe.exr", probe, {}).ok());
  t.json = {{"name", "tiny"},
            {"scene", "default"},
            {"probe", "assets/probe.exr"},
            {"camera", {{"position", {0, 1.5, 6}}, {"target", {0, 0.5, 0}}, {"up", {0, 1, 0}}, {"yfov_deg", 40}}},
            {"width", 24},
            {"height", 24},
            {"material_override", "lambert"},
            {"background", "transparent"},
            {"reference", {{"image", "tiny.exr"}}}};
  std::ofstream(t.cases / "tiny.json") << t.json.dump(2);
  return t;
}

// The case's reference image: the reference tracer itself at a few samples.
void write_traced_reference(const TinyCase& t) {
  auto request = pem::api::parse_render_request(t.json);
  ASSERT_TRUE(request.ok()) << request.error().message;
  request->quality = pem::api::Quality::Reference;
  request->samples = 32;
  auto traced = pem::api::render_reference_job(pem::api::resolve_paths(*request, t.root));
  ASSERT_TRUE(traced.ok()) << traced.error().message;
  ASSERT_TRUE(pem::write_image(t.cases / "tiny.exr", traced->frame, {}).ok());
}

int run(const std::vector<std::string>& args) { return pem::cli::bench_command(args); }

TEST(BenchQuality, BadInputGivesAnErrorExitCodeNotACrash) {
  const auto t = tiny_case("bad");
  EXPECT_EQ(run({"quality", "--cases", (t.root / "missing").string(), "--out", t.out.string()}), 66);
  EXPECT_EQ(run({"nonsense"}), 64);
  EXPECT_EQ(run({"quality", "--bogus"}), 64);
  EXPECT_EQ(run({"quality", "--decompose", "--samples-visibility", "0"}), 64);
  EXPECT_EQ(run({"quality", "--decompose", "--samples-reference", "many"}), 64);
  // The reference image is missing.
  EXPECT_EQ(run({"quality", "--cases", t.cases.string(), "--out", t.out.string()}), 66);
  // It has the wrong size.
  EXPECT_TRUE(pem::write_image(t.cases / "tiny.exr", pem::Image::make(16, 24, 4, 0.5f), {}).ok());
  EXPECT_EQ(run({"quality", "--cases", t.cases.string(), "--out", t.out.string()}), 64);
  // A case that is not JSON.
  std::ofstream(t.cases / "broken.json") << "{ not json";
  EXPECT_EQ(run({"quality", "--cases", t.cases.string(), "--out", t.out.string()}), 64);
  // An empty folder.
  fs::create_directories(t.root / "empty");
  EXPECT_EQ(run({"quality", "--cases", (t.root / "empty").string()}), 66);
  fs::remove_all(t.root);
}

TEST(BenchQuality, EndToEndTinyCaseListsEveryPointWithFiniteErrors) {
  const auto t = tiny_case("e2e");
  ASSERT_NO_FATAL_FAILURE(write_traced_reference(t));

  // The case and its reference are made above, so nothing can be absent: any failure,
  // a GPU one (exit 69) included, fails the test.
  ASSERT_EQ(run({"quality", "--cases", t.cases.string(), "--out", t.out.string(), "--test-sweep"}), 0);
  std::ifstream in(t.out / "quality.json");
  ASSERT_TRUE(in);
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["cases"].size(), 1u);
  const auto& points = j["cases"][0]["points"];
  // The three presets, one PEM point, two tracer sample counts.
  ASSERT_EQ(points.size(), 6u);
  size_t pem = 0, reference = 0;
  for (const auto& p : points) {
    ASSERT_TRUE(p["rel_rmse"].is_number()) << p.dump();
    EXPECT_TRUE(std::isfinite(p["rel_rmse"].get<double>()));
    ASSERT_TRUE(p["flip"].is_number()) << p.dump();
    EXPECT_GT(p["flip"].get<double>(), 0.0);
    EXPECT_LT(p["flip"].get<double>(), 1.0);
    EXPECT_GT(p["cold_s"].get<double>(), 0.0);
    EXPECT_GT(p["warm_s"].get<double>(), 0.0);
    EXPECT_FALSE(p.contains("failed"));
    (p["renderer"] == "pem" ? pem : reference) += 1;
  }
  EXPECT_EQ(pem, 4u);
  EXPECT_EQ(reference, 2u);
  // The one Lambert case: each PEM configuration once, its worst error that case's error.
  const auto& across = j["across_lambert_cases"];
  ASSERT_EQ(across.size(), 4u);
  size_t on_front = 0;
  for (const auto& c : across) {
    EXPECT_GT(c["worst_rel_rmse"].get<double>(), 0.0) << c.dump();
    EXPECT_NEAR(c["worst_rel_rmse"].get<double>(), c["geomean_rel_rmse"].get<double>(), 1e-12) << c.dump();
    on_front += c["on_front"].get<bool>();
  }
  EXPECT_GE(on_front, 1u);
  EXPECT_TRUE(j["cases"][0]["summary"]["balanced_rel_rmse"].is_number());
  EXPECT_TRUE(j["cases"][0]["summary"].contains("tracer_time_kind"));
  EXPECT_TRUE(j["device"]["name"].is_string());
  EXPECT_TRUE(j["date"].is_string());
  auto png = pem::read_image(t.out / "quality.png");
  ASSERT_TRUE(png.ok());
  EXPECT_GT(png->width, 100u);
  std::ifstream md(t.out / "quality.md");
  const std::string table((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(table.find("| error | FLIP | cold s |"), std::string::npos);
  fs::remove_all(t.root);
}

TEST(BenchQuality, DecomposeMeasuresEveryVariantAtBothPresetsAndTheTracer) {
  const auto t = tiny_case("decompose");
  ASSERT_NO_FATAL_FAILURE(write_traced_reference(t));

  ASSERT_EQ(run({"quality", "--cases", t.cases.string(), "--out", t.out.string(), "--decompose",
                 "--samples-visibility", "4", "--samples-reference", "8"}),
            0);
  std::ifstream in(t.out / "decomposition.json");
  ASSERT_TRUE(in);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["visibility_samples"], 4);
  ASSERT_EQ(j["cases"].size(), 1u);
  const auto& c = j["cases"][0];
  for (const char* preset : {"balanced", "high"})
    for (const char* variant : {"preset", "exact_filter", "ray_traced", "exact_filter_ray_traced"}) {
      const auto& m = c["presets"][preset][variant];
      ASSERT_TRUE(m["rel_rmse"].is_number()) << preset << " " << variant << ": " << m.dump();
      EXPECT_TRUE(m["rel_rmse_vs_tracer"].is_number()) << preset << " " << variant << ": " << m.dump();
      EXPECT_GT(m["seconds"].get<double>(), 0.0);
    }
  EXPECT_TRUE(c["presets"]["high"]["shares"]["vs_images"]["shadow_maps"].is_number());
  EXPECT_TRUE(c["presets"]["high"]["shares"]["vs_tracer"]["per_region_separation"].is_number());
  EXPECT_TRUE(c["reference_tracer"]["rel_rmse"].is_number());
  EXPECT_TRUE(fs::exists(t.out / "decomposition.md"));
  fs::remove_all(t.root);
}

}  // namespace
