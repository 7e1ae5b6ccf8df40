#version 450
#extension GL_GOOGLE_include_directive : require
// Depth from a light, passing on what the fragment stage needs to cut out masked texels.
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec4 in_color;
layout(location = 2) in vec2 in_uv0;
layout(location = 3) in vec2 in_uv1;

#include "shadow_frame.glsl"

layout(location = 0) out vec4 out_color;
layout(location = 1) out vec2 out_uv0;
layout(location = 2) out vec2 out_uv1;

void main() {
  gl_Position = shadow_clip_position(in_position);
  out_color = in_color;
  out_uv0 = in_uv0;
  out_uv1 = in_uv1;
}
