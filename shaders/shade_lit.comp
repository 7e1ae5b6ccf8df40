#version 450
#extension GL_GOOGLE_include_directive : require
// Shading with visibility: each term is Σ_i VIS_i x PEM_i(r', g), VIS_i from light i's
// shadow map (a soft, radiance-weighted percentage-closer filter), PEM_i the region's stack
// blended between the two built levels around g.
// Mode 0, glTF metallic-roughness (shaders/material_model.glsl): baseColor (1 - metallic)
//   D(n.v) x the g = 0 term around n, plus (F0 A + B) x the term at g(roughness) around r', plus
//   emission; unlit materials show their base colour.
// Mode 1, the overrides: albedo x the term at one uniform g; g = 1 is the mirror, the
//   probe itself looked up in r, unshadowed.
// Uncovered pixels show the background.
layout(local_size_x = 8, local_size_y = 8) in;
#include "camera.glsl"
#include "equirect.glsl"
#include "light_frame.glsl"
#include "pem_level_entry.glsl"
#include "depth_bounds_params.glsl"

layout(std430, binding = 0) readonly buffer Position { vec4 position[]; };
layout(std430, binding = 1) readonly buffer Normal { vec4 normal[]; };
layout(std430, binding = 2) readonly buffer Albedo { vec4 albedo[]; };
layout(std430, binding = 3) readonly buffer Surface { vec4 surface[]; };  // metallic, roughness, unlit
layout(std430, binding = 4) readonly buffer Emission { vec4 emission[]; };
layout(std430, binding = 5) readonly buffer Face { vec4 face[]; };  // the triangle's normal
layout(std430, binding = 6) readonly buffer ShadowDepth { float shadow_depth[]; };
// lit_shading_pass.cpp makes them all.
layout(std430, binding = 7) readonly buffer ShadowFrames {
  DepthBoundsLayout depth_bounds;
  LightFrame light_frames[];
};
layout(std430, binding = 8) readonly buffer PemTexels { float pem[]; };
// Per light, per built level.
layout(std430, binding = 9) readonly buffer PemTable { PemLevelEntry pem_table[]; };
layout(std430, binding = 10) readonly buffer LevelVariance { float level_variance[]; };  // per built level
layout(std430, binding = 11) buffer Frame { vec4 frame[]; };
#define PROBE_BINDING 12
#include "probe_buffers.glsl"
// VIS_i traced per pixel and light (pixel-major, the whole frame), used where flags has traced.
layout(std430, binding = 16) readonly buffer TracedVisibility { float traced_visibility[]; };
// The depth pyramids of this dispatch's maps (renderer/frame/depth_bounds.hpp).
layout(std430, binding = 17) readonly buffer DepthBounds { DepthPlane bounds[]; };
#define SPLIT_SUM_BINDING 18
#include "material_model.glsl"

#include "shade_lit_params.glsl"
#define LIGHT_TILES_BINDING 19
#include "light_tiles.glsl"

vec3 probe_texel(uint x, uint y) { return probe_rgb(x, y, params.probe_size.x, params.floats_per_probe_buffer); }

vec3 probe_lookup(vec3 world_dir) {
  vec2 uv = direction_to_uv(world_to_probe(world_dir, params.rotation));
  Bilinear b = bilinear_taps(uv, params.probe_size.x, params.probe_size.y);
  vec3 top = mix(probe_texel(b.x.x, b.y.x), probe_texel(b.x.y, b.y.x), b.t.x);
  vec3 bottom = mix(probe_texel(b.x.x, b.y.y), probe_texel(b.x.y, b.y.y), b.t.x);
  return mix(top, bottom, b.t.y);
}

// Zero outside the level's footprint.
vec3 pem_texel(PemLevelEntry level, uint x, uint y) {
  if (y < level.footprint_y0 || y >= level.footprint_y0 + level.footprint_height) return vec3(0.0);
  uint dx = (x - level.footprint_x0) & (level.width - 1u);  // level widths are powers of two
  if (dx >= level.footprint_width) return vec3(0.0);
  uint i = level.texel_offset + ((y - level.footprint_y0) * level.footprint_width + dx) * 3u;
  return vec3(pem[i], pem[i + 1u], pem[i + 2u]);
}

// Where a lookup at uv reads one level: bilinear between texel centres; past a polar row's
// centres the lookup blends toward the row's mean, reached at the pole, where the azimuth
// means nothing (pem_level_sample). The same for every light (their stacks share the
// levels' sizes), so it is found once per pixel.
struct LevelTaps {
  uint level_index;
  Bilinear b;
  float pole_t;    // weight of the polar row's mean
  bool top_pole;   // the top row's mean, else the bottom's
};

LevelTaps level_taps(uint level_index, vec2 uv) {
  PemLevelEntry level = pem_table[level_index];
  LevelTaps t;
  t.level_index = level_index;
  t.b = bilinear_taps(uv, level.width, level.height);
  float fy = uv.y * float(level.height) - 0.5;
  float past = max(-fy, fy - float(level.height - 1u));
  t.top_pole = fy < 0.0;
  t.pole_t = past > 0.0 && level.pole_blend != 0u ? min(2.0 * past, 1.0) : 0.0;
  return t;
}

vec3 pem_sample(uint light, LevelTaps t) {
  PemLevelEntry level = pem_table[light * params.built_levels + t.level_index];
  Bilinear b = t.b;
  vec3 top = mix(pem_texel(level, b.x.x, b.y.x), pem_texel(level, b.x.y, b.y.x), b.t.x);
  vec3 bottom = mix(pem_texel(level, b.x.x, b.y.y), pem_texel(level, b.x.y, b.y.y), b.t.x);
  vec3 v = mix(top, bottom, b.t.y);
  return t.pole_t > 0.0 ? mix(v, t.top_pole ? level.top_mean : level.bottom_mean, t.pole_t) : v;
}

// The two built levels around g and the upper one's weight: pem_blend of
// renderer/pem/pem_levels.cpp (L2-optimal for a point source between Gaussian blurs).
struct Blend {
  uint lower, upper;
  float t;
};

Blend blend_for(float glossiness) {
  uint n = params.built_levels;
  float g = clamp(glossiness, 0.0, 1.0);
  float v = (1.0 - g) / (3.0 - 2.0 * g);
  if (v <= level_variance[0]) return Blend(0u, 0u, 0.0);
  if (v >= level_variance[n - 1u]) return Blend(n - 1u, n - 1u, 0.0);
  for (uint k = 0u; k + 1u < n; ++k) {
    float va = level_variance[k], vb = level_variance[k + 1u];
    if (v == vb) return Blend(k + 1u, k + 1u, 0.0);
    if (v < vb) {
      float aa = 0.5 / va, bb = 0.5 / vb, ab = 1.0 / (va + vb);
      float t = (aa - ab - 1.0 / (va + v) + 1.0 / (vb + v)) / (aa + bb - 2.0 * ab);
      return Blend(k, k + 1u, clamp(t, 0.0, 1.0));
    }
  }
  return Blend(n - 1u, n - 1u, 0.0);
}

// A blend's two levels, read at one uv; where the lower one is the mirror level and g < 1,
// it is read through a cloud of taps around the axis instead (pem_mirror_cloud_sample of
// renderer/pem/pem_stack.cpp): a Gaussian of per-axis deviation sqrt(min(v(g), (pi/H)^2)),
// the lobe itself on the mirror's bilinear reconstruction, without the next level's tails.
const uint kCloudTaps = 16u;  // kPemCloudTaps

struct BlendTaps {
  LevelTaps lower, upper;
  float t;
  bool cloud;
  // The cloud's axis (probe space), frame and per-axis deviation. Its taps are found again
  // for each light that needs them: kept per pixel they would hold 16 LevelTaps in private
  // memory for every pixel, which costs far more than the lights that read them.
  vec3 r, e1, e2;
  float sigma;
  // The texels the cloud reads: columns x0 .. x0 + width - 1 (wrapping), rows y0 .. y1. A
  // light whose footprint misses them adds nothing, which spares most lights the taps.
  uint cloud_x0, cloud_width, cloud_y0, cloud_y1;
};

// Tap i of n of a 2D Gaussian of unit variance per axis: a golden-angle spiral with radii at
// the Rayleigh quantiles, turned by `turn`. The outermost of n lies at sqrt(2 ln 2n).
vec2 gaussian_tap(uint i, uint n, float turn) {
  float radius = sqrt(-2.0 * log(1.0 - (float(i) + 0.5) / float(n)));
  float a = float(i) * 2.39996323 + turn;
  return radius * vec2(cos(a), sin(a));
}

// pem_cloud_tap: the same spiral, unturned.
LevelTaps cloud_tap(BlendTaps bt, uint i) {
  vec2 t = bt.sigma * gaussian_tap(i, kCloudTaps, 0.0);
  return level_taps(bt.lower.level_index, direction_to_uv(normalize(bt.r + bt.e1 * t.x + bt.e2 * t.y)));
}

BlendTaps lookup_taps(float glossiness, vec3 world_axis) {
  Blend b = blend_for(glossiness);
  BlendTaps bt;
  bt.r = world_to_probe(world_axis, params.rotation);
  vec2 uv = direction_to_uv(bt.r);
  bt.lower = level_taps(b.lower, uv);
  bt.upper = b.t > 0.0 ? level_taps(b.upper, uv) : bt.lower;
  bt.t = b.t;
  float g = clamp(glossiness, 0.0, 1.0);
  float v = (1.0 - g) / (3.0 - 2.0 * g);
  // level_variance of the mirror level is (pi/H)^2, the cloud's widest.
  bt.sigma = sqrt(clamp(v, 0.0, level_variance[b.lower]));
  bt.cloud = g < 1.0 && pem_table[b.lower].pole_blend == 0u && bt.sigma > 0.0;
  if (!bt.cloud) return bt;
  // Any frame around r: the taps are isotropic up to the spiral's turn.
  vec3 helper = abs(bt.r.y) < 0.9 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
  bt.e1 = normalize(cross(helper, bt.r));
  bt.e2 = cross(bt.r, bt.e1);
  // Columns as signed offsets from the centre's, so the box survives the seam.
  int w = int(pem_table[b.lower].width), cx = int(bt.lower.b.x.x);
  int lo = 0, hi = 0;
  uint y0 = bt.lower.b.y.x, y1 = bt.lower.b.y.y;
  for (uint i = 0u; i < kCloudTaps; ++i) {
    Bilinear t = cloud_tap(bt, i).b;
    for (uint k = 0u; k < 2u; ++k) {
      int d = (int(t.x[k]) - cx + w + w / 2) % w - w / 2;
      lo = min(lo, d);
      hi = max(hi, d);
    }
    y0 = min(y0, t.y.x);
    y1 = max(y1, t.y.y);
  }
  bt.cloud_x0 = uint((cx + lo + w) % w);
  bt.cloud_width = uint(hi - lo + 1);
  bt.cloud_y0 = y0;
  bt.cloud_y1 = y1;
  return bt;
}

vec3 blended_sample(uint light, BlendTaps b) {
  vec3 a = vec3(0.0);
  if (b.cloud) {
    PemLevelEntry level = pem_table[light * params.built_levels + b.lower.level_index];
    uint start = (b.cloud_x0 - level.footprint_x0) & (level.width - 1u);
    bool rows = b.cloud_y1 >= level.footprint_y0 && b.cloud_y0 < level.footprint_y0 + level.footprint_height;
    bool columns = start < level.footprint_width || start + b.cloud_width > level.width;
    if (rows && columns) {
      for (uint i = 0u; i < kCloudTaps; ++i) a += pem_sample(light, cloud_tap(b, i));
      a /= float(kCloudTaps);
    }
  } else {
    a = pem_sample(light, b.lower);
  }
  return b.t > 0.0 ? mix(a, pem_sample(light, b.upper), b.t) : a;
}

// The blocker search: 12 taps, the outermost at sqrt(2 ln 24).
const uint kSearchTaps = 12u;
const float kOuterSearchTap = 2.5208;
// The widest search, in shadow-map texels; the filter's Gaussian is at most this over
// kOuterSearchTap wide (sigma, texels).
const float kMaxPenumbraTexels = 32.0;
const float kMaxFilterSigma = kMaxPenumbraTexels / kOuterSearchTap;
// The filter: as many taps as keep neighbours about 1.5 texels apart over the Gaussian's
// disc of radius 2 sigma (pi (2 sigma / 1.5)^2 = 5.585 sigma^2), between 8 and 32; the
// outermost of 32 at sqrt(2 ln 64). Even a narrow penumbra keeps 8: each tap also stands
// for a direction of the region, whose cosine weighs it (a 2x2 filter there lost that).
const uint kMinFilterTaps = 8u;
const uint kMaxFilterTaps = 32u;
const float kOuterFilterTap = 2.8841;
const float kFilterTurn = 1.3;  // the filter's spiral against the search's

// Each pixel and light turns both spirals by its own angle (interleaved gradient noise,
// decorrelated across lights by the golden ratio). Under one fixed pattern a blocker
// narrower than the taps' spacing shows as a copy per tap; turned, the copies become a
// fine noise that neighbouring pixels and the other lights average away.
float tap_turn(uvec2 pixel, uint light) {
  float ign = fract(52.9829189 * fract(dot(vec2(pixel), vec2(0.06711056, 0.00583715))));
  return 6.2831853 * fract(ign + 0.61803399 * float(light));
}


struct ShadowLookup {
  uint base;      // first depth of the light's map
  int size;
  vec2 s;         // the receiver in map texels (texel centres at integers)
  float z;        // its world distance from the map's near face
  vec2 slope;     // receiver-plane depth change per texel
  float range;    // world depth of the map's [0, 1]
  float bias;     // world
  bool behind;    // the light's centre is behind the receiver's plane
};

// The blocker depth (world) at texel offset o, and the receiver plane's depth there: the
// comparison extrapolates the receiver to the tap's texel centre, so a flat receiver
// never shadows itself at any filter width and no offset moves the shadow.
// A light behind the plane reaches the receiver only through the part of its region above
// the plane, which only geometry above the plane can block: seen from behind, farther than
// the plane and nearer than the receiver. What is nearer than the plane is the receiver's
// own side, which blocks none of that part; what it hides the map cannot tell, so lit.
bool tap_lit(ShadowLookup q, vec2 o, out float blocker) {
  ivec2 t = clamp(ivec2(floor(q.s + o + 0.5)), ivec2(0), ivec2(q.size - 1));
  blocker = shadow_depth[q.base + uint(t.y * q.size + t.x)] * q.range;
  float plane = q.z + dot(q.slope, vec2(t) - q.s);
  if (q.behind) return blocker <= plane + q.bias || blocker >= q.z - q.bias;
  return plane <= blocker + q.bias;
}

// Whether one pyramid texel (block centre `centre`) decides every tap over the map texels
// [r0, r1]: 1 all lit, 0 all shadowed, -1 neither. The receiver's plane and the block's are
// both linear there, so their extremes sit at the rectangle's corners.
float block_decision(ShadowLookup q, DepthPlane b, vec2 centre, vec2 r0, vec2 r1, float slack) {
  vec2 mid = 0.5 * (r0 + r1), half_extent = 0.5 * (r1 - r0);
  float receiver = q.z + dot(q.slope, mid - q.s);
  float receiver_reach = dot(abs(q.slope), half_extent);
  // The receiver's depth minus the block's plane (world units).
  float gap = receiver - q.range * (b.plane.x + dot(b.plane.yz, mid - centre));
  float gap_reach = dot(abs(q.slope - q.range * b.plane.yz), half_extent);
  float lit = q.bias - slack, shadowed = q.bias + slack;
  if (gap + gap_reach + q.range * b.spread.x <= lit || receiver + receiver_reach <= q.range * b.plane.w + lit) return 1.0;
  if (gap - gap_reach - q.range * b.spread.y > shadowed || receiver - receiver_reach > q.range * b.spread.z + shadowed)
    return 0.0;
  return -1.0;
}

// 1 or 0 where the depth pyramid decides every tap within `reach` texels of the receiver
// alike, -1 where the taps must decide: one to four texels of the lowest level whose
// texels are at least the footprint's width.
float decided_visibility(ShadowLookup q, uint light, float reach) {
  if (depth_bounds.levels == 0u) return -1.0;
  ivec2 last = ivec2(q.size - 1);
  ivec2 lo = clamp(ivec2(floor(q.s - reach + 0.5)), ivec2(0), last);
  ivec2 hi = clamp(ivec2(floor(q.s + reach + 0.5)), ivec2(0), last);
  // Rounding in the taps' own sums must not flip a decision.
  float slack = 1e-5 * (q.range + abs(q.z) + dot(abs(q.slope), vec2(hi - lo) + 1.0)) + 1e-6 * dot(abs(q.slope), abs(q.s));
  int extent = max(hi.x - lo.x, hi.y - lo.y);
  uint k = clamp(extent <= 1 ? 1u : uint(findMSB(extent - 1)) + 1u, depth_bounds.first_level, depth_bounds.levels);
  uvec4 level = depth_bounds.level[k];
  uvec2 t0 = uvec2(lo) >> k, t1 = uvec2(hi) >> k;
  uint base = (light - params.first_light) * depth_bounds.pyramid_texels + level.x;
  float block = float(1u << k);
  float decided = -1.0;
  for (uint y = t0.y; y <= t1.y; ++y)
    for (uint x = t0.x; x <= t1.x; ++x) {
      vec2 b0 = vec2(x, y) * block;
      vec2 r0 = max(vec2(lo), b0), r1 = min(vec2(hi), b0 + block - 1.0);
      float d = block_decision(q, bounds[base + y * level.y + x], b0 + 0.5 * (block - 1.0), r0, r1, slack);
      if (d < 0.0 || (decided >= 0.0 && d != decided)) return -1.0;
      decided = d;
    }
  return decided;
}

// The 2x2 bilinear percentage-closer filter at the receiver.
float bilinear_visibility(ShadowLookup q) {
  vec2 base = floor(q.s);
  vec2 w = q.s - base;
  float lit = 0.0, blocker;
  for (int k = 0; k < 4; ++k) {
    vec2 c = vec2(k & 1, k >> 1);
    float wk = (c.x == 1.0 ? w.x : 1.0 - w.x) * (c.y == 1.0 ? w.y : 1.0 - w.y);
    lit += tap_lit(q, base + c - q.s, blocker) ? wk : 0.0;
  }
  return lit;
}

// VIS_i: the fraction of the light's region seen from p, as a percentage-closer filter
// whose width follows the region's radiance-weighted spread and the blocker's distance
// (PCSS). A region without spread (one texel) casts a hard shadow, filtered 2x2.
// n: the triangle's normal; shading: the shading normal, whose cosine weights the taps.
// x: for the diffuse term, without the directions below the triangle's plane (rays there
// enter the surface); y: for the specular term, whose lobe has its own part above the
// plane (lobe_above_surface). The two differ only for lights behind the plane.
vec2 visibility(uint light, uvec2 pixel, vec3 p, vec3 n, vec3 shading) {
  LightFrame lf = light_frames[light];
  vec3 r = lf.right, u = lf.up, f = lf.forward;
  ShadowLookup q;
  q.size = int(params.shadow_map_size);
  q.base = (light - params.first_light) * params.shadow_map_size * params.shadow_map_size;
  vec2 texel = 2.0 / (vec2(lf.inv_half_width, lf.inv_half_height) * float(q.size));  // world size of a texel
  // One texel off the surface along its own normal clears the creases between triangles,
  // where the tangent plane of one facet cuts through its neighbour.
  vec3 d = p + n * max(texel.x, texel.y) - lf.origin;
  q.s = (vec2(dot(d, r) * lf.inv_half_width, dot(d, u) * lf.inv_half_height) * 0.5 + 0.5) * float(q.size) - 0.5;
  q.z = dot(d, f);
  q.range = 1.0 / lf.inv_depth_range;
  float nf = dot(n, f);
  q.behind = nf > 0.0;
  // A tap direction -f + a.x r + a.y u below the triangle's plane enters the surface.
  vec3 face_frame = vec3(-nf, dot(n, r), dot(n, u));
  nf = abs(nf) < 0.05 ? (q.behind ? 0.05 : -0.05) : nf;
  q.slope = -face_frame.yz / nf * texel;
  q.bias = 1e-5 * q.range + 0.1 * max(texel.x, texel.y) + 0.05 * (abs(q.slope.x) + abs(q.slope.y));
  float sigma = lf.spread * 0.70710678;  // per axis
  if (sigma == 0.0) {
    float hard = bilinear_visibility(q);
    return vec2(q.behind ? 0.0 : hard, hard);
  }
  // Blockers can be anywhere between p and the near face: search the widest footprint.
  float world_texel = max(texel.x, texel.y);
  float search = min(tan(min(kOuterSearchTap * sigma, 1.4)) * q.z / world_texel, kMaxPenumbraTexels);
  // The filter's taps reach no farther than its widest width (blockers at the map's near
  // face) or the search.
  float filter_reach = kOuterFilterTap * min(tan(min(sigma, 1.4)) * abs(q.z) / world_texel, kMaxFilterSigma);
  float decided = q.behind ? -1.0 : decided_visibility(q, light, max(abs(search), filter_reach));
  if (decided >= 0.0) return vec2(decided);
  float turn = tap_turn(pixel, light);
  float sum = 0.0, count = 0.0, blocker;
  for (uint i = 0u; i < kSearchTaps; ++i)
    if (!tap_lit(q, gaussian_tap(i, kSearchTaps, turn) * (search / kOuterSearchTap), blocker)) {
      sum += blocker;
      count += 1.0;
    }
  // Without blockers a light is lit; one behind still loses its taps below the plane.
  if (count == 0.0 && !q.behind) return vec2(1.0);
  float distance = count > 0.0 ? max(q.z - sum / count, 0.0) : 0.0;
  float width = min(tan(min(sigma, 1.4)) * distance / world_texel, kMaxFilterSigma);
  uint taps = clamp(uint(ceil(5.585 * width * width)), kMinFilterTaps, kMaxFilterTaps);
  // Each tap stands for a direction of the region (the same Gaussian in angle); weighting
  // it by the receiver's cosine makes VIS the cosine- and radiance-weighted visible fraction
  // that PEM_i's own cosine weighting asks for. The tap's direction is -f + tan(a.x) r +
  // tan(a.y) u, normalised.
  float along = -dot(shading, f), across_r = dot(shading, r), across_u = dot(shading, u);
  float lit = 0.0, lit_above = 0.0, total = 0.0;
  for (uint i = 0u; i < taps; ++i) {
    vec2 t = gaussian_tap(i, taps, turn + kFilterTurn);
    vec2 a = tan(clamp(sigma * t, -1.4, 1.4));
    float w = max((along + a.x * across_r + a.y * across_u) * inversesqrt(1.0 + dot(a, a)), 0.0);
    total += w;
    bool above = !q.behind || face_frame.x + a.x * face_frame.y + a.y * face_frame.z > 0.0;
    float tap = tap_lit(q, t * width, blocker) ? w : 0.0;
    lit += tap;
    lit_above += above ? tap : 0.0;
  }
  vec2 vis = total > 0.0 ? vec2(lit_above, lit) / total : vec2(0.0);
  return count == 0.0 ? vec2(vis.x, 1.0) : vis;
}

// VIS_i from the traced buffer where the dispatch has one, else from the light's map.
vec2 light_visibility(uint light, uvec2 pixel, uint frame_pixel, vec3 p, vec3 n, vec3 shading) {
  if ((params.flags & 2u) != 0u) return vec2(traced_visibility[frame_pixel * params.light_count + light]);
  return visibility(light, pixel, p, n, shading);
}

// The part of a specular lobe (axis r', per-axis variance v(g)) above the triangle's plane:
// rays below it enter the surface, which no shadow map sees (the receiver's own plane is
// excluded from its depth test) and the region's VIS averages away. Φ(θ / σ) for a Gaussian
// lobe whose axis is θ above the plane, in the logistic form of Φ (within 0.01).
float lobe_above_surface(vec3 face_normal, vec3 axis, float variance) {
  float sigma = max(sqrt(variance), 1e-4);
  float elevation = asin(clamp(dot(face_normal, axis), -1.0, 1.0));
  return 1.0 / (1.0 + exp(-1.702 * elevation / sigma));
}

void main() {
  uvec2 local = gl_GlobalInvocationID.xy;
  uvec2 pixel = local + uvec2(0u, params.first_row);
  if (pixel.x >= params.frame_size.x || pixel.y >= params.frame_size.y) return;
  uint i = local.y * params.frame_size.x + local.x;        // in this band's buffers
  uint frame_pixel = pixel.y * params.frame_size.x + pixel.x;
  vec4 p = position[i];
  bool adding = (params.flags & 1u) != 0u;
  if (adding && (p.w == 0.0 || surface[i].z != 0.0 || (params.mode == 1u && params.glossiness >= 1.0))) return;
  if (p.w == 0.0) {
    vec3 bg = params.background_mode == 2u ? params.background : vec3(0.0);
    if (params.background_mode == 0u)
      bg = probe_lookup(camera_ray(pixel, params.frame_size, params.right, params.up, cross(params.up.xyz, params.right.xyz)));
    frame[i] = vec4(bg, 0.0);
    return;
  }
  vec3 n = normalize(normal[i].xyz);
  vec3 face_normal = face[i].xyz;
  vec3 view = normalize(params.eye.xyz - p.xyz);
  vec3 r = reflect(-view, n);
  vec3 base = albedo[i].rgb;
  uint first = params.first_light, end = params.first_light + params.batch_lights;

  if (params.mode == 1u) {
    float g = params.glossiness;
    if (g >= 1.0) {
      frame[i] = vec4(base * probe_lookup(r), 1.0);
      return;
    }
    vec3 sum = vec3(0.0);
    if (first < end) {
      vec3 axis = normalize(n * (1.0 - g) + r * g);
      BlendTaps b = lookup_taps(g, axis);
      TileMask tiles = tile_mask();
      for (uint light = first; light < end; ++light) {
        if (!tile_needs(tiles, light)) continue;
        vec3 pem_term = blended_sample(light, b);
        // A region that adds nothing here needs no visibility.
        if (all(equal(pem_term, vec3(0.0)))) continue;
        sum += light_visibility(light, pixel, frame_pixel, p.xyz, face_normal, n).x * pem_term;
      }
    }
    frame[i] = adding ? frame[i] + vec4(base * sum, 0.0) : vec4(base * sum, 1.0);
    return;
  }

  vec4 s = surface[i];
  if (s.z != 0.0) {
    frame[i] = vec4(base, 1.0);
    return;
  }
  float metallic = s.x, roughness = s.y;
  vec3 diffuse_weight = base * ((1.0 - metallic) * diffuse_under_fresnel(dot(n, view)));
  vec2 ab = specular_albedo_terms(roughness, dot(n, view));
  vec3 specular_weight = max(mix(vec3(kDielectricF0), base, metallic) * ab.x + ab.y, vec3(0.0));
  float g = glossiness_from_roughness(roughness);
  bool diffuse_on = any(greaterThan(diffuse_weight, vec3(0.0)));
  vec3 axis = normalize(n * (1.0 - g) + r * g);
  vec3 diffuse = vec3(0.0), glossy = vec3(0.0);
  if (first < end) {
    BlendTaps lambert = lookup_taps(0.0, n);
    BlendTaps specular = lookup_taps(g, axis);
    TileMask tiles = tile_mask();
    for (uint light = first; light < end; ++light) {
      if (!tile_needs(tiles, light)) continue;
      vec3 d = diffuse_on ? blended_sample(light, lambert) : vec3(0.0);
      vec3 s_term = blended_sample(light, specular);
      // A region that adds nothing here needs no visibility.
      if (all(equal(d, vec3(0.0))) && all(equal(s_term, vec3(0.0)))) continue;
      vec2 vis = light_visibility(light, pixel, frame_pixel, p.xyz, face_normal, n);
      diffuse += vis.x * d;
      glossy += vis.y * s_term;
    }
  }
  float above = lobe_above_surface(face_normal, axis, (1.0 - g) / (3.0 - 2.0 * g));
  vec3 lit = diffuse_weight * diffuse + specular_weight * above * glossy;
  frame[i] = adding ? frame[i] + vec4(lit, 0.0) : vec4(lit + emission[i].rgb, 1.0);
}
