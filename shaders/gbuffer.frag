#version 450
// Writes what shading needs per pixel: world position with coverage, the shading normal
// flipped toward the viewer on back faces (spec/conventions.md), and the base colour.
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec4 in_color;
layout(location = 3) in vec2 in_uv0;

struct MaterialData {
  vec4 base_color;
  vec4 params;  // metallic, roughness, alpha cutoff, alpha mode
};
layout(std430, binding = 0) readonly buffer Materials { MaterialData materials[]; };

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
  out_albedo = m.base_color * in_color;
}
