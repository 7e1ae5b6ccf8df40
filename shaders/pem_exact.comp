#version 450
#extension GL_GOOGLE_include_directive : require
// PEM exact filter: the truncated, normalised lobe integral (PemLobe) of a source rectangle
// at each output texel centre r:
//   out(r) = sum over source texels q within the reach of r of
//            L(q) * omega(q) * max(0, (r.q)^s - eps) / Z(row of r)
// with Z the same sum over the whole sphere of omega(q) * max(0, (r.q)^s - eps).
// One invocation per output texel. A dispatch walks one band of the region's rows (the
// job's in_band_rows, sized so that an invocation runs at most ~30000 loop iterations:
// llvmpipe silently ends the loops of an invocation past 65535 iterations in all); band 0
// writes the texel, later bands add to it.
layout(local_size_x = 64) in;
#include "equirect.glsl"
#include "pem_common.glsl"

// The source: the probe, or the fast chain's level 0s (then all in the first buffer).
#define PROBE_BINDING 0
#include "probe_buffers.glsl"
layout(std430, binding = 4) buffer Out { float outv[]; };
layout(std430, binding = 5) readonly buffer Jobs { PemJob jobs[]; };
layout(std430, binding = 6) readonly buffer GroupJob { uint group_job[]; };
// cos theta[src_h], sin theta[src_h], omega[src_h], cos phi[src_w], sin phi[src_w].
layout(std430, binding = 7) readonly buffer SrcTab { float tab[]; };
// Z of each output row.
layout(std430, binding = 8) readonly buffer Norms { float norms[]; };
// Lambert passes (s = 1), per job.
layout(std430, binding = 9) readonly buffer Moments { PemLambertMoments moments[]; };
layout(push_constant) uniform Push { PemExactParams p; };

// log(1 - x) for x in [0, 1), accurate for small x.
float log1m(float x) {
  if (x < 0.05) return -x * (1.0 + x * (1.0 / 2.0 + x * (1.0 / 3.0 + x * (1.0 / 4.0 + x * (1.0 / 5.0 + x / 6.0)))));
  return log(1.0 - x);
}

// The walk over one source row's columns within the reach, reading buffer B.
#define WALK_ROW(B)                                                                          \
  for (int k = 0; k < len0 + len1; ++k) {                                                    \
    int xq = k < len0 ? span0.x + k : span1.x + (k - len0);                                  \
    vec3 q = vec3(sq * tab[3u * H + uint(xq)], cq, sq * tab[3u * H + W + uint(xq)]);        \
    vec3 d = r - q;                                                                          \
    float x = 0.5 * dot(d, d);                                                               \
    if (x >= 1.0) continue;                                                                  \
    /* s = 1 (the Lambert level, most of a fast build): the cosine r.q is 1 - x itself. */   \
    float w = (p.exponent == 1.0 ? 1.0 - x : exp(p.exponent * log1m(x))) - p.epsilon;       \
    if (w <= 0.0) continue;                                                                  \
    uint j = row_in_buffer + (uint(xq) - job.in_x0) * 3u;                                    \
    row += w * vec3(B[j], B[j + 1u], B[j + 2u]);                                             \
  }

void store(uint o, vec3 v) {
  if (p.band == 0u) {
    outv[o] = v.r;
    outv[o + 1u] = v.g;
    outv[o + 2u] = v.b;
  } else {
    outv[o] += v.r;
    outv[o + 1u] += v.g;
    outv[o + 2u] += v.b;
  }
}

void main() {
  uint group = p.group_base + gl_WorkGroupID.x;
  uint job_index = group_job[group];
  PemJob job = jobs[job_index];
  uint idx = (group - job.group_start) * 64u + gl_LocalInvocationID.x;
  if (idx >= job.out_w * job.out_h) return;
  int band_y0 = int(job.in_y0 + p.band * job.in_band_rows);
  int region_y1 = int(job.in_y0 + job.in_h);
  if (band_y0 >= region_y1) return;  // this region has fewer bands
  int band_y1 = min(region_y1, band_y0 + int(job.in_band_rows));
  uint ox = (job.out_x0 + idx % job.out_w) % p.out_w;
  uint oy = job.out_y0 + idx / job.out_w;
  float theta = PI * (float(oy) + 0.5) / float(p.out_h);
  float phi = 2.0 * PI * ((float(ox) + 0.5) / float(p.out_w) - 0.5);
  float ct = cos(theta), st = sin(theta);
  vec3 r = vec3(st * cos(phi), ct, st * sin(phi));
  // Where every texel of the region is within the reach, s = 1 makes the sum linear in r:
  // sum L omega (r.q - eps) = r.M - eps E, so no walk is needed (the first band writes it).
  if (p.closed_form != 0u) {
    PemLambertMoments lm = moments[job_index];
    if (dot(r, lm.cap_centre) >= lm.cap_min_dot) {
      if (p.band == 0u) {
        vec3 m = vec3(dot(r, lm.moment_r), dot(r, lm.moment_g), dot(r, lm.moment_b));
        store(job.out_offset + idx * 3u, (m - p.epsilon * lm.energy) / norms[oy]);
      }
      return;
    }
  }

  int rx0 = int(job.in_x0), rx1 = int(job.in_x0 + job.in_w);
  float rows_per_radian = float(p.src_h) / PI;
  int ya = max(band_y0, int(ceil((theta - p.reach) * rows_per_radian - 0.5)) - 1);
  int yb = min(band_y1, int(floor((theta + p.reach) * rows_per_radian - 0.5)) + 2);
  uint H = p.src_h, W = p.src_w;
  vec3 sum = vec3(0.0);
  for (int yq = ya; yq < yb; ++yq) {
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
    // Up to two column intervals [a, b) inside the source rectangle, walked as one loop.
    ivec2 span0, span1 = ivec2(0, 0);
    if (full) {
      span0 = ivec2(rx0, rx1);
    } else {
      int n0 = int(pem_wrap(i0, W));
      int n1 = n0 + (i1 - i0);
      span0 = ivec2(max(n0, rx0), min(min(n1, int(W) - 1) + 1, rx1));
      if (n1 >= int(W)) span1 = ivec2(max(0, rx0), min(n1 - int(W) + 1, rx1));
    }
    int len0 = max(0, span0.y - span0.x), len1 = max(0, span1.y - span1.x);
    // The row's first texel and its buffer, once per row: integer division is slow here.
    uint row_start = job.in_offset + (uint(yq) - job.in_y0) * job.in_stride * 3u;
    uint buffer_index = row_start / p.floats_per_buffer;
    uint row_in_buffer = row_start - buffer_index * p.floats_per_buffer;
    vec3 row = vec3(0.0);
    // One loop per buffer, so the buffer is chosen once per row, not per texel.
    if (buffer_index == 0u) WALK_ROW(probe_rows0)
    else if (buffer_index == 1u) WALK_ROW(probe_rows1)
    else if (buffer_index == 2u) WALK_ROW(probe_rows2)
    else WALK_ROW(probe_rows3)
    sum += row * tab[2u * H + uint(yq)];
  }
  store(job.out_offset + idx * 3u, sum / norms[oy]);
}
