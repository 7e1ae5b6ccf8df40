#include "frame/gpu_mesh.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <span>
#include <string>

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

// The texture table: the split, then one entry per texture.
std::vector<std::byte> texture_table(const std::vector<Texture>& textures, uint32_t texels_per_buffer) {
  const TexelSplit split{texels_per_buffer};
  std::vector<TextureEntry> entries;
  uint64_t offset = 0;
  for (const Texture& t : textures) {
    entries.push_back({uint32_t(offset), t.width, t.height, sampling_flags(t)});
    offset += uint64_t(t.width) * t.height;
  }
  std::vector<std::byte> table(sizeof(split) + entries.size() * sizeof(TextureEntry));
  std::memcpy(table.data(), &split, sizeof(split));
  std::memcpy(table.data() + sizeof(split), entries.data(), entries.size() * sizeof(TextureEntry));
  return table;
}

// Texel buffer b holds texels [b, b + 1) x texels_per_buffer of all textures, one after
// another: each texture's bytes go to the buffers its texels fall in.
Status upload_texels(gpu::Context& ctx, const std::vector<Texture>& textures, uint64_t total, GpuMesh& mesh) {
  // RGBA8 bytes in memory are the little-endian uints that unpackUnorm4x8 reads.
  static_assert(std::endian::native == std::endian::little);
  const uint64_t per = mesh.texels_per_buffer;
  for (uint32_t b = 0; b < kTexelBufferCount; ++b) {
    const uint64_t first = std::min(total, b * per), last = std::min(total, first + per);
    PEM_TRY(buffer, gpu::Buffer::create(ctx, std::max<uint64_t>((last - first) * 4, 16)));
    uint64_t offset = 0;
    for (const Texture& t : textures) {
      const uint64_t begin = std::max(offset, first), end = std::min(offset + uint64_t(t.width) * t.height, last);
      if (begin < end)
        PEM_CHECK(buffer.upload(std::as_bytes(std::span(t.rgba8)).subspan((begin - offset) * 4, (end - begin) * 4),
                                (begin - first) * 4));
      offset += uint64_t(t.width) * t.height;
    }
    mesh.texels[b] = std::move(buffer);
  }
  return ok_status();
}

// The texels of every texture, after checking that each holds its size's worth and that
// the device can hold them all.
Expected<uint64_t> count_texels(const std::vector<Texture>& textures, uint64_t texels_per_buffer) {
  uint64_t total = 0;
  for (size_t i = 0; i < textures.size(); ++i) {
    const Texture& t = textures[i];
    if (t.rgba8.size() != uint64_t(t.width) * t.height * 4)
      return make_error(ErrorCode::InvalidArgument, "texture " + std::to_string(i) + " holds " +
                                                        std::to_string(t.rgba8.size()) + " bytes, not " +
                                                        std::to_string(t.width) + " x " + std::to_string(t.height) +
                                                        " RGBA8 texels");
    total += uint64_t(t.width) * t.height;
  }
  const uint64_t capacity = texels_per_buffer * kTexelBufferCount;
  if (total > capacity)
    return make_error(ErrorCode::LimitExceeded,
                      "the scene's textures are " + std::to_string(total * 4) + " bytes as RGBA8; this device holds " +
                          std::to_string(capacity * 4) + " bytes of textures (" + std::to_string(kTexelBufferCount) +
                          " storage buffers of " + std::to_string(texels_per_buffer * 4) + " bytes)");
  return total;
}

}  // namespace

std::array<const gpu::Buffer*, kMaterialBufferCount> GpuMesh::material_buffers() const {
  std::array<const gpu::Buffer*, kMaterialBufferCount> b{&materials, &textures};
  for (uint32_t i = 0; i < kTexelBufferCount; ++i) b[2 + i] = &texels[i];
  return b;
}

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
  // Vulkan buffers cannot be empty: a scene without textures binds one unused white texel.
  const std::vector<Texture> blank = {Texture{1, 1, {255, 255, 255, 255}, false, Sampler{}}};
  const std::vector<Texture>& textures = scene.textures.empty() ? blank : scene.textures;
  // Shader texel indices are 32-bit: below 2^32 bytes a buffer, four buffers stay below 2^32 texels.
  mesh.texels_per_buffer = uint32_t(std::min<VkDeviceSize>(ctx.info().max_storage_buffer_range, UINT32_MAX) / 4);
  PEM_TRY(total, count_texels(textures, mesh.texels_per_buffer));
  PEM_CHECK(upload_texels(ctx, textures, total, mesh));
  PEM_TRY(table_buffer, upload(ctx, texture_table(textures, mesh.texels_per_buffer), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT));
  mesh.positions = std::move(positions);
  mesh.normals = std::move(normals);
  mesh.colors = std::move(colors);
  mesh.tangents = std::move(tangents);
  mesh.uv0 = std::move(uv0);
  mesh.uv1 = std::move(uv1);
  mesh.textures = std::move(table_buffer);
  mesh.indices = std::move(indices);
  mesh.materials = std::move(material_buffer);
  mesh.primitives = scene.primitives;
  mesh.bounds = scene.bounds;
  return mesh;
}

}  // namespace pem
