// The shading pass's push constants; renderer/frame/shade_lit_params.hpp mirrors them.
struct ShadeLitParams {
  vec4 eye;
  vec4 right;  // camera right, w tan_half_x
  vec4 up;     // camera up, w tan_half_y
  vec3 background;       // the colour where background_mode is 2
  uint background_mode;  // 0 probe, 1 transparent, 2 colour
  vec2 rotation;         // cos R, sin R of the probe's rotation
  float glossiness;      // the uniform g of mode 1
  uint floats_per_probe_buffer;
  uvec2 frame_size;
  uvec2 probe_size;
  uint light_count;
  uint shadow_map_size;
  uint built_levels;
  uint mode;  // 0 glTF metallic-roughness, 1 the overrides
  // The lights whose maps this dispatch has (first_light, batch_lights): maps come in
  // buffers that fit the device's storage range. flags bit 0 (adding): add to the frame
  // the earlier dispatches wrote; bit 1 (traced): VIS from the traced buffer, no maps.
  // first_row: the frame row where this dispatch's band of G-buffer and frame buffers
  // starts (frames are shaded in bands of rows that fit the storage range).
  uint first_light;
  uint batch_lights;
  uint flags;
  uint first_row;
};
layout(push_constant) uniform ShadeLitPush { ShadeLitParams params; };
