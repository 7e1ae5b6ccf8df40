#include "pem/pem_levels.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "probe/equirect.hpp"

namespace pem {
namespace {

constexpr double kPi = std::numbers::pi;

bool is_power_of_two(uint32_t v) { return v != 0 && (v & (v - 1)) == 0; }

TexelRect full_width(uint32_t width, uint32_t y0, uint32_t y1) { return {0, y0, width, y1}; }

// A column interval [i0, i1) of a width-wide row, possibly off the row on either side,
// as a footprint's x range.
void set_columns(TexelRect& fp, int64_t i0, int64_t i1, uint32_t width) {
  if (i1 - i0 >= int64_t(width)) {
    fp.x0 = 0;
    fp.x1 = width;
    return;
  }
  const int64_t x0 = ((i0 % int64_t(width)) + width) % width;
  fp.x0 = uint32_t(x0);
  fp.x1 = uint32_t(x0 + (i1 - i0));
}

}  // namespace

double pem_pyramid_exponent(double variance) { return kPemFitScale / variance - kPemFitOffset; }

Expected<PemLayout> pem_layout(uint32_t base_width) {
  if (base_width < 8 || !is_power_of_two(base_width))
    return make_error(ErrorCode::InvalidArgument,
                      "PEM base width must be a power of two >= 8, not " + std::to_string(base_width));
  PemLayout layout;
  layout.base_width = base_width;
  const uint32_t min_width = std::min(kPemMinWidth, base_width);
  const auto texel_angle = [](uint32_t height) { return kPi / height; };

  PemLevelSpec mirror;
  mirror.width = base_width;
  mirror.height = base_width / 2;
  mirror.kind = PemLevelKind::Mirror;
  mirror.glossiness = 1.0;
  mirror.exponent = std::numeric_limits<double>::infinity();
  // A level-0 texel is a box over the probe's texels: variance delta^2 / 12 (large factors).
  mirror.variance = std::pow(texel_angle(mirror.height), 2) / 12.0;
  layout.levels.push_back(mirror);

  for (uint32_t k = 1;; ++k) {
    const PemLevelSpec& prev = layout.levels.back();
    PemLevelSpec spec;
    spec.kind = PemLevelKind::Pyramid;
    spec.variance = prev.variance;
    if (prev.width > min_width) {
      spec.downsample = true;
      spec.width = prev.width / 2;
      spec.tap_step = 1;
      spec.prefilter = k == 1;
      if (spec.prefilter) spec.variance += std::pow(texel_angle(prev.height), 2);  // binomial at level 0
      spec.variance += std::pow(texel_angle(prev.height), 2) / 4.0;  // 2-texel box
    } else {
      spec.width = prev.width;
      spec.tap_step = prev.kind == PemLevelKind::Mirror ? 1 : 2 * prev.tap_step;
    }
    spec.height = spec.width / 2;
    if (2 * spec.tap_step >= spec.height) break;  // the taps would fold over a pole twice
    spec.variance += std::pow(spec.tap_step * texel_angle(spec.height), 2);  // binomial: 1 tap^2
    spec.exponent = pem_pyramid_exponent(spec.variance);
    if (spec.exponent < kPemMinPyramidExponent) break;
    spec.glossiness = 1.0 - 1.0 / spec.exponent;
    layout.levels.push_back(spec);
  }

  PemLevelSpec lambert;
  lambert.width = min_width;
  lambert.height = min_width / 2;
  lambert.kind = PemLevelKind::Lambert;
  lambert.glossiness = 0.0;
  lambert.exponent = 1.0;
  layout.levels.push_back(lambert);
  return layout;
}

double pem_exponent(Glossiness g) {
  const double v = std::clamp(g.value, 0.0, 1.0);
  if (v >= 1.0) return std::numeric_limits<double>::infinity();
  return 1.0 / (1.0 - v);
}

double pem_blend_variance(double glossiness, uint32_t height) {
  if (glossiness >= 1.0) return std::pow(kPi / height, 2);
  const double g = std::max(0.0, glossiness);
  return (1.0 - g) / (3.0 - 2.0 * g);
}

glm::dvec2 pem_cloud_tap(uint32_t i) {
  const double r = std::sqrt(-2.0 * std::log(1.0 - (i + 0.5) / kPemCloudTaps));
  const double a = i * 2.39996323;
  return r * glm::dvec2(std::cos(a), std::sin(a));
}

double pem_mirror_cloud_sigma(double lookup_variance, uint32_t mirror_height) {
  return std::sqrt(std::clamp(lookup_variance, 0.0, std::pow(kPi / mirror_height, 2)));
}

PemBlend pem_blend(std::span<const double> level_variance, Glossiness g) {
  const uint32_t n = uint32_t(level_variance.size());
  if (n == 0) return {};
  const double gv = std::clamp(g.value, 0.0, 1.0);
  const double v = (1.0 - gv) / (3.0 - 2.0 * gv);
  if (v <= level_variance[0]) return {0, 0, 0.0};
  if (v >= level_variance[n - 1]) return {n - 1, n - 1, 0.0};
  for (uint32_t k = 0; k + 1 < n; ++k) {
    const double va = level_variance[k], vb = level_variance[k + 1];
    if (v == vb) return {k + 1, k + 1, 0.0};
    if (v < vb) {
      const auto a = [](double x, double y) { return 1.0 / (x + y); };
      const double t = (a(va, va) - a(va, vb) - a(va, v) + a(vb, v)) / (a(va, va) + a(vb, vb) - 2.0 * a(va, vb));
      return {k, k + 1, std::clamp(t, 0.0, 1.0)};
    }
  }
  return {n - 1, n - 1, 0.0};
}

std::vector<bool> pem_needed_levels(const PemLayout& layout, double min_g, double max_g) {
  const size_t n = layout.levels.size();
  std::vector<bool> needed(n, false);
  const double lo = std::clamp(std::min(min_g, max_g), 0.0, 1.0);
  const double hi = std::clamp(std::max(min_g, max_g), 0.0, 1.0);
  int64_t last_above = -1, first_below = -1;
  for (size_t k = 0; k < n; ++k) {
    const double g = layout.levels[k].glossiness;
    if (g >= lo && g <= hi) needed[k] = true;
    if (g > hi) last_above = int64_t(k);
    if (g < lo && first_below < 0) first_below = int64_t(k);
  }
  if (last_above >= 0) needed[size_t(last_above)] = true;
  if (first_below >= 0) needed[size_t(first_below)] = true;
  return needed;
}

PemLobe pem_lobe(double exponent, double epsilon) {
  PemLobe lobe;
  lobe.exponent = exponent;
  lobe.epsilon = epsilon;
  const double log_eps_over_s = std::log(epsilon) / exponent;
  lobe.cos_reach = std::exp(log_eps_over_s);
  lobe.reach = std::acos(lobe.cos_reach);
  // 2 pi * integral over [cos_reach, 1] of (mu^s - eps) d mu.
  lobe.norm = 2.0 * kPi *
              ((1.0 - epsilon * lobe.cos_reach) / (exponent + 1.0) - epsilon * -std::expm1(log_eps_over_s));
  return lobe;
}

double pem_lobe_weight(const PemLobe& lobe, double one_minus_cos) {
  if (one_minus_cos >= 1.0) return 0.0;
  const double power = std::exp(lobe.exponent * std::log1p(-std::max(0.0, one_minus_cos)));
  return std::max(0.0, power - lobe.epsilon);
}

PemColumnSpans pem_reach_columns(double cos_reach, double cos_r, double sin_r, double phi_r, double cos_q,
                                 double sin_q, uint32_t x0, uint32_t x1, uint32_t width) {
  PemColumnSpans c;
  const double denom = sin_r * sin_q;
  bool full = denom <= 1e-12;
  double delta = kPi;
  if (!full) {
    const double cr = (cos_reach - cos_r * cos_q) / denom;
    if (cr > 1.0) return c;
    if (cr <= -1.0)
      full = true;
    else
      delta = std::acos(cr);
  }
  int64_t i0 = 0, i1 = 0;
  if (!full) {
    const double lo = ((phi_r - delta) / (2.0 * kPi) + 0.5) * width - 0.5;
    const double hi = ((phi_r + delta) / (2.0 * kPi) + 0.5) * width - 0.5;
    i0 = int64_t(std::ceil(lo)) - 1;
    i1 = int64_t(std::floor(hi)) + 1;  // inclusive
    full = i1 - i0 + 1 >= int64_t(width);
  }
  if (full) {
    c.a[0] = x0, c.b[0] = x1, c.count = 1;
    return c;
  }
  const int64_t w = width;
  const int64_t n0 = ((i0 % w) + w) % w, n1 = n0 + (i1 - i0);
  const auto add = [&](int64_t lo, int64_t hi_inclusive) {
    const int64_t a = std::max<int64_t>(lo, x0), b = std::min<int64_t>(hi_inclusive + 1, x1);
    if (a < b) c.a[c.count] = uint32_t(a), c.b[c.count] = uint32_t(b), ++c.count;
  };
  add(n0, std::min<int64_t>(n1, w - 1));
  if (n1 >= w) add(0, n1 - w);
  return c;
}

void pem_reach_rows(double theta_r, double reach, uint32_t height, int64_t& first, int64_t& last) {
  const double rows_per_radian = height / kPi;
  first = std::max<int64_t>(0, int64_t(std::ceil((theta_r - reach) * rows_per_radian - 0.5)) - 1);
  last = std::min<int64_t>(height, int64_t(std::floor((theta_r + reach) * rows_per_radian - 0.5)) + 2);
}

std::vector<double> pem_exact_row_norms(const PemLobe& lobe, uint32_t source_width, uint32_t source_height,
                                        uint32_t width, uint32_t height) {
  std::vector<double> norms(height, 0.0);
  std::vector<double> cos_t(source_height), sin_t(source_height);
  for (uint32_t y = 0; y < source_height; ++y) {
    cos_t[y] = std::cos(row_theta(y, source_height));
    sin_t[y] = std::sin(row_theta(y, source_height));
  }
  const double phi = 2.0 * kPi * (0.5 / width - 0.5);  // column 0; every column is alike
  for (uint32_t y = 0; y < height; ++y) {
    const double theta = row_theta(y, height), ct = std::cos(theta), st = std::sin(theta);
    const Direction r{st * std::cos(phi), ct, st * std::sin(phi)};
    int64_t ya = 0, yb = 0;
    pem_reach_rows(theta, lobe.reach, source_height, ya, yb);
    double z = 0.0;
    for (int64_t yq = ya; yq < yb; ++yq) {
      const auto row = uint32_t(yq);
      const PemColumnSpans cols =
          pem_reach_columns(lobe.cos_reach, ct, st, phi, cos_t[row], sin_t[row], 0, source_width, source_width);
      double row_sum = 0.0;
      for (int k = 0; k < cols.count; ++k)
        for (uint32_t xq = cols.a[k]; xq < cols.b[k]; ++xq) {
          const double pq = 2.0 * kPi * ((xq + 0.5) / source_width - 0.5);
          const Direction q{sin_t[row] * std::cos(pq), cos_t[row], sin_t[row] * std::sin(pq)};
          const Direction d = r - q;
          row_sum += pem_lobe_weight(lobe, 0.5 * (d.x * d.x + d.y * d.y + d.z * d.z));
        }
      z += row_sum * texel_solid_angle(row, source_width, source_height);
    }
    norms[y] = z;
  }
  return norms;
}

TexelRect pem_level0_footprint(const TexelRect& region, uint32_t factor) {
  return {region.x0 / factor, region.y0 / factor, (region.x1 + factor - 1) / factor,
          (region.y1 + factor - 1) / factor};
}

TexelRect pem_downsample_footprint(const TexelRect& fp, uint32_t width) {
  const uint32_t half = width / 2;
  TexelRect out{fp.x0 / 2, fp.y0 / 2, (fp.x1 + 1) / 2, (fp.y1 + 1) / 2};
  if (fp.width() + 1 >= width || out.width() >= half) {
    out.x0 = 0;
    out.x1 = half;
  }
  return out;
}

PemFastTables pem_fast_tables(const PemLevelSpec& spec) {
  PemFastTables t;
  t.width = spec.width;
  t.height = spec.height;
  t.tap_step = spec.tap_step;
  const uint32_t h = spec.height, m = spec.tap_step;
  t.pre.assign(h, 0.0);
  t.post.assign(h, 0.0);
  t.tap_row.assign(size_t(h) * 5, 0);
  t.tap_shift.assign(size_t(h) * 5, 0);
  t.tap_offset.assign(size_t(h) * 25, 0);
  t.tap_frac.assign(size_t(h) * 25, 0.0);
  std::vector<double> sin_theta(h), omega(h);
  for (uint32_t y = 0; y < h; ++y) {
    sin_theta[y] = std::sin(row_theta(y, h));
    omega[y] = texel_solid_angle(y, spec.width, h);
  }
  // Row-to-row weights of the symmetric kernel: bar_k(y, y') = sum of w_j over the taps j of
  // row y that land on row y' (the u taps of each sum to 1 whatever their spacing).
  std::vector<double> bar(size_t(h) * h, 0.0);
  for (uint32_t y = 0; y < h; ++y) {
    for (int j = -2; j <= 2; ++j) {
      int64_t q = int64_t(y) + int64_t(j) * m;
      uint32_t shift = 0;
      if (q < 0) {
        q = -1 - q;
        shift = spec.width / 2;
      } else if (q >= int64_t(h)) {
        q = 2 * int64_t(h) - 1 - q;
        shift = spec.width / 2;
      }
      const size_t idx = size_t(y) * 5 + size_t(j + 2);
      t.tap_row[idx] = uint32_t(q);
      t.tap_shift[idx] = shift;
      const double c = std::min(m / std::sqrt(sin_theta[y] * sin_theta[size_t(q)]), spec.width / 4.0);
      for (int i = -2; i <= 2; ++i) {
        const double pos = i * c;
        const double whole = std::floor(pos);
        t.tap_offset[idx * 5 + size_t(i + 2)] = int32_t(whole);
        t.tap_frac[idx * 5 + size_t(i + 2)] = pos - whole;
        t.max_offset = std::max(t.max_offset, int32_t(std::abs(whole)) + 1);
      }
      bar[size_t(y) * h + size_t(q)] += kPemBinomial[j + 2];
    }
  }
  // Symmetric Sinkhorn scaling: a_y * sum_y' bar(y, y') a_y' = omega_y. Then the kernel
  // M(p, q) = a_p K(p, q) a_q has row and column sums omega, so out = post * K (pre * in)
  // keeps constants (rows) and energy (columns) exactly.
  std::vector<double> a(h), ka(h);
  for (uint32_t y = 0; y < h; ++y) a[y] = std::sqrt(omega[y]);
  for (int iter = 0; iter < 10000; ++iter) {
    double worst = 0.0;
    for (uint32_t y = 0; y < h; ++y) {
      double s = 0.0;
      for (uint32_t q = 0; q < h; ++q) s += bar[size_t(y) * h + q] * a[q];
      ka[y] = s;
      worst = std::max(worst, std::abs(a[y] * s / omega[y] - 1.0));
    }
    if (worst < 1e-15) break;
    for (uint32_t y = 0; y < h; ++y) a[y] = std::sqrt(a[y] * omega[y] / ka[y]);
  }
  for (uint32_t y = 0; y < h; ++y) {
    t.pre[y] = a[y];
    t.post[y] = a[y] / omega[y];
  }
  return t;
}

PemLevelSpec pem_prefilter_spec(uint32_t width) {
  PemLevelSpec spec;
  spec.width = width;
  spec.height = width / 2;
  spec.kind = PemLevelKind::Pyramid;
  spec.tap_step = 1;
  return spec;
}

TexelRect pem_filter_footprint(const PemFastTables& t, const TexelRect& input) {
  const int64_t reach = 2 * int64_t(t.tap_step);
  TexelRect out;
  out.y0 = uint32_t(std::max<int64_t>(0, int64_t(input.y0) - reach));
  out.y1 = uint32_t(std::min<int64_t>(t.height, int64_t(input.y1) + reach));
  if (int64_t(input.y0) < reach || int64_t(input.y1) + reach > int64_t(t.height) || input.width() >= t.width)
    return full_width(t.width, out.y0, out.y1);
  int64_t d = 0;
  for (uint32_t y = out.y0; y < out.y1; ++y)
    for (size_t k = 0; k < 25; ++k) {
      const int64_t o = t.tap_offset[size_t(y) * 25 + k];
      d = std::max(d, o < 0 ? -o : o + 1);
    }
  set_columns(out, int64_t(input.x0) - d, int64_t(input.x1) + d, t.width);
  return out;
}

TexelRect pem_exact_footprint(const TexelRect& source, uint32_t source_width, uint32_t source_height,
                              double reach, uint32_t width, uint32_t height) {
  const double theta_min = row_theta(source.y0, source_height);
  const double theta_max = row_theta(source.y1 - 1, source_height);
  const double lo = theta_min - reach, hi = theta_max + reach;
  TexelRect fp;
  const double rows_per_radian = height / kPi;
  fp.y0 = uint32_t(std::clamp<int64_t>(int64_t(std::ceil(lo * rows_per_radian - 0.5)) - 1, 0, height));
  fp.y1 = uint32_t(std::clamp<int64_t>(int64_t(std::floor(hi * rows_per_radian - 0.5)) + 2, 0, height));
  if (lo <= 0.0 || hi >= kPi) return full_width(width, fp.y0, fp.y1);
  const double sin_min = std::min(std::sin(theta_min), std::sin(theta_max));
  const double ratio = std::sin(reach) / sin_min;
  if (ratio >= 1.0) return full_width(width, fp.y0, fp.y1);
  const double delta = std::asin(ratio);
  const double phi_min = 2.0 * kPi * ((source.x0 + 0.5) / source_width - 0.5) - delta;
  const double phi_max = 2.0 * kPi * ((source.x1 - 0.5) / source_width - 0.5) + delta;
  if (phi_max - phi_min >= 2.0 * kPi) return full_width(width, fp.y0, fp.y1);
  const auto column = [&](double phi) { return (phi / (2.0 * kPi) + 0.5) * width - 0.5; };
  const int64_t i0 = int64_t(std::ceil(column(phi_min))) - 1;
  const int64_t i1 = int64_t(std::floor(column(phi_max))) + 2;
  set_columns(fp, i0, i1, width);
  return fp;
}

}  // namespace pem
