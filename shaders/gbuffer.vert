#version 450
#extension GL_GOOGLE_include_directive : require
// The G-buffer pass: the conventions' pinhole camera as a reversed, infinite-far
// projection (depth = near / view distance), so pixel centres sample the same rays as
// frame/camera.cpp and depth precision holds at every scene scale.
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec4 in_color;
layout(location = 3) in vec2 in_uv0;
layout(location = 4) in vec2 in_uv1;
layout(location = 5) in vec4 in_tangent;

#include "gbuffer_params.glsl"

layout(location = 0) out vec3 out_position;
layout(location = 1) out vec3 out_normal;
layout(location = 2) out vec4 out_color;
layout(location = 3) out vec2 out_uv0;
layout(location = 4) out vec2 out_uv1;
layout(location = 5) out vec4 out_tangent;

void main() {
  vec3 d = in_position - params.eye;
  gl_Position = vec4(dot(d, params.right) * params.inv_tan_half_x, -dot(d, params.up) * params.inv_tan_half_y,
                     params.near_distance, dot(d, params.forward));
  out_position = in_position;
  out_normal = in_normal;
  out_color = in_color;
  out_uv0 = in_uv0;
  out_uv1 = in_uv1;
  out_tangent = in_tangent;
}
