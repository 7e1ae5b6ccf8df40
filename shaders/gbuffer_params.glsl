// The G-buffer pass's push constants, one set per draw, read by both stages;
// renderer/frame/gbuffer_params.hpp mirrors them.
struct GBufferParams {
  vec3 eye;
  uint material;  // index into the materials buffer
  vec3 right;
  float inv_tan_half_x;
  vec3 up;
  float inv_tan_half_y;
  vec3 forward;
  float near_distance;
  uint metallic_roughness;  // 1: the metallic-roughness model, 0: an override
};
layout(push_constant) uniform GBufferPush { GBufferParams params; };
