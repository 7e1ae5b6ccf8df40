#pragma once
// A scene's triangles and materials on the device: one vertex buffer per attribute, a
// 32-bit index buffer, and the storage buffers the fragment shaders read: per-material
// constants, the texture table and every texture's texels. The texels are spread over
// kTexelBufferCount buffers (shaders/texture_buffers.glsl): one buffer cannot hold a large
// scene's textures within every device's storage range (lavapipe: 128 MiB).
#include <array>
#include <cstdint>
#include <vector>

#include "core/expected.hpp"
#include "gpu/buffer.hpp"
#include "gpu/context.hpp"
#include "scene/scene.hpp"

namespace pem {

constexpr uint32_t kTexelBufferCount = 4;
// Materials, the texture table, the texel buffers: bindings 0.. of the passes that sample.
constexpr uint32_t kMaterialBufferCount = 2 + kTexelBufferCount;

struct GpuMesh {
  gpu::Buffer positions, normals, colors, tangents, uv0, uv1;
  gpu::Buffer indices;
  gpu::Buffer materials;  // MaterialData of shaders/material_data.glsl, one per scene material
  gpu::Buffer textures;   // TexelSplit, then per texture: texel offset, width, height, sampling flags
  // Every texture's RGBA8 texels, one uint each, one texture after another: texel i is in
  // buffer i / texels_per_buffer. Those past the last texel hold 16 bytes.
  std::array<gpu::Buffer, kTexelBufferCount> texels;
  uint32_t texels_per_buffer = 0;  // as many as the device's storage range holds
  std::vector<Primitive> primitives;
  std::vector<AlphaMode> alpha_modes;  // per material, as the host chooses pipelines by them
  Bounds bounds;

  std::array<const gpu::Buffer*, kMaterialBufferCount> material_buffers() const;
};

// Fails on an empty scene (nothing to draw) with InvalidArgument, and with LimitExceeded,
// naming the textures' bytes and what the device holds, where kTexelBufferCount buffers of
// the device's storage range cannot hold the scene's texels.
Expected<GpuMesh> upload_mesh(gpu::Context& ctx, const Scene& scene);

}  // namespace pem
