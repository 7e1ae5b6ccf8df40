#include <cmath>
#include <optional>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "frame/gbuffer_pass.hpp"
#include "gpu_test.hpp"

namespace {

using pem::testing::GpuTest;

struct Hit {
  double t;
  double min_barycentric;  // > 0 inside, < 0 outside
};

// Moller-Trumbore in double: where the ray meets the triangle's plane and how far inside.
std::optional<Hit> intersect(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& a, const glm::dvec3& b,
                             const glm::dvec3& c) {
  const glm::dvec3 e1 = b - a, e2 = c - a, p = glm::cross(d, e2);
  const double det = glm::dot(e1, p);
  if (std::abs(det) < 1e-15) return std::nullopt;
  const glm::dvec3 s = o - a;
  const double u = glm::dot(s, p) / det;
  const glm::dvec3 q = glm::cross(s, e1);
  const double v = glm::dot(d, q) / det;
  const double t = glm::dot(e2, q) / det;
  if (t <= 0) return std::nullopt;
  return Hit{t, std::min({u, v, 1 - u - v})};
}

// Two triangles: a near one facing +Z (CCW from the camera) and a far one behind it,
// wound clockwise (a back face from the camera).
pem::Scene two_triangles() {
  pem::Scene s;
  s.positions = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}, {-2, -2, -1}, {0, 2, -1}, {2, -2, -1}};
  s.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, -1}, {0, 0, -1}, {0, 0, -1}};
  s.colors.assign(6, glm::vec4(1));
  s.uv0.assign(6, glm::vec2(0));
  s.uv1 = s.uv0;
  s.tangents.assign(6, glm::vec4(0));
  s.indices = {0, 1, 2, 3, 4, 5};
  s.materials.resize(2);
  s.materials[0].base_color_factor = {0.8f, 0.2f, 0.1f, 1.0f};
  s.materials[1].base_color_factor = {0.1f, 0.3f, 0.9f, 1.0f};
  s.primitives = {{0, 3, 0}, {3, 3, 1}};
  s.bounds = pem::triangle_bounds(s);
  return s;
}

struct Rendered {
  pem::Image position, normal, albedo;
  pem::CameraBasis basis;
};

Rendered render(pem::gpu::Context& ctx, const pem::Scene& scene, const pem::Camera& camera, uint32_t w, uint32_t h) {
  auto mesh = pem::upload_mesh(ctx, scene);
  EXPECT_TRUE(mesh.ok()) << mesh.error().message;
  auto pass = pem::GBufferPass::create(ctx);
  EXPECT_TRUE(pass.ok()) << pass.error().message;
  auto basis = pem::make_camera_basis(camera, w, h);
  auto g = pass->render(*mesh, *basis);
  EXPECT_TRUE(g.ok()) << g.error().message;
  return {*pem::download_target(g->targets.colors[0]), *pem::download_target(g->targets.colors[1]),
          *pem::download_target(g->targets.colors[2]), *basis};
}

TEST_F(GpuTest, GBufferCoverageAndPositionsMatchRaysThroughPixelCentres) {
  const auto scene = two_triangles();
  const pem::Camera camera{{0.3, 0.2, 3.0}, {0, 0, 0}, {0, 1, 0}, 60};
  const auto r = render(gpu(), scene, camera, 61, 47);
  int checked = 0;
  for (uint32_t y = 0; y < r.basis.height; ++y)
    for (uint32_t x = 0; x < r.basis.width; ++x) {
      const auto dir = pem::camera_ray(r.basis, x, y);
      std::optional<Hit> best;
      for (size_t t = 0; t < scene.indices.size(); t += 3) {
        auto hit = intersect(camera.position, dir, scene.positions[t], scene.positions[t + 1], scene.positions[t + 2]);
        if (hit && hit->min_barycentric > -1e-4 && (!best || hit->t < best->t)) best = hit;
      }
      const float coverage = r.position.at(x, y)[3];
      if (best && std::abs(best->min_barycentric) < 1e-4) continue;  // on an edge: either answer is right
      ASSERT_EQ(coverage, best ? 1.0f : 0.0f) << "pixel " << x << "," << y;
      if (!best) continue;
      const glm::dvec3 expected = camera.position + best->t * dir;
      const glm::dvec3 got(r.position.at(x, y)[0], r.position.at(x, y)[1], r.position.at(x, y)[2]);
      ASSERT_LE(glm::length(got - expected), 1e-4 * best->t) << "pixel " << x << "," << y;
      ++checked;
    }
  EXPECT_GT(checked, 500);
}

TEST_F(GpuTest, GBufferNearestSurfaceWinsAndCarriesItsMaterial) {
  const auto r = render(gpu(), two_triangles(), {{0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 60}, 33, 33);
  EXPECT_NEAR(r.position.at(16, 16)[2], 0.0, 1e-5);  // the near triangle at z = 0
  EXPECT_FLOAT_EQ(r.albedo.at(16, 16)[0], 0.8f);
  EXPECT_EQ(r.normal.at(16, 16)[3], 0.0f);
  // Below the near triangle's lower edge only the far one is seen.
  EXPECT_NEAR(r.position.at(16, 30)[2], -1.0, 1e-5);
  EXPECT_EQ(r.normal.at(16, 30)[3], 1.0f);
}

TEST_F(GpuTest, GBufferFlipsBackFaceNormalsTowardTheViewer) {
  const auto r = render(gpu(), two_triangles(), {{0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 60}, 33, 33);
  // The far triangle's stored normal is -Z (away from the camera) on a back face: flipped to +Z.
  EXPECT_NEAR(r.normal.at(16, 30)[2], 1.0, 1e-6);
  EXPECT_NEAR(r.normal.at(16, 16)[2], 1.0, 1e-6);
}

TEST_F(GpuTest, GBufferWorksAtTinyAndHugeSceneScales) {
  for (double scale : {1e-3, 1e3}) {
    auto scene = two_triangles();
    for (auto& p : scene.positions) p *= float(scale);
    scene.bounds = pem::triangle_bounds(scene);
    const auto r = render(gpu(), scene, {{0, 0, 3 * scale}, {0, 0, 0}, {0, 1, 0}, 60}, 33, 33);
    EXPECT_EQ(r.position.at(16, 16)[3], 1.0f) << scale;
    EXPECT_NEAR(r.position.at(16, 16)[2], 0.0, 1e-5 * scale) << scale;
    EXPECT_NEAR(r.position.at(16, 30)[2], -scale, 1e-5 * scale) << scale;
  }
}

TEST(GpuMesh, EmptySceneIsRefused) {
  auto ctx = pem::testing::shared_gpu();
  ASSERT_NE(ctx, nullptr);
  auto mesh = pem::upload_mesh(*ctx, pem::Scene{});
  ASSERT_FALSE(mesh.ok());
  EXPECT_EQ(mesh.error().code, pem::ErrorCode::InvalidArgument);
}

}  // namespace

namespace {

// A square facing the camera with UV (0, 0) at its top-left corner and a 2 x 2 texture:
// red, green on the top row; blue, grey (sRGB 128) on the bottom row.
pem::Scene textured_square(pem::Sampler::Filter filter) {
  pem::Scene s;
  s.positions = {{-1, 1, 0}, {1, 1, 0}, {1, -1, 0}, {-1, -1, 0}};
  s.normals.assign(4, {0, 0, 1});
  s.colors.assign(4, glm::vec4(1));
  s.uv0 = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  s.uv1 = s.uv0;
  s.tangents.assign(4, glm::vec4(0));
  s.indices = {0, 3, 2, 0, 2, 1};
  pem::Texture t;
  t.width = t.height = 2;
  t.rgba8 = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 128, 128, 128, 255};
  t.srgb = true;
  t.sampler.mag_filter = t.sampler.min_filter = filter;
  s.textures.push_back(t);
  s.materials.resize(1);
  s.materials[0].base_color_texture.texture = 0;
  s.primitives = {{0, 6, 0}};
  s.bounds = pem::triangle_bounds(s);
  return s;
}

TEST_F(GpuTest, BaseColourTextureIsSampledWithUvOriginAtTheTopLeftAndSrgbDecoded) {
  const auto r = render(gpu(), textured_square(pem::Sampler::Filter::Nearest), {{0, 0, 2}, {0, 0, 0}, {0, 1, 0}, 90},
                        32, 32);
  const auto albedo = [&](uint32_t x, uint32_t y) { return glm::vec3(r.albedo.rgb(x, y)); };
  EXPECT_EQ(albedo(10, 10), glm::vec3(1, 0, 0));  // top-left
  EXPECT_EQ(albedo(21, 10), glm::vec3(0, 1, 0));  // top-right
  EXPECT_EQ(albedo(10, 21), glm::vec3(0, 0, 1));  // bottom-left
  EXPECT_NEAR(albedo(21, 21).x, 0.21586050011389926, 1e-5);
}

TEST_F(GpuTest, LinearTextureFilteringBlendsBetweenTexelCentres) {
  const auto r = render(gpu(), textured_square(pem::Sampler::Filter::Linear), {{0, 0, 2}, {0, 0, 0}, {0, 1, 0}, 90},
                        32, 32);
  // Half way across, near the top texel row's centres, red and green mix about evenly.
  const glm::vec3 mid = r.albedo.rgb(16, 12);
  EXPECT_GT(mid.x, 0.3f);
  EXPECT_GT(mid.y, 0.3f);
}

TEST_F(GpuTest, TextureTransformOffsetShiftsTheLookup) {
  auto scene = textured_square(pem::Sampler::Filter::Nearest);
  scene.materials[0].base_color_texture.uv_transform[2] = glm::vec3(0.5f, 0.0f, 1.0f);  // offset u by half
  const auto r = render(gpu(), scene, {{0, 0, 2}, {0, 0, 0}, {0, 1, 0}, 90}, 32, 32);
  EXPECT_EQ(glm::vec3(r.albedo.rgb(10, 10)), glm::vec3(0, 1, 0));  // top-left now reads the green texel
}

}  // namespace
