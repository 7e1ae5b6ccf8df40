#version 450
#extension GL_GOOGLE_include_directive : require
// PEM level 0: each region's texels box-downsampled from the probe by an integer factor,
// solid-angle weighted: the energy of the part of the base texel inside the region over the
// solid angle of the whole base texel.
layout(local_size_x = 64) in;
#include "equirect.glsl"
#include "pem_common.glsl"

#define PROBE_BINDING 0
#include "probe_buffers.glsl"
layout(std430, binding = 4) writeonly buffer Out { float outv[]; };
layout(std430, binding = 5) readonly buffer Jobs { PemJob jobs[]; };
layout(std430, binding = 6) readonly buffer GroupJob { uint group_job[]; };
layout(push_constant) uniform Push { PemLevel0Params p; };

void main() {
  uint group = p.group_base + gl_WorkGroupID.x;
  PemJob job = jobs[group_job[group]];
  uint idx = (group - job.group_start) * 64u + gl_LocalInvocationID.x;
  if (idx >= job.out_w * job.out_h) return;
  uint bx = (job.out_x0 + idx % job.out_w) % p.base_w;
  uint by = job.out_y0 + idx / job.out_w;
  // The region: in_x0, in_y0, in_w, in_h in probe texels.
  uint rx0 = job.in_x0, rx1 = job.in_x0 + job.in_w, ry0 = job.in_y0, ry1 = job.in_y0 + job.in_h;
  vec3 sum = vec3(0.0);
  float omega_total = 0.0;
  for (uint py = by * p.factor; py < (by + 1u) * p.factor; ++py) {
    float omega = texel_solid_angle(py, p.probe_w, p.probe_h);
    omega_total += omega * float(p.factor);
    if (py < ry0 || py >= ry1) continue;
    vec3 row = vec3(0.0);
    uint xa = max(bx * p.factor, rx0), xb = min((bx + 1u) * p.factor, rx1);
    uint row_start = py * p.probe_w * 3u;
    uint buffer_index = row_start / p.floats_per_buffer;
    uint row_in_buffer = row_start - buffer_index * p.floats_per_buffer;
    for (uint px = xa; px < xb; ++px) row += probe_rgb_in(buffer_index, row_in_buffer + px * 3u);
    sum += row * omega;
  }
  vec3 v = sum / omega_total;
  uint o = job.out_offset + idx * 3u;
  outv[o] = v.r;
  outv[o + 1u] = v.g;
  outv[o + 2u] = v.b;
}
