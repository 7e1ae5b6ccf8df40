// Per-material constants (std430; renderer/frame/material_data.hpp mirrors them) and their
// texture lookups.
// Needs, before inclusion, shaders/texture_sampling.glsl (and the buffers it reads).
struct TextureSlot {
  int texture;    // index into the texture table, -1 none
  uint texcoord;  // TEXCOORD_0 or _1
  vec3 uv_row0;   // KHR_texture_transform, first two rows of the 3x3 matrix
  vec3 uv_row1;
};

struct MaterialData {
  vec4 base_color;
  float metallic;
  float roughness;
  float alpha_cutoff;
  uint alpha_mode;  // 0 opaque, 1 mask, 2 blend
  vec3 emissive;
  float normal_scale;
  uint unlit;
  TextureSlot slots[4];  // base colour, metallic-roughness, normal, emissive
};

const uint kSlotBaseColor = 0u;
const uint kSlotMetallicRoughness = 1u;
const uint kSlotNormal = 2u;
const uint kSlotEmissive = 3u;

vec4 sample_slot(TextureSlot s, vec2 uv0, vec2 uv1) {
  if (s.texture < 0) return vec4(1.0);
  vec3 uv = vec3(s.texcoord == 1u ? uv1 : uv0, 1.0);
  return sample_texture(uint(s.texture), vec2(dot(s.uv_row0, uv), dot(s.uv_row1, uv)));
}

// MASK cuts below its cutoff. BLEND has no order-independent answer in a G-buffer; it is
// cut at alpha 0.5, so a mostly transparent surface vanishes and a mostly opaque one stays.
bool is_cut_out(MaterialData m, float alpha) {
  if (m.alpha_mode == 1u) return alpha < m.alpha_cutoff;
  if (m.alpha_mode == 2u) return alpha < 0.5;
  return false;
}
