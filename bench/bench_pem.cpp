// PEM stacks: build time and memory on the GPU, fast vs exact error per level, the fit of
// the fast levels' exponents and the choice of the blend between levels (docs/pem.md).
// Not a test: run by hand.
//
//   bench_pem --bench [--budget S] [--probe FILE] [--json OUT.json]  GPU grid: N x probe size x filter
//   bench_pem --fit                                 fit s_k = a / V_k - b (CPU, double)
//   bench_pem --errors [--width W] [--n N]          fast vs exact per level (CPU reference)
//   bench_pem --lookup [--width W] [--lambda]       lookup error of blends, synthetic sky
//   bench_pem --lookup-smooth [--width W]           the same on a smooth probe
//   bench_pem --diag [--width W] [--n N] [--cpu]    energy per level, GPU (and CPU) builds
//   bench_pem --pole                                energy per level of one texel vs latitude
//   bench_pem --peer [--probe FILE]                 N = 64 build times and sampled-prefilter error per level
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "device.hpp"
#include "gpu/context.hpp"
#include "image/image_io.hpp"
#include "pem/pem_build.hpp"
#include "pem/pem_levels.hpp"
#include "pem/pem_stack.hpp"
#include "probe/equirect.hpp"
#include "probe/median_cut.hpp"

namespace {

void stderr_log(pem::LogLevel, std::string_view text) {
  std::fprintf(stderr, "bench_pem: %.*s\n", int(text.size()), text.data());
}


constexpr double kPi = std::numbers::pi;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A clear sky with a sun: blue zenith, bright horizon, dark ground, and a sun disc of 0.27 deg
// radius and radiance 1.6e5 at 40 deg elevation (texels on its edge hold their covered share).
pem::Image synthetic_sky(uint32_t width) {
  const uint32_t height = width / 2;
  pem::Image img = pem::Image::make(width, height, 3);
  const pem::Direction sun = glm::normalize(pem::Direction{std::cos(0.7), std::sin(0.7), 0.35});
  const double sun_radius = 0.27 * kPi / 180.0;
  const double sun_radiance = 1.6e5;
  const int sub = 8;
  for (uint32_t y = 0; y < height; ++y)
    for (uint32_t x = 0; x < width; ++x) {
      const pem::Direction d = pem::uv_to_direction({(x + 0.5) / width, (y + 0.5) / height});
      glm::dvec3 c;
      if (d.y > 0) {
        const double h = std::pow(1.0 - d.y, 4.0);
        c = glm::mix(glm::dvec3(0.15, 0.3, 0.8), glm::dvec3(0.9, 0.9, 1.0), h);
      } else {
        c = glm::dvec3(0.12, 0.1, 0.08) * (0.6 + 0.4 * std::exp(8.0 * d.y));
      }
      if (glm::dot(d, sun) > std::cos(sun_radius + 2.0 * kPi / width)) {
        int covered = 0;
        for (int sy = 0; sy < sub; ++sy)
          for (int sx = 0; sx < sub; ++sx) {
            const pem::Direction e =
                pem::uv_to_direction({(x + (sx + 0.5) / sub) / width, (y + (sy + 0.5) / sub) / height});
            covered += glm::dot(e, sun) > std::cos(sun_radius);
          }
        c += glm::dvec3(1.0, 0.95, 0.9) * (sun_radiance * covered / double(sub * sub));
      }
      float* p = img.at(x, y);
      p[0] = float(c.r), p[1] = float(c.g), p[2] = float(c.b);
    }
  return img;
}

// A smooth environment: a few broad lobes over a gradient (as tests/test_pem_stack.cpp).
pem::Image smooth_probe(uint32_t width) {
  pem::Image probe = pem::Image::make(width, width / 2, 3);
  const pem::Direction a = glm::normalize(pem::Direction{0.3, 0.8, -0.5});
  const pem::Direction b = glm::normalize(pem::Direction{-0.6, -0.2, 0.7});
  for (uint32_t y = 0; y < probe.height; ++y)
    for (uint32_t x = 0; x < probe.width; ++x) {
      const pem::Direction d = pem::uv_to_direction({(x + 0.5) / probe.width, (y + 0.5) / probe.height});
      const double la = std::exp(4.0 * (glm::dot(d, a) - 1.0)), lb = std::exp(2.0 * (glm::dot(d, b) - 1.0));
      float* p = probe.at(x, y);
      p[0] = float(0.5 + 0.3 * d.y + 3.0 * la + 1.0 * lb);
      p[1] = float(0.6 + 0.2 * d.y + 2.0 * la + 1.5 * lb);
      p[2] = float(0.8 + 0.1 * d.y + 1.0 * la + 2.0 * lb);
    }
  return probe;
}

std::vector<pem::Light> lights_for(const pem::Image& probe, uint32_t n) {
  auto set = pem::median_cut(probe, {n, pem::SplitMethod::MedianEnergy});
  if (!set.ok()) {
    std::fprintf(stderr, "median cut: %s\n", set.error().message.c_str());
    std::exit(1);
  }
  return set->lights;
}

// Solid-angle-weighted sum of |a - b|^2 and |b|^2 over a level (dense images).
void accumulate_error(const pem::Image& a, const pem::Image& b, double& err, double& ref) {
  for (uint32_t y = 0; y < a.height; ++y) {
    const double omega = pem::texel_solid_angle(y, a.width, a.height);
    for (uint32_t x = 0; x < a.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const double d = double(a.at(x, y)[c]) - double(b.at(x, y)[c]);
        err += omega * d * d;
        ref += omega * double(b.at(x, y)[c]) * double(b.at(x, y)[c]);
      }
  }
}

// ---- --fit -------------------------------------------------------------------------

struct Impulse {
  pem::TexelRect rect;
};

void run_fit() {
  std::printf("# Fit of the fast levels' exponents: fast level k vs the exact lobe integral with exponent\n"
              "# s, least squares (solid-angle weighted) over 15 single-texel sources, latitudes uniform\n"
              "# in cos(theta) over 5..85 deg from the pole, random phi; probe = factor x base width.\n"
              "# s_var = 1/V_k (variance match), s_fit = argmin, s_formula = the layout's formula.\n");
  std::printf("%6s %4s %3s %5s %4s %11s %9s %9s %9s %9s %9s %9s\n", "factor", "base", "k", "width", "step", "V_k",
              "s_var", "s_fit", "s_formula", "err(var)", "err(fit)", "err(form)");
  std::vector<double> reg_v, reg_s;
  for (uint32_t factor : {4u, 1u})
    for (uint32_t base : {64u, 128u, 256u, 512u}) {
      const uint32_t pw = base * factor, ph = pw / 2;
      pem::Image probe = pem::Image::make(pw, ph, 3, 0.0f);
      std::mt19937 rng(7);
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      std::vector<Impulse> impulses;
      const int count = 15;
      for (int i = 0; i < count; ++i) {
        const double c0 = std::cos(5.0 * kPi / 180), c1 = std::cos(85.0 * kPi / 180);
        const double theta = std::acos(c0 + (c1 - c0) * (i + 0.5) / count);
        const uint32_t y = std::min(ph - 1, uint32_t(theta / kPi * ph));
        const uint32_t x = std::min(pw - 1, uint32_t(unit(rng) * pw));
        probe.at(x, y)[0] = probe.at(x, y)[1] = probe.at(x, y)[2] = 1.0f;
        impulses.push_back({{x, y, x + 1, y + 1}});
      }
      const pem::PemLayout layout = pem::pem_layout(base).value();
      // The fast chain, with one more a-trous level past the last pyramid level to see how
      // near the pyramid itself comes to Lambert.
      std::vector<pem::PemLevelSpec> specs(layout.levels.begin(), layout.levels.end() - 1);
      {
        pem::PemLevelSpec extra = specs.back();
        extra.downsample = extra.prefilter = false;
        extra.tap_step = std::max(1u, extra.tap_step * 2);
        extra.variance += std::pow(extra.tap_step * kPi / extra.height, 2);
        extra.exponent = 0.0;
        if (2 * extra.tap_step < extra.height) specs.push_back(extra);
      }
      std::vector<std::vector<pem::Image>> fast(specs.size());
      for (const Impulse& imp : impulses) {
        pem::PemLevel level = pem::pem_level0_cpu(probe, imp.rect, base);
        for (size_t k = 1; k < specs.size(); ++k) {
          level = pem::pem_fast_level_cpu(level, specs[k]);
          fast[k].push_back(pem::pem_level_image(level));
        }
      }
      std::vector<pem::TexelRect> rects;
      for (const Impulse& imp : impulses) rects.push_back(imp.rect);
      const auto residual = [&](size_t k, double s) {
        double err = 0, ref = 0;
        const auto x = pem::pem_exact_levels_cpu(probe, rects, s, specs[k].width, specs[k].height);
        for (size_t i = 0; i < impulses.size(); ++i) accumulate_error(fast[k][i], pem::pem_level_image(x[i]), err, ref);
        return std::sqrt(err / ref);
      };
      for (size_t k = 1; k < specs.size(); ++k) {
        const double v = specs[k].variance;
        const double s_var = 1.0 / v;
        // Golden-section search on log s.
        double lo = std::log(s_var / 8.0), hi = std::log(s_var * 2.0);
        const double gr = (std::sqrt(5.0) - 1.0) / 2.0;
        double a = hi - gr * (hi - lo), b = lo + gr * (hi - lo);
        double fa = residual(k, std::exp(a)), fb = residual(k, std::exp(b));
        for (int it = 0; it < 40 && hi - lo > 1e-4; ++it) {
          if (fa < fb) {
            hi = b, b = a, fb = fa, a = hi - gr * (hi - lo), fa = residual(k, std::exp(a));
          } else {
            lo = a, a = b, fa = fb, b = lo + gr * (hi - lo), fb = residual(k, std::exp(b));
          }
        }
        const double s_fit = std::exp(0.5 * (lo + hi));
        const bool extra = k + 1 == layout.levels.size();
        const double s_form = extra ? 0.0 : specs[k].exponent;
        if (!extra && factor == 4) reg_v.push_back(v), reg_s.push_back(s_fit);
        std::printf("%6u %4u %3zu %5u %4u %11.4e %9.3f %9.3f %9.3f %9.4f %9.4f %9.4f%s\n", factor, base, k,
                    specs[k].width, specs[k].tap_step, v, s_var, s_fit, s_form, residual(k, s_var),
                    residual(k, s_fit), extra ? 0.0 : residual(k, s_form), extra ? "  (extra a-trous level)" : "");
        if (extra) std::printf("%6u %4u %3s %5u %4s %11s %9s %9s %9s %9s %9s %9.4f  (that level vs Lambert)\n",
                               factor, base, "", specs[k].width, "", "", "", "", "1", "", "", residual(k, 1.0));
      }
      std::fflush(stdout);
    }
  // s = a / V - b by least squares in relative terms: minimise sum ((a/V - b)/s_fit - 1)^2.
  double m11 = 0, m12 = 0, m22 = 0, r1 = 0, r2 = 0;
  for (size_t i = 0; i < reg_v.size(); ++i) {
    const double x1 = 1.0 / (reg_v[i] * reg_s[i]), x2 = -1.0 / reg_s[i];
    m11 += x1 * x1, m12 += x1 * x2, m22 += x2 * x2, r1 += x1, r2 += x2;
  }
  const double det = m11 * m22 - m12 * m12;
  std::printf("# least squares over the factor-4 rows: s_k = %.4f / V_k - %.4f\n", (r1 * m22 - r2 * m12) / det,
              (m11 * r2 - m12 * r1) / det);
}

// ---- --errors ------------------------------------------------------------------------

void run_errors(const pem::Image& probe, const std::vector<uint32_t>& ns) {
  const pem::PemLayout layout = pem::pem_layout(std::min(256u, probe.width)).value();
  std::printf("# Fast vs exact per level, CPU reference, probe %ux%u, base %u\n", probe.width, probe.height,
              layout.base_width);
  std::printf("%4s %3s %5s %9s %9s %12s %12s\n", "N", "k", "width", "g_k", "s_k", "relL2", "max|rel|>1%pk");
  for (uint32_t n : ns) {
    const auto lights = lights_for(probe, n);
    pem::PemBuildParams params;
    params.base_width = layout.base_width;
    params.filter = pem::PemFilter::Fast;
    const auto t0 = std::chrono::steady_clock::now();
    const pem::PemSet fast = pem::build_pem_set_cpu(probe, lights, params);
    const double t_fast = seconds_since(t0);
    params.filter = pem::PemFilter::Exact;
    const auto t1 = std::chrono::steady_clock::now();
    const pem::PemSet exact = pem::build_pem_set_cpu(probe, lights, params);
    const double t_exact = seconds_since(t1);
    for (size_t k = 0; k < layout.levels.size(); ++k) {
      double err = 0, ref = 0;
      pem::Image fsum = pem::Image::make(layout.levels[k].width, layout.levels[k].height, 3);
      pem::Image xsum = fsum;
      for (size_t i = 0; i < lights.size(); ++i) {
        const pem::Image f = pem::pem_level_image(fast.stacks[i].levels[k]);
        const pem::Image x = pem::pem_level_image(exact.stacks[i].levels[k]);
        accumulate_error(f, x, err, ref);
        for (size_t p = 0; p < f.pixels.size(); ++p) fsum.pixels[p] += f.pixels[p], xsum.pixels[p] += x.pixels[p];
      }
      // Largest relative error of the summed level over texels above 1% of its peak.
      float peak = 0;
      for (float v : xsum.pixels) peak = std::max(peak, v);
      double worst = 0;
      for (size_t p = 0; p < xsum.pixels.size(); ++p)
        if (xsum.pixels[p] > 0.01f * peak)
          worst = std::max(worst, std::abs(double(fsum.pixels[p]) - xsum.pixels[p]) / xsum.pixels[p]);
      std::printf("%4u %3zu %5u %9.6f %9.3f %12.4f %12.4f\n", n, k, layout.levels[k].width,
                  layout.levels[k].glossiness, layout.levels[k].exponent, std::sqrt(err / ref), worst);
    }
    std::printf("# N=%u CPU build: fast %.2f s, exact %.2f s, %zu / %zu bytes\n", n, t_fast, t_exact, fast.bytes(),
                exact.bytes());
    std::fflush(stdout);
  }
}

// ---- --lookup -----------------------------------------------------------------------
// Lookup error against exact_lobe_integral for two ways of blending levels: linear in
// b = sqrt(1 - g) and linear in u = 1/(s + 2) = (1 - g)/(3 - 2g).

// Linear in x(g) between the levels' x, for x = u(g) = 1/(s + 2) or b(g) = sqrt(1 - g).
glm::dvec3 lookup_linear(const pem::PemStack& stack, const pem::Direction& r, double g, bool in_b) {
  const auto u_of = [&](double gl) { return in_b ? std::sqrt(1.0 - gl) : (1.0 - gl) / (3.0 - 2.0 * gl); };
  const double u = u_of(g);
  const auto& lv = stack.levels;
  if (u <= u_of(lv.front().glossiness)) return pem::pem_level_sample(lv.front(), r);
  for (size_t k = 0; k + 1 < lv.size(); ++k) {
    const double u0 = u_of(lv[k].glossiness), u1 = u_of(lv[k + 1].glossiness);
    if (u <= u1) {
      const double t = (u - u0) / (u1 - u0);
      return (1 - t) * pem::pem_level_sample(lv[k], r) + t * pem::pem_level_sample(lv[k + 1], r);
    }
  }
  return pem::pem_level_sample(lv.back(), r);
}

// The library's weight (pem_blend), generalised: L2-optimal for a Gaussian source of
// variance lambda * v (lambda = 0: a point source, as pem_blend).
glm::dvec3 lookup_l2(const pem::PemStack& stack, const pem::Direction& r, double g, double lambda = 0.0) {
  const auto& lv = stack.levels;
  const auto v_of = [&](size_t k) {
    if (k == 0) return std::pow(kPi / lv[0].height, 2) / 4.0;
    const double gl = lv[k].glossiness;
    return (1.0 - gl) / (3.0 - 2.0 * gl);
  };
  const double v = (1.0 - g) / (3.0 - 2.0 * g);
  if (v <= v_of(0)) return pem::pem_level_sample(lv.front(), r);
  for (size_t k = 0; k + 1 < lv.size(); ++k) {
    const double va = v_of(k), vb = v_of(k + 1);
    if (v <= vb) {
      const double src = 2.0 * lambda * v;
      const auto A = [&](double x, double y) { return 1.0 / (x + y + src); };
      double t = (A(va, va) - A(va, vb) - A(va, v) + A(vb, v)) / (A(va, va) + A(vb, vb) - 2 * A(va, vb));
      t = std::clamp(t, 0.0, 1.0);
      return (1 - t) * pem::pem_level_sample(lv[k], r) + t * pem::pem_level_sample(lv[k + 1], r);
    }
  }
  return pem::pem_level_sample(lv.back(), r);
}

void run_lookup(const pem::Image& probe, uint32_t base, bool lambda_sweep) {
  std::vector<pem::Light> one(1);
  one[0].rect = {0, 0, probe.width, probe.height};
  std::mt19937 rng(3);
  std::normal_distribution<double> nd;
  std::vector<pem::Direction> dirs;
  for (int i = 0; i < 48; ++i) dirs.push_back(glm::normalize(pem::Direction{nd(rng), nd(rng), nd(rng)}));
  // Directions near the brightest texel too (the sun), where the lobes' shapes matter most.
  uint32_t bx = 0, by = 0;
  float best = -1;
  for (uint32_t y = 0; y < probe.height; ++y)
    for (uint32_t x = 0; x < probe.width; ++x)
      if (probe.at(x, y)[1] > best) best = probe.at(x, y)[1], bx = x, by = y;
  const pem::Direction peak = pem::uv_to_direction({(bx + 0.5) / probe.width, (by + 0.5) / probe.height});
  for (int i = 0; i < 48; ++i) dirs.push_back(glm::normalize(peak + 0.15 * pem::Direction{nd(rng), nd(rng), nd(rng)}));
  std::printf("# lookup error, probe %ux%u base %u, N=1: relative RMS over %zu directions (half near the peak)\n",
              probe.width, probe.height, base, dirs.size());
  std::printf("# b: linear in sqrt(1-g); u: linear in 1/(s+2); L2: pem_lookup (pem_blend)\n");
  std::printf("%8s %9s %9s %9s %9s %9s %9s\n", "g", "fast b", "fast u", "fast L2", "exact b", "exact u", "exact L2");
  pem::PemBuildParams p;
  p.base_width = base;
  p.filter = pem::PemFilter::Fast;
  const pem::PemSet fast = pem::build_pem_set_cpu(probe, one, p);
  p.filter = pem::PemFilter::Exact;
  const pem::PemSet exact = pem::build_pem_set_cpu(probe, one, p);
  if (lambda_sweep) {
    std::printf("# exact set, L2 blend with source variance lambda * v: mean relative RMS over g in (0, 0.999]\n");
    for (double lambda : {0.0, 0.1, 0.25, 0.5, 1.0, 2.0, 4.0}) {
      double total = 0;
      int count = 0;
      for (double g : {0.2, 0.4, 0.5, 0.6, 0.7, 0.8, 0.85, 0.9, 0.93, 0.95, 0.97, 0.98, 0.99, 0.993, 0.996, 0.998, 0.999}) {
        double e = 0, ref = 0;
        for (const auto& r : dirs) {
          const glm::dvec3 x = pem::exact_lobe_integral(probe, one[0].rect, r, pem::Glossiness{g});
          const glm::dvec3 v = lookup_l2(exact.stacks[0], r, g, lambda);
          e += glm::dot(v - x, v - x);
          ref += glm::dot(x, x);
        }
        total += std::sqrt(e / ref);
        ++count;
      }
      std::printf("lambda %.2f: %.4f\n", lambda, total / count);
    }
    return;
  }
  for (double g : {0.0, 0.2, 0.4, 0.5, 0.6, 0.7, 0.8, 0.85, 0.9, 0.93, 0.95, 0.97, 0.98, 0.99, 0.993, 0.996, 0.998,
                   0.999, 0.9995}) {
    double e[6] = {0, 0, 0, 0, 0, 0}, ref = 0;
    for (const auto& r : dirs) {
      const glm::dvec3 x = pem::exact_lobe_integral(probe, one[0].rect, r, pem::Glossiness{g});
      const glm::dvec3 v[6] = {lookup_linear(fast.stacks[0], r, g, true), lookup_linear(fast.stacks[0], r, g, false),
                               pem::pem_lookup(fast.stacks[0], r, pem::Glossiness{g}),
                               lookup_linear(exact.stacks[0], r, g, true), lookup_linear(exact.stacks[0], r, g, false),
                               pem::pem_lookup(exact.stacks[0], r, pem::Glossiness{g})};
      for (int i = 0; i < 6; ++i) e[i] += glm::dot(v[i] - x, v[i] - x);
      ref += glm::dot(x, x);
    }
    std::printf("%8.4f", g);
    for (int i = 0; i < 6; ++i) std::printf(" %9.4f", std::sqrt(e[i] / ref));
    std::printf("\n");
  }
}

// ---- --bench ------------------------------------------------------------------------

// Estimated inner-loop iterations of an exact build (the same estimate as the builder's).
double exact_cost(const pem::Image& probe, const std::vector<pem::Light>& lights, uint32_t base) {
  const pem::PemLayout layout = pem::pem_layout(base).value();
  double total = 0;
  for (size_t k = 1; k < layout.levels.size(); ++k) {
    const auto& spec = layout.levels[k];
    const pem::PemLobe lobe = pem::pem_lobe(spec.exponent);
    for (const auto& l : lights) {
      const pem::TexelRect fp =
          pem::pem_exact_footprint(l.rect, probe.width, probe.height, lobe.reach, spec.width, spec.height);
      const double cap = std::min(1.0, 1.0 - std::cos(lobe.reach)) * probe.width * probe.height;
      total += double(fp.texels()) * std::min(double(l.rect.texels()), cap);
    }
  }
  return total;
}

struct LevelError {
  double rel_l2 = 0, worst = 0;
};

std::vector<LevelError> level_errors(const pem::PemSet& fast, const pem::PemSet& exact) {
  std::vector<LevelError> out;
  for (size_t k = 0; k < fast.stacks[0].levels.size(); ++k) {
    const auto& l0 = fast.stacks[0].levels[k];
    pem::Image fsum = pem::Image::make(l0.width, l0.height, 3), xsum = fsum;
    for (size_t i = 0; i < fast.stacks.size(); ++i) {
      const pem::Image f = pem::pem_level_image(fast.stacks[i].levels[k]);
      const pem::Image x = pem::pem_level_image(exact.stacks[i].levels[k]);
      for (size_t p = 0; p < f.pixels.size(); ++p) fsum.pixels[p] += f.pixels[p], xsum.pixels[p] += x.pixels[p];
    }
    LevelError e;
    double err = 0, ref = 0;
    accumulate_error(fsum, xsum, err, ref);
    e.rel_l2 = std::sqrt(err / ref);
    float peak = 0;
    for (float v : xsum.pixels) peak = std::max(peak, v);
    for (size_t p = 0; p < xsum.pixels.size(); ++p)
      if (xsum.pixels[p] > 0.01f * peak)
        e.worst = std::max(e.worst, std::abs(double(fsum.pixels[p]) - xsum.pixels[p]) / xsum.pixels[p]);
    out.push_back(e);
  }
  return out;
}

// The probe's mip chain (2 x 2 box averages) down to 8 x 4, for filtered importance sampling.
std::vector<pem::Image> mip_chain(const pem::Image& probe) {
  std::vector<pem::Image> chain{probe};
  while (chain.back().width >= 16 && chain.back().width % 2 == 0 && chain.back().height % 2 == 0) {
    const pem::Image& a = chain.back();
    pem::Image b = pem::Image::make(a.width / 2, a.height / 2, 3);
    for (uint32_t y = 0; y < b.height; ++y)
      for (uint32_t x = 0; x < b.width; ++x)
        for (int c = 0; c < 3; ++c)
          b.at(x, y)[c] = 0.25f * (a.at(2 * x, 2 * y)[c] + a.at(2 * x + 1, 2 * y)[c] + a.at(2 * x, 2 * y + 1)[c] +
                                   a.at(2 * x + 1, 2 * y + 1)[c]);
    chain.push_back(std::move(b));
  }
  return chain;
}

// A Monte Carlo estimate of each texel of a level, as an importance-sampling prefilter
// computes it (the glTF-IBL-Sampler's method): `samples` directions drawn from the level's
// normalised cos^s lobe around the texel centre, each read from the probe's mip chain at
// the level of detail of its sample's solid angle (Krivanek & Colbert 2008: lod =
// log2(omega_sample / omega_texel) / 2 + 1, trilinear), averaged.
pem::Image sampled_level(const std::vector<pem::Image>& mips, const pem::PemLevel& level, double exponent,
                         uint32_t samples, std::mt19937_64& rng) {
  const pem::Image& probe = mips[0];
  const double texel_omega = 4.0 * std::numbers::pi / (double(probe.width) * probe.height);
  const auto read = [&](const pem::Direction& d, double lod) {
    lod = std::clamp(lod, 0.0, double(mips.size() - 1));
    const auto lo = size_t(std::floor(lod));
    const size_t hi = std::min(lo + 1, mips.size() - 1);
    const glm::dvec2 uv = pem::direction_to_uv(d);
    const double t = lod - double(lo);
    return (1.0 - t) * pem::sample_bilinear(mips[lo], uv) + t * pem::sample_bilinear(mips[hi], uv);
  };
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  pem::Image out = pem::Image::make(level.width, level.height, 3);
  for (uint32_t y = 0; y < level.height; ++y)
    for (uint32_t x = 0; x < level.width; ++x) {
      const pem::Direction r = pem::uv_to_direction({(x + 0.5) / level.width, (y + 0.5) / level.height});
      const glm::dvec3 a = std::abs(r.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
      const glm::dvec3 t = glm::normalize(glm::cross(a, r)), b = glm::cross(r, t);
      glm::dvec3 sum(0.0);
      for (uint32_t i = 0; i < samples; ++i) {
        const double c = std::pow(u01(rng), 1.0 / (exponent + 1.0)), sn = std::sqrt(std::max(0.0, 1.0 - c * c));
        const double phi = 2.0 * std::numbers::pi * u01(rng);
        const glm::dvec3 d = c * r + sn * (std::cos(phi) * t + std::sin(phi) * b);
        const double pdf = (exponent + 1.0) / (2.0 * std::numbers::pi) * std::pow(c, exponent);
        sum += read(d, 0.5 * std::log2(1.0 / (samples * pdf * texel_omega)) + 1.0);
      }
      const glm::dvec3 v = sum / double(samples);
      for (int ch = 0; ch < 3; ++ch) out.at(x, y)[ch] = float(v[ch]);
    }
  return out;
}

// Fast and exact builds of N = 64 on one probe, and the error an importance-sampling
// prefilter reaches at 16..1024 samples per texel, per pyramid level, against the exact
// level (N = 1): the figures for comparing with a sampling peer at equal error.
int run_peer(const pem::Image& probe) {
  auto ctx = pem::api::open_device({"", stderr_log});
  if (!ctx.ok()) return 1;
  std::printf("# probe %ux%u, base 256\n", probe.width, probe.height);
  const auto timed = [&](uint32_t n, pem::PemFilter f) {
    pem::PemBuildParams p;
    p.filter = f;
    pem::PemBuildStats stats;
    auto set = pem::build_pem_set_gpu(**ctx, probe, lights_for(probe, n), p, &stats);
    if (!set.ok()) {
      std::fprintf(stderr, "build failed: %s\n", set.error().message.c_str());
      std::exit(1);
    }
    return std::make_pair(std::move(set).value(), stats.seconds);
  };
  timed(4, pem::PemFilter::Fast);  // pipelines compiled once
  const auto fast64 = timed(64, pem::PemFilter::Fast);
  const auto exact64 = timed(64, pem::PemFilter::Exact);
  const auto fast1 = timed(1, pem::PemFilter::Fast);
  const auto exact1 = timed(1, pem::PemFilter::Exact);
  std::printf("build N=64: fast %.3f s, exact %.3f s\n", fast64.second, exact64.second);
  const auto layout = pem::pem_layout(256);
  if (!layout.ok()) return 1;
  std::mt19937_64 rng(7);
  const std::vector<pem::Image> mips = mip_chain(probe);
  std::printf("%5s %9s %8s %10s", "level", "g", "s", "fast");
  const uint32_t counts[] = {16, 64, 256, 1024};
  for (uint32_t k : counts) std::printf(" %9s%u", "mc", k);
  std::printf("\n");
  const auto& stack_x = exact1.first.stacks[0];
  for (size_t k = 1; k + 1 < stack_x.levels.size(); ++k) {
    const pem::Image exact = pem::pem_level_image(stack_x.levels[k]);
    const pem::Image fast = pem::pem_level_image(fast1.first.stacks[0].levels[k]);
    double err = 0, ref = 0;
    accumulate_error(fast, exact, err, ref);
    const double s_k = layout->levels[k].exponent;
    std::printf("%5zu %9.6f %8.2f %10.4f", k, stack_x.levels[k].glossiness, s_k, std::sqrt(err / ref));
    for (uint32_t count : counts) {
      const pem::Image mc = sampled_level(mips, stack_x.levels[k], s_k, count, rng);
      double e = 0, r = 0;
      accumulate_error(mc, exact, e, r);
      std::printf(" %10.4f", std::sqrt(e / r));
    }
    std::printf("\n");
    std::fflush(stdout);
  }
  return 0;
}

// Energy of each level summed over the stacks, GPU fast and exact (and the CPU exact
// levels 3 and 5 of one stack with --cpu), against the probe's: a quick consistency check.
int run_diag(uint32_t width, uint32_t n, bool cpu) {
  auto ctx = pem::api::open_device({"", stderr_log});
  if (!ctx.ok()) return 1;
  const pem::Image probe = synthetic_sky(width);
  const auto lights = lights_for(probe, n);
  for (pem::PemFilter f : {pem::PemFilter::Fast, pem::PemFilter::Exact}) {
    pem::PemBuildParams p;
    p.filter = f;
    auto set = pem::build_pem_set_gpu(**ctx, probe, lights, p);
    if (!set.ok()) return 1;
    std::printf("%s:", f == pem::PemFilter::Fast ? "fast" : "exact");
    for (size_t k = 0; k < set->stacks[0].levels.size(); ++k) {
      pem::RadiantEnergy e(0.0);
      for (const auto& st : set->stacks) e += pem::pem_level_energy(st.levels[k]);
      std::printf(" L%zu %.6g", k, e.g);
    }
    std::printf("\n");
  }
  if (cpu) {
    const auto layout = pem::pem_layout(256).value();
    for (size_t k : {3u, 5u}) {
      const auto& spec = layout.levels[k];
      const auto l = pem::pem_exact_levels_cpu(probe, {{0, 0, probe.width, probe.height}}, spec.exponent, spec.width,
                                               spec.height);
      std::printf("cpu exact N=1 L%zu %.6g\n", k, pem::pem_level_energy(l[0]).g);
    }
  }
  pem::RadiantEnergy total(0.0);
  for (uint32_t y = 0; y < probe.height; ++y)
    for (uint32_t x = 0; x < probe.width; ++x)
      total += glm::dvec3(probe.rgb(x, y)) * pem::texel_solid_angle(y, probe.width, probe.height);
  std::printf("probe energy %.6g\n", total.g);
  return 0;
}

// Energy kept per level by a single texel at several distances from the pole (GPU build,
// 512 x 256 probe, base 256): fast keeps it exactly; exact samples the lobe integral at texel
// centres, whose midpoint sum is high for a point near a pole at the coarse levels.
int run_pole() {
  auto ctx = pem::api::open_device({"", stderr_log});
  if (!ctx.ok()) return 1;
  std::printf("# single texel, probe 512x256, base 256: level energy / texel energy - 1, per level\n");
  for (uint32_t row : {0u, 2u, 7u, 14u, 21u, 28u, 43u, 64u, 128u}) {
    pem::Image probe = pem::Image::make(512, 256, 3, 0.0f);
    probe.at(100, row)[0] = probe.at(100, row)[1] = probe.at(100, row)[2] = 1.0f;
    std::vector<pem::Light> one(1);
    one[0].rect = {0, 0, 512, 256};
    const double e = pem::texel_solid_angle(row, 512, 256);
    for (pem::PemFilter f : {pem::PemFilter::Fast, pem::PemFilter::Exact}) {
      pem::PemBuildParams p;
      p.filter = f;
      auto set = pem::build_pem_set_gpu(**ctx, probe, one, p);
      if (!set.ok()) return 1;
      std::printf("theta %6.2f deg %5s:", (row + 0.5) * 180.0 / 256, f == pem::PemFilter::Fast ? "fast" : "exact");
      for (const auto& l : set->stacks[0].levels) std::printf(" %+8.4f%%", 100.0 * (pem::pem_level_energy(l).g / e - 1.0));
      std::printf("\n");
    }
  }
  return 0;
}

// The probe widths the build grid measures.
constexpr uint32_t kBenchWidths[] = {256, 1024, 2048};

// One point of the build grid; the grid as JSON (docs/pem-build.json) is what
// scripts/plot_figures.py draws docs/pem-build.png from.
struct BenchPoint {
  uint32_t width = 0, n = 0;
  bool exact = false;
  double seconds = 0.0, gpu_seconds = 0.0, ratio = 0.0;
  size_t stack_bytes = 0, device_bytes = 0;
  double lobe_evaluations = 0.0;
  uint32_t submissions = 0;
};

int write_bench_json(const std::vector<BenchPoint>& points, const std::string& device, double budget,
                     const std::string& path) {
  nlohmann::json rows = nlohmann::json::array();
  for (const BenchPoint& p : points)
    rows.push_back({{"probe_width", p.width},
                    {"lights", p.n},
                    {"filter", p.exact ? "exact" : "fast"},
                    {"build_s", p.seconds},
                    {"gpu_s", p.gpu_seconds},
                    {"ratio_to_one_light", p.ratio},
                    {"stack_bytes", p.stack_bytes},
                    {"device_bytes", p.device_bytes},
                    {"loop_iterations", p.lobe_evaluations},
                    {"submissions", p.submissions}});
  const nlohmann::json j = {{"device", device},
                            {"exact_budget_s", budget},
                            {"times", "wall seconds of build_pem_set_gpu including upload and readback; fast: median "
                                      "of eleven builds, exact: one build"},
                            {"points", rows}};
  std::ofstream out(path);
  out << j.dump(2) << "\n";
  out.close();
  if (!out) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    return 1;
  }
  std::printf("# wrote %s\n", path.c_str());
  return 0;
}

int run_bench(double budget, const std::string& probe_file, const std::string& json_file) {
  auto ctx = pem::api::open_device({"", stderr_log});
  if (!ctx.ok()) {
    std::fprintf(stderr, "no Vulkan context: %s\n", ctx.error().message.c_str());
    return 1;
  }
  pem::gpu::Context& gpu = **ctx;
  std::printf("# device: %s (%s), budget %.0f s per exact point\n", gpu.info().name.c_str(), gpu.info().type.c_str(),
              budget);
  const auto build = [&](const pem::Image& probe, const std::vector<pem::Light>& lights, pem::PemFilter f,
                         pem::PemBuildStats& stats) {
    pem::PemBuildParams p;
    p.filter = f;
    auto set = pem::build_pem_set_gpu(gpu, probe, lights, p, &stats);
    if (!set.ok()) {
      std::fprintf(stderr, "build failed: %s\n", set.error().message.c_str());
      std::exit(1);
    }
    return std::move(set).value();
  };
  {  // Warm-up: pipelines compiled once.
    pem::PemBuildStats s;
    const pem::Image small = synthetic_sky(64);
    build(small, lights_for(small, 4), pem::PemFilter::Fast, s);
    build(small, lights_for(small, 4), pem::PemFilter::Exact, s);
  }
  double exact_rate = 0.0;  // iterations per second, from the points run so far
  std::vector<BenchPoint> points;
  std::printf("%6s %4s %6s %9s %9s %8s %12s %12s %10s %8s\n", "probe", "N", "filter", "build_s", "gpu_s", "x_N=1",
              "stack_bytes", "device_bytes", "iters", "submits");
  for (uint32_t width : kBenchWidths) {
    pem::Image probe;
    if (probe_file.empty()) {
      probe = synthetic_sky(width);
    } else {
      auto loaded = pem::read_probe(probe_file);
      if (!loaded.ok()) return 1;
      probe = std::move(loaded->image);
      if (probe.width != width) continue;
    }
    double t1[2] = {0, 0};
    std::vector<LevelError> errors;
    for (uint32_t n : {1u, 16u, 64u, 256u}) {
      const auto lights = lights_for(probe, n);
      pem::PemSet sets[2];
      bool have[2] = {false, false};
      for (int fi = 0; fi < 2; ++fi) {
        const pem::PemFilter f = fi == 0 ? pem::PemFilter::Fast : pem::PemFilter::Exact;
        if (f == pem::PemFilter::Exact && exact_rate > 0.0) {
          const double predicted = exact_cost(probe, lights, 256) / exact_rate;
          if (predicted > budget) {
            std::printf("%6u %4u %6s   skipped: predicted %.0f s > budget\n", width, n, "exact", predicted);
            continue;
          }
        }
        // Fast builds take a tenth of a second, where a shared machine's noise is large: the
        // median of eleven.
        pem::PemBuildStats stats;
        sets[fi] = build(probe, lights, f, stats);
        if (f == pem::PemFilter::Fast) {
          std::vector<pem::PemBuildStats> runs{stats};
          for (int r = 0; r < 10; ++r) build(probe, lights, f, runs.emplace_back());
          std::sort(runs.begin(), runs.end(), [](const auto& a, const auto& b) { return a.seconds < b.seconds; });
          stats = runs[5];
        }
        have[fi] = true;
        if (n == 1) t1[fi] = stats.seconds;
        if (f == pem::PemFilter::Exact && stats.gpu_seconds > 0.05)
          exact_rate = double(stats.lobe_evaluations) / stats.gpu_seconds;
        points.push_back({width, n, fi == 1, stats.seconds, stats.gpu_seconds, t1[fi] > 0 ? stats.seconds / t1[fi] : 0.0,
                          sets[fi].bytes(), stats.device_bytes, double(stats.lobe_evaluations), stats.submissions});
        std::printf("%6u %4u %6s %9.3f %9.3f %8.2f %12zu %12zu %10.3g %8u\n", width, n, fi == 0 ? "fast" : "exact",
                    stats.seconds, stats.gpu_seconds, t1[fi] > 0 ? stats.seconds / t1[fi] : 0.0, sets[fi].bytes(),
                    stats.device_bytes, double(stats.lobe_evaluations), stats.submissions);
        std::fflush(stdout);
      }
      if (n == 16 && have[0] && have[1]) errors = level_errors(sets[0], sets[1]);
      if (n > 1)
        for (int fi = 0; fi < 2; ++fi) {
          if (!have[fi]) continue;
          std::printf("#   %s N=%u footprint area / level area per level:", fi == 0 ? "fast" : "exact", n);
          for (size_t k = 0; k < sets[fi].stacks[0].levels.size(); ++k) {
            uint64_t area = 0;
            for (const auto& st : sets[fi].stacks) area += st.levels[k].footprint.texels();
            const auto& l = sets[fi].stacks[0].levels[k];
            std::printf(" %.2f", double(area) / (double(l.width) * l.height));
          }
          std::printf("\n");
        }
    }
    if (!errors.empty()) {
      std::printf("# %u: fast vs exact at N=16, per level: relative L2 (largest relative error over texels > 1%% of peak)\n#",
                  width);
      for (size_t k = 0; k < errors.size(); ++k) std::printf("  L%zu %.4f (%.3f)", k, errors[k].rel_l2, errors[k].worst);
      std::printf("\n");
    }
  }
  return json_file.empty() ? 0 : write_bench_json(points, gpu.info().name, budget, json_file);
}

}  // namespace

pem::Image load_shared_probe(const std::string& name) {
  auto p = pem::read_probe(std::string(PEM_SOURCE_DIR) + "/../shared/assets/probes/" + name);
  if (!p.ok()) {
    std::fprintf(stderr, "%s\n", p.error().message.c_str());
    std::exit(1);
  }
  return std::move(p->image);
}

int main(int argc, char** argv) {
  std::string mode = "--bench", probe_file, json_file;
  uint32_t width = 256, n = 16;
  double budget = 60.0;
  bool cpu = false, lambda_sweep = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--fit" || a == "--errors" || a == "--bench" || a == "--lookup" || a == "--lookup-smooth" || a == "--diag" ||
        a == "--pole" || a == "--peer")
      mode = a;
    else if (a == "--width" && i + 1 < argc) width = uint32_t(std::stoul(argv[++i]));
    else if (a == "--n" && i + 1 < argc) n = uint32_t(std::stoul(argv[++i]));
    else if (a == "--budget" && i + 1 < argc) budget = std::stod(argv[++i]);
    else if (a == "--probe" && i + 1 < argc) probe_file = argv[++i];
    else if (a == "--json" && i + 1 < argc) json_file = argv[++i];
    else if (a == "--cpu") cpu = true;
    else if (a == "--lambda") lambda_sweep = true;
    else {
      std::fprintf(stderr,
                   "usage: bench_pem [--fit | --errors | --bench | --lookup | --lookup-smooth | --diag | --peer]\n"
                   "                 [--width W] [--n N] [--budget S] [--probe FILE] [--json OUT.json] [--cpu] [--lambda]\n");
      return 2;
    }
  }
  const auto load = [&](uint32_t w) {
    if (probe_file.empty()) return synthetic_sky(w);
    auto p = pem::read_probe(probe_file);
    if (!p.ok()) {
      std::fprintf(stderr, "%s\n", p.error().message.c_str());
      std::exit(1);
    }
    return std::move(p->image);
  };
  if (mode == "--fit") {
    run_fit();
  } else if (mode == "--peer") {
    return run_peer(probe_file.empty() ? load_shared_probe("spiaggia_di_mondello_1k.hdr") : load(0));
  } else if (mode == "--pole") {
    return run_pole();
  } else if (mode == "--diag") {
    return run_diag(width, n, cpu);
  } else if (mode == "--lookup-smooth") {
    run_lookup(smooth_probe(width), std::min(256u, width), lambda_sweep);
  } else if (mode == "--lookup") {
    run_lookup(load(width), std::min(256u, width), lambda_sweep);
  } else if (mode == "--errors") {
    run_errors(load(width), {1, n});
  } else {
    return run_bench(budget, probe_file, json_file);
  }
  return 0;
}
