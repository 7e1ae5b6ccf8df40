// The shadow pass's push constants, one set per light and draw, read by both stages;
// renderer/frame/shadow_params.hpp mirrors them.
struct ShadowParams {
  vec3 right;  // the map's axes
  float inv_half_width;
  vec3 up;
  float inv_half_height;
  vec3 forward;  // from the light into the scene
  float inv_depth_range;
  vec3 origin;    // the centre of the box's near face
  uint material;  // index into the materials buffer
  uint metallic_roughness;  // 1: the metallic-roughness model, whose alpha cut-outs cast no shadow
};
layout(push_constant) uniform ShadowPush { ShadowParams params; };
