#version 450
#extension GL_GOOGLE_include_directive : require
// Writes what shading needs per pixel: world position with coverage, the shading normal
// flipped toward the viewer on back faces (spec/conventions.md), and the base colour.
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec4 in_color;
layout(location = 3) in vec2 in_uv0;
layout(location = 4) in vec2 in_uv1;

struct MaterialData {
  vec4 base_color;
  vec4 params;         // metallic, roughness, alpha cutoff, alpha mode
  ivec4 base_texture;  // x: texture index (-1 none), y: texcoord set
  vec4 uv_row0;        // KHR_texture_transform, first two rows of the 3x3 matrix
  vec4 uv_row1;
};
layout(std430, binding = 0) readonly buffer Materials { MaterialData materials[]; };
layout(std430, binding = 1) readonly buffer Textures { uvec4 textures[]; };
layout(std430, binding = 2) readonly buffer Texels { uint texels[]; };
#include "texture_sampling.glsl"

layout(push_constant) uniform Params {
  vec4 eye;
  vec4 right;
  vec4 up;
  vec4 forward;
  uvec4 material;
} params;

layout(location = 0) out vec4 out_position;  // xyz world position, w coverage (1)
layout(location = 1) out vec4 out_normal;    // xyz shading normal, w material index
layout(location = 2) out vec4 out_albedo;    // rgb base colour, a alpha

void main() {
  vec3 n = in_normal;
  float len = length(n);
  n = len > 0.0 ? n / len : vec3(0.0, 1.0, 0.0);
  if (!gl_FrontFacing) n = -n;
  MaterialData m = materials[params.material.x];
  out_position = vec4(in_position, 1.0);
  out_normal = vec4(n, float(params.material.x));
  vec4 albedo = m.base_color * in_color;
  if (m.base_texture.x >= 0) {
    vec3 uv = vec3(m.base_texture.y == 1 ? in_uv1 : in_uv0, 1.0);
    albedo *= sample_texture(uint(m.base_texture.x), vec2(dot(m.uv_row0.xyz, uv), dot(m.uv_row1.xyz, uv)));
  }
  out_albedo = albedo;
}
