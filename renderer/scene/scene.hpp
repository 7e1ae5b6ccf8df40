#pragma once
// A flat, world-space scene ready for upload: one set of vertex arrays (SoA) shared by
// every primitive, triangle lists only, materials in glTF's metallic-roughness model.
// Coordinates are glTF world coordinates (spec/conventions.md): +Y up, metres.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace pem {

struct Sampler {
  enum class Filter : uint8_t { Nearest, Linear };
  enum class Wrap : uint8_t { Repeat, Clamp, Mirror };
  Filter mag_filter = Filter::Linear;
  Filter min_filter = Filter::Linear;  // glTF's mipmap variants reduce to their base filter
  Wrap wrap_s = Wrap::Repeat;
  Wrap wrap_t = Wrap::Repeat;
};

// Decoded texels, row 0 at the top (glTF UV (0, 0) is the top-left corner), 4 bytes per texel.
struct Texture {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<uint8_t> rgba8;
  bool srgb = false;  // base colour and emissive are sRGB-encoded; the rest is linear
  Sampler sampler;
};

struct TextureRef {
  int32_t texture = -1;   // index into Scene::textures; -1 = none
  uint32_t texcoord = 0;  // 0 = uv0, 1 = uv1 (after KHR_texture_transform's texCoord override)
  // KHR_texture_transform: uv' = (uv_transform * vec3(uv, 1)).xy, i.e. T(offset) · R(rotation) · S(scale).
  glm::mat3 uv_transform{1.0f};
  bool valid() const { return texture >= 0; }
};

enum class AlphaMode : uint8_t { Opaque, Mask, Blend };

struct Material {
  std::string name;
  glm::vec4 base_color_factor{1.0f};
  TextureRef base_color_texture;
  float metallic_factor = 1.0f;
  float roughness_factor = 1.0f;
  TextureRef metallic_roughness_texture;  // B = metallic, G = roughness
  TextureRef normal_texture;
  float normal_scale = 1.0f;
  glm::vec3 emissive_factor{0.0f};  // already multiplied by KHR_materials_emissive_strength
  TextureRef emissive_texture;
  AlphaMode alpha_mode = AlphaMode::Opaque;
  float alpha_cutoff = 0.5f;
  bool double_sided = false;
  bool unlit = false;  // KHR_materials_unlit
};

// A run of triangles in Scene::indices; the indices address the scene-wide vertex arrays.
struct Primitive {
  uint32_t first_index = 0;
  uint32_t index_count = 0;
  uint32_t material = 0;  // index into Scene::materials
};

struct SceneCamera {
  glm::dvec3 position{0.0};
  glm::dvec3 target{0.0, 0.0, -1.0};
  glm::dvec3 up{0.0, 1.0, 0.0};
  double yfov_deg = 45.0;
};

struct Bounds {
  glm::vec3 min{std::numeric_limits<float>::infinity()};
  glm::vec3 max{-std::numeric_limits<float>::infinity()};
  bool empty() const { return !(min.x <= max.x); }
};

struct Scene {
  // One entry per vertex in each array.
  std::vector<glm::vec3> positions;  // world space
  std::vector<glm::vec3> normals;    // world space, unit length; flat face normals where the file has none
  // World xyz (unit) + handedness w (bitangent = cross(normal, xyz) * w). Filled only for
  // primitives whose material has a normal map; (0, 0, 0, 0) elsewhere.
  std::vector<glm::vec4> tangents;
  std::vector<glm::vec2> uv0;        // (0, 0) where the file has none
  std::vector<glm::vec2> uv1;
  std::vector<glm::vec4> colors;     // COLOR_0, (1, 1, 1, 1) where the file has none

  std::vector<uint32_t> indices;     // triangle lists, counter-clockwise front faces
  std::vector<Primitive> primitives;
  std::vector<Material> materials;
  std::vector<Texture> textures;

  std::optional<SceneCamera> camera;  // the file's first perspective camera, if any
  Bounds bounds;                      // of the vertices the triangles use
  std::vector<std::string> warnings;  // what was ignored or repaired on the way in

  size_t triangle_count() const { return indices.size() / 3; }
  size_t vertex_count() const { return positions.size(); }
};

// Grows (or shrinks) every vertex array to `count` entries; new entries get normal +Y,
// tangent 0, UVs 0 and colour 1.
void resize_vertices(Scene& scene, size_t count);

// The bounds of every vertex that some triangle uses.
Bounds triangle_bounds(const Scene& scene);

}  // namespace pem
