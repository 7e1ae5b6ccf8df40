// Per-material constants of frame/gpu_mesh.cpp (std430) and their texture lookups.
// Needs, before inclusion, shaders/texture_sampling.glsl (and the buffers it reads).
struct TextureSlot {
  ivec4 ref;  // x: texture index (-1 none), y: texcoord set
  vec4 uv_row0;  // KHR_texture_transform, first two rows of the 3x3 matrix
  vec4 uv_row1;
};

struct MaterialData {
  vec4 base_color;
  vec4 params;    // metallic, roughness, alpha cutoff, alpha mode (0 opaque, 1 mask, 2 blend)
  vec4 emissive;  // rgb, w: normal-map scale
  uvec4 flags;    // x: unlit
  TextureSlot slots[4];  // base colour, metallic-roughness, normal, emissive
};

const uint kSlotBaseColor = 0u;
const uint kSlotMetallicRoughness = 1u;
const uint kSlotNormal = 2u;
const uint kSlotEmissive = 3u;

vec4 sample_slot(TextureSlot s, vec2 uv0, vec2 uv1) {
  if (s.ref.x < 0) return vec4(1.0);
  vec3 uv = vec3(s.ref.y == 1 ? uv1 : uv0, 1.0);
  return sample_texture(uint(s.ref.x), vec2(dot(s.uv_row0.xyz, uv), dot(s.uv_row1.xyz, uv)));
}

// MASK cuts below its cutoff. BLEND has no order-independent answer in a G-buffer; it is
// cut at alpha 0.5, so a mostly transparent surface vanishes and a mostly opaque one stays.
bool is_cut_out(MaterialData m, float alpha) {
  if (m.params.w == 1.0) return alpha < m.params.z;
  if (m.params.w == 2.0) return alpha < 0.5;
  return false;
}
