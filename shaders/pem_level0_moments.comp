#version 450
#extension GL_GOOGLE_include_directive : require
// Pass 1 of the fast Lambert level's moments: each workgroup sums L omega (q, 1) per channel
// over its share of one stack's level 0 (texels_per_group texels, a few per invocation: far
// under llvmpipe's 65535 loop iterations) into one partial.
layout(local_size_x = 64) in;
#include "pem_common.glsl"
#include "pem_moments_reduce.glsl"

layout(std430, binding = 0) readonly buffer Levels { float levels[]; };
layout(std430, binding = 1) readonly buffer Jobs { PemJob jobs[]; };
layout(std430, binding = 2) readonly buffer GroupJob { uint group_job[]; };
// cos theta[src_h], sin theta[src_h], omega[src_h], cos phi[src_w], sin phi[src_w].
layout(std430, binding = 3) readonly buffer SrcTab { float tab[]; };
// Per group, per channel: vec4(sum L_c omega q, sum L_c omega).
layout(std430, binding = 4) writeonly buffer Partials { vec4 partials[]; };
layout(push_constant) uniform Push { PemMomentsParams p; };

void main() {
  uint group = p.group_base + gl_WorkGroupID.x;
  PemJob job = jobs[group_job[group]];
  uint H = p.src_h, W = p.src_w;
  uint first = (group - job.group_start) * p.texels_per_group;
  uint last = min(first + p.texels_per_group, job.in_w * job.in_h);
  vec4 s[3] = vec4[3](vec4(0.0), vec4(0.0), vec4(0.0));
  for (uint t = first + gl_LocalInvocationID.x; t < last; t += 64u) {
    uint y = job.in_y0 + t / job.in_w;
    uint x = (job.in_x0 + t % job.in_w) & (W - 1u);  // columns wrap; widths are powers of two
    float st = tab[H + y];
    vec4 q = vec4(st * tab[3u * H + x], tab[y], st * tab[3u * H + W + x], 1.0) * tab[2u * H + y];
    uint j = job.in_offset + t * 3u;
    for (int c = 0; c < 3; ++c) s[c] += levels[j + uint(c)] * q;
  }
  pem_reduce_moments(s);
  if (gl_LocalInvocationID.x == 0u)
    for (int c = 0; c < 3; ++c) partials[group * 3u + uint(c)] = s[c];
}
