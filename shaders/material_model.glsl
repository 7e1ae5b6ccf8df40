// GPU twin of renderer/shading/material_model.cpp: glTF metallic-roughness as a diffuse
// lookup at g = 0, weighted by baseColor (1 − metallic) D(n·v), and a specular lookup at
// g(roughness), weighted by F0 · A + B. The tables are renderer/shading/split_sum_table.cpp's,
// in a buffer at SPLIT_SUM_BINDING (a constant array would be copied per invocation).
const int kSplitSumNodes = 32;
layout(std430, binding = SPLIT_SUM_BINDING) readonly buffer SplitSums {
  vec2 split_sum_table[kSplitSumNodes * kSplitSumNodes];  // [roughness][n·v]: (scale, bias)
  float diffuse_share_table[kSplitSumNodes];              // [n·v]
};
const float kGgxFitScale = 0.33515;
const float kGgxFitOffset = 0.29380;
const float kDielectricF0 = 0.04;

float glossiness_from_roughness(float roughness) {
  float r = clamp(roughness, 0.0, 1.0);
  float a2 = r * r * r * r;
  return clamp(1.0 - a2 / (kGgxFitScale + kGgxFitOffset * a2), 0.0, 1.0);
}

// Position between the tables' nodes i/31: the first node and the weight of the next.
vec2 split_sum_span(float x) {
  float at = clamp(x, 0.0, 1.0) * float(kSplitSumNodes - 1);
  float first = min(floor(at), float(kSplitSumNodes - 2));
  return vec2(first, at - first);
}

vec2 specular_albedo_terms(float roughness, float n_dot_v) {
  vec2 r = split_sum_span(roughness), v = split_sum_span(n_dot_v);
  int at = int(r.x) * kSplitSumNodes + int(v.x);
  vec2 low = mix(split_sum_table[at], split_sum_table[at + 1], v.y);
  vec2 high = mix(split_sum_table[at + kSplitSumNodes], split_sum_table[at + kSplitSumNodes + 1], v.y);
  return mix(low, high, r.y);
}

float diffuse_under_fresnel(float n_dot_v) {
  vec2 v = split_sum_span(n_dot_v);
  return mix(diffuse_share_table[int(v.x)], diffuse_share_table[int(v.x) + 1], v.y);
}
