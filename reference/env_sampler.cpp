#include "env_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

#include "probe/equirect.hpp"

namespace pem::reference {
namespace {

// The bilinear taps of sample_bilinear (equirect.cpp), computed once for both the radiance
// and the density; uv.x lies in [0, 1], so wrapping needs no division.
struct Taps {
  uint32_t x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  double tx = 0.0, ty = 0.0;
};

Taps bilinear_taps(const Image& probe, const glm::dvec2& uv) {
  const uint32_t w = probe.width, h = probe.height;
  const double fx = uv.x * w - 0.5;
  const double fy = std::clamp(uv.y * h - 0.5, 0.0, double(h - 1));
  const double x0f = std::floor(fx), y0f = std::floor(fy);
  Taps t;
  t.tx = fx - x0f;
  t.ty = fy - y0f;
  t.x0 = x0f < 0.0 ? w - 1 : std::min(uint32_t(x0f), w - 1);
  t.x1 = t.x0 + 1 == w ? 0 : t.x0 + 1;
  t.y0 = uint32_t(y0f);
  t.y1 = std::min(t.y0 + 1, h - 1);
  return t;
}

template <class F>
auto interpolate(const Taps& t, F&& at) {
  return (1 - t.ty) * ((1 - t.tx) * at(t.x0, t.y0) + t.tx * at(t.x1, t.y0)) +
         t.ty * ((1 - t.tx) * at(t.x0, t.y1) + t.tx * at(t.x1, t.y1));
}

glm::dvec3 radiance(const Image& probe, const Taps& t) {
  return interpolate(t, [&](uint32_t x, uint32_t y) {
    const float* p = probe.at(x, y);
    return glm::dvec3(p[0], p[1], p[2]);
  });
}

// Texel k is drawn with probability P_k and the point under its bilinear basis function
// B_k (integral 1/(W H) in (u, v)), so the density in (u, v) is W H Σ_k P_k B_k(u, v): the
// bilinear interpolation of the probabilities, with the radiance's taps and clamping.
// Over solid angle it is divided by the Jacobian 2π² sin θ.
double density(const EnvironmentSampler& env, const Taps& t, double v) {
  const double sin_theta = std::sin(std::numbers::pi * v);
  if (!(sin_theta > 0.0)) return 0.0;
  const uint32_t w = env.probe->width, h = env.probe->height;
  const double p = interpolate(t, [&](uint32_t x, uint32_t y) {
    const double* cdf = env.column_cdf.data() + size_t(y) * (w + 1);
    return env.row_weight[y] * (cdf[x + 1] - cdf[x]);  // texel (x, y)'s probability
  });
  return p * double(w) * h / (2.0 * std::numbers::pi * std::numbers::pi * sin_theta);
}

// Maps a uniform in [0, 1) onto the tent density 1 − |t| on (−1, 1).
double tent(double xi) { return xi < 0.5 ? std::sqrt(2.0 * xi) - 1.0 : 1.0 - std::sqrt(2.0 - 2.0 * xi); }

// The index i with cdf[i] <= x < cdf[i + 1], skipping empty intervals.
uint32_t find_interval(const double* cdf, uint32_t count, double x) {
  const double* it = std::upper_bound(cdf, cdf + count + 1, x);
  return uint32_t(std::clamp<std::ptrdiff_t>(it - cdf - 1, 0, std::ptrdiff_t(count) - 1));
}

double fraction_within(double x, double lo, double hi) {
  return hi > lo ? std::clamp((x - lo) / (hi - lo), 0.0, std::nextafter(1.0, 0.0)) : 0.5;
}

}  // namespace

EnvironmentSampler make_environment_sampler(const Image& probe, Degrees rotation) {
  EnvironmentSampler env;
  env.probe = &probe;
  env.rotation = rotation;
  const uint32_t w = probe.width, h = probe.height;
  env.column_cdf.assign(size_t(h) * (w + 1), 0.0);
  env.row_weight.assign(h, 0.0);
  for (uint32_t y = 0; y < h; ++y) {
    double* cdf = env.column_cdf.data() + size_t(y) * (w + 1);
    const double omega = texel_solid_angle(y, w, h);
    for (uint32_t x = 0; x < w; ++x) {
      const float* p = probe.at(x, y);
      cdf[x + 1] = cdf[x] + luminance({p[0], p[1], p[2]}) * omega;
    }
    env.row_weight[y] = cdf[w];
    if (cdf[w] > 0.0)
      for (uint32_t x = 1; x <= w; ++x) cdf[x] /= cdf[w];
  }
  env.row_cdf.assign(h + 1, 0.0);
  for (uint32_t y = 0; y < h; ++y) env.row_cdf[y + 1] = env.row_cdf[y] + env.row_weight[y];
  env.total_weight = env.row_cdf[h];
  if (env.total_weight > 0.0) {
    for (double& c : env.row_cdf) c /= env.total_weight;
    for (double& r : env.row_weight) r /= env.total_weight;
  }
  return env;
}

glm::dvec3 environment_radiance(const EnvironmentSampler& env, const Direction& d) {
  return radiance(*env.probe, bilinear_taps(*env.probe, direction_to_uv(world_to_probe(d, env.rotation))));
}

EnvironmentSample sample_environment(const EnvironmentSampler& env, const glm::dvec2& xi) {
  const uint32_t w = env.probe->width, h = env.probe->height;
  const uint32_t y = find_interval(env.row_cdf.data(), h, xi.x);
  const double* cdf = env.column_cdf.data() + size_t(y) * (w + 1);
  const uint32_t x = find_interval(cdf, w, xi.y);
  // What is left of each uniform inside its interval is again uniform: it places the point
  // under the texel's bilinear basis function, wrapped in u and reflected at the poles.
  const double u = x + 0.5 + tent(fraction_within(xi.y, cdf[x], cdf[x + 1]));
  double v = y + 0.5 + tent(fraction_within(xi.x, env.row_cdf[y], env.row_cdf[y + 1]));
  v = v < 0.0 ? -v : v > h ? 2.0 * h - v : v;
  const glm::dvec2 uv(u / w - std::floor(u / w), v / h);
  EnvironmentSample s;
  s.direction = world_to_probe(uv_to_direction(uv), Degrees{-env.rotation.value});
  const Taps taps = bilinear_taps(*env.probe, uv);
  s.radiance = radiance(*env.probe, taps);
  s.pdf = density(env, taps, uv.y);
  return s;
}

EnvironmentLookup environment_lookup(const EnvironmentSampler& env, const Direction& d) {
  const glm::dvec2 uv = direction_to_uv(world_to_probe(d, env.rotation));
  const Taps taps = bilinear_taps(*env.probe, uv);
  return {radiance(*env.probe, taps), env.total_weight > 0.0 ? density(env, taps, uv.y) : 0.0};
}

}  // namespace pem::reference
