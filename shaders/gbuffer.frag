#version 450
#extension GL_GOOGLE_include_directive : require
// Writes what shading needs per pixel: world position with coverage, the shading normal
// flipped toward the viewer on back faces (spec/conventions.md), the base colour, and,
// for the metallic-roughness model, metallic, roughness, unlit and emission. With the
// model off (the material overrides) only the base colour and vertex normals count, and
// every surface is opaque.
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec4 in_color;
layout(location = 3) in vec2 in_uv0;
layout(location = 4) in vec2 in_uv1;
layout(location = 5) in vec4 in_tangent;

#define TEXTURE_BINDING 1
#include "texture_buffers.glsl"
#include "texture_sampling.glsl"
#include "material_data.glsl"
layout(std430, binding = 0) readonly buffer Materials { MaterialData materials[]; };

#include "gbuffer_params.glsl"

layout(location = 0) out vec4 out_position;  // xyz world position, w coverage (1)
layout(location = 1) out vec4 out_normal;    // xyz shading normal, w material index
layout(location = 2) out vec4 out_albedo;    // rgb base colour, a alpha
layout(location = 3) out vec4 out_surface;   // metallic, roughness, unlit, -
layout(location = 4) out vec4 out_emission;  // rgb emitted radiance
layout(location = 5) out vec4 out_face;      // xyz the triangle's own normal, viewer side

// The tangent-space normal map on the interpolated frame; n unchanged where the
// primitive has no tangents or the frame degenerates.
vec3 mapped_normal(MaterialData m, vec3 n) {
  if (m.slots[kSlotNormal].texture < 0) return n;
  vec3 t = in_tangent.xyz - n * dot(n, in_tangent.xyz);
  if (dot(t, t) < 1e-12) return n;
  t = normalize(t);
  vec3 b = cross(n, t) * (in_tangent.w < 0.0 ? -1.0 : 1.0);
  vec3 c = sample_slot(m.slots[kSlotNormal], in_uv0, in_uv1).xyz * 2.0 - 1.0;
  c.xy *= m.normal_scale;
  vec3 mapped = t * c.x + b * c.y + n * c.z;
  return dot(mapped, mapped) > 0.0 ? normalize(mapped) : n;
}

void main() {
  MaterialData m = materials[params.material];
  bool model = params.metallic_roughness != 0u;
  vec4 albedo = m.base_color * in_color * sample_slot(m.slots[kSlotBaseColor], in_uv0, in_uv1);
  if (model && is_cut_out(m, albedo.a)) discard;
  vec3 n = in_normal;
  float len = length(n);
  n = len > 0.0 ? n / len : vec3(0.0, 1.0, 0.0);
  if (model) n = mapped_normal(m, n);
  if (!gl_FrontFacing) n = -n;
  // Positions interpolate linearly over the triangle, so their screen derivatives span its
  // plane: shadow lookups extrapolate depth on it, where shading normals would bend.
  vec3 face = cross(dFdx(in_position), dFdy(in_position));
  float face_len = length(face);
  face = face_len > 0.0 ? face / face_len : n;
  out_face = vec4(dot(face, n) < 0.0 ? -face : face, 0.0);
  out_position = vec4(in_position, 1.0);
  out_normal = vec4(n, float(params.material));
  out_albedo = albedo;
  out_surface = vec4(0.0, 1.0, 0.0, 0.0);
  out_emission = vec4(0.0);
  if (model) {
    vec4 mr = sample_slot(m.slots[kSlotMetallicRoughness], in_uv0, in_uv1);
    out_surface = vec4(clamp(m.metallic * mr.b, 0.0, 1.0), clamp(m.roughness * mr.g, 0.0, 1.0), float(m.unlit), 0.0);
    out_emission = vec4(m.emissive * sample_slot(m.slots[kSlotEmissive], in_uv0, in_uv1).rgb, 0.0);
  }
}
