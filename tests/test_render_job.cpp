#include <cmath>

#include <gtest/gtest.h>

#include "gpu_test.hpp"
#include "render_job.hpp"

namespace {

using pem::testing::GpuTest;

pem::api::RenderRequest small_default() {
  pem::api::RenderRequest r;
  r.width = 64;
  r.height = 48;
  return r;
}

TEST_F(GpuTest, DefaultRequestRendersAFiniteNonBlackFrame) {
  auto result = pem::api::render(gpu(), small_default());
  ASSERT_TRUE(result.ok()) << result.error().message;
  ASSERT_EQ(result->frame.width, 64u);
  ASSERT_EQ(result->frame.height, 48u);
  double sum = 0;
  for (float v : result->frame.pixels) {
    ASSERT_TRUE(std::isfinite(v));
    sum += v;
  }
  EXPECT_GT(sum, 0.0);
}

TEST_F(GpuTest, ExrOutputHoldsTheLinearFrameUnchanged) {
  auto result = pem::api::render(gpu(), small_default());
  ASSERT_TRUE(result.ok());
  pem::api::OutputOptions output;
  output.format = pem::ImageFormat::Exr;
  output.display.exposure = 4.0f;  // must not touch EXR
  auto bytes = pem::api::encode_output(result->frame, output, pem::Background::Probe);
  ASSERT_TRUE(bytes.ok()) << bytes.error().message;
  auto back = pem::read_probe_memory(*bytes, "exr");
  ASSERT_TRUE(back.ok()) << back.error().message;
  for (uint32_t y = 0; y < result->frame.height; ++y)
    for (uint32_t x = 0; x < result->frame.width; ++x)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(back->image.at(x, y)[c], result->frame.at(x, y)[c]);
}

TEST_F(GpuTest, TransparentBackgroundGivesZeroRadianceAndZeroAlpha) {
  auto request = small_default();
  request.background = pem::Background::Transparent;
  auto result = pem::api::render(gpu(), request);
  ASSERT_TRUE(result.ok());
  for (uint32_t y = 0; y < result->frame.height; ++y)
    for (uint32_t x = 0; x < result->frame.width; ++x) {
      const float* p = result->frame.at(x, y);
      if (p[3] == 0.0f) {
        ASSERT_TRUE(p[0] == 0.0f && p[1] == 0.0f && p[2] == 0.0f) << x << "," << y;
      }
    }
}

TEST_F(GpuTest, MissingSceneFileIsNotFoundNamingThePath) {
  auto request = small_default();
  request.scene = "/nonexistent/model.gltf";
  auto result = pem::api::render(gpu(), request);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, pem::ErrorCode::NotFound);
  EXPECT_NE(result.error().message.find("/nonexistent/model.gltf"), std::string::npos) << result.error().message;
}

TEST_F(GpuTest, DefaultSceneCoversPartOfTheFrameAndLeavesSkyAbove) {
  auto result = pem::api::render(gpu(), small_default());
  ASSERT_TRUE(result.ok()) << result.error().message;
  size_t covered = 0;
  for (uint32_t y = 0; y < result->frame.height; ++y)
    for (uint32_t x = 0; x < result->frame.width; ++x) covered += result->frame.at(x, y)[3] > 0.5f;
  EXPECT_GT(covered, result->frame.width * result->frame.height / 4);
  EXPECT_EQ(result->frame.at(32, 0)[3], 0.0f);  // the top row sees the sky
}

TEST_F(GpuTest, MissingProbeFileIsNotFoundNamingThePath) {
  auto request = small_default();
  request.probe = "/nonexistent/probe.hdr";
  auto result = pem::api::render(gpu(), request);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, pem::ErrorCode::NotFound);
  EXPECT_NE(result.error().message.find("/nonexistent/probe.hdr"), std::string::npos);
}

TEST_F(GpuTest, SameRequestGivesByteIdenticalPng) {
  pem::api::RenderRequest request;
  request.width = 48;
  request.height = 32;
  pem::api::OutputOptions png;
  png.format = pem::ImageFormat::Png;
  auto a = pem::api::render(gpu(), request);
  auto b = pem::api::render(gpu(), request);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->frame.pixels, b->frame.pixels);
  auto pa = pem::api::encode_output(a->frame, png, request.background);
  auto pb = pem::api::encode_output(b->frame, png, request.background);
  ASSERT_TRUE(pa.ok() && pb.ok());
  EXPECT_EQ(*pa, *pb);
}

}  // namespace
