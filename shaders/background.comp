#version 450
#extension GL_GOOGLE_include_directive : require
// The background pass: one ray through each pixel centre, looked up in the probe
// (bilinear between texel centres) exactly as spec/conventions.md says.
layout(local_size_x = 8, local_size_y = 8) in;
#include "equirect.glsl"
#include "camera.glsl"

#define PROBE_BINDING 0
#include "probe_buffers.glsl"
layout(std430, binding = 4) writeonly buffer Frame { vec4 frame[]; };
#include "background_params.glsl"

vec3 texel(uint x, uint y) { return probe_rgb(x, y, params.probe_size.x, params.floats_per_probe_buffer); }

void main() {
  uvec2 local = gl_GlobalInvocationID.xy;
  uvec2 pixel = local + uvec2(0u, params.first_row);
  if (pixel.x >= params.frame_size.x || pixel.y >= params.frame_size.y) return;
  vec3 dir = camera_ray(pixel, params.frame_size, params.right, params.up, params.forward);
  vec2 uv = direction_to_uv(world_to_probe(dir, params.rotation));
  Bilinear b = bilinear_taps(uv, params.probe_size.x, params.probe_size.y);
  vec3 top = mix(texel(b.x.x, b.y.x), texel(b.x.y, b.y.x), b.t.x);
  vec3 bottom = mix(texel(b.x.x, b.y.y), texel(b.x.y, b.y.y), b.t.x);
  frame[local.y * params.frame_size.x + local.x] = vec4(mix(top, bottom, b.t.y), 0.0);
}
