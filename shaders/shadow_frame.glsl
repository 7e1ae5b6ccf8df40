// The light's frame of a shadow map: an orthographic box along the light's direction
// fitted to the scene; depth 0 at the side facing the light, 1 at the far side.
#include "shadow_params.glsl"

vec4 shadow_clip_position(vec3 position) {
  vec3 d = position - params.origin;
  return vec4(dot(d, params.right) * params.inv_half_width, dot(d, params.up) * params.inv_half_height,
              dot(d, params.forward) * params.inv_depth_range, 1.0);
}
