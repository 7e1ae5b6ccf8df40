// Material textures held in storage buffers of RGBA8 texels (packed in a uint each),
// sampled by hand: bilinear between texel centres (nearest where the sampler says), no
// mipmaps, the glTF wrap modes, and sRGB decoded per texel before filtering, as a
// hardware sRGB format would. glTF UV (0, 0) is the image's top-left corner, row 0.
//
// Needs, before inclusion, shaders/texture_buffers.glsl (the table and the texels).
// Flags: bit 0 sRGB, bit 1 nearest, bits 2-3 wrap s, bits 4-5 wrap t (0 repeat, 1 clamp,
// 2 mirrored repeat).

float srgb_to_linear(float c) {
  return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

int wrap_texel(int i, int n, uint mode) {
  if (mode == 1u) return clamp(i, 0, n - 1);
  if (mode == 2u) {
    int period = 2 * n;
    int m = ((i % period) + period) % period;
    return m < n ? m : period - 1 - m;
  }
  return ((i % n) + n) % n;
}

vec4 fetch_texel(TextureEntry t, int x, int y) {
  uint flags = t.flags;
  int w = int(t.width), h = int(t.height);
  x = wrap_texel(x, w, (flags >> 2) & 3u);
  y = wrap_texel(y, h, (flags >> 4) & 3u);
  vec4 c = unpackUnorm4x8(packed_texel(t.texel_offset + uint(y) * t.width + uint(x)));
  if ((flags & 1u) != 0u) c.rgb = vec3(srgb_to_linear(c.r), srgb_to_linear(c.g), srgb_to_linear(c.b));
  return c;
}

vec4 sample_texture(uint index, vec2 uv) {
  TextureEntry t = textures[index];
  vec2 f = uv * vec2(float(t.width), float(t.height)) - 0.5;
  if ((t.flags & 2u) != 0u) return fetch_texel(t, int(floor(f.x + 0.5)), int(floor(f.y + 0.5)));
  vec2 f0 = floor(f);
  vec2 w = f - f0;
  int x = int(f0.x), y = int(f0.y);
  vec4 top = mix(fetch_texel(t, x, y), fetch_texel(t, x + 1, y), w.x);
  vec4 bottom = mix(fetch_texel(t, x, y + 1), fetch_texel(t, x + 1, y + 1), w.x);
  return mix(top, bottom, w.y);
}
