#version 450
#extension GL_GOOGLE_include_directive : require
// PEM exact filter: the truncated, normalised lobe integral (PemLobe) of a source rectangle
// at each output texel centre r:
//   out(r) = sum over source texels q within the reach of r of
//            L(q) * omega(q) * max(0, (r.q)^s - eps) / Z(row of r)
// with Z the same sum over the whole sphere of omega(q) * max(0, (r.q)^s - eps).
// One workgroup per output texel: its 256 invocations split the lobe's rows (R of them, a
// power of two) and each row's columns (256 / R), walking only the columns within the reach
// (per-row spans, one column of margin), then add up in shared memory. (Besides spreading
// the work, this keeps every invocation's loop count far below llvmpipe's limit of 65535
// loop iterations per invocation, past which lavapipe silently ends loops.)
layout(local_size_x = 256) in;
#include "equirect.glsl"
#include "pem_common.glsl"

layout(std430, binding = 0) readonly buffer Src { float src[]; };
layout(std430, binding = 1) writeonly buffer Out { float outv[]; };
layout(std430, binding = 2) readonly buffer Jobs { PemJob jobs[]; };
layout(std430, binding = 3) readonly buffer GroupJob { uint group_job[]; };
// cos theta[src_h], sin theta[src_h], omega[src_h], cos phi[src_w], sin phi[src_w].
layout(std430, binding = 4) readonly buffer SrcTab { float tab[]; };
// Z of each output row.
layout(std430, binding = 5) readonly buffer Norms { float norms[]; };
layout(push_constant) uniform Params {
  uint src_w, src_h, src_channels, out_w, out_h, group_base;
  float exponent, epsilon, cos_reach, reach;
} p;

// log(1 - x) for x in [0, 1), accurate for small x.
float log1m(float x) {
  if (x < 0.05) return -x * (1.0 + x * (1.0 / 2.0 + x * (1.0 / 3.0 + x * (1.0 / 4.0 + x * (1.0 / 5.0 + x / 6.0)))));
  return log(1.0 - x);
}

shared vec3 partial[256];

void main() {
  uint group = p.group_base + gl_WorkGroupID.x;
  PemJob job = jobs[group_job[group]];
  uint idx = group - job.group_start;  // one texel per workgroup
  uint lid = gl_LocalInvocationID.x;
  uint ox = (job.out_x0 + idx % job.out_w) % p.out_w;
  uint oy = job.out_y0 + idx / job.out_w;
  float theta = PI * (float(oy) + 0.5) / float(p.out_h);
  float phi = 2.0 * PI * ((float(ox) + 0.5) / float(p.out_w) - 0.5);
  float ct = cos(theta), st = sin(theta);
  vec3 r = vec3(st * cos(phi), ct, st * sin(phi));

  int rx0 = int(job.in_x0), rx1 = int(job.in_x0 + job.in_w);
  float rows_per_radian = float(p.src_h) / PI;
  int ya = max(int(job.in_y0), int(ceil((theta - p.reach) * rows_per_radian - 0.5)) - 1);
  int yb = min(int(job.in_y0 + job.in_h), int(floor((theta + p.reach) * rows_per_radian - 0.5)) + 2);
  int row_threads = 1;
  while (row_threads * 2 <= min(yb - ya, 256)) row_threads *= 2;
  int col_threads = 256 / row_threads;
  int t_row = int(lid) % row_threads, t_col = int(lid) / row_threads;
  uint H = p.src_h, W = p.src_w;
  vec3 sum = vec3(0.0);
  for (int yq = ya + t_row; yq < yb; yq += row_threads) {
    float cq = tab[yq], sq = tab[H + uint(yq)];
    // The columns of this row within the reach: |phi_q - phi| <= delta.
    float denom = st * sq;
    bool full = denom <= 1e-12;
    float delta = PI;
    if (!full) {
      float c = (p.cos_reach - ct * cq) / denom;
      if (c > 1.0) continue;
      if (c <= -1.0) full = true;
      else delta = acos(c);
    }
    int i0 = 0, i1 = 0;
    if (!full) {
      float lo = ((phi - delta) / (2.0 * PI) + 0.5) * float(W) - 0.5;
      float hi = ((phi + delta) / (2.0 * PI) + 0.5) * float(W) - 0.5;
      i0 = int(ceil(lo)) - 1;
      i1 = int(floor(hi)) + 1;  // inclusive
      full = i1 - i0 + 1 >= int(W);
    }
    // Up to two column intervals [a, b) inside the source rectangle.
    ivec2 span0, span1 = ivec2(0, 0);
    if (full) {
      span0 = ivec2(rx0, rx1);
    } else {
      int n0 = int(pem_wrap(i0, W));
      int n1 = n0 + (i1 - i0);
      span0 = ivec2(max(n0, rx0), min(min(n1, int(W) - 1) + 1, rx1));
      if (n1 >= int(W)) span1 = ivec2(max(0, rx0), min(n1 - int(W) + 1, rx1));
    }
    vec3 row = vec3(0.0);
    for (int s = 0; s < 2; ++s) {
      ivec2 span = s == 0 ? span0 : span1;
      for (int xq = span.x + t_col; xq < span.y; xq += col_threads) {
        vec3 q = vec3(sq * tab[3u * H + uint(xq)], cq, sq * tab[3u * H + W + uint(xq)]);
        vec3 d = r - q;
        float x = 0.5 * dot(d, d);
        if (x >= 1.0) continue;
        float w = exp(p.exponent * log1m(x)) - p.epsilon;
        if (w <= 0.0) continue;
        uint i = job.in_offset + ((uint(yq) - job.in_y0) * job.in_stride + (uint(xq) - job.in_x0)) * p.src_channels;
        row += w * vec3(src[i], src[i + 1u], src[i + 2u]);
      }
    }
    sum += row * tab[2u * H + uint(yq)];
  }
  partial[lid] = sum;
  barrier();
  for (uint stride = 128u; stride > 0u; stride >>= 1u) {
    if (lid < stride) partial[lid] += partial[lid + stride];
    barrier();
  }
  if (lid == 0u) {
    vec3 v = partial[0] / norms[oy];
    uint o = job.out_offset + idx * 3u;
    outv[o] = v.r;
    outv[o + 1u] = v.g;
    outv[o + 2u] = v.b;
  }
}
