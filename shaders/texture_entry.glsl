// One texture of the table (renderer/frame/material_data.hpp mirrors it): where its RGBA8
// texels start in `texels`, its size, and its flags (shaders/texture_sampling.glsl).
struct TextureEntry {
  uint texel_offset;
  uint width;
  uint height;
  uint flags;
};
