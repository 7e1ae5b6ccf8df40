#include <gtest/gtest.h>

#include "gpu_test.hpp"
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

TEST_F(GpuTest, SessionFrameEqualsAFreshRenderOfTheSameRequest) {
  auto session = pem::api::RenderSession::create(gpu());
  ASSERT_TRUE(session.ok());
  ASSERT_TRUE(pem::api::render(**session, view(0.0)).ok());
  const auto cached = pem::api::render(**session, view(0.3));
  const auto fresh = pem::api::render(gpu(), view(0.3));
  ASSERT_TRUE(cached.ok() && fresh.ok());
  EXPECT_EQ(cached->frame.pixels, fresh->frame.pixels);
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

}  // namespace
