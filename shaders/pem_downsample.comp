#version 450
#extension GL_GOOGLE_include_directive : require
// PEM fast filter, step 1 of a level: 2x2 downsample, solid-angle weighted (constants kept).
layout(local_size_x = 64) in;
#include "equirect.glsl"
#include "pem_common.glsl"

layout(std430, binding = 0) readonly buffer In { float inv[]; };
layout(std430, binding = 1) writeonly buffer Out { float outv[]; };
layout(std430, binding = 2) readonly buffer Jobs { PemJob jobs[]; };
layout(std430, binding = 3) readonly buffer GroupJob { uint group_job[]; };
layout(push_constant) uniform Push { PemDownsampleParams p; };

PemJob job;

vec3 fetch(uint x, uint y) {
  int i = pem_sparse_index(job.in_offset, job.in_x0, job.in_y0, job.in_w, job.in_h, p.in_w, int(x), y);
  if (i < 0) return vec3(0.0);
  return vec3(inv[i], inv[i + 1], inv[i + 2]);
}

void main() {
  uint group = p.group_base + gl_WorkGroupID.x;
  job = jobs[group_job[group]];
  uint idx = (group - job.group_start) * 64u + gl_LocalInvocationID.x;
  if (idx >= job.out_w * job.out_h) return;
  uint half_w = p.in_w / 2u;
  uint x = (job.out_x0 + idx % job.out_w) % half_w;
  uint y = job.out_y0 + idx / job.out_w;
  float w0 = texel_solid_angle(2u * y, p.in_w, p.in_h);
  float w1 = texel_solid_angle(2u * y + 1u, p.in_w, p.in_h);
  vec3 top = fetch(2u * x, 2u * y) + fetch(2u * x + 1u, 2u * y);
  vec3 bottom = fetch(2u * x, 2u * y + 1u) + fetch(2u * x + 1u, 2u * y + 1u);
  vec3 v = (w0 * top + w1 * bottom) / (2.0 * (w0 + w1));
  uint o = job.out_offset + idx * 3u;
  outv[o] = v.r;
  outv[o + 1u] = v.g;
  outv[o + 2u] = v.b;
}
