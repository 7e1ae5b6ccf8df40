// The ray through the centre of a pixel, as frame/camera.cpp computes it on the CPU.
// right.w = tan(yfov/2) * aspect, up.w = tan(yfov/2).
vec3 camera_ray(uvec2 pixel, uvec2 size, vec4 right, vec4 up, vec3 forward) {
  vec2 ndc = vec2(2.0 * (float(pixel.x) + 0.5) / float(size.x) - 1.0,
                  1.0 - 2.0 * (float(pixel.y) + 0.5) / float(size.y));
  return normalize(forward + ndc.x * right.w * right.xyz + ndc.y * up.w * up.xyz);
}
