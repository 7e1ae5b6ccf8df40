#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "render_request.hpp"
#include "shared_assets.hpp"
#include "status_map.hpp"

namespace {

using pem::api::parse_render_request_text;

TEST(RenderRequest, EmptyObjectGivesTheDefaults) {
  auto r = parse_render_request_text("{}");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->scene, "default");
  EXPECT_EQ(r->probe, "default");
  EXPECT_EQ(r->width, 512u);
  EXPECT_EQ(r->height, 512u);
  EXPECT_FALSE(r->camera.has_value());
}

TEST(RenderRequest, UnknownFieldIsAnErrorNamingIt) {
  auto r = parse_render_request_text(R"({"widht": 64})");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, pem::ErrorCode::InvalidArgument);
  EXPECT_NE(r.error().message.find(".widht"), std::string::npos) << r.error().message;
}

TEST(RenderRequest, UnknownNestedFieldGivesItsJsonPath) {
  auto r = parse_render_request_text(R"({"camera": {"position": [0,0,1], "target": [0,0,0], "fov": 3}})");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("request.camera.fov"), std::string::npos) << r.error().message;
}

TEST(RenderRequest, MetadataFieldsAreIgnored) {
  auto r = parse_render_request_text(R"({"name": "x", "reference": {"a": 1}, "pose": 3, "x-note": "hi"})");
  EXPECT_TRUE(r.ok()) << r.error().message;
}

TEST(RenderRequest, WrongTypeSaysWhatWasExpected) {
  auto r = parse_render_request_text(R"({"camera": {"position": [0, "a", 1], "target": [0,0,0]}})");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("request.camera.position[1]: must be a number"), std::string::npos)
      << r.error().message;
}

TEST(RenderRequest, ChoiceFieldsListTheAllowedValues) {
  auto r = parse_render_request_text(R"({"output": {"tonemap": "filmic"}})");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("filmic"), std::string::npos) << r.error().message;
}

TEST(RenderRequest, SizeOverTheLimitIsALimitError) {
  pem::api::RequestLimits limits;
  limits.max_pixels = 100;
  auto r = parse_render_request_text(R"({"width": 11, "height": 10})", limits);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, pem::ErrorCode::LimitExceeded);
  EXPECT_EQ(pem::api::http_status(r.error().code), 413);
}

TEST(RenderRequest, ZeroOrFractionalSizeIsRefused) {
  EXPECT_FALSE(parse_render_request_text(R"({"width": 0})").ok());
  EXPECT_FALSE(parse_render_request_text(R"({"height": 2.5})").ok());
}

TEST(RenderRequest, BackgroundTakesAModeOrAColour) {
  auto colour = parse_render_request_text(R"({"background": [0.1, 0.2, 0.3]})");
  ASSERT_TRUE(colour.ok());
  EXPECT_EQ(colour->background, pem::Background::Colour);
  EXPECT_FLOAT_EQ(colour->background_colour[2], 0.3f);
  auto transparent = parse_render_request_text(R"({"background": "transparent"})");
  ASSERT_TRUE(transparent.ok());
  EXPECT_EQ(transparent->background, pem::Background::Transparent);
}

TEST(RenderRequest, InvalidJsonIsAnInvalidArgument) {
  auto r = parse_render_request_text("{\"width\": ");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, pem::ErrorCode::InvalidArgument);
}

TEST(RenderRequest, RelativePathsResolveAgainstTheBase) {
  auto r = parse_render_request_text(R"({"scene": "a/b.gltf", "probe": "/abs/p.hdr"})");
  ASSERT_TRUE(r.ok());
  const auto resolved = pem::api::resolve_paths(*r, "/base/dir");
  EXPECT_EQ(resolved.scene, "/base/dir/a/b.gltf");
  EXPECT_EQ(resolved.probe, "/abs/p.hdr");
}

TEST(RenderRequest, EverySharedReferenceCaseParses) {
  PEM_REQUIRE_SHARED();
  const auto dir = pem::testing::shared_dir() / "reference/cases";
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    auto r = parse_render_request_text(text.str());
    EXPECT_TRUE(r.ok()) << entry.path() << ": " << r.error().message;
    ++count;
  }
  EXPECT_GT(count, 0);
}

}  // namespace

namespace {

TEST(RenderRequest, ReferenceModelNamesEachStepOfTheDecomposition) {
  const std::pair<const char*, pem::api::ReferenceModel> names[] = {
      {"gltf", pem::api::ReferenceModel::Gltf},
      {"gltf_averaged_diffuse", pem::api::ReferenceModel::GltfAveragedDiffuse},
      {"pem", pem::api::ReferenceModel::Pem}};
  for (const auto& [name, model] : names) {
    auto r = pem::api::parse_render_request_text(std::string(R"({"reference_model": ")") + name + "\"}");
    ASSERT_TRUE(r.ok()) << name << ": " << r.error().message;
    EXPECT_EQ(r->reference_model, model) << name;
  }
  auto wrong = pem::api::parse_render_request_text(R"({"reference_model": "ggx"})");
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.error().message.find("reference_model"), std::string::npos) << wrong.error().message;
}

TEST(RenderRequest, SeedIsAnUnsignedThirtyTwoBitInteger) {
  auto r = parse_render_request_text(R"({"seed": 4294967295})");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->seed, 4294967295u);
  EXPECT_FALSE(parse_render_request_text("{}")->seed.has_value());
  for (const char* bad : {R"({"seed": -1})", R"({"seed": 4294967296})", R"({"seed": 1.5})", R"({"seed": "7"})"}) {
    auto wrong = parse_render_request_text(bad);
    ASSERT_FALSE(wrong.ok()) << bad;
    EXPECT_EQ(wrong.error().code, pem::ErrorCode::InvalidArgument) << bad;
    EXPECT_NE(wrong.error().message.find(".seed"), std::string::npos) << wrong.error().message;
  }
}

TEST(RenderRequest, LightSplitDefaultsToTheVarianceMinimisingCut) {
  auto r = parse_render_request_text("{}");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->light_split, pem::SplitMethod::MinVariance);
  auto m = parse_render_request_text(R"({"light_split": "median_energy"})");
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->light_split, pem::SplitMethod::MedianEnergy);
}

TEST(RenderRequest, UnknownLightSplitIsAnErrorNamingTheField) {
  auto r = parse_render_request_text(R"({"light_split": "kd-tree"})");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find(".light_split"), std::string::npos) << r.error().message;
}

}  // namespace
