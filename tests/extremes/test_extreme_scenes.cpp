// Scenes at the ends of what geometry can be: degenerate triangles, unusable normals, NaN
// positions, scene scales of 1e-3 and 1e3, a camera inside a closed mesh, no triangles.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "extreme_support.hpp"
#include "pem/pem_stack.hpp"

namespace {

using pem::Direction;
using pem::ErrorCode;
using pem::Image;
namespace ex = pem::testing::extremes;

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

Image sky_probe() {
  Image probe = Image::make(64, 32, 3);
  for (uint32_t y = 0; y < 32; ++y)
    for (uint32_t x = 0; x < 64; ++x) {
      const Direction d = ex::texel_direction(probe, x, y);
      for (int c = 0; c < 3; ++c) probe.at(x, y)[c] = float(0.3 + 0.5 * std::max(0.0, d.y) + 0.2 * (d.x + 1) * c);
    }
  return probe;
}

double max_difference(const Image& a, const Image& b) {
  double worst = 0.0;
  for (size_t i = 0; i < a.pixels.size(); ++i) worst = std::max(worst, std::abs(double(a.pixels[i]) - b.pixels[i]));
  return worst;
}

class ExtremeScenesGpu : public ex::ExtremeGpuTest {
 protected:
  std::string probe() { return ex::write_probe(dir() / "sky.exr", sky_probe()); }
  static pem::Camera oblique() { return pem::Camera{{0.0, 3.0, 3.0}, {0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 50.0}; }
};

// No ray hits a triangle without area: a point-triangle, a line-triangle (exactly
// collinear in float) and a repeated-index triangle beside a box on the ground render
// exactly as the scene without them. They lie inside its bounds, which place the shadow
// maps, so that nothing else changes.
TEST_F(ExtremeScenesGpu, DegenerateAndZeroAreaTrianglesRenderTheSameFrameAsWithoutThem) {
  const std::vector<ex::MeshData> clean = {ex::ground(4.0f), ex::box({-0.5f, 0, -0.5f}, {0.5f, 1, 0.5f})};
  ex::MeshData degenerate{"degenerate", {}, {}, {}};
  degenerate.positions = {1.0f,  0.5f,  1.0f,  1.0f,  0.5f,  1.0f,  1.0f, 0.5f,  1.0f,   // a point
                          1.5f,  0.25f, -1.0f, 2.0f,  0.5f,  -1.0f, 2.5f, 0.75f, -1.0f,  // a line
                          -1.0f, 0.0f,  1.0f,  -1.0f, 0.75f, 1.5f};                      // a repeated index
  degenerate.indices = {0, 1, 2, 3, 4, 5, 6, 6, 7};
  std::vector<ex::MeshData> dirty = clean;
  dirty.push_back(degenerate);
  const auto a =
      pem::api::render(gpu(), ex::small_request(ex::write_gltf(dir() / "clean.gltf", clean), probe(), oblique()));
  const auto b =
      pem::api::render(gpu(), ex::small_request(ex::write_gltf(dir() / "degenerate.gltf", dirty), probe(), oblique()));
  PEM_EXPECT_FINITE_FRAME(a, 32u, 32u);
  PEM_EXPECT_FINITE_FRAME(b, 32u, 32u);
  EXPECT_GT(ex::covered_pixels(a->frame), 100u);
  EXPECT_EQ(ex::covered_pixels(b->frame), ex::covered_pixels(a->frame));
  EXPECT_LE(max_difference(b->frame, a->frame), 1e-6) << ex::notes_of(*b);
}

// Zero-length and NaN normals are replaced by the faces' (gltf_import.hpp), so the frame is
// that of the same plane with its true normal, and a note says what was repaired.
TEST_F(ExtremeScenesGpu, ZeroLengthAndNanNormalsAreRecomputedAndRenderLikeTheTrueNormal) {
  ex::MeshData good = ex::ground(1.0f);
  good.normals = {0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0};
  ex::MeshData bad = good;
  bad.normals = {0, 0, 0, kNan, kNan, kNan, 0, kNan, 0, 0, 0, 0};
  const auto a =
      pem::api::render(gpu(), ex::small_request(ex::write_gltf(dir() / "good.gltf", {good}), probe(), oblique()));
  const auto b =
      pem::api::render(gpu(), ex::small_request(ex::write_gltf(dir() / "bad.gltf", {bad}), probe(), oblique()));
  PEM_EXPECT_FINITE_FRAME(a, 32u, 32u);
  PEM_EXPECT_FINITE_FRAME(b, 32u, 32u);
  EXPECT_TRUE(ex::has_note(*b, "4 normals were zero or not finite")) << ex::notes_of(*b);
  EXPECT_LE(max_difference(a->frame, b->frame), 1e-5);
}

TEST_F(ExtremeScenesGpu, NanPositionIsRefusedNamingTheMeshAndTheProblem) {
  ex::MeshData broken = ex::ground(1.0f, 0.0f, "broken");
  broken.positions[4] = kNan;  // vertex 1, y
  const auto result =
      pem::api::render(gpu(), ex::small_request(ex::write_gltf(dir() / "nan.gltf", {broken}), probe(), oblique()));
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, ErrorCode::InvalidArgument);
  const std::string& message = result.error().message;
  EXPECT_NE(message.find("'broken'"), std::string::npos) << message;
  EXPECT_NE(message.find("vertex 1"), std::string::npos) << message;
  EXPECT_NE(message.find("not finite"), std::string::npos) << message;
}

// A ground square (half-size 4 s) with a 1 x 2 x 1 s box at the origin under a sun from +X,
// seen from straight above, at scale s.
struct SunScene {
  Image frame;
  pem::CameraBasis basis;
};

Direction sun_direction() { return glm::normalize(Direction{1.0, 1.2, 0.4}); }

// Where pixel (x, y)'s ray meets the ground plane y = 0, in units of the scale.
glm::dvec3 ground_point(const pem::CameraBasis& basis, uint32_t x, uint32_t y, double scale) {
  const Direction d = pem::camera_ray(basis, x, y);
  return (basis.position - d * (basis.position.y / d.y)) / scale;
}

class ExtremeScenesAtScale : public ExtremeScenesGpu {
 protected:
  SunScene render_at(float scale) {
    const std::string tag = std::to_string(int(std::log10(scale)));
    const std::string scene = ex::write_gltf(dir() / ("scale" + tag + ".gltf"),
                                             {ex::ground(4.0f * scale), ex::box(glm::vec3(-0.5f, 0.0f, -0.5f) * scale,
                                                                                glm::vec3(0.5f, 2.0f, 0.5f) * scale)});
    const std::string file = ex::write_probe(dir() / "sun.exr", ex::sun_probe(128, sun_direction(), 2e4f));
    const pem::Camera camera = ex::top_down(12.0 * scale, 40.0);
    auto request = ex::small_request(scene, file, camera, 48, 48);
    request.shadow_map_size = 512;
    const auto result = pem::api::render(gpu(), request);
    EXPECT_TRUE(result.ok()) << result.error().message;
    if (!result.ok()) return {};
    EXPECT_EQ(ex::non_finite_values(result->frame), 0u) << "scale " << scale;
    return {result->frame, pem::make_camera_basis(camera, 48, 48).value()};
  }
};

// Ground that no blocker shadows (x > 1, the sun's side of the box) is one flat Lambert
// surface under a distant probe: uniform, with no texel dropping toward the sky's level.
TEST_F(ExtremeScenesAtScale, PlaneAwayFromTheBlockerIsUniformlyLitWithoutAcneAt1eMinus3And1e3) {
  for (float scale : {1e-3f, 1.0f, 1e3f}) {
    const SunScene s = render_at(scale);
    ASSERT_FALSE(s.frame.empty()) << "scale " << scale;
    double lo = 1e30, hi = 0.0;
    size_t pixels = 0;
    for (uint32_t y = 0; y < 48; ++y)
      for (uint32_t x = 0; x < 48; ++x) {
        const glm::dvec3 p = ground_point(s.basis, x, y, scale);
        if (s.frame.at(x, y)[3] < 0.5f || p.x < 1.0 || std::abs(p.z) > 3.8 || p.x > 3.8) continue;
        lo = std::min(lo, double(s.frame.at(x, y)[0]));
        hi = std::max(hi, double(s.frame.at(x, y)[0]));
        ++pixels;
      }
    std::printf("[ scale %g ] open ground: %zu pixels in [%.3f, %.3f]\n", double(scale), pixels, lo, hi);
    EXPECT_GT(pixels, 100u) << "scale " << scale;
    EXPECT_GT(lo, 0.98 * hi) << "scale " << scale;
  }
}

// The box's shadow falls toward -X: a ground point well inside it keeps only sky light.
TEST_F(ExtremeScenesAtScale, BlockersShadowIsPresentAt1eMinus3And1e3) {
  const Direction sun = sun_direction();
  // A point deep inside the box, (-0.1, 1, 0), sent down along -sun: 0.4 into the shadow,
  // and seen from the camera past the box.
  const glm::dvec3 in_shadow = glm::dvec3(-0.1, 1.0, 0.0) - sun * (1.0 / sun.y);
  // Open ground reads about the cosine-weighted probe.
  const double sunlit =
      pem::exact_lobe_integral(ex::sun_probe(128, sun, 2e4f), {0, 0, 128, 64}, {0, 1, 0}, pem::Glossiness{0.0}).r;
  for (float scale : {1e-3f, 1.0f, 1e3f}) {
    const SunScene s = render_at(scale);
    ASSERT_FALSE(s.frame.empty()) << "scale " << scale;
    double shadow = -1.0, lit = 0.0, best = 1e9;
    for (uint32_t y = 0; y < 48; ++y)
      for (uint32_t x = 0; x < 48; ++x) {
        const glm::dvec3 p = ground_point(s.basis, x, y, scale);
        if (p.x > 1.0) lit = std::max(lit, double(s.frame.at(x, y)[0]));
        const double d = glm::length(p - in_shadow);
        if (d < best) best = d, shadow = s.frame.at(x, y)[0];
      }
    std::printf("[ scale %g ] shadow %.4f vs lit %.3f\n", double(scale), shadow, lit);
    ASSERT_LT(best, 0.2) << "scale " << scale;
    EXPECT_GT(lit, 0.5 * sunlit) << "scale " << scale << ": the open ground is not lit";
    EXPECT_LT(shadow, 0.05 * lit) << "scale " << scale;
  }
}

// Inside a closed box every ray meets a wall (faces seen from behind): the frame is all
// covered and finite.
TEST_F(ExtremeScenesGpu, CameraInsideAClosedBoxRendersCoveredAndFinite) {
  const std::string scene = ex::write_gltf(dir() / "box.gltf", {ex::box({-1, -1, -1}, {1, 1, 1})});
  const pem::Camera camera{{0.1, 0.2, 0.0}, {1.0, 0.1, 0.3}, {0.0, 1.0, 0.0}, 90.0};
  const auto result = pem::api::render(gpu(), ex::small_request(scene, probe(), camera));
  PEM_EXPECT_FINITE_FRAME(result, 32u, 32u);
  EXPECT_EQ(ex::covered_pixels(result->frame), 32u * 32u);
}

// A file with a scene but no meshes: background only, the probe as it is.
TEST_F(ExtremeScenesGpu, EmptySceneShowsOnlyTheBackground) {
  const float c = 0.75f;
  const std::string constant = ex::write_probe(dir() / "constant.exr", Image::make(64, 32, 3, c));
  const auto result =
      pem::api::render(gpu(), ex::small_request(ex::write_gltf(dir() / "empty.gltf", {}), constant, oblique()));
  PEM_EXPECT_FINITE_FRAME(result, 32u, 32u);
  EXPECT_TRUE(ex::has_note(*result, "no triangles")) << ex::notes_of(*result);
  EXPECT_EQ(ex::covered_pixels(result->frame), 0u);
  for (uint32_t y = 0; y < 32; ++y)
    for (uint32_t x = 0; x < 32; ++x) {
      ASSERT_EQ(result->frame.at(x, y)[3], 0.0f);
      for (int k = 0; k < 3; ++k) ASSERT_NEAR(result->frame.at(x, y)[k], c, 1e-6f) << x << "," << y;
    }
}

}  // namespace
