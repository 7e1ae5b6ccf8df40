#include "frame/gpu_mesh.hpp"

#include <span>

#include <glm/vec4.hpp>

namespace pem {
namespace {

template <class T>
Expected<gpu::Buffer> upload(gpu::Context& ctx, const std::vector<T>& values, VkBufferUsageFlags usage) {
  PEM_TRY(buffer, gpu::Buffer::create(ctx, values.size() * sizeof(T), usage));
  PEM_CHECK(buffer.upload(std::span<const T>(values)));
  return buffer;
}

}  // namespace

Expected<GpuMesh> upload_mesh(gpu::Context& ctx, const Scene& scene) {
  if (scene.indices.empty() || scene.positions.empty())
    return make_error(ErrorCode::InvalidArgument, "the scene has no triangles to upload");
  GpuMesh mesh;
  constexpr VkBufferUsageFlags vertex = VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  PEM_TRY(positions, upload(ctx, scene.positions, vertex));
  PEM_TRY(normals, upload(ctx, scene.normals, vertex));
  PEM_TRY(colors, upload(ctx, scene.colors, vertex));
  PEM_TRY(uv0, upload(ctx, scene.uv0, vertex));
  PEM_TRY(indices, upload(ctx, scene.indices, VK_BUFFER_USAGE_INDEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT));
  std::vector<glm::vec4> materials;
  for (const Material& m : scene.materials) {
    materials.push_back(m.base_color_factor);
    materials.emplace_back(m.metallic_factor, m.roughness_factor, m.alpha_cutoff, float(int(m.alpha_mode)));
  }
  if (materials.empty()) materials = {glm::vec4(1.0f), glm::vec4(1.0f, 1.0f, 0.5f, 0.0f)};
  PEM_TRY(material_buffer, upload(ctx, materials, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT));
  mesh.positions = std::move(positions);
  mesh.normals = std::move(normals);
  mesh.colors = std::move(colors);
  mesh.uv0 = std::move(uv0);
  mesh.indices = std::move(indices);
  mesh.materials = std::move(material_buffer);
  mesh.primitives = scene.primitives;
  mesh.bounds = scene.bounds;
  return mesh;
}

}  // namespace pem
