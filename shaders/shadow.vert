#version 450
// Depth from a light: an orthographic box along the light's direction fitted to the
// scene; depth 0 at the side facing the light, 1 at the far side.
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec4 in_color;
layout(location = 2) in vec2 in_uv0;
layout(location = 3) in vec2 in_uv1;

layout(push_constant) uniform Params {
  vec4 right;    // xyz axis, w: 1 / half width
  vec4 up;       // xyz axis, w: 1 / half height
  vec4 forward;  // xyz: from the light into the scene, w: 1 / depth range
  vec4 origin;   // xyz: centre of the box's near face
  uvec4 material;  // x: material index, y: 1 = alpha cut-outs cast no shadow
} params;

layout(location = 0) out vec4 out_color;
layout(location = 1) out vec2 out_uv0;
layout(location = 2) out vec2 out_uv1;

void main() {
  vec3 d = in_position - params.origin.xyz;
  gl_Position = vec4(dot(d, params.right.xyz) * params.right.w, dot(d, params.up.xyz) * params.up.w,
                     dot(d, params.forward.xyz) * params.forward.w, 1.0);
  out_color = in_color;
  out_uv0 = in_uv0;
  out_uv1 = in_uv1;
}
