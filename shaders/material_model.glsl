// GPU twin of renderer/shading/material_model.cpp: glTF metallic-roughness as a diffuse
// lookup at g = 0 and a specular lookup at g(roughness), weighted by F0 · A + B.
const float kGgxFitScale = 0.33515;
const float kGgxFitOffset = 0.29380;
const float kDielectricF0 = 0.04;

float glossiness_from_roughness(float roughness) {
  float r = clamp(roughness, 0.0, 1.0);
  float a2 = r * r * r * r;
  return clamp(1.0 - a2 / (kGgxFitScale + kGgxFitOffset * a2), 0.0, 1.0);
}

vec2 specular_albedo_terms(float roughness, float n_dot_v) {
  const vec4 c0 = vec4(-1.0, -0.0275, -0.572, 0.022);
  const vec4 c1 = vec4(1.0, 0.0425, 1.04, -0.04);
  vec4 q = clamp(roughness, 0.0, 1.0) * c0 + c1;
  float a004 = min(q.x * q.x, exp2(-9.28 * clamp(n_dot_v, 0.0, 1.0))) * q.x + q.y;
  return vec2(-1.04, 1.04) * a004 + q.zw;
}
