// bench_quality and its pieces: the Pareto front, the log-log reading of the tracer's
// error-time curve, the image metric, and the executable itself on a tiny case.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "error_curve.hpp"
#include "image/image_io.hpp"
#include "image_metrics.hpp"
#include "pareto_front.hpp"
#include "reference_job.hpp"
#include "render_request.hpp"

namespace {

namespace fs = std::filesystem;
using pem::bench::TimeAtError;
using pem::bench::TimeError;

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
  EXPECT_EQ(pem::bench::pareto_front(points), (std::vector<size_t>{3, 0, 4, 5}));
  EXPECT_TRUE(pem::bench::pareto_front({}).empty());
}

TEST(BenchQuality, TimeAtErrorInterpolatesLogLogAndSaysWhenOutsideTheCurve) {
  const std::vector<TimeError> curve = {{1.0, 0.08}, {4.0, 0.04}, {16.0, 0.02}};
  // Halfway between 4 s and 16 s in log error is halfway in log time: 8 s.
  auto mid = pem::bench::time_at_error(curve, 0.04 * std::sqrt(0.5));
  ASSERT_TRUE(mid);
  EXPECT_EQ(mid->kind, TimeAtError::Kind::Interpolated);
  EXPECT_NEAR(mid->time, 8.0, 1e-9);
  auto first = pem::bench::time_at_error(curve, 0.06);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->kind, TimeAtError::Kind::Interpolated);
  EXPECT_NEAR(first->time, std::pow(4.0, std::log(0.06 / 0.08) / std::log(0.5)), 1e-9);
  auto exact = pem::bench::time_at_error(curve, 0.02);
  ASSERT_TRUE(exact);
  EXPECT_NEAR(exact->time, 16.0, 1e-9);

  auto easy = pem::bench::time_at_error(curve, 0.1);
  ASSERT_TRUE(easy);
  EXPECT_EQ(easy->kind, TimeAtError::Kind::AtMost);
  EXPECT_EQ(easy->time, 1.0);
  auto hard = pem::bench::time_at_error(curve, 0.01);
  ASSERT_TRUE(hard);
  EXPECT_EQ(hard->kind, TimeAtError::Kind::NotReached);
  EXPECT_EQ(hard->time, 16.0);
  EXPECT_FALSE(pem::bench::time_at_error({}, 0.01));
  EXPECT_FALSE(pem::bench::time_at_error(curve, 0.0));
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

TEST(BenchQuality, SquashedErrorLetsNoHighlightDominate) {
  // Ten grey pixels, one of them a highlight the test renders at a tenth of its value.
  auto ref = pem::Image::make(10, 1, 3, 0.5f);
  auto test = ref;
  for (int c = 0; c < 3; ++c) {
    ref.at(9, 0)[c] = 1000.0f;
    test.at(9, 0)[c] = 100.0f;
  }
  auto e = pem::api::compare_images(test, ref);
  ASSERT_TRUE(e.ok());
  // Linear: sqrt(900^2 / 10) / ((9 * 0.5 + 1000) / 10); squashed: 1000/1001 against 100/101.
  EXPECT_NEAR(e->rel_rmse, std::sqrt(900.0 * 900.0 / 10) / (1004.5 / 10), 1e-6);
  const double s_ref = 1000.0 / 1001.0, s_test = 100.0 / 101.0, grey = 0.5 / 1.5;
  EXPECT_NEAR(e->rel_rmse_squashed, std::sqrt((s_ref - s_test) * (s_ref - s_test) / 10) / ((9 * grey + s_ref) / 10), 1e-6);
  EXPECT_LT(e->rel_rmse_squashed, 0.01);
  EXPECT_GT(e->rel_rmse, 2.0);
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

std::string shell_quoted(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// The exit status of bench_quality run with `args`; its standard output goes to `stdout_file`
// where one is given, else with its errors to the test's log.
int run(const std::vector<std::string>& args, const fs::path& stdout_file = {}) {
  std::string command = shell_quoted(PEM_BENCH_QUALITY);
  for (const auto& a : args) command += " " + shell_quoted(a);
  if (!stdout_file.empty()) command += " >" + shell_quoted(stdout_file.string());
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST(BenchQuality, HelpDescribesEveryOptionAndExitsZero) {
  const fs::path out = fs::temp_directory_path() / ("pem_bench_quality_help_" + std::to_string(::getpid()));
  ASSERT_EQ(run({"--help"}, out), 0);
  std::ifstream in(out);
  const std::string help((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* option : {"--cases", "--out", "--sweep", "--case", "--device", "--decompose", "--materials",
                             "--truth-samples", "--samples-visibility", "--samples-reference"})
    EXPECT_NE(help.find(option), std::string::npos) << option;
  EXPECT_NE(help.find("small"), std::string::npos);
  fs::remove(out);
}

TEST(BenchQuality, UsageErrorsExit64) {
  EXPECT_EQ(run({"--bogus"}), 64);
  EXPECT_EQ(run({"quality"}), 64);
  EXPECT_EQ(run({"--sweep", "huge"}), 64);
  EXPECT_EQ(run({"--decompose", "--materials", "--truth-samples", "--samples-visibility", "0"}), 64);
  EXPECT_EQ(run({"--decompose", "--samples-reference", "many"}), 64);
  EXPECT_EQ(run({"--cases"}), 64);
}

TEST(BenchQuality, MissingCasesOrReferenceExit66) {
  const auto t = tiny_case("missing");
  EXPECT_EQ(run({"--cases", (t.root / "missing").string(), "--out", t.out.string()}), 66);
  // The reference image is missing.
  EXPECT_EQ(run({"--cases", t.cases.string(), "--out", t.out.string()}), 66);
  fs::create_directories(t.root / "empty");
  EXPECT_EQ(run({"--cases", (t.root / "empty").string(), "--out", t.out.string()}), 66);
  fs::remove_all(t.root);
}

TEST(BenchQuality, InvalidCaseExit64) {
  const auto t = tiny_case("invalid");
  // A reference of the wrong size.
  EXPECT_TRUE(pem::write_image(t.cases / "tiny.exr", pem::Image::make(16, 24, 4, 0.5f), {}).ok());
  EXPECT_EQ(run({"--cases", t.cases.string(), "--out", t.out.string()}), 64);
  // A case that is not JSON.
  EXPECT_TRUE(pem::write_image(t.cases / "tiny.exr", pem::Image::make(24, 24, 4, 0.5f), {}).ok());
  std::ofstream(t.cases / "broken.json") << "{ not json";
  EXPECT_EQ(run({"--cases", t.cases.string(), "--out", t.out.string()}), 64);
  fs::remove_all(t.root);
}

TEST(BenchQuality, EndToEndTinyCaseListsEveryPointWithFiniteErrors) {
  const auto t = tiny_case("e2e");
  ASSERT_NO_FATAL_FAILURE(write_traced_reference(t));

  // The case and its reference are made above, so nothing can be absent: any failure,
  // a GPU one (exit 69) included, fails the test.
  ASSERT_EQ(run({"--cases", t.cases.string(), "--out", t.out.string(), "--sweep", "small"}), 0);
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
  std::ifstream md(t.out / "quality.md");
  const std::string table((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(table.find("| error | x/(1+x) error | FLIP | cold s |"), std::string::npos);
  fs::remove_all(t.root);
}

TEST(BenchQuality, MaterialsSweepMeasuresTheScenesOwnMaterialsAgainstTheGltfTracer) {
  const auto t = tiny_case("materials");
  ASSERT_NO_FATAL_FAILURE(write_traced_reference(t));

  ASSERT_EQ(run({"--cases", t.cases.string(), "--out", t.out.string(), "--sweep", "small", "--materials",
                 "--truth-samples", "64"}),
            0);
  std::ifstream in(t.out / "quality.json");
  ASSERT_TRUE(in);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["materials"], "the scenes' own, against the glTF tracer");
  ASSERT_EQ(j["cases"].size(), 1u);
  const auto& c = j["cases"][0];
  EXPECT_EQ(c["truth"]["samples"], 64);
  EXPECT_EQ(c["truth"]["seed"], 2);
  EXPECT_GT(c["truth"]["noise_rel_rms"].get<double>(), 0.0);

  // The truth has the default scene's own materials (a gold sphere among dielectrics), so it
  // is far from the case's Lambert image.
  const auto truth = pem::read_image(t.out / "truth" / "tiny.exr");
  const auto lambert = pem::read_image(t.cases / "tiny.exr");
  ASSERT_TRUE(truth.ok() && lambert.ok());
  auto apart = pem::api::compare_images(*truth, *lambert);
  ASSERT_TRUE(apart.ok());
  EXPECT_GT(apart->rel_rmse, 0.05);

  // The three presets, one PEM point, two sample counts for each of the two material models.
  const auto& points = c["points"];
  ASSERT_EQ(points.size(), 8u);
  size_t gltf = 0, pem_model = 0;
  for (const auto& p : points) {
    ASSERT_TRUE(p["rel_rmse"].is_number()) << p.dump();
    ASSERT_TRUE(p["rel_rmse_squashed"].is_number()) << p.dump();
    EXPECT_GT(p["rel_rmse_squashed"].get<double>(), 0.0) << p.dump();
    EXPECT_FALSE(p.contains("failed"));
    if (p["renderer"] != "reference") continue;
    // Another seed than the truth's: an independent estimate, never its copy.
    EXPECT_GT(p["rel_rmse"].get<double>(), 0.0) << p.dump();
    (p["reference_model"] == "gltf" ? gltf : pem_model) += 1;
    EXPECT_TRUE(p["reference_model"] == "gltf" || p["reference_model"] == "pem") << p.dump();
  }
  EXPECT_EQ(gltf, 2u);
  EXPECT_EQ(pem_model, 2u);
  EXPECT_TRUE(j["across_lambert_cases"].empty());
  std::ifstream md(t.out / "quality.md");
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("## The presets against the glTF tracer"), std::string::npos);
  EXPECT_NE(text.find("| reference, PEM lobes |"), std::string::npos);
  fs::remove_all(t.root);
}

TEST(BenchQuality, MaterialsAndDecomposeAreAUsageError) {
  EXPECT_EQ(run({"--materials", "--decompose"}), 64);
}

TEST(BenchQuality, DecomposeMeasuresEveryVariantAtBothPresetsAndTheTracer) {
  const auto t = tiny_case("decompose");
  ASSERT_NO_FATAL_FAILURE(write_traced_reference(t));

  ASSERT_EQ(run({"--cases", t.cases.string(), "--out", t.out.string(), "--decompose", "--samples-visibility", "4",
                 "--samples-reference", "8"}),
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
