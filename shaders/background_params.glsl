// The background pass's push constants; renderer/frame/background_params.hpp mirrors them.
struct BackgroundParams {
  vec4 right;    // xyz: camera right, w: tan(yfov/2) * aspect
  vec4 up;       // xyz: camera up, w: tan(yfov/2)
  vec3 forward;  // the view direction
  uint floats_per_probe_buffer;
  uvec2 frame_size;
  uvec2 probe_size;
  vec2 rotation;  // cos R, sin R of the probe's rotation
  uint first_row;  // the frame row this dispatch's band of the frame starts at
};
layout(push_constant) uniform BackgroundPush { BackgroundParams params; };
