#include "pem/pem_stack.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>

#include "probe/equirect.hpp"

namespace pem {
namespace {

constexpr double kPi = std::numbers::pi;

uint32_t wrap_column(int64_t x, uint32_t width) {
  const int64_t w = width;
  return uint32_t(((x % w) + w) % w);
}

// A level under construction, in double.
struct DLevel {
  uint32_t width = 0, height = 0;
  TexelRect fp;
  std::vector<double> rgb;

  void allocate(const TexelRect& footprint) {
    fp = footprint;
    rgb.assign(size_t(fp.texels()) * 3, 0.0);
  }
  size_t index(uint32_t x, uint32_t y) const {
    return (size_t(y - fp.y0) * fp.width() + (x + width - fp.x0) % width) * 3;
  }
  glm::dvec3 at(uint32_t x, uint32_t y) const {
    if (!pem_in_footprint(fp, width, x, y)) return glm::dvec3(0.0);
    const size_t i = index(x, y);
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
  void set(uint32_t x, uint32_t y, const glm::dvec3& v) {
    const size_t i = index(x, y);
    rgb[i] = v.r, rgb[i + 1] = v.g, rgb[i + 2] = v.b;
  }
  template <class F>
  void for_each_texel(F&& f) const {
    for (uint32_t y = fp.y0; y < fp.y1; ++y)
      for (uint32_t i = 0; i < fp.width(); ++i) f((fp.x0 + i) % width, y);
  }
};

PemLevel to_level(const DLevel& d, double glossiness) {
  PemLevel level;
  level.width = d.width;
  level.height = d.height;
  level.glossiness = glossiness;
  level.footprint = d.fp;
  level.rgb.resize(d.rgb.size());
  for (size_t i = 0; i < d.rgb.size(); ++i) level.rgb[i] = float(d.rgb[i]);
  return level;
}

// Level 0: the region's texels box-downsampled by `factor`, solid-angle weighted; a base
// texel's value is the energy of its part inside the region over the whole base texel's
// solid angle (so the regions' level 0s add up to the downsampled probe).
DLevel build_level0(const Image& probe, const TexelRect& region, uint32_t factor) {
  DLevel out;
  out.width = probe.width / factor;
  out.height = probe.height / factor;
  out.allocate(pem_level0_footprint(region, factor));
  out.for_each_texel([&](uint32_t bx, uint32_t by) {
    glm::dvec3 sum(0.0);
    double omega_total = 0.0;
    for (uint32_t py = by * factor; py < (by + 1) * factor; ++py) {
      const double omega = texel_solid_angle(py, probe.width, probe.height);
      omega_total += omega * factor;
      if (py < region.y0 || py >= region.y1) continue;
      glm::dvec3 row(0.0);
      for (uint32_t px = std::max(bx * factor, region.x0); px < std::min((bx + 1) * factor, region.x1); ++px)
        row += glm::dvec3(probe.rgb(px, py));
      sum += row * omega;
    }
    out.set(bx, by, sum / omega_total);
  });
  return out;
}

// 2x2 downsample, solid-angle weighted (constants kept).
DLevel downsample(const DLevel& in) {
  DLevel out;
  out.width = in.width / 2;
  out.height = in.height / 2;
  out.allocate(pem_downsample_footprint(in.fp, in.width));
  out.for_each_texel([&](uint32_t x, uint32_t y) {
    const double w0 = texel_solid_angle(2 * y, in.width, in.height);
    const double w1 = texel_solid_angle(2 * y + 1, in.width, in.height);
    const glm::dvec3 top = in.at(2 * x, 2 * y) + in.at(2 * x + 1, 2 * y);
    const glm::dvec3 bottom = in.at(2 * x, 2 * y + 1) + in.at(2 * x + 1, 2 * y + 1);
    out.set(x, y, (w0 * top + w1 * bottom) / (2.0 * (w0 + w1)));
  });
  return out;
}

// The fast filter of one level (pem_fast_tables): input and output at the same size.
DLevel fast_filter(const DLevel& in, const PemFastTables& t) {
  DLevel out;
  out.width = in.width;
  out.height = in.height;
  out.allocate(pem_filter_footprint(t, in.fp));
  out.for_each_texel([&](uint32_t x, uint32_t y) {
    glm::dvec3 sum(0.0);
    for (size_t j = 0; j < 5; ++j) {
      const size_t row_idx = size_t(y) * 5 + j;
      const uint32_t q = t.tap_row[row_idx];
      const int64_t base = int64_t(x) + t.tap_shift[row_idx];
      glm::dvec3 row(0.0);
      for (size_t i = 0; i < 5; ++i) {
        const int64_t x0 = base + t.tap_offset[row_idx * 5 + i];
        const double f = t.tap_frac[row_idx * 5 + i];
        row += kPemBinomial[i] * ((1.0 - f) * in.at(wrap_column(x0, in.width), q) +
                                  f * in.at(wrap_column(x0 + 1, in.width), q));
      }
      sum += kPemBinomial[j] * t.pre[q] * row;
    }
    out.set(x, y, t.post[y] * sum);
  });
  return out;
}

// A source map for the lobe integral: a rectangle (no wrap) of a width x height map.
struct ProbeSource {
  const Image* probe;
  TexelRect rect;
  uint32_t width() const { return probe->width; }
  uint32_t height() const { return probe->height; }
  glm::dvec3 at(uint32_t x, uint32_t y) const { return glm::dvec3(probe->rgb(x, y)); }
};
struct LevelSource {
  const DLevel* level;
  TexelRect rect;
  uint32_t width() const { return level->width; }
  uint32_t height() const { return level->height; }
  glm::dvec3 at(uint32_t x, uint32_t y) const { return level->at(x, y); }
};

// `norms`: pem_exact_row_norms of the lobe and grids.
template <class Source>
DLevel exact_level(const Source& src, const PemLobe& lobe, uint32_t width, uint32_t height,
                   const std::vector<double>& norms) {
  DLevel out;
  out.width = width;
  out.height = height;
  const uint32_t sw = src.width(), sh = src.height();
  out.allocate(pem_exact_footprint(src.rect, sw, sh, lobe.reach, width, height));
  std::vector<double> cos_t(sh), sin_t(sh), omega(sh);
  for (uint32_t y = 0; y < sh; ++y) {
    cos_t[y] = std::cos(row_theta(y, sh));
    sin_t[y] = std::sin(row_theta(y, sh));
    omega[y] = texel_solid_angle(y, sw, sh);
  }
  std::vector<Direction> col_dir(sw);
  for (uint32_t x = 0; x < sw; ++x) col_dir[x] = {std::cos(column_phi(x, sw)), 0.0, std::sin(column_phi(x, sw))};
  out.for_each_texel([&](uint32_t x, uint32_t y) {
    const double theta = row_theta(y, height), phi = column_phi(x, width);
    const double ct = std::cos(theta), st = std::sin(theta);
    const Direction r{st * std::cos(phi), ct, st * std::sin(phi)};
    int64_t ya = 0, yb = 0;
    pem_reach_rows(theta, lobe.reach, sh, ya, yb);
    ya = std::max<int64_t>(ya, src.rect.y0);
    yb = std::min<int64_t>(yb, src.rect.y1);
    glm::dvec3 sum(0.0);
    for (int64_t yq = ya; yq < yb; ++yq) {
      const uint32_t row = uint32_t(yq);
      const PemColumnSpans cols =
          pem_reach_columns(lobe.cos_reach, ct, st, phi, cos_t[row], sin_t[row], src.rect.x0, src.rect.x1, sw);
      glm::dvec3 row_sum(0.0);
      for (int k = 0; k < cols.count; ++k)
        for (uint32_t xq = cols.a[k]; xq < cols.b[k]; ++xq) {
          const Direction q{sin_t[row] * col_dir[xq].x, cos_t[row], sin_t[row] * col_dir[xq].z};
          const Direction d = r - q;
          const double w = pem_lobe_weight(lobe, 0.5 * glm::dot(d, d));
          if (w > 0.0) row_sum += w * src.at(xq, row);
        }
      sum += row_sum * omega[row];
    }
    out.set(x, y, sum / norms[y]);
  });
  return out;
}

// Bilinear between texel centres of a width x height map given by fetch(x, y).
template <class Fetch>
glm::dvec3 bilinear(uint32_t width, uint32_t height, const Fetch& fetch, const glm::dvec2& uv) {
  const double fx = uv.x * width - 0.5;
  const double fy = std::clamp(uv.y * height - 0.5, 0.0, double(height - 1));
  const double x0f = std::floor(fx), y0f = std::floor(fy);
  const double tx = fx - x0f, ty = fy - y0f;
  const uint32_t x0 = wrap_column(int64_t(x0f), width), x1 = wrap_column(int64_t(x0f) + 1, width);
  const uint32_t y0 = uint32_t(y0f), y1 = std::min(y0 + 1, height - 1);
  return (1 - ty) * ((1 - tx) * fetch(x0, y0) + tx * fetch(x1, y0)) + ty * ((1 - tx) * fetch(x0, y1) + tx * fetch(x1, y1));
}

bool inside(const TexelRect& r, uint32_t x, uint32_t y) { return x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1; }

}  // namespace

glm::dvec3 PemLevel::texel(uint32_t x, uint32_t y) const {
  if (!built() || !pem_in_footprint(footprint, width, x, y)) return glm::dvec3(0.0);
  const size_t i = (size_t(y - footprint.y0) * footprint.width() + (x + width - footprint.x0) % width) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

size_t PemStack::bytes() const {
  size_t total = 0;
  for (const auto& level : levels) total += level.bytes();
  return total;
}

size_t PemSet::bytes() const {
  size_t total = 0;
  for (const auto& stack : stacks) total += stack.bytes();
  return total;
}

Status validate_pem_inputs(const Image& probe, const std::vector<Light>& lights, const PemBuildParams& params) {
  if (probe.empty() || (probe.channels != 3 && probe.channels != 4) ||
      probe.pixels.size() != size_t(probe.width) * probe.height * probe.channels)
    return make_error(ErrorCode::InvalidArgument, "PEM build needs a non-empty RGB or RGBA probe");
  if (probe.width != 2 * probe.height)
    return make_error(ErrorCode::InvalidArgument, "PEM build needs a probe twice as wide as tall, not " +
                                                      std::to_string(probe.width) + "x" + std::to_string(probe.height));
  PEM_TRY(layout, pem_layout(params.base_width));
  (void)layout;
  const uint32_t base = std::min(params.base_width, probe.width);
  // A probe narrower than the base width becomes the base itself: its width must be a valid
  // base too, or the builders would meet a failed layout the caller never asked for.
  if (base < params.base_width && !pem_layout(base).ok())
    return make_error(ErrorCode::InvalidArgument,
                      "probe is " + std::to_string(probe.width) + "x" + std::to_string(probe.height) +
                          ": narrower than the PEM base width " + std::to_string(params.base_width) +
                          ", so its width is the base, and a PEM base width must be a power of two >= 8");
  if (probe.width % base != 0)
    return make_error(ErrorCode::InvalidArgument, "probe width " + std::to_string(probe.width) +
                                                      " is not a multiple of the PEM base width " + std::to_string(base));
  if (!(params.min_glossiness >= 0.0 && params.min_glossiness <= 1.0 && params.max_glossiness >= 0.0 &&
        params.max_glossiness <= 1.0 && params.min_glossiness <= params.max_glossiness))
    return make_error(ErrorCode::InvalidArgument, "PEM glossiness range must satisfy 0 <= min <= max <= 1");
  if (lights.empty()) return make_error(ErrorCode::InvalidArgument, "PEM build needs at least one light");
  for (size_t i = 0; i < lights.size(); ++i) {
    const TexelRect& r = lights[i].rect;
    if (r.x0 >= r.x1 || r.y0 >= r.y1 || r.x1 > probe.width || r.y1 > probe.height)
      return make_error(ErrorCode::InvalidArgument, "light " + std::to_string(i) + " has an empty rectangle or one outside the probe");
  }
  return ok_status();
}

PemBuildParams pem_effective_params(const Image& probe, const PemBuildParams& params) {
  PemBuildParams p = params;
  if (probe.width > 0) p.base_width = std::min(params.base_width, probe.width);
  return p;
}

PemSet build_pem_set_cpu(const Image& probe, const std::vector<Light>& lights, const PemBuildParams& params) {
  const Status valid = validate_pem_inputs(probe, lights, params);
  if (!valid.ok()) throw std::invalid_argument(valid.error().message);
  PemSet set;
  set.params = pem_effective_params(probe, params);
  const PemLayout layout = pem_layout(set.params.base_width).value();
  const std::vector<bool> needed = pem_needed_levels(layout, set.params.min_glossiness, set.params.max_glossiness);
  const uint32_t factor = probe.width / set.params.base_width;
  const size_t n = layout.levels.size();
  size_t deepest_pyramid = 0;
  for (size_t k = 1; k + 1 < n; ++k)
    if (needed[k]) deepest_pyramid = k;
  std::vector<PemFastTables> tables(n);
  for (size_t k = 1; k + 1 < n; ++k) tables[k] = pem_fast_tables(layout.levels[k]);
  const PemFastTables prefilter_tables = pem_fast_tables(pem_prefilter_spec(set.params.base_width));
  // The exact filter's normalisers, per level (fast: the Lambert level, from level 0).
  std::vector<std::vector<double>> norms(n);
  for (size_t k = 1; k < n; ++k) {
    const PemLevelSpec& spec = layout.levels[k];
    const bool fast = set.params.filter == PemFilter::Fast;
    if (!needed[k] || (fast && k + 1 < n)) continue;
    norms[k] = fast ? pem_exact_row_norms(pem_lobe(1.0), set.params.base_width, set.params.base_width / 2, spec.width,
                                          spec.height)
                    : pem_exact_row_norms(pem_lobe(spec.exponent), probe.width, probe.height, spec.width, spec.height);
  }

  for (const Light& light : lights) {
    PemStack stack;
    stack.levels.resize(n);
    for (size_t k = 0; k < n; ++k) {
      stack.levels[k].width = layout.levels[k].width;
      stack.levels[k].height = layout.levels[k].height;
      stack.levels[k].glossiness = layout.levels[k].glossiness;
    }
    const DLevel level0 = build_level0(probe, light.rect, factor);
    if (needed[0]) stack.levels[0] = to_level(level0, 1.0);
    if (set.params.filter == PemFilter::Fast) {
      DLevel current = level0;
      for (size_t k = 1; k <= deepest_pyramid; ++k) {
        if (layout.levels[k].prefilter) current = fast_filter(current, prefilter_tables);
        const DLevel input = layout.levels[k].downsample ? downsample(current) : current;
        current = fast_filter(input, tables[k]);
        if (needed[k]) stack.levels[k] = to_level(current, layout.levels[k].glossiness);
      }
      if (needed[n - 1]) {
        const PemLevelSpec& spec = layout.levels[n - 1];
        const LevelSource src{&level0, level0.fp};
        stack.levels[n - 1] = to_level(exact_level(src, pem_lobe(1.0), spec.width, spec.height, norms[n - 1]), 0.0);
      }
    } else {
      for (size_t k = 1; k < n; ++k) {
        if (!needed[k]) continue;
        const PemLevelSpec& spec = layout.levels[k];
        const ProbeSource src{&probe, light.rect};
        stack.levels[k] = to_level(exact_level(src, pem_lobe(spec.exponent), spec.width, spec.height, norms[k]),
                                   spec.glossiness);
      }
    }
    set.stacks.push_back(std::move(stack));
  }
  return set;
}

PemLevel pem_level0_cpu(const Image& probe, const TexelRect& region, uint32_t base_width) {
  return to_level(build_level0(probe, region, probe.width / base_width), 1.0);
}

PemLevel pem_fast_level_cpu(const PemLevel& above, const PemLevelSpec& spec) {
  DLevel in;
  in.width = above.width;
  in.height = above.height;
  in.fp = above.footprint;
  in.rgb.assign(above.rgb.begin(), above.rgb.end());
  if (spec.prefilter) in = fast_filter(in, pem_fast_tables(pem_prefilter_spec(above.width)));
  if (spec.downsample) in = downsample(in);
  return to_level(fast_filter(in, pem_fast_tables(spec)), spec.glossiness);
}

std::vector<PemLevel> pem_exact_levels_cpu(const Image& probe, const std::vector<TexelRect>& regions,
                                           double exponent, uint32_t width, uint32_t height) {
  const PemLobe lobe = pem_lobe(exponent);
  const std::vector<double> norms = pem_exact_row_norms(lobe, probe.width, probe.height, width, height);
  std::vector<PemLevel> levels;
  for (const TexelRect& region : regions) {
    const ProbeSource src{&probe, region};
    levels.push_back(to_level(exact_level(src, lobe, width, height, norms), 1.0 - 1.0 / exponent));
  }
  return levels;
}

glm::dvec3 pem_level_sample(const PemLevel& level, const Direction& r) {
  if (!level.built()) return glm::dvec3(0.0);
  const glm::dvec2 uv = direction_to_uv(r);
  const glm::dvec3 v =
      bilinear(level.width, level.height, [&](uint32_t x, uint32_t y) { return level.texel(x, y); }, uv);
  // Past the centres of a polar row v clamps, so the row would be read at the direction's
  // azimuth all the way to the pole, where the azimuth is arbitrary (atan2 of signed zeros:
  // a normal of exactly +Y jumped by 7 % on a sunny probe's Lambert level). Blending toward
  // the row's mean, reached at the pole, makes the lookup continuous there. The mirror level
  // keeps the conventions' plain bilinear lookup, so that g -> 1 tends to the mirror exactly.
  const double fy = uv.y * level.height - 0.5;
  const double past = std::max(-fy, fy - double(level.height - 1));  // in [0, 0.5] past the row's centres
  if (!(past > 0.0) || level.glossiness >= 1.0) return v;
  const uint32_t row = fy < 0.0 ? 0 : level.height - 1;
  glm::dvec3 mean(0.0);
  for (uint32_t x = 0; x < level.width; ++x) mean += level.texel(x, row);
  const double t = 2.0 * past;
  return (1.0 - t) * v + t * mean / double(level.width);
}

glm::dvec3 pem_mirror_cloud_sample(const PemLevel& level, const Direction& r, double sigma) {
  if (!(sigma > 0.0)) return pem_level_sample(level, r);
  // Any frame around r: the taps are isotropic up to the spiral's turn.
  const glm::dvec3 helper = std::abs(r.y) < 0.9 ? glm::dvec3(0.0, 1.0, 0.0) : glm::dvec3(1.0, 0.0, 0.0);
  const glm::dvec3 e1 = glm::normalize(glm::cross(helper, r)), e2 = glm::cross(r, e1);
  glm::dvec3 sum(0.0);
  for (uint32_t i = 0; i < kPemCloudTaps; ++i) {
    const glm::dvec2 t = pem_cloud_tap(i) * sigma;
    sum += pem_level_sample(level, glm::normalize(r + e1 * t.x + e2 * t.y));
  }
  return sum / double(kPemCloudTaps);
}

glm::dvec3 pem_lookup(const PemStack& stack, const Direction& r, Glossiness g) {
  std::vector<double> variance;
  std::vector<uint32_t> index;
  for (uint32_t k = 0; k < stack.levels.size(); ++k)
    if (stack.levels[k].built()) {
      variance.push_back(pem_blend_variance(stack.levels[k].glossiness, stack.levels[k].height));
      index.push_back(k);
    }
  if (variance.empty()) return glm::dvec3(0.0);
  const PemBlend blend = pem_blend(variance, g);
  const PemLevel& low = stack.levels[index[blend.lower]];
  const double gv = std::clamp(g.value, 0.0, 1.0);
  const glm::dvec3 lower = low.glossiness >= 1.0 && gv < 1.0
                               ? pem_mirror_cloud_sample(low, r, pem_mirror_cloud_sigma((1.0 - gv) / (3.0 - 2.0 * gv), low.height))
                               : pem_level_sample(low, r);
  if (blend.t == 0.0) return lower;
  return (1.0 - blend.t) * lower + blend.t * pem_level_sample(stack.levels[index[blend.upper]], r);
}

RadiantEnergy pem_level_energy(const PemLevel& level) {
  RadiantEnergy total(0.0);
  if (!level.built()) return total;
  const TexelRect& fp = level.footprint;
  for (uint32_t y = fp.y0; y < fp.y1; ++y) {
    glm::dvec3 row(0.0);
    for (uint32_t i = 0; i < fp.width(); ++i) row += level.texel((fp.x0 + i) % level.width, y);
    total += row * texel_solid_angle(y, level.width, level.height);
  }
  return total;
}

Image pem_level_image(const PemLevel& level) {
  Image image = Image::make(level.width, level.height, 3);
  for (uint32_t y = 0; y < level.height; ++y)
    for (uint32_t x = 0; x < level.width; ++x) {
      const glm::dvec3 v = level.texel(x, y);
      float* p = image.at(x, y);
      p[0] = float(v.r), p[1] = float(v.g), p[2] = float(v.b);
    }
  return image;
}

glm::dvec3 exact_lobe_integral(const Image& probe, const TexelRect& region, const Direction& dir, Glossiness g) {
  const Direction r = glm::normalize(dir);
  const auto masked = [&](uint32_t x, uint32_t y) {
    return inside(region, x, y) ? glm::dvec3(probe.rgb(x, y)) : glm::dvec3(0.0);
  };
  const double s = pem_exponent(g);
  if (!std::isfinite(s)) return bilinear(probe.width, probe.height, masked, direction_to_uv(r));
  const double sigma = 1.0 / std::sqrt(s);
  const double texel = kPi / probe.height;
  if (sigma >= 2.0 * texel) {
    // The conventions' texel sum, the lobe normalised by the same sum over the whole
    // sphere (its analytic norm 2pi/(s+1) to within the midpoint rule's error).
    glm::dvec3 sum(0.0);
    double norm = 0.0;
    for (uint32_t y = 0; y < probe.height; ++y) {
      const double theta = row_theta(y, probe.height), st = std::sin(theta), ct = std::cos(theta);
      const double omega = texel_solid_angle(y, probe.width, probe.height);
      glm::dvec3 row(0.0);
      double row_weight = 0.0;
      for (uint32_t x = 0; x < probe.width; ++x) {
        const double phi = column_phi(x, probe.width);
        const Direction d = r - Direction{st * std::cos(phi), ct, st * std::sin(phi)};
        const double one_minus_cos = 0.5 * glm::dot(d, d);
        if (one_minus_cos >= 1.0) continue;
        const double w = std::exp(s * std::log1p(-one_minus_cos));
        row_weight += w;
        if (inside(region, x, y)) row += glm::dvec3(probe.rgb(x, y)) * w;
      }
      sum += row * omega;
      norm += row_weight * omega;
    }
    return norm > 0.0 ? sum / norm : glm::dvec3(0.0);
  }
  // A midpoint quadrature in the lobe's frame (polar angle a, azimuth b) of the bilinear
  // reconstruction, out to where cos^s a falls to 1e-16, nodes a quarter of the smaller of
  // the texel and the lobe apart; normalised by its own weights.
  const double cos_max = std::exp(std::log(1e-16) / s);
  const double a_max = std::acos(cos_max);
  const double h = std::min(texel, sigma) / 4.0;
  const int na = std::max(32, int(std::ceil(a_max / h)));
  const int nb = std::max(32, int(std::ceil(2.0 * kPi * std::sin(a_max) / h)));
  const Direction helper = std::abs(r.y) < 0.9 ? Direction{0, 1, 0} : Direction{1, 0, 0};
  const Direction t1 = glm::normalize(glm::cross(helper, r));
  const Direction t2 = glm::cross(r, t1);
  glm::dvec3 sum(0.0);
  double weights = 0.0;
  for (int ia = 0; ia < na; ++ia) {
    const double a = (ia + 0.5) * a_max / na;
    const double w = std::exp(s * std::log1p(-2.0 * std::pow(std::sin(0.5 * a), 2))) * std::sin(a);
    if (w == 0.0) continue;
    glm::dvec3 ring(0.0);
    for (int ib = 0; ib < nb; ++ib) {
      const double b = (ib + 0.5) * 2.0 * kPi / nb;
      const Direction omega = std::cos(a) * r + std::sin(a) * (std::cos(b) * t1 + std::sin(b) * t2);
      ring += bilinear(probe.width, probe.height, masked, direction_to_uv(omega));
    }
    sum += w * ring;
    weights += w * nb;
  }
  return weights > 0.0 ? sum / weights : bilinear(probe.width, probe.height, masked, direction_to_uv(r));
}

}  // namespace pem
