// The light-reach pass's push constants; renderer/frame/light_reach_params.hpp mirrors them.
struct LightReachParams {
  vec4 eye;
  vec2 rotation;  // cos R, sin R of the probe's rotation
  uvec2 frame_size;
  uint light_count;
  uint first_row;  // the frame row where this dispatch's band of G-buffer copies starts
};
layout(push_constant) uniform LightReachPush { LightReachParams params; };
