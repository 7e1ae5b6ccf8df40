#version 450
#extension GL_GOOGLE_include_directive : require
// Depth only: the rasteriser writes depth. Where the material cuts its surface out (alpha
// MASK, BLEND), the cut-out texels cast no shadow, as they show no surface to the camera.
layout(location = 0) in vec4 in_color;
layout(location = 1) in vec2 in_uv0;
layout(location = 2) in vec2 in_uv1;

#define TEXTURE_BINDING 1
#include "texture_buffers.glsl"
#include "texture_sampling.glsl"
#include "material_data.glsl"
layout(std430, binding = 0) readonly buffer Materials { MaterialData materials[]; };

#include "shadow_frame.glsl"

void main() {
  if (params.metallic_roughness == 0u) return;
  MaterialData m = materials[params.material];
  if (m.alpha_mode == 0u) return;
  float alpha = m.base_color.a * in_color.a * sample_slot(m.slots[kSlotBaseColor], in_uv0, in_uv1).a;
  if (is_cut_out(m, alpha)) discard;
}
