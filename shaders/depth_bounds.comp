#version 450
#extension GL_GOOGLE_include_directive : require
// One level of the shadow maps' depth pyramids (renderer/frame/depth_bounds.hpp). A
// receiver's filter compares it with the depths under its footprint along its own tilted
// plane, so a flat min/max bounds nothing on a tilted receiver; a plane per block, with
// the depths' deviations from it, bounds such receivers against the surface itself.
layout(local_size_x = 8, local_size_y = 8) in;
#include "depth_bounds_params.glsl"

layout(std430, binding = 0) readonly buffer Depths { float depths[]; };
layout(std430, binding = 1) buffer Bounds { DepthPlane bounds[]; };
layout(push_constant) uniform Push { DepthBoundsParams p; };

// Rounding in the planes' own arithmetic, added to every deviation.
float rounding(vec4 plane, float half_extent) {
  return 1e-6 * (1.0 + abs(plane.x) + (abs(plane.y) + abs(plane.z)) * half_extent);
}

// The first level: a least-squares plane through the block's covered texels (depth < 1;
// the empty far face would tilt it), then the deviations of every texel from it.
DepthPlane from_map(uint map, uvec2 block0, uvec2 block1, vec2 centre) {
  float n = 0.0, least = 1.0, greatest = 0.0;
  vec3 sum = vec3(0.0);     // u, v, d
  vec3 second = vec3(0.0);  // uu, uv, vv
  vec2 cross_terms = vec2(0.0);  // ud, vd
  for (uint y = block0.y; y < block1.y; ++y)
    for (uint x = block0.x; x < block1.x; ++x) {
      float d = depths[map * p.map_size * p.map_size + y * p.map_size + x];
      least = min(least, d);
      greatest = max(greatest, d);
      if (d >= 1.0) continue;
      vec2 t = vec2(x, y) - centre;
      n += 1.0;
      sum += vec3(t, d);
      second += vec3(t.x * t.x, t.x * t.y, t.y * t.y);
      cross_terms += t * d;
    }
  vec4 plane = vec4(1.0, 0.0, 0.0, least);
  if (n > 0.0) {
    vec3 mean = sum / n;
    float cuu = second.x / n - mean.x * mean.x, cuv = second.y / n - mean.x * mean.y, cvv = second.z / n - mean.y * mean.y;
    float cud = cross_terms.x / n - mean.x * mean.z, cvd = cross_terms.y / n - mean.y * mean.z;
    float det = cuu * cvv - cuv * cuv;
    vec2 b = det > 1e-6 * max(cuu * cvv, 1e-12) ? vec2(cvv * cud - cuv * cvd, cuu * cvd - cuv * cud) / det : vec2(0.0);
    plane.xyz = vec3(mean.z - dot(b, mean.xy), b);
  }
  float below = 0.0, above = 0.0;
  for (uint y = block0.y; y < block1.y; ++y)
    for (uint x = block0.x; x < block1.x; ++x) {
      float d = depths[map * p.map_size * p.map_size + y * p.map_size + x];
      float fit = plane.x + dot(plane.yz, vec2(x, y) - centre);
      below = max(below, fit - d);
      above = max(above, d - fit);
    }
  float r = rounding(plane, 0.5 * float(p.block));
  return DepthPlane(plane, vec4(below + r, above + r, greatest, 0.0));
}

// A level above: the mean of the blocks' planes, and the deviations widened by how far
// each block's plane leaves it over that block (linear: largest at a corner).
DepthPlane from_level(uint map, uvec2 id, vec2 centre) {
  uint half_block = p.block / 2u;
  vec4 plane = vec4(0.0);
  float count = 0.0;
  for (uint k = 0u; k < 4u; ++k) {
    uvec2 c = 2u * id + uvec2(k & 1u, k >> 1u);
    if (c.x >= p.source_size || c.y >= p.source_size) continue;
    DepthPlane child = bounds[map * p.pyramid_texels + p.source_offset + c.y * p.source_size + c.x];
    vec2 child_centre = vec2(c) * float(half_block) + 0.5 * float(half_block - 1u);
    plane.xyz += vec3(child.plane.x + dot(child.plane.yz, centre - child_centre), child.plane.yz);
    count += 1.0;
  }
  plane.xyz /= count;
  float below = 0.0, above = 0.0, least = 1.0, greatest = 0.0;
  for (uint k = 0u; k < 4u; ++k) {
    uvec2 c = 2u * id + uvec2(k & 1u, k >> 1u);
    if (c.x >= p.source_size || c.y >= p.source_size) continue;
    DepthPlane child = bounds[map * p.pyramid_texels + p.source_offset + c.y * p.source_size + c.x];
    vec2 child_centre = vec2(c) * float(half_block) + 0.5 * float(half_block - 1u);
    // parent - child over the child's block: at its centre, then out to its corners.
    float at_centre = plane.x + dot(plane.yz, child_centre - centre) - child.plane.x;
    float reach = dot(abs(plane.yz - child.plane.yz), vec2(0.5 * float(half_block - 1u)));
    below = max(below, at_centre + reach + child.spread.x);
    above = max(above, -at_centre + reach + child.spread.y);
    least = min(least, child.plane.w);
    greatest = max(greatest, child.spread.z);
  }
  plane.w = least;
  float r = rounding(plane, 0.5 * float(p.block));
  return DepthPlane(plane, vec4(below + r, above + r, greatest, 0.0));
}

void main() {
  uvec3 id = gl_GlobalInvocationID;
  if (id.x >= p.target_size || id.y >= p.target_size || id.z >= p.maps) return;
  vec2 centre = vec2(id.xy) * float(p.block) + 0.5 * float(p.block - 1u);
  DepthPlane t;
  if (p.from_map == 1u) {
    uvec2 block0 = id.xy * p.block, block1 = min(block0 + p.block, uvec2(p.map_size));
    t = from_map(id.z, block0, block1, centre);
  } else {
    t = from_level(id.z, id.xy, centre);
  }
  bounds[id.z * p.pyramid_texels + p.target_offset + id.y * p.target_size + id.x] = t;
}
