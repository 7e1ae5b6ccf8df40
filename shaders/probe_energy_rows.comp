#version 450
#extension GL_GOOGLE_include_directive : require
// Pass 1 of the probe energy: one workgroup per row sums the row's RGB and weights it by
// the row's texel solid angle.
layout(local_size_x = 256) in;
#include "equirect.glsl"
#include "probe_energy_params.glsl"

layout(std430, binding = 0) readonly buffer Probe { float probe[]; };
layout(std430, binding = 1) writeonly buffer Rows { vec4 rows[]; };
layout(push_constant) uniform ProbeEnergyRowsPush { ProbeEnergyRowsParams params; };

shared vec3 partial[256];

void main() {
  uint row = gl_WorkGroupID.x;
  vec3 sum = vec3(0.0);
  for (uint x = gl_LocalInvocationID.x; x < params.width; x += 256u) {
    uint i = (row * params.width + x) * 3u;
    sum += vec3(probe[i], probe[i + 1u], probe[i + 2u]);
  }
  partial[gl_LocalInvocationID.x] = sum;
  barrier();
  for (uint stride = 128u; stride > 0u; stride >>= 1u) {
    if (gl_LocalInvocationID.x < stride)
      partial[gl_LocalInvocationID.x] += partial[gl_LocalInvocationID.x + stride];
    barrier();
  }
  if (gl_LocalInvocationID.x == 0u)
    rows[row] = vec4(partial[0] * texel_solid_angle(row, params.width, params.height), 0.0);
}
