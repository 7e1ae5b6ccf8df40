// The texture table at binding TEXTURE_BINDING and every texture's RGBA8 texels (packed in
// a uint each) in four storage buffers at TEXTURE_BINDING + 1 .. + 4, so that a scene's
// textures need not fit one device's storage range (renderer/frame/gpu_mesh.hpp). Separate
// bindings chosen by branches, not an array indexed per texel: non-uniform indexing of
// descriptor arrays is a feature not every device has. Define TEXTURE_BINDING before including.
#include "texture_entry.glsl"
layout(std430, binding = TEXTURE_BINDING) readonly buffer Textures {
  TexelSplit texel_split;
  TextureEntry textures[];
};
layout(std430, binding = TEXTURE_BINDING + 1) readonly buffer Texels0 { uint texels0[]; };
layout(std430, binding = TEXTURE_BINDING + 2) readonly buffer Texels1 { uint texels1[]; };
layout(std430, binding = TEXTURE_BINDING + 3) readonly buffer Texels2 { uint texels2[]; };
layout(std430, binding = TEXTURE_BINDING + 4) readonly buffer Texels3 { uint texels3[]; };

// The packed texel at index i of all textures' texels.
uint packed_texel(uint i) {
  uint b = i / texel_split.texels_per_buffer;
  uint j = i - b * texel_split.texels_per_buffer;
  if (b == 0u) return texels0[j];
  if (b == 1u) return texels1[j];
  if (b == 2u) return texels2[j];
  return texels3[j];
}
