#version 450
#extension GL_GOOGLE_include_directive : require
// Pass 2 of the probe energy: one workgroup sums the weighted row sums.
layout(local_size_x = 256) in;

layout(std430, binding = 0) readonly buffer Rows { vec4 rows[]; };
layout(std430, binding = 1) writeonly buffer Total { vec4 total; };
#include "probe_energy_params.glsl"

layout(push_constant) uniform ProbeEnergyTotalPush { ProbeEnergyTotalParams params; };

shared vec3 partial[256];

void main() {
  vec3 sum = vec3(0.0);
  for (uint r = gl_LocalInvocationID.x; r < params.row_count; r += 256u) sum += rows[r].xyz;
  partial[gl_LocalInvocationID.x] = sum;
  barrier();
  for (uint stride = 128u; stride > 0u; stride >>= 1u) {
    if (gl_LocalInvocationID.x < stride)
      partial[gl_LocalInvocationID.x] += partial[gl_LocalInvocationID.x + stride];
    barrier();
  }
  if (gl_LocalInvocationID.x == 0u) total = vec4(partial[0], 0.0);
}
