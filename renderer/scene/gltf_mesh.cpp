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

Status append_primitive(const tinygltf::Model& model, const PrimitiveInstance& instance, AccessorCache& cache,
                        Scene& scene) {
  const tinygltf::Primitive& primitive = *instance.primitive;
  const std::string& where = instance.where;
  const auto invalid = [&](const std::string& message) {
    return make_error(ErrorCode::InvalidArgument, where + ": " + message);
  };
  const int mode = mode_of(primitive);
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

  auto positions = cache.get(position_index);
  if (!positions) return invalid("POSITION: " + positions.error().message);
  if ((*positions)->components != 3) return invalid("POSITION is not VEC3");
  const AccessorData& local = **positions;
  const size_t vertex_count = local.count;
  for (size_t v = 0; v < vertex_count; ++v)
    for (uint32_t c = 0; c < 3; ++c)
      if (!std::isfinite(local.values[3 * v + c]))
        return invalid("POSITION of vertex " + std::to_string(v) + " is not finite (NaN or infinity)");

  // An optional attribute: nullptr when absent; its count must match POSITION's.
  const auto optional = [&](const char* name, uint32_t min_components,
                            uint32_t max_components) -> Expected<const AccessorData*> {
    const int index = attribute(primitive, name);
    if (index < 0) return static_cast<const AccessorData*>(nullptr);
    auto count = accessor_count(model, index);  // checked before decoding, which allocates by it
    if (count && *count != vertex_count)
      return invalid(std::string(name) + " has " + std::to_string(*count) + " elements, POSITION " +
                     std::to_string(vertex_count));
    auto data = cache.get(index);
    if (!data) return invalid(std::string(name) + ": " + data.error().message);
    if ((*data)->components < min_components || (*data)->components > max_components)
      return invalid(std::string(name) + " has " + std::to_string((*data)->components) + " components");
    return *data;
  };
  PEM_TRY(normals, optional("NORMAL", 3, 3));
  PEM_TRY(file_tangents, optional("TANGENT", 4, 4));
  PEM_TRY(uv0, optional("TEXCOORD_0", 2, 2));
  PEM_TRY(uv1, optional("TEXCOORD_1", 2, 2));
  PEM_TRY(colors, optional("COLOR_0", 3, 4));

  std::vector<uint32_t> corners;
  if (primitive.indices >= 0) {
    auto read = read_index_accessor(model, primitive.indices);
    if (!read) return invalid("indices: " + read.error().message);
    corners = std::move(*read);
    for (size_t i = 0; i < corners.size(); ++i)
      if (corners[i] >= vertex_count)
        return invalid("index " + std::to_string(corners[i]) + " (entry " + std::to_string(i) +
                       ") is out of range: POSITION has " + std::to_string(vertex_count) + " vertices");
  } else {
    corners.resize(vertex_count);
    std::iota(corners.begin(), corners.end(), 0u);
  }
  if (mode == TINYGLTF_MODE_TRIANGLES && corners.size() % 3 != 0)
    scene.warnings.push_back(where + ": " + std::to_string(corners.size() % 3) +
                             " trailing indices ignored (not a whole triangle)");
  const std::vector<uint32_t> triangles = to_triangle_list(mode, corners);
  if (triangles.empty()) return ok_status();

  // Without normals every triangle gets its own three vertices, so each can be flat.
  const bool flat = normals == nullptr;
  const size_t out_count = flat ? triangles.size() : vertex_count;
  const size_t base = scene.vertex_count();
  if (base + out_count > std::numeric_limits<uint32_t>::max())
    return make_error(ErrorCode::LimitExceeded, where + ": the scene has more than 2^32 vertices");
  resize_vertices(scene, base + out_count);

  const glm::dmat4& world = instance.world;
  const glm::dmat3 linear(world);
  const bool mirrored = glm::determinant(linear) < 0.0;
  // Normals transform by the cofactor matrix (det · M^-T): defined even for singular M,
  // sign-corrected so mirroring keeps them on the same side of the surface.
  const glm::dmat3 normal_matrix = glm::dmat3(glm::cross(linear[1], linear[2]), glm::cross(linear[2], linear[0]),
                                              glm::cross(linear[0], linear[1])) *
                                   (mirrored ? -1.0 : 1.0);
  for (size_t v = 0; v < out_count; ++v) {
    const size_t s = flat ? triangles[v] : v;
    const size_t o = base + v;
    const float* p = &local.values[3 * s];
    scene.positions[o] = glm::vec3(world * glm::dvec4(p[0], p[1], p[2], 1.0));
    if (!finite(scene.positions[o]))
      return invalid("vertex " + std::to_string(s) + " is not finite in world space (node transform too large)");
    if (normals) {
      const float* n = &normals->values[3 * s];
      scene.normals[o] = glm::vec3(normal_matrix * glm::dvec3(n[0], n[1], n[2]));
    }
    if (uv0) scene.uv0[o] = glm::vec2(uv0->values[2 * s], uv0->values[2 * s + 1]);
    if (uv1) scene.uv1[o] = glm::vec2(uv1->values[2 * s], uv1->values[2 * s + 1]);
    if (colors) {
      const float* c = &colors->values[colors->components * s];
      scene.colors[o] = glm::vec4(c[0], c[1], c[2], colors->components == 4 ? c[3] : 1.0f);
    }
  }

  const size_t first_index = scene.indices.size();
  for (size_t t = 0; t < triangles.size(); t += 3) {
    uint32_t a = flat ? uint32_t(t) : triangles[t];
    uint32_t b = flat ? uint32_t(t + 1) : triangles[t + 1];
    uint32_t c = flat ? uint32_t(t + 2) : triangles[t + 2];
    if (mirrored) std::swap(b, c);  // keeps front faces counter-clockwise in world space
    scene.indices.insert(scene.indices.end(), {uint32_t(base + a), uint32_t(base + b), uint32_t(base + c)});
  }
  const std::span<const uint32_t> added(scene.indices.data() + first_index, triangles.size());

  if (flat) {
    for (size_t t = 0; t < added.size(); t += 3) {
      const glm::vec3 n = face_normal(scene.positions[added[t]], scene.positions[added[t + 1]],
                                      scene.positions[added[t + 2]]);
      for (size_t k = 0; k < 3; ++k) scene.normals[added[t + k]] = n;
    }
  } else if (const size_t repaired = repair_normals(scene, added, base, out_count); repaired > 0) {
    scene.warnings.push_back(where + ": " + std::to_string(repaired) +
                             " normals were zero or not finite; recomputed from the faces");
  }

  const Material& material = scene.materials[instance.material];
  if (material.normal_texture.valid()) {
    bool from_file = file_tangents != nullptr;
    for (size_t v = 0; from_file && v < out_count; ++v) {
      const float* t = &file_tangents->values[4 * (flat ? triangles[v] : v)];
      const glm::vec3 xyz(linear * glm::dvec3(t[0], t[1], t[2]));
      const float length2 = glm::dot(xyz, xyz);
      if (!std::isfinite(length2) || length2 <= 1e-30f) {
        from_file = false;
        scene.warnings.push_back(where + ": TANGENT unusable; tangents derived from the UVs instead");
      } else {
        // Mirroring reverses the bitangent relative to cross(normal, tangent).
        const float w = (t[3] < 0.0f ? -1.0f : 1.0f) * (mirrored ? -1.0f : 1.0f);
        scene.tangents[base + v] = glm::vec4(glm::normalize(xyz), w);
      }
    }
    const uint32_t texcoord = material.normal_texture.texcoord;
    if (!from_file && (texcoord == 0 ? uv0 : uv1) != nullptr)
      generate_tangents(scene, added, base, out_count, texcoord);
    else if (!from_file)
      scene.warnings.push_back(where + ": normal map has no TEXCOORD_" + std::to_string(texcoord) +
                               "; no tangents (the normal map cannot apply)");
  }

  scene.primitives.push_back(Primitive{uint32_t(first_index), uint32_t(added.size()), instance.material});
  return ok_status();
}

}  // namespace pem
