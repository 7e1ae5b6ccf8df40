#version 450
#extension GL_GOOGLE_include_directive : require
// Shading without visibility: Σ_i PEM_i is the whole probe's PEM, so an unshadowed pixel
// needs one lookup in that stack at r' = normalize(n (1 - g) + r g), blended between the
// two levels around g. g = 1 looks the probe itself up (the mirror, exactly). Pixels that
// no geometry covers show the background.
layout(local_size_x = 8, local_size_y = 8) in;
#include "equirect.glsl"
#include "camera.glsl"

layout(std430, binding = 0) readonly buffer Position { vec4 position[]; };  // xyz, w coverage
layout(std430, binding = 1) readonly buffer Normal { vec4 normal[]; };
layout(std430, binding = 2) readonly buffer Albedo { vec4 albedo[]; };
layout(std430, binding = 3) readonly buffer LevelA { float level_a[]; };
layout(std430, binding = 4) readonly buffer LevelB { float level_b[]; };
layout(std430, binding = 5) readonly buffer Probe { float probe[]; };
layout(std430, binding = 6) writeonly buffer Frame { vec4 frame[]; };

layout(push_constant) uniform Params {
  vec4 eye;         // xyz camera position
  vec4 right;       // xyz camera right, w tan(yfov/2) * aspect
  vec4 up;          // xyz camera up, w tan(yfov/2)
  vec4 shading;     // x: glossiness g, y: blend t toward level B, zw: rotation (cos R, sin R)
  vec4 background;  // rgb colour; w: 0 probe, 1 transparent, 2 colour
  uvec4 size;       // frame width, height; probe width, height
  uvec4 levels;     // level A width, height; level B width, height
} params;

vec3 texel_of(uint which, uint x, uint y, uint w) {
  uint i = (y * w + x) * 3u;
  if (which == 0u) return vec3(level_a[i], level_a[i + 1u], level_a[i + 2u]);
  if (which == 1u) return vec3(level_b[i], level_b[i + 1u], level_b[i + 2u]);
  return vec3(probe[i], probe[i + 1u], probe[i + 2u]);
}

vec3 lookup(uint which, vec3 world_dir, uint w, uint h) {
  vec2 uv = direction_to_uv(world_to_probe(world_dir, params.shading.zw));
  Bilinear b = bilinear_taps(uv, w, h);
  vec3 top = mix(texel_of(which, b.x.x, b.y.x, w), texel_of(which, b.x.y, b.y.x, w), b.t.x);
  vec3 bottom = mix(texel_of(which, b.x.x, b.y.y, w), texel_of(which, b.x.y, b.y.y, w), b.t.x);
  return mix(top, bottom, b.t.y);
}

void main() {
  uvec2 pixel = gl_GlobalInvocationID.xy;
  if (pixel.x >= params.size.x || pixel.y >= params.size.y) return;
  uint i = pixel.y * params.size.x + pixel.x;
  vec4 p = position[i];
  if (p.w == 0.0) {
    vec3 bg = params.background.w == 2.0 ? params.background.rgb : vec3(0.0);
    if (params.background.w == 0.0) {
      vec3 forward = cross(params.up.xyz, params.right.xyz);
      bg = lookup(2u, camera_ray(pixel, params.size.xy, params.right, params.up, forward), params.size.z,
                  params.size.w);
    }
    frame[i] = vec4(bg, 0.0);
    return;
  }
  vec3 n = normalize(normal[i].xyz);
  vec3 view = normalize(p.xyz - params.eye.xyz);
  vec3 r = reflect(view, n);
  float g = params.shading.x;
  vec3 radiance;
  if (g >= 1.0) {
    radiance = lookup(2u, r, params.size.z, params.size.w);
  } else {
    vec3 rp = normalize(n * (1.0 - g) + r * g);
    vec3 a = lookup(0u, rp, params.levels.x, params.levels.y);
    vec3 b = params.shading.y > 0.0 ? lookup(1u, rp, params.levels.z, params.levels.w) : a;
    radiance = mix(a, b, params.shading.y);
  }
  frame[i] = vec4(albedo[i].rgb * radiance, 1.0);
}
