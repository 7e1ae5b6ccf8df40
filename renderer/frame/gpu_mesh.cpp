#include "frame/gpu_mesh.hpp"

#include <span>

#include <glm/mat3x3.hpp>
#include <glm/vec4.hpp>

#include "frame/material_data.hpp"

namespace pem {
namespace {

template <class T>
Expected<gpu::Buffer> upload(gpu::Context& ctx, const std::vector<T>& values, VkBufferUsageFlags usage) {
  return gpu::upload_buffer(ctx, std::span<const T>(values), usage);
}

TextureSlot texture_slot(const TextureRef& ref) {
  TextureSlot s{};
  s.texture = ref.texture;
  s.texcoord = ref.texcoord;
  const glm::mat3& t = ref.uv_transform;  // column-major: t[column][row]
  s.uv_row0 = {t[0][0], t[1][0], t[2][0]};
  s.uv_row1 = {t[0][1], t[1][1], t[2][1]};
  return s;
}

MaterialData material_data(const Material& m) {
  MaterialData d{};
  d.base_color = m.base_color_factor;
  d.metallic = m.metallic_factor;
  d.roughness = m.roughness_factor;
  d.alpha_cutoff = m.alpha_cutoff;
  d.alpha_mode = uint32_t(m.alpha_mode);
  d.emissive = m.emissive_factor;
  d.normal_scale = m.normal_scale;
  d.unlit = m.unlit ? 1u : 0u;
  d.slots[0] = texture_slot(m.base_color_texture);
  d.slots[1] = texture_slot(m.metallic_roughness_texture);
  d.slots[2] = texture_slot(m.normal_texture);
  d.slots[3] = texture_slot(m.emissive_texture);
  return d;
}

uint32_t wrap_code(Sampler::Wrap w) {
  return w == Sampler::Wrap::Clamp ? 1u : w == Sampler::Wrap::Mirror ? 2u : 0u;
}

// The flags of shaders/texture_sampling.glsl. Without mipmaps the minifying filter
// follows the magnifying one, as the reference renders do.
uint32_t sampling_flags(const Texture& t) {
  return (t.srgb ? 1u : 0u) | (t.sampler.mag_filter == Sampler::Filter::Nearest ? 2u : 0u) |
         wrap_code(t.sampler.wrap_s) << 2 | wrap_code(t.sampler.wrap_t) << 4;
}

}  // namespace

Expected<GpuMesh> upload_mesh(gpu::Context& ctx, const Scene& scene) {
  if (scene.indices.empty() || scene.positions.empty())
    return make_error(ErrorCode::InvalidArgument, "the scene has no triangles to upload");
  GpuMesh mesh;
  // Read by the vertex input alone, never as storage buffers, so a mesh is not bound by the
  // storage range.
  constexpr VkBufferUsageFlags vertex = VK_BUFFER_USAGE_VERTEX_BUFFER_BIT;
  PEM_TRY(positions, upload(ctx, scene.positions, vertex));
  PEM_TRY(normals, upload(ctx, scene.normals, vertex));
  PEM_TRY(colors, upload(ctx, scene.colors, vertex));
  PEM_TRY(tangents, upload(ctx, scene.tangents.size() == scene.positions.size()
                                    ? scene.tangents
                                    : std::vector<glm::vec4>(scene.positions.size(), glm::vec4(0.0f)),
                           vertex));
  PEM_TRY(uv0, upload(ctx, scene.uv0, vertex));
  PEM_TRY(uv1, upload(ctx, scene.uv1.empty() ? scene.uv0 : scene.uv1, vertex));
  PEM_TRY(indices, upload(ctx, scene.indices, VK_BUFFER_USAGE_INDEX_BUFFER_BIT));
  // A scene without materials draws with the default one.
  const std::vector<Material> defaults(scene.materials.empty() ? 1 : 0);
  std::vector<MaterialData> materials;
  for (const Material& m : scene.materials.empty() ? defaults : scene.materials) {
    materials.push_back(material_data(m));
    mesh.alpha_modes.push_back(m.alpha_mode);
  }
  PEM_TRY(material_buffer, upload(ctx, materials, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT));
  std::vector<TextureEntry> table;
  std::vector<uint32_t> texels;
  for (const Texture& t : scene.textures) {
    table.push_back({uint32_t(texels.size()), t.width, t.height, sampling_flags(t)});
    for (size_t i = 0; i + 3 < t.rgba8.size(); i += 4)
      texels.push_back(uint32_t(t.rgba8[i]) | uint32_t(t.rgba8[i + 1]) << 8 | uint32_t(t.rgba8[i + 2]) << 16 |
                       uint32_t(t.rgba8[i + 3]) << 24);
  }
  // Vulkan buffers cannot be empty: a scene without textures binds one unused entry.
  if (table.empty()) table.push_back({0u, 1u, 1u, 0u});
  if (texels.empty()) texels.push_back(0xffffffffu);
  PEM_TRY(table_buffer, upload(ctx, table, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT));
  PEM_TRY(texel_buffer, upload(ctx, texels, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT));
  mesh.positions = std::move(positions);
  mesh.normals = std::move(normals);
  mesh.colors = std::move(colors);
  mesh.tangents = std::move(tangents);
  mesh.uv0 = std::move(uv0);
  mesh.uv1 = std::move(uv1);
  mesh.textures = std::move(table_buffer);
  mesh.texels = std::move(texel_buffer);
  mesh.indices = std::move(indices);
  mesh.materials = std::move(material_buffer);
  mesh.primitives = scene.primitives;
  mesh.bounds = scene.bounds;
  return mesh;
}

}  // namespace pem
