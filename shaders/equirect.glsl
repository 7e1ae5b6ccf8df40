// The equirectangular mapping of spec/conventions.md; renderer/probe/equirect.cpp is
// its double-precision twin on the CPU.
const float PI = 3.14159265358979323846;

vec2 direction_to_uv(vec3 d) {
  return vec2(0.5 + atan(d.z, d.x) / (2.0 * PI), acos(clamp(d.y, -1.0, 1.0)) / PI);
}

// Solid angle of one texel in row j of a W x H map.
float texel_solid_angle(uint j, uint w, uint h) {
  return (2.0 * PI / float(w)) * (PI / float(h)) * sin(PI * (float(j) + 0.5) / float(h));
}

// The environment turns by +R about +Y; the lookup turns by -R. cs = (cos R, sin R).
vec3 world_to_probe(vec3 d, vec2 cs) {
  return vec3(cs.x * d.x - cs.y * d.z, d.y, cs.y * d.x + cs.x * d.z);
}

// Bilinear weights and texel coordinates between texel centres: u wraps, v clamps.
struct Bilinear {
  uvec2 x;  // left, right column
  uvec2 y;  // upper, lower row
  vec2 t;   // fractions toward right and lower
};

Bilinear bilinear_taps(vec2 uv, uint w, uint h) {
  float fx = uv.x * float(w) - 0.5;
  float fy = clamp(uv.y * float(h) - 0.5, 0.0, float(h - 1u));
  float x0 = floor(fx);
  float y0 = floor(fy);
  Bilinear b;
  int iw = int(w);
  int ix = int(x0);
  b.x = uvec2(uint(((ix % iw) + iw) % iw), uint((((ix + 1) % iw) + iw) % iw));
  b.y = uvec2(uint(y0), min(uint(y0) + 1u, h - 1u));
  b.t = vec2(fx - x0, fy - y0);
  return b;
}
