#include <cmath>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "scene/default_scene.hpp"

namespace {

using pem::Scene;

// Object order in the default scene: ground, five row spheres, gold, red.
constexpr size_t kGround = 0, kFirstRowSphere = 1, kGold = 6, kRed = 7;

// The centre of a sphere primitive: the mean of its vertices' (position - radius · normal).
glm::vec3 centre_of(const Scene& scene, const pem::Primitive& p) {
  glm::dvec3 sum(0.0);
  for (uint32_t i = p.first_index; i < p.first_index + p.index_count; ++i)
    sum += glm::dvec3(scene.positions[scene.indices[i]] - pem::kDefaultSphereRadius * scene.normals[scene.indices[i]]);
  return glm::vec3(sum / double(p.index_count));
}

TEST(DefaultScene, HasAGroundPlaneAndSevenSpheres) {
  const Scene scene = pem::make_default_scene();
  ASSERT_EQ(scene.primitives.size(), 8u);
  ASSERT_EQ(scene.materials.size(), 8u);
  EXPECT_EQ(scene.primitives[kGround].index_count, 6u);
  EXPECT_FLOAT_EQ(scene.bounds.min.y, 0.0f);
  EXPECT_FLOAT_EQ(scene.bounds.max.x - scene.bounds.min.x, 12.0f);
  EXPECT_FLOAT_EQ(scene.bounds.max.z - scene.bounds.min.z, 12.0f);
  for (size_t p = kFirstRowSphere; p < 8; ++p) EXPECT_EQ(scene.primitives[p].material, p);
}

TEST(DefaultScene, SphereVerticesLieOnTheSphereWithExactNormals) {
  const Scene scene = pem::make_default_scene();
  for (size_t p = kFirstRowSphere; p < 8; ++p) {
    const pem::Primitive& primitive = scene.primitives[p];
    const glm::vec3 centre = centre_of(scene, primitive);
    EXPECT_NEAR(centre.y, pem::kDefaultSphereRadius, 1e-5f) << p;  // resting on the ground
    for (uint32_t i = primitive.first_index; i < primitive.first_index + primitive.index_count; ++i) {
      const uint32_t v = scene.indices[i];
      ASSERT_NEAR(glm::distance(scene.positions[v], centre), pem::kDefaultSphereRadius, 1e-5f);
      ASSERT_NEAR(glm::distance(scene.normals[v], (scene.positions[v] - centre) / pem::kDefaultSphereRadius), 0.0f,
                  1e-5f);
    }
  }
}

TEST(DefaultScene, TrianglesFaceOutwardAndThePlaneFacesUp) {
  const Scene scene = pem::make_default_scene();
  for (size_t t = 0; t < scene.triangle_count(); ++t) {
    const glm::vec3& a = scene.positions[scene.indices[3 * t]];
    const glm::vec3& b = scene.positions[scene.indices[3 * t + 1]];
    const glm::vec3& c = scene.positions[scene.indices[3 * t + 2]];
    const glm::vec3 mean_normal =
        scene.normals[scene.indices[3 * t]] + scene.normals[scene.indices[3 * t + 1]] + scene.normals[scene.indices[3 * t + 2]];
    ASSERT_GT(glm::dot(glm::cross(b - a, c - a), mean_normal), 0.0f) << "triangle " << t;
  }
}

TEST(DefaultScene, SpheresAreRoundEnoughAtFiveHundredTwelvePixels) {
  const Scene scene = pem::make_default_scene();
  // 64 segments: a polygon edge subtends 2π/64, so its sagitta is r(1 - cos(π/64)) ≈ 0.06 % of r.
  EXPECT_GE(scene.primitives[kFirstRowSphere].index_count / 3, 64u * 32u * 2u - 2u * 64u);
}

TEST(DefaultScene, FrontRowHasTheDocumentedRoughnessOnOneWhiteDielectric) {
  const Scene scene = pem::make_default_scene();
  const pem::Material& first = scene.materials[scene.primitives[kFirstRowSphere].material];
  float previous_x = -1e9f;
  for (size_t i = 0; i < 5; ++i) {
    const pem::Primitive& p = scene.primitives[kFirstRowSphere + i];
    const pem::Material& m = scene.materials[p.material];
    EXPECT_FLOAT_EQ(m.roughness_factor, pem::kDefaultRowRoughness[i]);
    EXPECT_FLOAT_EQ(m.metallic_factor, 0.0f);
    EXPECT_EQ(m.base_color_factor, first.base_color_factor);
    EXPECT_GT(m.base_color_factor.r, 0.7f);
    const glm::vec3 centre = centre_of(scene, p);
    EXPECT_NEAR(centre.z, 0.0f, 1e-5f);
    EXPECT_GT(centre.x, previous_x);  // left to right
    previous_x = centre.x;
  }
  EXPECT_EQ(std::vector<float>(std::begin(pem::kDefaultRowRoughness), std::end(pem::kDefaultRowRoughness)),
            (std::vector<float>{1.0f, 0.6f, 0.35f, 0.15f, 0.0f}));
}

TEST(DefaultScene, BackRowPairsAGoldMetalWithARedDielectric) {
  const Scene scene = pem::make_default_scene();
  const pem::Material& gold = scene.materials[scene.primitives[kGold].material];
  const pem::Material& red = scene.materials[scene.primitives[kRed].material];
  EXPECT_FLOAT_EQ(gold.metallic_factor, 1.0f);
  EXPECT_GT(gold.base_color_factor.r, gold.base_color_factor.g);
  EXPECT_GT(gold.base_color_factor.g, gold.base_color_factor.b);
  EXPECT_FLOAT_EQ(red.metallic_factor, 0.0f);
  EXPECT_GT(red.base_color_factor.r, 5.0f * red.base_color_factor.g);
  EXPECT_LT(centre_of(scene, scene.primitives[kGold]).z, -0.5f);  // behind the front row
  EXPECT_LT(centre_of(scene, scene.primitives[kRed]).z, -0.5f);
}

TEST(DefaultScene, CameraFramesEverySphereFromTheFrontAndAbove) {
  const Scene scene = pem::make_default_scene();
  ASSERT_TRUE(scene.camera.has_value());
  const pem::SceneCamera& camera = *scene.camera;
  EXPECT_GT(camera.position.z, 0.0);
  EXPECT_GT(camera.position.y, camera.target.y);
  const glm::dvec3 forward = glm::normalize(camera.target - camera.position);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, camera.up));
  const glm::dvec3 up = glm::cross(right, forward);
  const double tan_half = std::tan(camera.yfov_deg * std::numbers::pi / 360.0);
  // Every sphere vertex must land inside a square frame.
  for (size_t p = kFirstRowSphere; p < 8; ++p) {
    const pem::Primitive& primitive = scene.primitives[p];
    for (uint32_t i = primitive.first_index; i < primitive.first_index + primitive.index_count; ++i) {
      const glm::dvec3 d = glm::dvec3(scene.positions[scene.indices[i]]) - camera.position;
      const double depth = glm::dot(d, forward);
      ASSERT_GT(depth, 0.0);
      ASSERT_LT(std::abs(glm::dot(d, right)) / depth, tan_half) << "sphere " << p;
      ASSERT_LT(std::abs(glm::dot(d, up)) / depth, tan_half) << "sphere " << p;
    }
  }
}

TEST(DefaultScene, NoWarningsAndNoTangentsAreNeeded) {
  const Scene scene = pem::make_default_scene();
  EXPECT_TRUE(scene.warnings.empty());
  EXPECT_TRUE(scene.textures.empty());
  EXPECT_EQ(scene.tangents.size(), scene.positions.size());
  EXPECT_EQ(scene.colors.size(), scene.positions.size());
}

}  // namespace
