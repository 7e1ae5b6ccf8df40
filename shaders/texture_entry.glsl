// The texture table (renderer/frame/material_data.hpp mirrors it): a TexelSplit, then one
// TextureEntry per texture. Every texture's RGBA8 texels lie one after another, texture
// after texture; texel i of them is at index i - b * texels_per_buffer of texel buffer
// b = i / texels_per_buffer (shaders/texture_buffers.glsl), so one texture may straddle two.
struct TexelSplit {
  uint texels_per_buffer;
};

// Where a texture's texels start among all of them, its size, and its flags
// (shaders/texture_sampling.glsl).
struct TextureEntry {
  uint texel_offset;
  uint width;
  uint height;
  uint flags;
};
