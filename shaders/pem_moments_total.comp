#version 450
#extension GL_GOOGLE_include_directive : require
// Pass 2 of the fast Lambert level's moments: one workgroup per stack adds its groups'
// partials (pem_level0_moments.comp) and writes the stack's moments and energy; the host
// wrote its bounding cap, which depends on the region alone.
layout(local_size_x = 64) in;
#include "pem_common.glsl"
#include "pem_moments_reduce.glsl"

layout(std430, binding = 0) readonly buffer Jobs { PemJob jobs[]; };
layout(std430, binding = 1) readonly buffer Partials { vec4 partials[]; };
layout(std430, binding = 2) buffer Moments { PemLambertMoments moments[]; };
layout(push_constant) uniform Push { PemMomentsParams p; };

void main() {
  uint stack = p.group_base + gl_WorkGroupID.x;
  PemJob job = jobs[stack];
  uint groups = (job.in_w * job.in_h + p.texels_per_group - 1u) / p.texels_per_group;
  vec4 s[3] = vec4[3](vec4(0.0), vec4(0.0), vec4(0.0));
  for (uint g = gl_LocalInvocationID.x; g < groups; g += 64u)
    for (int c = 0; c < 3; ++c) s[c] += partials[(job.group_start + g) * 3u + uint(c)];
  pem_reduce_moments(s);
  if (gl_LocalInvocationID.x == 0u) {
    moments[stack].moment_r = s[0].xyz;
    moments[stack].moment_g = s[1].xyz;
    moments[stack].moment_b = s[2].xyz;
    moments[stack].energy = vec3(s[0].w, s[1].w, s[2].w);
  }
}
