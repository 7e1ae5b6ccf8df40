#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "check_suite.hpp"
#include "command_output.hpp"
#include "commands.hpp"
#include "image/image_io.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A scratch folder holding tests files; the built-in scene and probe keep renders small.
class CheckCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("pem_check_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "goldens");
  }
  void TearDown() override { fs::remove_all(dir_); }

  static json request(double exposure = 1.0) {
    return {{"width", 40}, {"height", 32}, {"quality", "draft"}, {"output", {{"exposure", exposure}}}};
  }
  static json test(const std::string& name, const std::string& golden, double exposure = 1.0) {
    return {{"name", name}, {"request", request(exposure)}, {"golden", golden}};
  }
  fs::path write_suite(const json& suite, const std::string& name = "suite.json") {
    const fs::path p = dir_ / name;
    std::ofstream(p) << suite.dump(2);
    return p;
  }
  int check(std::vector<std::string> args, std::string* out = nullptr) {
    ::testing::internal::CaptureStdout();
    const int rc = pem::cli::check_command(args);
    const std::string text = ::testing::internal::GetCapturedStdout();
    if (out) *out = text;
    return rc;
  }
  fs::path dir_;
};

std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Python's ElementTree is the independent parser: it prints the suite's counts and each
// testcase with whether it holds a <failure>.
std::string parsed_junit(const fs::path& xml) {
  const std::string command =
      "/usr/bin/python3 -c \"import sys, xml.etree.ElementTree as E; s = E.parse(sys.argv[1]).getroot().find('testsuite'); "
      "print(s.get('tests'), s.get('failures'), s.get('errors'), ' '.join(c.get('name') + ('!' if c.find('failure') "
      "is not None else '') for c in s.iter('testcase')))\" " +
      xml.string();
  return pem::testing::run_command(command).output;
}

TEST_F(CheckCommand, UpdateWritesMissingGoldensAndTheNextRunPasses) {
  const auto suite = write_suite({{"tests", {test("sky", "goldens/sky.png"), test("sky-hdr", "goldens/sky.exr")}}});
  std::string out;
  EXPECT_EQ(check({suite.string()}, &out), 2) << out;  // no goldens yet
  EXPECT_NE(out.find("no golden image at"), std::string::npos) << out;
  EXPECT_EQ(check({"--update", suite.string()}), 0);
  ASSERT_TRUE(fs::exists(dir_ / "goldens/sky.png"));
  ASSERT_TRUE(fs::exists(dir_ / "goldens/sky.exr"));
  EXPECT_EQ(check({suite.string()}, &out), 0) << out;
  EXPECT_NE(out.find("2 tests: 2 passed, 0 warned, 0 failed, 0 errors"), std::string::npos) << out;
}

TEST_F(CheckCommand, ARenderThatDiffersFromItsGoldenFailsWithTheThresholdNamed) {
  ASSERT_EQ(check({"--update", write_suite({{"tests", {test("base", "goldens/base.png")}}}).string()}), 0);
  const auto suite = write_suite({{"tests", {test("bright", "goldens/base.png", 4.0)}}}, "bright.json");
  std::string out;
  EXPECT_EQ(check({suite.string()}, &out), 2);
  EXPECT_NE(out.find("bright"), std::string::npos) << out;
  EXPECT_NE(out.find("fail"), std::string::npos) << out;
  EXPECT_NE(out.find("mean FLIP"), std::string::npos) << out;
}

TEST_F(CheckCommand, ATestsThresholdsOverrideTheFilesDefaults) {
  ASSERT_EQ(check({"--update", write_suite({{"tests", {test("base", "goldens/base.png")}}}).string()}), 0);
  json lenient = test("bright", "goldens/base.png", 4.0);
  lenient["thresholds"] = {{"fail", 1.0}, {"percentiles", json::array()}, {"warn", 0.0}};
  const auto suite = write_suite({{"thresholds", {{"fail", 0.0}}}, {"tests", {lenient}}}, "lenient.json");
  std::string out;
  EXPECT_EQ(check({suite.string()}, &out), 1) << out;  // warned, not failed
}

TEST_F(CheckCommand, UpdateFailingRewritesOnlyTheFailingGoldens) {
  ASSERT_EQ(check({"--update", write_suite({{"tests", {test("a", "goldens/a.png"), test("b", "goldens/b.png")}}})
                                   .string()}),
            0);
  const std::string a_before = file_text(dir_ / "goldens/a.png"), b_before = file_text(dir_ / "goldens/b.png");
  const auto suite = write_suite({{"tests", {test("a", "goldens/a.png"), test("b", "goldens/b.png", 4.0)}}}, "next.json");
  EXPECT_EQ(check({"--update-failing", suite.string()}), 0);
  EXPECT_EQ(file_text(dir_ / "goldens/a.png"), a_before);
  EXPECT_NE(file_text(dir_ / "goldens/b.png"), b_before);
  EXPECT_EQ(check({suite.string()}), 0);
}

TEST_F(CheckCommand, JunitReportIsValidXmlWithTheFailureCounted) {
  ASSERT_EQ(check({"--update", write_suite({{"tests", {test("base", "goldens/base.png")}}}).string()}), 0);
  const auto suite = write_suite({{"tests", {test("base", "goldens/base.png"), test("bright", "goldens/base.png", 4.0),
                                             test("broken", "goldens/base.png")}}},
                                 "mixed.json");
  // A golden the decoder cannot read is an error, not a failure.
  std::ofstream(dir_ / "goldens/broken.png") << "not a png";
  auto j = json::parse(file_text(suite));
  j["tests"][2]["golden"] = "goldens/broken.png";
  std::ofstream(suite) << j.dump();
  const fs::path xml = dir_ / "junit.xml";
  EXPECT_EQ(check({"--junit", xml.string(), suite.string()}), 2);
  EXPECT_EQ(parsed_junit(xml), "3 1 1 base bright! broken");
}

TEST_F(CheckCommand, HtmlReportShowsGoldenRenderAndHeatmapOfEachFailure) {
  ASSERT_EQ(check({"--update", write_suite({{"tests", {test("base", "goldens/base.png")}}}).string()}), 0);
  const auto suite = write_suite({{"tests", {test("base", "goldens/base.png"), test("bright", "goldens/base.png", 4.0)}}},
                                 "report.json");
  const fs::path report = dir_ / "report";
  EXPECT_EQ(check({"--report", report.string(), suite.string()}), 2);
  const std::string html = file_text(report / "index.html");
  EXPECT_NE(html.find("bright/golden.png"), std::string::npos);
  EXPECT_NE(html.find("bright/test.png"), std::string::npos);
  EXPECT_NE(html.find("bright/heatmap.png"), std::string::npos);
  EXPECT_FALSE(fs::exists(report / "base"));  // passing tests get no images
  for (const char* f : {"golden.png", "test.png", "heatmap.png"}) {
    auto image = pem::read_image(report / "bright" / f);
    ASSERT_TRUE(image.ok()) << f << ": " << image.error().message;
    EXPECT_GE(image->width, 40u) << f;
  }
}

TEST_F(CheckCommand, AGoldenOfAnotherSizeFails) {
  ASSERT_EQ(check({"--update", write_suite({{"tests", {test("base", "goldens/base.png")}}}).string()}), 0);
  json wide = test("wide", "goldens/base.png");
  wide["request"]["width"] = 48;
  std::string out;
  EXPECT_EQ(check({write_suite({{"tests", {wide}}}, "wide.json").string()}, &out), 2);
  EXPECT_NE(out.find("fail"), std::string::npos) << out;
}

TEST_F(CheckCommand, OutputDirKeepsEveryRender) {
  const fs::path renders = dir_ / "renders";
  EXPECT_EQ(check({"--update", "--output-dir", renders.string(), write_suite({{"tests", {test("sky", "goldens/sky.png")}}}).string()}), 0);
  EXPECT_EQ(file_text(renders / "sky.png"), file_text(dir_ / "goldens/sky.png"));
}

TEST_F(CheckCommand, ABadTestsFileIsAUsageErrorNamingTheField) {
  const auto unknown = write_suite({{"tests", {{{"name", "x"}, {"request", request()}, {"golden", "g.png"}, {"gold", 1}}}}});
  EXPECT_EQ(check({unknown.string()}), 64);
  const auto outside = write_suite({{"tests", {test("x", "../elsewhere.png")}}}, "outside.json");
  EXPECT_EQ(check({outside.string()}), 64);
  const auto twice = write_suite({{"tests", {test("x", "goldens/a.png"), test("x", "goldens/b.png")}}}, "twice.json");
  EXPECT_EQ(check({twice.string()}), 64);
  EXPECT_EQ(check({(dir_ / "missing.json").string()}), 66);
}

TEST(CheckSuite, ErrorsNameTheTestAndTheField) {
  const json suite = {{"tests", {{{"name", "helmet"}, {"request", {{"width", "wide"}}}, {"golden", "g.png"}}}}};
  auto parsed = pem::api::parse_check_suite(suite, "s", fs::temp_directory_path(), fs::temp_directory_path());
  ASSERT_FALSE(parsed.ok());
  EXPECT_NE(parsed.error().message.find("tests[0] (helmet)"), std::string::npos) << parsed.error().message;
  EXPECT_NE(parsed.error().message.find("width"), std::string::npos) << parsed.error().message;
}

TEST(CheckSuite, TheGoldensExtensionSetsTheOutputFormat) {
  const json suite = {{"tests", {{{"name", "a"}, {"request", json::object()}, {"golden", "a.exr"}}}}};
  auto parsed = pem::api::parse_check_suite(suite, "s", fs::temp_directory_path(), fs::temp_directory_path());
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  EXPECT_EQ(parsed->tests[0].request.output.format, pem::ImageFormat::Exr);
  const json clash = {{"tests", {{{"name", "a"}, {"request", {{"output", {{"format", "png"}}}}}, {"golden", "a.exr"}}}}};
  EXPECT_FALSE(pem::api::parse_check_suite(clash, "s", fs::temp_directory_path(), fs::temp_directory_path()).ok());
}

}  // namespace
