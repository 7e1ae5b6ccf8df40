#include "exact_split_sum.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>

#include "gltf_brdf.hpp"

namespace pem::reference {
namespace {

constexpr int kNodes = 32;  // per axis: n·v and roughness, each from 0 to 1
constexpr int kStrata = 64;  // per axis of the visible-normal samples
constexpr double kLeastNdotV = 1e-3;  // the n·v = 0 column, where the view grazes

glm::dvec2 integrate(double n_dot_v, double roughness) {
  const double alpha = std::max(roughness * roughness, kGgxMirrorAlpha);
  const Direction n(0.0, 0.0, 1.0);
  const Direction v(std::sqrt(1.0 - n_dot_v * n_dot_v), 0.0, n_dot_v);
  glm::dvec2 sum(0.0);
  for (int i = 0; i < kStrata; ++i)
    for (int j = 0; j < kStrata; ++j) {
      // The first uniform as 1 − (1 − u)³: GGX's long tail, where its normals send the light
      // past the horizon, lies in a sliver next to 1 that even strata undersample.
      const double u = (i + 0.5) / kStrata, jacobian = 3.0 * (1.0 - u) * (1.0 - u);
      const glm::dvec2 xi(1.0 - (1.0 - u) * (1.0 - u) * (1.0 - u), (j + 0.5) / kStrata);
      const BrdfSample s = sample_ggx_visible(alpha, n, v, xi);
      const double n_dot_l = s.direction.z;
      if (!(s.pdf > 0.0) || !(n_dot_l > 0.0)) continue;
      const Direction h = glm::normalize(v + s.direction);
      // f·cos / pdf without the Fresnel factor.
      const double w = smith_visibility(alpha, n_dot_v, n_dot_l) * ggx_distribution(alpha, h.z) * n_dot_l / s.pdf;
      const double m = std::clamp(1.0 - glm::dot(v, h), 0.0, 1.0);
      const double fc = m * m * m * m * m;
      sum += jacobian * glm::dvec2(w * (1.0 - fc), w * fc);
    }
  return sum / double(kStrata * kStrata);
}

struct Table {
  std::array<glm::dvec2, kNodes * kNodes> at;  // [roughness][n·v]
  Table() {
    for (int r = 0; r < kNodes; ++r)
      for (int c = 0; c < kNodes; ++c)
        at[r * kNodes + c] = integrate(std::max(double(c) / (kNodes - 1), kLeastNdotV), double(r) / (kNodes - 1));
  }
};

}  // namespace

glm::dvec2 exact_split_sum(double n_dot_v, double roughness) {
  static const Table table;
  const double x = std::clamp(n_dot_v, 0.0, 1.0) * (kNodes - 1), y = std::clamp(roughness, 0.0, 1.0) * (kNodes - 1);
  const int c = std::min(int(x), kNodes - 2), r = std::min(int(y), kNodes - 2);
  const double fx = x - c, fy = y - r;
  const auto node = [&](int rr, int cc) { return table.at[rr * kNodes + cc]; };
  return glm::mix(glm::mix(node(r, c), node(r, c + 1), fx), glm::mix(node(r + 1, c), node(r + 1, c + 1), fx), fy);
}

}  // namespace pem::reference
