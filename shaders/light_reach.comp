#version 450
#extension GL_GOOGLE_include_directive : require
// Which lights can reach what the camera sees, per 8 x 8 tile and in all: a light reaches
// a pixel where the pixel's normal or mirror direction lies within the light's cone
// (light_cone.glsl), the two ends of every lookup direction r' = normalize(a n + b r),
// a, b >= 0. A light no pixel reaches gets no shadow map and no lookups; one no pixel of a
// tile reaches costs that tile no lookups (renderer/frame/light_culling.hpp).
layout(local_size_x = 8, local_size_y = 8) in;
#include "equirect.glsl"
#include "light_cone.glsl"
#include "light_reach_params.glsl"

layout(std430, binding = 0) readonly buffer Position { vec4 position[]; };
layout(std430, binding = 1) readonly buffer Normal { vec4 normal[]; };
layout(std430, binding = 2) readonly buffer Cones { LightCone cones[]; };
layout(std430, binding = 3) buffer Reached { uint reached[]; };
layout(std430, binding = 4) buffer Tiles { uint light_tiles[]; };

void main() {
  uvec2 local = gl_GlobalInvocationID.xy;
  uvec2 pixel = local + uvec2(0u, params.first_row);
  if (pixel.x >= params.frame_size.x || pixel.y >= params.frame_size.y) return;
  uint i = local.y * params.frame_size.x + local.x;
  vec4 p = position[i];
  if (p.w == 0.0) return;
  vec3 n = normalize(normal[i].xyz);
  vec3 r = reflect(normalize(p.xyz - params.eye.xyz), n);
  n = world_to_probe(n, params.rotation);
  r = world_to_probe(r, params.rotation);
  uint words = (params.light_count + 31u) / 32u;
  uint tile = (pixel.y / 8u) * ((params.frame_size.x + 7u) / 8u) + pixel.x / 8u;
  uint tile_words = light_tiles[1] + tile * words;  // light_tiles.glsl's layout
  for (uint w = 0u; w < words; ++w) {
    uint count = min(32u, params.light_count - 32u * w);
    // Only the lights no pixel of the tile has marked yet: the first pixels mark most.
    uint todo = ~light_tiles[tile_words + w] & (count == 32u ? ~0u : (1u << count) - 1u);
    uint bits = 0u;
    while (todo != 0u) {
      int k = findLSB(todo);
      todo &= todo - 1u;
      LightCone c = cones[32u * w + uint(k)];
      if (max(dot(n, c.toward_light), dot(r, c.toward_light)) > c.min_dot) bits |= 1u << uint(k);
    }
    if (bits == 0u) continue;
    atomicOr(light_tiles[tile_words + w], bits);
    if ((reached[w] | bits) != reached[w]) atomicOr(reached[w], bits);
  }
}
