#version 450
#extension GL_GOOGLE_include_directive : require
// Shading with visibility: pixel = albedo x Σ_i VIS_i x PEM_i(r', g), with VIS_i from
// light i's shadow map (3x3 percentage-closer filter, normal-offset bias) and PEM_i the
// region's stack blended between the two levels around g. The mirror (g = 1) looks the
// probe itself up. Uncovered pixels show the background.
layout(local_size_x = 8, local_size_y = 8) in;
#include "camera.glsl"
#include "equirect.glsl"

layout(std430, binding = 0) readonly buffer Position { vec4 position[]; };
layout(std430, binding = 1) readonly buffer Normal { vec4 normal[]; };
layout(std430, binding = 2) readonly buffer Albedo { vec4 albedo[]; };
layout(std430, binding = 3) readonly buffer ShadowDepth { float shadow_depth[]; };
layout(std430, binding = 4) readonly buffer ShadowFrames { vec4 shadow_frame[]; };  // 4 per light
layout(std430, binding = 5) readonly buffer PemTexels { float pem[]; };
layout(std430, binding = 6) readonly buffer PemTable { uvec4 pem_table[]; };  // 4 per light
layout(std430, binding = 7) readonly buffer Probe { float probe[]; };
layout(std430, binding = 8) writeonly buffer Frame { vec4 frame[]; };

layout(push_constant) uniform Params {
  vec4 eye;
  vec4 right;       // camera right, w tan_half_x
  vec4 up;          // camera up, w tan_half_y
  vec4 shading;     // g, blend t, cos R, sin R
  vec4 background;  // rgb, w: 0 probe, 1 transparent, 2 colour
  uvec4 size;       // frame w, h; probe w, h
  uvec4 counts;     // lights, shadow map size
} params;

vec3 probe_texel(uint x, uint y) {
  uint i = (y * params.size.z + x) * 3u;
  return vec3(probe[i], probe[i + 1u], probe[i + 2u]);
}

vec3 probe_lookup(vec3 world_dir) {
  vec2 uv = direction_to_uv(world_to_probe(world_dir, params.shading.zw));
  Bilinear b = bilinear_taps(uv, params.size.z, params.size.w);
  vec3 top = mix(probe_texel(b.x.x, b.y.x), probe_texel(b.x.y, b.y.x), b.t.x);
  vec3 bottom = mix(probe_texel(b.x.x, b.y.y), probe_texel(b.x.y, b.y.y), b.t.x);
  return mix(top, bottom, b.t.y);
}

// level: (texel offset, width, height, -); footprint: (x0, y0, width, height). Zero outside.
vec3 pem_texel(uvec4 level, uvec4 fp, uint x, uint y) {
  if (y < fp.y || y >= fp.y + fp.w) return vec3(0.0);
  uint dx = (x + level.y - fp.x) % level.y;
  if (dx >= fp.z) return vec3(0.0);
  uint i = level.x + ((y - fp.y) * fp.z + dx) * 3u;
  return vec3(pem[i], pem[i + 1u], pem[i + 2u]);
}

vec3 pem_sample(uvec4 level, uvec4 fp, vec2 uv) {
  Bilinear b = bilinear_taps(uv, level.y, level.z);
  vec3 top = mix(pem_texel(level, fp, b.x.x, b.y.x), pem_texel(level, fp, b.x.y, b.y.x), b.t.x);
  vec3 bottom = mix(pem_texel(level, fp, b.x.x, b.y.y), pem_texel(level, fp, b.x.y, b.y.y), b.t.x);
  return mix(top, bottom, b.t.y);
}

float visibility(uint light, vec3 p, vec3 n) {
  vec4 r = shadow_frame[light * 4u], u = shadow_frame[light * 4u + 1u];
  vec4 f = shadow_frame[light * 4u + 2u], o = shadow_frame[light * 4u + 3u];
  uint size = params.counts.y;
  // Offset along the normal by about two shadow texels: no acne, and at every scene scale.
  float texel_world = 2.0 / (r.w * float(size));
  vec3 q = p + n * (2.0 * texel_world);
  vec3 d = q - o.xyz;
  vec2 s = vec2(dot(d, r.xyz) * r.w, dot(d, u.xyz) * u.w);
  float depth = dot(d, f.xyz) * f.w;
  vec2 texel = (vec2(s.x, s.y) * 0.5 + 0.5) * float(size) - 0.5;
  float lit = 0.0;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      ivec2 t = clamp(ivec2(floor(texel + 0.5)) + ivec2(dx, dy), ivec2(0), ivec2(int(size) - 1));
      float blocker = shadow_depth[light * size * size + uint(t.y) * size + uint(t.x)];
      lit += depth <= blocker + 1e-5 ? 1.0 : 0.0;
    }
  return lit / 9.0;
}

void main() {
  uvec2 pixel = gl_GlobalInvocationID.xy;
  if (pixel.x >= params.size.x || pixel.y >= params.size.y) return;
  uint i = pixel.y * params.size.x + pixel.x;
  vec4 p = position[i];
  if (p.w == 0.0) {
    vec3 bg = params.background.w == 2.0 ? params.background.rgb : vec3(0.0);
    if (params.background.w == 0.0)
      bg = probe_lookup(camera_ray(pixel, params.size.xy, params.right, params.up, cross(params.up.xyz, params.right.xyz)));
    frame[i] = vec4(bg, 0.0);
    return;
  }
  vec3 n = normalize(normal[i].xyz);
  vec3 r = reflect(normalize(p.xyz - params.eye.xyz), n);
  float g = params.shading.x;
  if (g >= 1.0) {
    frame[i] = vec4(albedo[i].rgb * probe_lookup(r), 1.0);
    return;
  }
  vec2 uv = direction_to_uv(world_to_probe(normalize(n * (1.0 - g) + r * g), params.shading.zw));
  vec3 sum = vec3(0.0);
  for (uint light = 0u; light < params.counts.x; ++light) {
    float vis = visibility(light, p.xyz, n);
    if (vis == 0.0) continue;
    uvec4 la = pem_table[light * 4u], fa = pem_table[light * 4u + 1u];
    uvec4 lb = pem_table[light * 4u + 2u], fb = pem_table[light * 4u + 3u];
    vec3 a = pem_sample(la, fa, uv);
    vec3 b = params.shading.y > 0.0 ? pem_sample(lb, fb, uv) : a;
    sum += vis * mix(a, b, params.shading.y);
  }
  frame[i] = vec4(albedo[i].rgb * sum, 1.0);
}
