#include "scene/default_scene.hpp"

#include <cmath>
#include <numbers>
#include <string>

namespace pem {
namespace {

// UV sphere with exact normals; 64 segments × 32 rings keeps the silhouette round at 512².
constexpr uint32_t kSegments = 64;
constexpr uint32_t kRings = 32;

Material dielectric(const std::string& name, glm::vec3 colour, float roughness) {
  Material m;
  m.name = name;
  m.base_color_factor = glm::vec4(colour, 1.0f);
  m.metallic_factor = 0.0f;
  m.roughness_factor = roughness;
  return m;
}

void add_primitive(Scene& scene, size_t first_index, uint32_t material) {
  scene.primitives.push_back(
      Primitive{uint32_t(first_index), uint32_t(scene.indices.size() - first_index), material});
}

void add_ground(Scene& scene, float half_size, uint32_t material) {
  const size_t base = scene.vertex_count(), first_index = scene.indices.size();
  resize_vertices(scene, base + 4);
  const float corners[4][2] = {{-1, -1}, {-1, 1}, {1, 1}, {1, -1}};  // (x, z) signs, CCW seen from +Y
  for (size_t i = 0; i < 4; ++i) {
    scene.positions[base + i] = glm::vec3(corners[i][0] * half_size, 0.0f, corners[i][1] * half_size);
    scene.normals[base + i] = glm::vec3(0.0f, 1.0f, 0.0f);
    scene.uv0[base + i] = glm::vec2(corners[i][0] + 1.0f, corners[i][1] + 1.0f) * (0.5f * half_size);  // metres
  }
  const auto b = uint32_t(base);
  scene.indices.insert(scene.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
  add_primitive(scene, first_index, material);
}

void add_sphere(Scene& scene, glm::vec3 centre, float radius, uint32_t material) {
  const size_t base = scene.vertex_count(), first_index = scene.indices.size();
  const uint32_t columns = kSegments + 1;  // the seam column is duplicated for its UVs
  resize_vertices(scene, base + size_t(columns) * (kRings + 1));
  for (uint32_t r = 0; r <= kRings; ++r) {
    const double theta = std::numbers::pi * r / kRings;  // from +Y down
    for (uint32_t s = 0; s <= kSegments; ++s) {
      const double phi = 2.0 * std::numbers::pi * s / kSegments;
      const glm::vec3 n(float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)),
                        float(-std::sin(theta) * std::sin(phi)));
      const size_t v = base + size_t(r) * columns + s;
      scene.positions[v] = centre + radius * n;
      scene.normals[v] = n;
      scene.uv0[v] = glm::vec2(float(s) / kSegments, float(r) / kRings);
    }
  }
  for (uint32_t r = 0; r < kRings; ++r) {
    for (uint32_t s = 0; s < kSegments; ++s) {
      const auto a = uint32_t(base + size_t(r) * columns + s), b = a + columns;  // b is one ring lower
      // Counter-clockwise seen from outside; the pole rows have one real triangle per quad.
      if (r != 0) scene.indices.insert(scene.indices.end(), {a, b, a + 1});
      if (r != kRings - 1) scene.indices.insert(scene.indices.end(), {a + 1, b, b + 1});
    }
  }
  add_primitive(scene, first_index, material);
}

}  // namespace

Scene make_default_scene() {
  Scene scene;
  scene.materials.push_back(dielectric("ground", glm::vec3(0.5f), 0.9f));
  for (const float roughness : kDefaultRowRoughness)
    scene.materials.push_back(dielectric("white roughness " + std::to_string(roughness), glm::vec3(0.8f), roughness));
  Material gold = dielectric("gold", glm::vec3(1.0f, 0.766f, 0.336f), 0.25f);
  gold.metallic_factor = 1.0f;
  scene.materials.push_back(gold);
  scene.materials.push_back(dielectric("red", glm::vec3(0.8f, 0.05f, 0.05f), 0.4f));

  const float r = kDefaultSphereRadius;
  add_ground(scene, 6.0f, 0);
  for (uint32_t i = 0; i < 5; ++i) add_sphere(scene, glm::vec3(-2.4f + 1.2f * float(i), r, 0.0f), r, 1 + i);
  add_sphere(scene, glm::vec3(-0.75f, r, -1.5f), r, 6);
  add_sphere(scene, glm::vec3(0.75f, r, -1.5f), r, 7);

  scene.camera = SceneCamera{glm::dvec3(0.0, 2.2, 8.0), glm::dvec3(0.0, 0.5, -0.5), glm::dvec3(0.0, 1.0, 0.0), 45.0};
  scene.bounds = triangle_bounds(scene);
  return scene;
}

}  // namespace pem
