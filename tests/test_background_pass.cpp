#include <cmath>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "frame/background_pass.hpp"
#include "gpu_test.hpp"
#include "probe/equirect.hpp"

namespace {

using pem::testing::GpuTest;

// A smooth probe whose radiance tells the direction it faces: rgb = 2 + d.
pem::Image direction_probe(uint32_t height) {
  auto probe = pem::Image::make(2 * height, height, 3);
  for (uint32_t y = 0; y < probe.height; ++y)
    for (uint32_t x = 0; x < probe.width; ++x) {
      const auto d = pem::uv_to_direction({(x + 0.5) / probe.width, (y + 0.5) / probe.height});
      float* p = probe.at(x, y);
      p[0] = float(2.0 + d.x);
      p[1] = float(2.0 + d.y);
      p[2] = float(2.0 + d.z);
    }
  return probe;
}

pem::Image cpu_background(const pem::Image& probe, pem::Degrees rotation, const pem::CameraBasis& basis) {
  auto out = pem::Image::make(basis.width, basis.height, 4);
  for (uint32_t y = 0; y < basis.height; ++y)
    for (uint32_t x = 0; x < basis.width; ++x) {
      const auto uv = pem::direction_to_uv(pem::world_to_probe(pem::camera_ray(basis, x, y), rotation));
      const auto rgb = pem::sample_bilinear(probe, uv);
      float* p = out.at(x, y);
      p[0] = float(rgb.x);
      p[1] = float(rgb.y);
      p[2] = float(rgb.z);
    }
  return out;
}

struct View {
  const char* name;
  pem::Camera camera;
};

std::vector<View> views() {
  return {
      {"+X", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 60}},
      {"-X", {{0, 0, 0}, {-1, 0, 0}, {0, 1, 0}, 60}},
      {"+Y", {{0, 0, 0}, {0, 1, 0}, {0, 0, -1}, 60}},
      {"-Y", {{0, 0, 0}, {0, -1, 0}, {0, 0, 1}, 60}},
      {"+Z", {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}, 60}},
      {"-Z", {{0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 60}},
      {"oblique", {{1, 2, 3}, {-0.3, 0.4, -0.2}, {0.1, 1, 0}, 75}},
  };
}

TEST_F(GpuTest, BackgroundMatchesTheCpuEvaluationAtEveryPixelForAxisAndObliqueViews) {
  const auto probe = direction_probe(128);
  for (const auto& view : views()) {
    for (double rotation : {0.0, 37.0}) {
      SCOPED_TRACE(std::string(view.name) + " rotation " + std::to_string(rotation));
      auto basis = pem::make_camera_basis(view.camera, 48, 32);
      ASSERT_TRUE(basis.ok()) << basis.error().message;
      auto frame = pem::render_background(gpu(), probe, pem::Degrees{rotation}, *basis);
      ASSERT_TRUE(frame.ok()) << frame.error().message;
      const auto expected = cpu_background(probe, pem::Degrees{rotation}, *basis);
      double worst = 0.0;
      for (size_t i = 0; i < expected.pixels.size(); ++i) {
        if (i % 4 == 3) {
          ASSERT_EQ(frame->pixels[i], 0.0f) << "background alpha is coverage, so 0";
          continue;
        }
        worst = std::max(worst, double(std::abs(frame->pixels[i] - expected.pixels[i]) / std::abs(expected.pixels[i])));
      }
      EXPECT_LE(worst, 1e-4);
    }
  }
}

TEST_F(GpuTest, CentrePixelOfEachAxisViewSeesThatAxisOfTheProbe) {
  const auto probe = direction_probe(256);
  for (const auto& view : views()) {
    SCOPED_TRACE(view.name);
    auto basis = pem::make_camera_basis(view.camera, 33, 33);  // odd size: a pixel centre on the axis
    ASSERT_TRUE(basis.ok());
    auto frame = pem::render_background(gpu(), probe, pem::Degrees{0}, *basis);
    ASSERT_TRUE(frame.ok());
    const auto axis = glm::normalize(view.camera.target - view.camera.position);
    const auto seen = frame->rgb(16, 16);
    // Bilinear reconstruction of 2 + d is within a texel's curvature of the exact value;
    // at a pole v clamps to the first row, whose texels lie sin(pi / 2H) off the axis.
    const bool pole = std::abs(axis.y) > 0.5;
    const double tolerance = 2e-3 + (pole ? std::sin(3.14159265358979 / (2.0 * probe.height)) : 0.0);
    EXPECT_NEAR(seen.x, 2.0 + axis.x, tolerance);
    EXPECT_NEAR(seen.y, 2.0 + axis.y, tolerance);
    EXPECT_NEAR(seen.z, 2.0 + axis.z, tolerance);
  }
}

TEST_F(GpuTest, TopRowOfTheImageLooksUpward) {
  const auto probe = direction_probe(128);
  auto basis = pem::make_camera_basis({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 90}, 16, 16);
  ASSERT_TRUE(basis.ok());
  auto frame = pem::render_background(gpu(), probe, pem::Degrees{0}, *basis);
  ASSERT_TRUE(frame.ok());
  EXPECT_GT(frame->rgb(8, 0).y, frame->rgb(8, 15).y);   // top sees more +Y than bottom
  EXPECT_LT(frame->rgb(0, 8).z, frame->rgb(15, 8).z);   // looking at +X, right is +Z
}

TEST_F(GpuTest, RotationNinetyShowsPlusXContentWhenLookingTowardMinusZ) {
  const auto probe = direction_probe(128);
  auto basis = pem::make_camera_basis({{0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 40}, 33, 33);
  ASSERT_TRUE(basis.ok());
  auto frame = pem::render_background(gpu(), probe, pem::Degrees{90}, *basis);
  ASSERT_TRUE(frame.ok());
  EXPECT_NEAR(frame->rgb(16, 16).x, 3.0, 2e-3);
  EXPECT_NEAR(frame->rgb(16, 16).z, 2.0, 2e-3);
}

TEST(Camera, RefusesPositionAtTarget) {
  auto basis = pem::make_camera_basis({{1, 1, 1}, {1, 1, 1}, {0, 1, 0}, 40}, 8, 8);
  ASSERT_FALSE(basis.ok());
  EXPECT_NE(basis.error().message.find("target"), std::string::npos);
}

TEST(Camera, RefusesUpParallelToTheView) {
  auto basis = pem::make_camera_basis({{0, 0, 0}, {0, 5, 0}, {0, 1, 0}, 40}, 8, 8);
  ASSERT_FALSE(basis.ok());
  EXPECT_NE(basis.error().message.find("parallel"), std::string::npos);
}

TEST(Camera, RefusesFieldOfViewOutsideZeroTo180) {
  for (double fov : {0.0, -5.0, 180.0, 200.0, std::nan("")}) {
    auto basis = pem::make_camera_basis({{0, 0, 5}, {0, 0, 0}, {0, 1, 0}, fov}, 8, 8);
    EXPECT_FALSE(basis.ok()) << fov;
  }
}

}  // namespace
