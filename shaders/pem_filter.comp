#version 450
#extension GL_GOOGLE_include_directive : require
// PEM fast filter, step 2 of a level: the 5x5 binomial, equirect-aware (pem_fast_tables):
//   out(p) = post[y_p] * sum_j w_j pre[q_j] sum_i w_i bilinear_u(in, row q_j, x + shift + i c)
// Tap rows fold over the poles onto the opposite meridian; the u taps spread by
// 1/sqrt(sin theta_p sin theta_q); pre/post are the Sinkhorn factors that keep energy.
layout(local_size_x = 64) in;
#include "pem_common.glsl"

layout(std430, binding = 0) readonly buffer In { float inv[]; };
layout(std430, binding = 1) writeonly buffer Out { float outv[]; };
layout(std430, binding = 2) readonly buffer Jobs { PemJob jobs[]; };
layout(std430, binding = 3) readonly buffer GroupJob { uint group_job[]; };
layout(std430, binding = 4) readonly buffer ITab { int itab[]; };
layout(std430, binding = 5) readonly buffer FTab { float ftab[]; };
layout(push_constant) uniform Push { PemFilterParams p; };

const float kBinomial[5] = float[5](1.0 / 16.0, 4.0 / 16.0, 6.0 / 16.0, 4.0 / 16.0, 1.0 / 16.0);

PemJob job;

vec3 fetch(int x, uint y) {
  int i = pem_sparse_index(job.in_offset, job.in_x0, job.in_y0, job.in_w, job.in_h, p.width, x, y);
  if (i < 0) return vec3(0.0);
  return vec3(inv[i], inv[i + 1], inv[i + 2]);
}

void main() {
  uint group = p.group_base + gl_WorkGroupID.x;
  job = jobs[group_job[group]];
  uint idx = (group - job.group_start) * 64u + gl_LocalInvocationID.x;
  if (idx >= job.out_w * job.out_h) return;
  uint x = (job.out_x0 + idx % job.out_w) % p.width;
  uint y = job.out_y0 + idx / job.out_w;
  vec3 sum = vec3(0.0);
  for (uint j = 0u; j < 5u; ++j) {
    uint row_idx = y * 5u + j;
    uint q = uint(itab[p.row_base + row_idx]);
    int base = int(x) + itab[p.shift_base + row_idx];
    vec3 row = vec3(0.0);
    for (uint i = 0u; i < 5u; ++i) {
      int x0 = base + itab[p.offset_base + row_idx * 5u + i];
      float f = ftab[p.frac_base + row_idx * 5u + i];
      row += kBinomial[i] * ((1.0 - f) * fetch(x0, q) + f * fetch(x0 + 1, q));
    }
    sum += kBinomial[j] * ftab[p.pre_base + q] * row;
  }
  vec3 v = ftab[p.post_base + y] * sum;
  uint o = job.out_offset + idx * 3u;
  outv[o] = v.r;
  outv[o + 1u] = v.g;
  outv[o + 2u] = v.b;
}
