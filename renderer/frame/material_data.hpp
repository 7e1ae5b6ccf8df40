#pragma once
// The materials and texture table on the device, mirroring shaders/material_data.glsl and
// shaders/texture_entry.glsl field for field (std430 offsets, checked below).
#include <cstddef>
#include <cstdint>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace pem {

// The head of the texture table, before its entries: how every texture's texels, one
// after another, are spread over the texel buffers (texel i is in buffer
// i / texels_per_buffer). std430 puts the first entry at offset 4, right after it.
struct TexelSplit {
  uint32_t texels_per_buffer;
};
static_assert(sizeof(TexelSplit) == 4);
static_assert(offsetof(TexelSplit, texels_per_buffer) == 0);

// One texture of the table: where its RGBA8 texels start among all textures' texels, its
// size, and its sampling flags (shaders/texture_sampling.glsl).
struct TextureEntry {
  uint32_t texel_offset;
  uint32_t width;
  uint32_t height;
  uint32_t flags;
};
static_assert(sizeof(TextureEntry) == 16);
static_assert(offsetof(TextureEntry, texel_offset) == 0);
static_assert(offsetof(TextureEntry, width) == 4);
static_assert(offsetof(TextureEntry, height) == 8);
static_assert(offsetof(TextureEntry, flags) == 12);

// std430 aligns a vec3 to 16 bytes, and a struct holding one to 16.
struct alignas(16) TextureSlot {
  int32_t texture;    // index into the texture table, -1 none
  uint32_t texcoord;  // TEXCOORD_0 or _1
  alignas(16) glm::vec3 uv_row0;  // KHR_texture_transform, first two rows of the 3x3 matrix
  alignas(16) glm::vec3 uv_row1;
};
static_assert(sizeof(TextureSlot) == 48);
static_assert(offsetof(TextureSlot, texture) == 0);
static_assert(offsetof(TextureSlot, texcoord) == 4);
static_assert(offsetof(TextureSlot, uv_row0) == 16);
static_assert(offsetof(TextureSlot, uv_row1) == 32);

struct MaterialData {
  glm::vec4 base_color;
  float metallic;
  float roughness;
  float alpha_cutoff;
  uint32_t alpha_mode;  // AlphaMode: 0 opaque, 1 mask, 2 blend
  glm::vec3 emissive;
  float normal_scale;
  uint32_t unlit;
  TextureSlot slots[4];  // base colour, metallic-roughness, normal, emissive
};
static_assert(sizeof(MaterialData) == 256);
static_assert(offsetof(MaterialData, base_color) == 0);
static_assert(offsetof(MaterialData, metallic) == 16);
static_assert(offsetof(MaterialData, roughness) == 20);
static_assert(offsetof(MaterialData, alpha_cutoff) == 24);
static_assert(offsetof(MaterialData, alpha_mode) == 28);
static_assert(offsetof(MaterialData, emissive) == 32);
static_assert(offsetof(MaterialData, normal_scale) == 44);
static_assert(offsetof(MaterialData, unlit) == 48);
static_assert(offsetof(MaterialData, slots) == 64);

}  // namespace pem
