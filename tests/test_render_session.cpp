#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "gpu_test.hpp"
#include "image/image_io.hpp"
#include "render_job.hpp"
#include "render_session.hpp"

namespace {

using pem::testing::GpuTest;

pem::api::RenderRequest view(double x) {
  pem::api::RenderRequest r;
  r.width = 64;
  r.height = 48;
  r.lights = 8;
  r.shadow_map_size = 256;
  r.camera = pem::Camera{{x, 1.5, 6.0}, {0.0, 0.5, 0.0}, {0.0, 1.0, 0.0}, 40.0};
  return r;
}

TEST_F(GpuTest, FurtherViewOfASceneReusesItsStacksSceneAndShadowMaps) {
  auto session = pem::api::RenderSession::create(gpu());
  ASSERT_TRUE(session.ok()) << session.error().message;
  ASSERT_TRUE(pem::api::render(**session, view(0.0)).ok());
  ASSERT_TRUE(pem::api::render(**session, view(0.3)).ok());
  const auto stats = (*session)->stats();
  EXPECT_EQ(stats.lighting.builds, 1u);
  EXPECT_EQ(stats.scenes.builds, 1u);
  EXPECT_EQ(stats.shadows.builds, 1u);
  EXPECT_EQ(stats.shadows.hits, 1u);
}

// The probe and the packed stacks stay on the device: a further view uploads neither.
TEST_F(GpuTest, FurtherViewsShadeFromTheProbeAndStacksAlreadyOnTheDevice) {
  auto session = pem::api::RenderSession::create(gpu());
  ASSERT_TRUE(session.ok()) << session.error().message;
  for (double x : {0.0, 0.3, 0.6}) ASSERT_TRUE(pem::api::render(**session, view(x)).ok());
  const auto stats = (*session)->stats().device_lighting;
  EXPECT_EQ(stats.builds, 1u);
  EXPECT_EQ(stats.hits, 2u);
}

TEST_F(GpuTest, SessionFrameEqualsAFreshRenderOfTheSameRequest) {
  auto session = pem::api::RenderSession::create(gpu());
  ASSERT_TRUE(session.ok());
  ASSERT_TRUE(pem::api::render(**session, view(0.0)).ok());
  const auto cached = pem::api::render(**session, view(0.3));
  const auto fresh = pem::api::render(gpu(), view(0.3));
  ASSERT_TRUE(cached.ok() && fresh.ok());
  EXPECT_EQ(cached->frame.pixels, fresh->frame.pixels);
}

// Depth pyramids only spare the filter where it would agree: the same frames, both inputs.
TEST_F(GpuTest, ASessionWithDepthPyramidsRendersTheSameFrames) {
  pem::api::SessionOptions bounds;
  bounds.depth_bounds = true;
  auto plain = pem::api::RenderSession::create(gpu());
  auto pyramids = pem::api::RenderSession::create(gpu(), bounds);
  ASSERT_TRUE(plain.ok() && pyramids.ok());
  for (auto override : {pem::api::MaterialOverride::None, pem::api::MaterialOverride::Lambert}) {
    auto request = view(0.0);
    request.material_override = override;
    const auto a = pem::api::render(**plain, request);
    const auto b = pem::api::render(**pyramids, request);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(a->frame.pixels, b->frame.pixels);
  }
}

// More levels only add levels no material reaches: the frame is the same, bit for bit,
// and one build serves materials of every glossiness.
TEST_F(GpuTest, ASessionBuildingEveryPemLevelRendersTheSameFramesFromOneBuild) {
  pem::api::SessionOptions every;
  every.every_pem_level = true;
  auto needed = pem::api::RenderSession::create(gpu());
  auto all = pem::api::RenderSession::create(gpu(), every);
  ASSERT_TRUE(needed.ok() && all.ok());
  for (auto override : {pem::api::MaterialOverride::None, pem::api::MaterialOverride::Lambert}) {
    auto request = view(0.0);
    request.material_override = override;
    const auto a = pem::api::render(**needed, request);
    const auto b = pem::api::render(**all, request);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(a->frame.pixels, b->frame.pixels);
  }
  EXPECT_EQ((*needed)->stats().lighting.builds, 2u);
  EXPECT_EQ((*all)->stats().lighting.builds, 1u);
}

TEST_F(GpuTest, AnotherShadowMapSizeRendersNewMaps) {
  auto session = pem::api::RenderSession::create(gpu());
  ASSERT_TRUE(session.ok());
  auto request = view(0.0);
  ASSERT_TRUE(pem::api::render(**session, request).ok());
  request.shadow_map_size = 128;
  ASSERT_TRUE(pem::api::render(**session, request).ok());
  EXPECT_EQ((*session)->stats().shadows.builds, 2u);
  EXPECT_EQ((*session)->stats().lighting.builds, 1u);
}

bool has_note(const pem::api::RenderResult& r, const std::string& text) {
  return std::any_of(r.notes.begin(), r.notes.end(), [&](const std::string& n) { return n.find(text) != std::string::npos; });
}

// A uniform probe file of `value`, with one negative texel for validation to clamp.
std::filesystem::path write_probe(const std::filesystem::path& path, float value) {
  auto probe = pem::Image::make(64, 32, 3, value);
  probe.at(3, 3)[0] = -1.0f;
  pem::EncodeOptions exr;
  exr.format = pem::ImageFormat::Exr;
  EXPECT_TRUE(pem::write_image(path, probe, exr).ok());
  return path;
}

TEST_F(GpuTest, FurtherViewReusesTheDecodedProbeAndKeepsItsNotes) {
  const auto dir = std::filesystem::temp_directory_path() / ("pem-session-probe-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto request = view(0.0);
  request.probe = write_probe(dir / "probe.exr", 1.0f).string();
  auto session = pem::api::RenderSession::create(gpu());
  ASSERT_TRUE(session.ok());
  const auto first = pem::api::render(**session, request);
  request.camera->position.x = 0.3;
  const auto second = pem::api::render(**session, request);
  ASSERT_TRUE(first.ok() && second.ok());
  EXPECT_EQ((*session)->stats().probes.builds, 1u);
  EXPECT_EQ((*session)->stats().probes.hits, 1u);
  EXPECT_TRUE(has_note(*first, "negative probe values clamped"));
  EXPECT_TRUE(has_note(*second, "negative probe values clamped"));
  std::filesystem::remove_all(dir);
}

TEST_F(GpuTest, AProbeFileRewrittenBetweenRendersIsDecodedAgain) {
  const auto dir = std::filesystem::temp_directory_path() / ("pem-session-rewrite-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto request = view(0.0);
  const auto path = write_probe(dir / "probe.exr", 1.0f);
  request.probe = path.string();
  auto session = pem::api::RenderSession::create(gpu());
  ASSERT_TRUE(session.ok());
  const auto dim = pem::api::render(**session, request);
  const auto written = std::filesystem::last_write_time(path);
  write_probe(path, 2.0f);
  std::filesystem::last_write_time(path, written + std::chrono::seconds(1));
  const auto bright = pem::api::render(**session, request);
  ASSERT_TRUE(dim.ok() && bright.ok());
  EXPECT_EQ((*session)->stats().probes.builds, 2u);
  // Linear in the probe: the same covered pixel, twice as bright.
  size_t compared = 0;
  for (size_t i = 0; i + 3 < dim->frame.pixels.size(); i += 4)
    if (dim->frame.pixels[i + 3] == 1.0f && dim->frame.pixels[i + 1] > 0.05f) {
      EXPECT_NEAR(bright->frame.pixels[i + 1] / dim->frame.pixels[i + 1], 2.0f, 1e-3f);
      ++compared;
    }
  EXPECT_GT(compared, 100u);
  std::filesystem::remove_all(dir);
}

TEST_F(GpuTest, ARenderReportsTheTimeOfEachStageInOrder) {
  const auto result = pem::api::render(gpu(), view(0.0));
  ASSERT_TRUE(result.ok());
  std::vector<std::string> names;
  for (const auto& s : result->stages) {
    EXPECT_GE(s.seconds, 0.0) << s.stage;
    names.push_back(s.stage);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"probe", "scene", "gbuffer", "lighting", "light culling", "shadow maps",
                                              "shading"}));
}

}  // namespace
