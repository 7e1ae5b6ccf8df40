#include "scene/gltf_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <span>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <tiny_gltf.h>

#include "scene/normals.hpp"
#include "scene/tangents.hpp"

namespace pem {
namespace {

int mode_of(const tinygltf::Primitive& primitive) {
  return primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
}

bool is_triangle_mode(int mode) {
  return mode == TINYGLTF_MODE_TRIANGLES || mode == TINYGLTF_MODE_TRIANGLE_STRIP || mode == TINYGLTF_MODE_TRIANGLE_FAN;
}

const char* mode_name(int mode) {
  switch (mode) {
    case TINYGLTF_MODE_POINTS: return "POINTS";
    case TINYGLTF_MODE_LINE: return "LINES";
    case TINYGLTF_MODE_LINE_LOOP: return "LINE_LOOP";
    case TINYGLTF_MODE_LINE_STRIP: return "LINE_STRIP";
    default: return "unknown";
  }
}

uint64_t triangles_for(int mode, uint64_t corners) {
  if (mode == TINYGLTF_MODE_TRIANGLES) return corners / 3;
  return corners >= 3 ? corners - 2 : 0;
}

int attribute(const tinygltf::Primitive& primitive, const char* name) {
  const auto it = primitive.attributes.find(name);
  return it == primitive.attributes.end() ? -1 : it->second;
}

Expected<uint64_t> accessor_count(const tinygltf::Model& model, int index) {
  if (index < 0 || size_t(index) >= model.accessors.size())
    return make_error(ErrorCode::InvalidArgument, "accessor " + std::to_string(index) + " does not exist");
  return uint64_t(model.accessors[size_t(index)].count);
}

// Strips alternate so every triangle keeps the strip's facing (glTF 2.0 §3.7.2.1).
std::vector<uint32_t> to_triangle_list(int mode, const std::vector<uint32_t>& corners) {
  std::vector<uint32_t> out;
  const size_t triangles = size_t(triangles_for(mode, corners.size()));
  out.reserve(triangles * 3);
  for (size_t i = 0; i < triangles; ++i) {
    if (mode == TINYGLTF_MODE_TRIANGLES)
      out.insert(out.end(), {corners[3 * i], corners[3 * i + 1], corners[3 * i + 2]});
    else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP)
      out.insert(out.end(), {corners[i], corners[i + 1 + i % 2], corners[i + 2 - i % 2]});
    else
      out.insert(out.end(), {corners[i + 1], corners[i + 2], corners[0]});
  }
  return out;
}

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

Expected<const AccessorData*> AccessorCache::get(int accessor) {
  if (const auto it = decoded_.find(accessor); it != decoded_.end()) return &it->second;
  PEM_TRY(data, read_float_accessor(model_, accessor));
  return &(decoded_[accessor] = std::move(data));
}

Expected<PrimitiveSize> primitive_size(const tinygltf::Model& model, const tinygltf::Primitive& primitive) {
  const int mode = mode_of(primitive);
  const int position = attribute(primitive, "POSITION");
  if (!is_triangle_mode(mode) || position < 0) return PrimitiveSize{};
  PEM_TRY(vertices, accessor_count(model, position));
  uint64_t corners = vertices;
  if (primitive.indices >= 0) {
    PEM_TRY(indices, accessor_count(model, primitive.indices));
    corners = indices;
  }
  const uint64_t triangles = triangles_for(mode, corners);
  // Every POSITION is decoded even where flat shading then re-emits 3 per triangle.
  return PrimitiveSize{triangles, attribute(primitive, "NORMAL") >= 0 ? vertices : std::max(vertices, 3 * triangles)};
}

namespace {

// The accessors one primitive reads; nullptr where an optional attribute is absent.
struct PrimitiveAttributes {
  const AccessorData* positions = nullptr;
  const AccessorData* normals = nullptr;
  const AccessorData* tangents = nullptr;
  const AccessorData* uv0 = nullptr;
  const AccessorData* uv1 = nullptr;
  const AccessorData* colors = nullptr;
};

// The node's transform as each attribute needs it.
struct InstanceTransform {
  glm::dmat4 world{1.0};
  glm::dmat3 linear{1.0};
  glm::dmat3 normal_matrix{1.0};
  bool mirrored = false;
};

// Where the primitive's vertices land: without normals every triangle gets its own three
// vertices (corner t reads source vertex triangles[t]), so each can be flat.
struct VertexMapping {
  bool flat = false;
  size_t base = 0;   // the first vertex in the scene
  size_t count = 0;  // vertices written
  size_t source(const std::vector<uint32_t>& triangles, size_t v) const { return flat ? triangles[v] : v; }
};

Error invalid(const PrimitiveInstance& instance, const std::string& message) {
  return make_error(ErrorCode::InvalidArgument, instance.where + ": " + message);
}

Expected<const AccessorData*> read_positions(const PrimitiveInstance& instance, int index, AccessorCache& cache) {
  auto positions = cache.get(index);
  if (!positions) return invalid(instance, "POSITION: " + positions.error().message);
  if ((*positions)->components != 3) return invalid(instance, "POSITION is not VEC3");
  const AccessorData& local = **positions;
  for (size_t v = 0; v < local.count; ++v)
    for (uint32_t c = 0; c < 3; ++c)
      if (!std::isfinite(local.values[3 * v + c]))
        return invalid(instance, "POSITION of vertex " + std::to_string(v) + " is not finite (NaN or infinity)");
  return &local;
}

// An optional attribute: nullptr when absent; its count must match POSITION's.
Expected<const AccessorData*> read_optional(const tinygltf::Model& model, const PrimitiveInstance& instance,
                                            AccessorCache& cache, size_t vertex_count, const char* name,
                                            uint32_t min_components, uint32_t max_components) {
  const int index = attribute(*instance.primitive, name);
  if (index < 0) return static_cast<const AccessorData*>(nullptr);
  auto count = accessor_count(model, index);  // checked before decoding, which allocates by it
  if (count && *count != vertex_count)
    return invalid(instance, std::string(name) + " has " + std::to_string(*count) + " elements, POSITION " +
                                 std::to_string(vertex_count));
  auto data = cache.get(index);
  if (!data) return invalid(instance, std::string(name) + ": " + data.error().message);
  if ((*data)->components < min_components || (*data)->components > max_components)
    return invalid(instance, std::string(name) + " has " + std::to_string((*data)->components) + " components");
  return *data;
}

Expected<PrimitiveAttributes> read_attributes(const tinygltf::Model& model, const PrimitiveInstance& instance,
                                              AccessorCache& cache, int position_index) {
  PrimitiveAttributes a;
  PEM_TRY(positions, read_positions(instance, position_index, cache));
  a.positions = positions;
  const size_t n = positions->count;
  PEM_TRY(normals, read_optional(model, instance, cache, n, "NORMAL", 3, 3));
  PEM_TRY(tangents, read_optional(model, instance, cache, n, "TANGENT", 4, 4));
  PEM_TRY(uv0, read_optional(model, instance, cache, n, "TEXCOORD_0", 2, 2));
  PEM_TRY(uv1, read_optional(model, instance, cache, n, "TEXCOORD_1", 2, 2));
  PEM_TRY(colors, read_optional(model, instance, cache, n, "COLOR_0", 3, 4));
  a.normals = normals;
  a.tangents = tangents;
  a.uv0 = uv0;
  a.uv1 = uv1;
  a.colors = colors;
  return a;
}

// The primitive's corners as a triangle list: its indices (checked against the vertex
// count), or every vertex in order.
Expected<std::vector<uint32_t>> read_triangles(const tinygltf::Model& model, const PrimitiveInstance& instance,
                                               int mode, size_t vertex_count, Scene& scene) {
  const tinygltf::Primitive& primitive = *instance.primitive;
  std::vector<uint32_t> corners;
  if (primitive.indices >= 0) {
    auto read = read_index_accessor(model, primitive.indices);
    if (!read) return invalid(instance, "indices: " + read.error().message);
    corners = std::move(*read);
    for (size_t i = 0; i < corners.size(); ++i)
      if (corners[i] >= vertex_count)
        return invalid(instance, "index " + std::to_string(corners[i]) + " (entry " + std::to_string(i) +
                                     ") is out of range: POSITION has " + std::to_string(vertex_count) + " vertices");
  } else {
    corners.resize(vertex_count);
    std::iota(corners.begin(), corners.end(), 0u);
  }
  if (mode == TINYGLTF_MODE_TRIANGLES && corners.size() % 3 != 0)
    scene.warnings.push_back(instance.where + ": " + std::to_string(corners.size() % 3) +
                             " trailing indices ignored (not a whole triangle)");
  return to_triangle_list(mode, corners);
}

InstanceTransform instance_transform(const glm::dmat4& world) {
  InstanceTransform t;
  t.world = world;
  t.linear = glm::dmat3(world);
  t.mirrored = glm::determinant(t.linear) < 0.0;
  // Normals transform by the cofactor matrix (det · M^-T): defined even for singular M,
  // sign-corrected so mirroring keeps them on the same side of the surface.
  t.normal_matrix = glm::dmat3(glm::cross(t.linear[1], t.linear[2]), glm::cross(t.linear[2], t.linear[0]),
                               glm::cross(t.linear[0], t.linear[1])) *
                    (t.mirrored ? -1.0 : 1.0);
  return t;
}

// Positions, normals (where the file has them), UVs and colours in world space.
Status write_vertices(const PrimitiveInstance& instance, const PrimitiveAttributes& a, const InstanceTransform& t,
                      const VertexMapping& m, const std::vector<uint32_t>& triangles, Scene& scene) {
  for (size_t v = 0; v < m.count; ++v) {
    const size_t s = m.source(triangles, v);
    const size_t o = m.base + v;
    const float* p = &a.positions->values[3 * s];
    scene.positions[o] = glm::vec3(t.world * glm::dvec4(p[0], p[1], p[2], 1.0));
    if (!finite(scene.positions[o]))
      return invalid(instance, "vertex " + std::to_string(s) + " is not finite in world space (node transform too large)");
    if (a.normals) {
      const float* n = &a.normals->values[3 * s];
      scene.normals[o] = glm::vec3(t.normal_matrix * glm::dvec3(n[0], n[1], n[2]));
    }
    if (a.uv0) scene.uv0[o] = glm::vec2(a.uv0->values[2 * s], a.uv0->values[2 * s + 1]);
    if (a.uv1) scene.uv1[o] = glm::vec2(a.uv1->values[2 * s], a.uv1->values[2 * s + 1]);
    if (a.colors) {
      const float* c = &a.colors->values[a.colors->components * s];
      scene.colors[o] = glm::vec4(c[0], c[1], c[2], a.colors->components == 4 ? c[3] : 1.0f);
    }
  }
  return ok_status();
}

// Appends the triangles' scene indices; returns where they start.
size_t write_indices(const std::vector<uint32_t>& triangles, const VertexMapping& m,
                                        bool mirrored, Scene& scene) {
  const size_t first_index = scene.indices.size();
  for (size_t t = 0; t < triangles.size(); t += 3) {
    uint32_t a = m.flat ? uint32_t(t) : triangles[t];
    uint32_t b = m.flat ? uint32_t(t + 1) : triangles[t + 1];
    uint32_t c = m.flat ? uint32_t(t + 2) : triangles[t + 2];
    if (mirrored) std::swap(b, c);  // keeps front faces counter-clockwise in world space
    scene.indices.insert(scene.indices.end(), {uint32_t(m.base + a), uint32_t(m.base + b), uint32_t(m.base + c)});
  }
  return first_index;
}

// Flat primitives get their faces' normals; others have unusable normals recomputed.
void finish_normals(const PrimitiveInstance& instance, const VertexMapping& m, std::span<const uint32_t> added,
                    Scene& scene) {
  if (m.flat) {
    for (size_t t = 0; t < added.size(); t += 3) {
      const glm::vec3 n = face_normal(scene.positions[added[t]], scene.positions[added[t + 1]],
                                      scene.positions[added[t + 2]]);
      for (size_t k = 0; k < 3; ++k) scene.normals[added[t + k]] = n;
    }
  } else if (const size_t repaired = repair_normals(scene, added, m.base, m.count); repaired > 0) {
    scene.warnings.push_back(instance.where + ": " + std::to_string(repaired) +
                             " normals were zero or not finite; recomputed from the faces");
  }
}

// The file's tangents in world space; false (with a warning) where one is unusable.
bool write_file_tangents(const PrimitiveInstance& instance, const AccessorData& tangents, const InstanceTransform& t,
                         const VertexMapping& m, const std::vector<uint32_t>& triangles, Scene& scene) {
  for (size_t v = 0; v < m.count; ++v) {
    const float* f = &tangents.values[4 * m.source(triangles, v)];
    const glm::vec3 xyz(t.linear * glm::dvec3(f[0], f[1], f[2]));
    const float length2 = glm::dot(xyz, xyz);
    if (!std::isfinite(length2) || length2 <= 1e-30f) {
      scene.warnings.push_back(instance.where + ": TANGENT unusable; tangents derived from the UVs instead");
      return false;
    }
    // Mirroring reverses the bitangent relative to cross(normal, tangent).
    const float w = (f[3] < 0.0f ? -1.0f : 1.0f) * (t.mirrored ? -1.0f : 1.0f);
    scene.tangents[m.base + v] = glm::vec4(glm::normalize(xyz), w);
  }
  return true;
}

// A normal map needs tangents: the file's, else derived from the map's UVs.
void write_tangents(const PrimitiveInstance& instance, const PrimitiveAttributes& a, const InstanceTransform& t,
                    const VertexMapping& m, const std::vector<uint32_t>& triangles, std::span<const uint32_t> added,
                    Scene& scene) {
  const Material& material = scene.materials[instance.material];
  if (!material.normal_texture.valid()) return;
  if (a.tangents && write_file_tangents(instance, *a.tangents, t, m, triangles, scene)) return;
  const uint32_t texcoord = material.normal_texture.texcoord;
  if ((texcoord == 0 ? a.uv0 : a.uv1) != nullptr)
    generate_tangents(scene, added, m.base, m.count, texcoord);
  else
    scene.warnings.push_back(instance.where + ": normal map has no TEXCOORD_" + std::to_string(texcoord) +
                             "; no tangents (the normal map cannot apply)");
}

}  // namespace

Status append_primitive(const tinygltf::Model& model, const PrimitiveInstance& instance, AccessorCache& cache,
                        Scene& scene) {
  const tinygltf::Primitive& primitive = *instance.primitive;
  const std::string& where = instance.where;
  const int mode = mode_of(primitive);
  // glTF defines modes 0-6; any other value is a broken file, not a primitive to skip.
  if (mode > TINYGLTF_MODE_TRIANGLE_FAN)
    return make_error(ErrorCode::InvalidArgument,
                      where + ": mode " + std::to_string(mode) + " is not a glTF primitive mode (0-6)");
  if (!is_triangle_mode(mode)) {
    scene.warnings.push_back(where + ": mode " + mode_name(mode) + " skipped (only triangles are rendered)");
    return ok_status();
  }
  if (!primitive.targets.empty())
    scene.warnings.push_back(where + ": morph targets ignored; the rest pose is rendered");
  const int position_index = attribute(primitive, "POSITION");
  if (position_index < 0) {
    scene.warnings.push_back(where + ": no POSITION attribute; skipped");
    return ok_status();
  }

  PEM_TRY(attributes, read_attributes(model, instance, cache, position_index));
  const size_t vertex_count = attributes.positions->count;
  PEM_TRY(triangles, read_triangles(model, instance, mode, vertex_count, scene));
  if (triangles.empty()) return ok_status();

  VertexMapping mapping;
  mapping.flat = attributes.normals == nullptr;
  mapping.count = mapping.flat ? triangles.size() : vertex_count;
  mapping.base = scene.vertex_count();
  if (mapping.base + mapping.count > std::numeric_limits<uint32_t>::max())
    return make_error(ErrorCode::LimitExceeded, where + ": the scene has more than 2^32 vertices");
  resize_vertices(scene, mapping.base + mapping.count);

  const InstanceTransform transform = instance_transform(instance.world);
  PEM_CHECK(write_vertices(instance, attributes, transform, mapping, triangles, scene));
  const size_t first_index = write_indices(triangles, mapping, transform.mirrored, scene);
  const std::span<const uint32_t> added(scene.indices.data() + first_index, triangles.size());
  finish_normals(instance, mapping, added, scene);
  write_tangents(instance, attributes, transform, mapping, triangles, added, scene);
  scene.primitives.push_back(Primitive{uint32_t(first_index), uint32_t(added.size()), instance.material});
  return ok_status();
}

}  // namespace pem
