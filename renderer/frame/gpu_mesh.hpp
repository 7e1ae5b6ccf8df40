#pragma once
// A scene's triangles and materials on the device: one buffer per vertex attribute,
// a 32-bit index buffer, and a storage buffer of per-material constants.
#include <vector>

#include "core/expected.hpp"
#include "gpu/buffer.hpp"
#include "gpu/context.hpp"
#include "scene/scene.hpp"

namespace pem {

struct GpuMesh {
  gpu::Buffer positions, normals, colors, tangents, uv0, uv1;
  gpu::Buffer indices;
  gpu::Buffer materials;  // MaterialData of shaders/material_data.glsl, one per scene material
  gpu::Buffer textures;   // per texture: texel offset, width, height, sampling flags
  gpu::Buffer texels;     // every texture's RGBA8 texels, one uint each
  std::vector<Primitive> primitives;
  std::vector<AlphaMode> alpha_modes;  // per material, as the host chooses pipelines by them
  Bounds bounds;
};

// Fails on an empty scene (nothing to draw) with InvalidArgument.
Expected<GpuMesh> upload_mesh(gpu::Context& ctx, const Scene& scene);

}  // namespace pem
