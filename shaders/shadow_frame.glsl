// The light's frame of a shadow map: an orthographic box along the light's direction
// fitted to the scene; depth 0 at the side facing the light, 1 at the far side.
layout(push_constant) uniform Params {
  vec4 right;    // xyz axis, w: 1 / half width
  vec4 up;       // xyz axis, w: 1 / half height
  vec4 forward;  // xyz: from the light into the scene, w: 1 / depth range
  vec4 origin;   // xyz: centre of the box's near face
  uvec4 material;  // x: material index, y: 1 = alpha cut-outs cast no shadow
} params;

vec4 shadow_clip_position(vec3 position) {
  vec3 d = position - params.origin.xyz;
  return vec4(dot(d, params.right.xyz) * params.right.w, dot(d, params.up.xyz) * params.up.w,
              dot(d, params.forward.xyz) * params.forward.w, 1.0);
}
