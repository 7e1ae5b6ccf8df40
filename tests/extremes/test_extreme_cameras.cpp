// Cameras and images at their ends: no view direction, an up vector along the view, a
// field of view at or past 0 and 180 degrees, 1 x 1 and one-pixel-high or -wide images.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include <glm/vec3.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "extreme_support.hpp"
#include "render_request.hpp"

namespace {

using pem::Camera;
using pem::ErrorCode;
using pem::Image;
namespace ex = pem::testing::extremes;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

nlohmann::json camera_json(double yfov) {
  return {{"camera", {{"position", {0, 1, 5}}, {"target", {0, 0, 0}}, {"yfov_deg", yfov}}}};
}

TEST(ExtremeCameras, RequestRefusesAFieldOfViewAtOrBeyond0And180NamingTheField) {
  for (double yfov : {0.0, -1e-9, -30.0, 180.0, 180.0001, 1e300}) {
    const auto r = pem::api::parse_render_request(camera_json(yfov));
    ASSERT_FALSE(r.ok()) << yfov;
    EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
    EXPECT_TRUE(contains(r.error().message, ".camera.yfov_deg")) << r.error().message;
    EXPECT_TRUE(contains(r.error().message, "(0, 180)")) << r.error().message;
  }
  for (double yfov : {1e-4, 179.9}) EXPECT_TRUE(pem::api::parse_render_request(camera_json(yfov)).ok()) << yfov;
}

TEST(ExtremeCameras, RequestTakesOnePixelImagesAndRefusesSizesPastTheLimitNamingIt) {
  for (const char* ok :
       {R"({"width": 1, "height": 1})", R"({"width": 8192, "height": 1})", R"({"width": 1, "height": 8192})"}) {
    const auto r = pem::api::parse_render_request_text(ok);
    EXPECT_TRUE(r.ok()) << ok << ": " << r.error().message;
  }
  const auto wide = pem::api::parse_render_request_text(R"({"width": 8193, "height": 1})");
  ASSERT_FALSE(wide.ok());
  EXPECT_TRUE(contains(wide.error().message, ".width")) << wide.error().message;
  const auto zero = pem::api::parse_render_request_text(R"({"width": 0, "height": 16})");
  ASSERT_FALSE(zero.ok());
  EXPECT_TRUE(contains(zero.error().message, ".width")) << zero.error().message;
}

class ExtremeCamerasGpu : public ex::ExtremeGpuTest {
 protected:
  void SetUp() override {
    ex::ExtremeGpuTest::SetUp();
    if (HasFatalFailure()) return;
    Image sky = Image::make(64, 32, 3, 0.2f);
    for (uint32_t y = 0; y < 16; ++y)
      for (uint32_t x = 0; x < 64; ++x) sky.at(x, y)[0] = sky.at(x, y)[1] = sky.at(x, y)[2] = 1.0f;
    probe_ = ex::write_probe(dir() / "sky.exr", sky);
    scene_ = ex::write_gltf(dir() / "scene.gltf", {ex::ground(4.0f), ex::box({-0.5f, 0, -0.5f}, {0.5f, 1, 0.5f})});
  }
  pem::Expected<pem::api::RenderResult> render(const Camera& camera, uint32_t width = 32, uint32_t height = 32) {
    return pem::api::render(gpu(), ex::small_request(scene_, probe_, camera, width, height));
  }
  static Camera oblique() { return Camera{{0.0, 2.0, 5.0}, {0.0, 0.5, 0.0}, {0.0, 1.0, 0.0}, 50.0}; }

  std::string probe_, scene_;
};

TEST_F(ExtremeCamerasGpu, CameraAtItsTargetIsRefusedSayingThereIsNoViewDirection) {
  const auto result = render({{1.0, 0.5, 2.0}, {1.0, 0.5, 2.0}, {0.0, 1.0, 0.0}, 40.0});
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, ErrorCode::InvalidArgument);
  EXPECT_TRUE(contains(result.error().message, "camera.position equals camera.target")) << result.error().message;
}

TEST_F(ExtremeCamerasGpu, UpAlongTheViewEitherWayIsRefusedSayingItIsParallel) {
  for (const glm::dvec3& up : {glm::dvec3{0, 1, 0}, glm::dvec3{0, -3, 0}, glm::dvec3{1e-12, 1, 0}}) {
    const auto result = render({{0.0, 5.0, 0.0}, {0.0, 0.0, 0.0}, up, 40.0});
    ASSERT_FALSE(result.ok()) << up.x << "," << up.y;
    EXPECT_EQ(result.error().code, ErrorCode::InvalidArgument);
    EXPECT_TRUE(contains(result.error().message, "camera.up is parallel to the view direction"))
        << result.error().message;
  }
  const auto zero = render({{0.0, 5.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, 40.0});
  ASSERT_FALSE(zero.ok());
  EXPECT_TRUE(contains(zero.error().message, "camera.up")) << zero.error().message;
}

TEST_F(ExtremeCamerasGpu, FieldOfViewAtOrBeyond0And180IsRefusedByTheRender) {
  for (double yfov : {0.0, -10.0, 180.0, 270.0}) {
    Camera camera = oblique();
    camera.yfov_deg = yfov;
    const auto result = render(camera);
    ASSERT_FALSE(result.ok()) << yfov;
    EXPECT_EQ(result.error().code, ErrorCode::InvalidArgument);
    EXPECT_TRUE(contains(result.error().message, "camera.yfov_deg must be in (0, 180)")) << result.error().message;
  }
}

// Whether the ray through a pixel meets the scene of SetUp: the ground square |x|, |z| <= 4
// at y = 0 or the box [-0.5, 0.5] x [0, 1] x [-0.5, 0.5].
bool ray_hits_scene(const glm::dvec3& o, const glm::dvec3& d) {
  if (d.y < 0.0) {
    const glm::dvec3 p = o - d * (o.y / d.y);
    if (std::abs(p.x) <= 4.0 && std::abs(p.z) <= 4.0) return true;
  }
  double near = 0.0, far = 1e300;
  const glm::dvec3 lo(-0.5, 0.0, -0.5), hi(0.5, 1.0, 0.5);
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    const double t0 = (lo[a] - o[a]) / d[a], t1 = (hi[a] - o[a]) / d[a];
    near = std::max(near, std::min(t0, t1));
    far = std::min(far, std::max(t0, t1));
  }
  return near <= far;
}

// At 1e-4 deg every ray meets the box ahead; at 179.9 deg every ray leaves at 88 deg or more
// off the axis, and only the downward ones meet the ground. The G-buffer covers the pixels
// whose rays (frame/camera.hpp) meet the scene, up to the few that graze an edge.
TEST_F(ExtremeCamerasGpu, NarrowestAndWidestFieldsOfViewCoverThePixelsWhoseRaysMeetTheScene) {
  for (double yfov : {1e-4, 179.9}) {
    SCOPED_TRACE(yfov);
    const Camera camera{{0.0, 0.5, 2.0}, {0.0, 0.5, 0.0}, {0.0, 1.0, 0.0}, yfov};
    const auto result = render(camera);
    PEM_EXPECT_FINITE_FRAME(result, 32u, 32u);
    const auto basis = pem::make_camera_basis(camera, 32, 32);
    ASSERT_TRUE(basis.ok());
    size_t expected = 0, mismatched = 0;
    for (uint32_t y = 0; y < 32; ++y)
      for (uint32_t x = 0; x < 32; ++x) {
        const bool hit = ray_hits_scene(basis->position, pem::camera_ray(*basis, x, y));
        expected += hit;
        mismatched += hit != (result->frame.at(x, y)[3] > 0.5f);
      }
    std::printf("[ yfov %g ] %zu pixels covered, %zu rays meet the scene, %zu differ\n", yfov,
                ex::covered_pixels(result->frame), expected, mismatched);
    EXPECT_GT(expected, 0u);
    EXPECT_LE(mismatched, 8u);
  }
}

TEST_F(ExtremeCamerasGpu, OneByOneImageRendersTheCentrePixel) {
  const auto result = render(oblique(), 1, 1);
  PEM_EXPECT_FINITE_FRAME(result, 1u, 1u);
  EXPECT_EQ(result->frame.at(0, 0)[3], 1.0f);  // the ray through the centre meets the box
  EXPECT_GT(result->frame.at(0, 0)[1], 0.0f);
}

// One row across the horizon and one column down through it: both meet geometry and sky.
TEST_F(ExtremeCamerasGpu, OnePixelHighAndOnePixelWideImagesRenderFinite) {
  for (const auto& [w, h] : {std::pair<uint32_t, uint32_t>{4096, 1}, std::pair<uint32_t, uint32_t>{1, 4096}}) {
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    const Camera camera{{0.0, 0.5, 6.0}, {0.0, 0.5, 0.0}, {0.0, 1.0, 0.0}, h == 1 ? 1.0 : 90.0};
    const auto result = render(camera, w, h);
    PEM_EXPECT_FINITE_FRAME(result, w, h);
    const size_t covered = ex::covered_pixels(result->frame);
    EXPECT_GT(covered, 0u);
    EXPECT_LT(covered, size_t(w) * h);
  }
}

}  // namespace
