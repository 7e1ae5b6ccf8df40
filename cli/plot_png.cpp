#include "plot_png.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <limits>

#include "bitmap_font.hpp"

namespace pem::cli {
namespace {

constexpr Rgb kBackground{1, 1, 1};
constexpr Rgb kAxis{0.15f, 0.15f, 0.15f};
constexpr Rgb kGrid{0.88f, 0.88f, 0.88f};
constexpr Rgb kPem{0.10f, 0.35f, 0.80f};
constexpr Rgb kReference{0.85f, 0.20f, 0.10f};
constexpr Rgb kFront{0.10f, 0.60f, 0.20f};

bool usable(const TimeError& p) { return std::isfinite(p.time) && std::isfinite(p.error) && p.time > 0 && p.error > 0; }

void line(Image& img, int x0, int y0, int x1, int y1, const Rgb& c, int thickness = 1) {
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  for (;;) {
    for (int t = 0; t < thickness; ++t)
      for (int u = 0; u < thickness; ++u) put_pixel(img, x0 + t - thickness / 2, y0 + u - thickness / 2, c);
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}

void square(Image& img, int x, int y, const Rgb& c) {
  for (int dy = -3; dy <= 3; ++dy)
    for (int dx = -3; dx <= 3; ++dx) put_pixel(img, x + dx, y + dy, c);
}

void diamond(Image& img, int x, int y, const Rgb& c) {
  for (int r = 4; r <= 5; ++r)
    for (int t = 0; t <= r; ++t) {
      put_pixel(img, x + t, y + (r - t), c);
      put_pixel(img, x - t, y + (r - t), c);
      put_pixel(img, x + t, y - (r - t), c);
      put_pixel(img, x - t, y - (r - t), c);
    }
}

// A log axis over [lo, hi] (log10 values): ticks at 1, 2, 5 x 10^k, thinned to decades
// when there would be too many, every 1..9 x 10^k when there would be fewer than three.
std::vector<double> ticks(double lo, double hi) {
  const auto at = [&](std::initializer_list<double> mantissas) {
    std::vector<double> out;
    for (int k = int(std::floor(lo)) - 1; k <= int(std::ceil(hi)) + 1; ++k)
      for (double m : mantissas) {
        const double v = std::log10(m) + k;
        if (v >= lo && v <= hi) out.push_back(v);
      }
    return out;
  };
  std::vector<double> out = at({1.0, 2.0, 5.0});
  if (out.size() > 9) {
    std::vector<double> decades = at({1.0});
    if (decades.size() >= 2) out = decades;
  }
  if (out.size() < 3) out = at({1, 2, 3, 4, 5, 6, 7, 8, 9});
  if (out.size() > 9) {
    std::vector<double> every_other;
    for (size_t i = 0; i < out.size(); i += 2) every_other.push_back(out[i]);
    out = every_other;
  }
  return out;
}

std::string label(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

void draw_panel(Image& img, int ox, int oy, int w, int h, const PlotPanel& panel) {
  const int left = ox + 56, right = ox + w - 14, top = oy + 38, bottom = oy + h - 38;
  draw_text(img, ox + 8, oy + 8, panel.title, 2, kAxis);

  std::vector<TimeError> all;
  for (const auto& p : panel.pem)
    if (usable(p)) all.push_back(p);
  for (const auto& p : panel.reference)
    if (usable(p)) all.push_back(p);
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (const auto& p : all) {
    x_lo = std::min(x_lo, std::log10(p.time));
    x_hi = std::max(x_hi, std::log10(p.time));
    y_lo = std::min(y_lo, std::log10(p.error));
    y_hi = std::max(y_hi, std::log10(p.error));
  }
  if (all.empty()) x_lo = -1, x_hi = 1, y_lo = -3, y_hi = -1;
  // At least a factor of 2 on each axis, and a margin so no marker sits on an axis.
  const auto widen = [](double& lo, double& hi) {
    const double mid = 0.5 * (lo + hi), half = std::max(0.5 * (hi - lo), 0.15);
    lo = mid - half * 1.08;
    hi = mid + half * 1.08;
  };
  widen(x_lo, x_hi);
  widen(y_lo, y_hi);
  const auto px = [&](double t) { return left + int(std::lround((std::log10(t) - x_lo) / (x_hi - x_lo) * (right - left))); };
  const auto py = [&](double e) { return bottom - int(std::lround((std::log10(e) - y_lo) / (y_hi - y_lo) * (bottom - top))); };

  for (double v : ticks(x_lo, x_hi)) {
    const int x = left + int(std::lround((v - x_lo) / (x_hi - x_lo) * (right - left)));
    line(img, x, top, x, bottom, kGrid);
    line(img, x, bottom, x, bottom + 4, kAxis);
    const std::string s = label(std::pow(10.0, v));
    draw_text(img, x - text_width(s, 2) / 2, bottom + 8, s, 2, kAxis);
  }
  for (double v : ticks(y_lo, y_hi)) {
    const int y = bottom - int(std::lround((v - y_lo) / (y_hi - y_lo) * (bottom - top)));
    line(img, left, y, right, y, kGrid);
    line(img, left - 4, y, left, y, kAxis);
    const std::string s = label(100.0 * std::pow(10.0, v));
    draw_text(img, left - 7 - text_width(s, 2), y - text_height(2) / 2, s, 2, kAxis);
  }
  line(img, left, top, left, bottom, kAxis);
  line(img, left, bottom, right, bottom, kAxis);
  draw_text(img, right - text_width("TIME S", 2), bottom + 24, "TIME S", 2, kAxis);
  draw_text(img, ox + 4, oy + 22, "ERROR %", 2, kAxis);

  const auto front = pareto_front(all);
  for (size_t i = 0; i + 1 < front.size(); ++i)
    line(img, px(all[front[i]].time), py(all[front[i]].error), px(all[front[i + 1]].time),
         py(all[front[i + 1]].error), kFront, 2);
  for (const auto& p : panel.pem)
    if (usable(p)) square(img, px(p.time), py(p.error), kPem);
  for (const auto& p : panel.reference)
    if (usable(p)) diamond(img, px(p.time), py(p.error), kReference);

  // Legend, on the title line at the right.
  const int lx = right - 150, ly = oy + 13;
  square(img, lx, ly, kPem);
  draw_text(img, lx + 7, ly - 5, "PEM", 2, kAxis);
  diamond(img, lx + 46, ly, kReference);
  draw_text(img, lx + 54, ly - 5, "REF", 2, kAxis);
  line(img, lx + 92, ly, lx + 102, ly, kFront, 2);
  draw_text(img, lx + 106, ly - 5, "FRONT", 2, kAxis);
}

}  // namespace

Image plot_error_time(const std::vector<PlotPanel>& panels, const PlotLayout& layout) {
  const uint32_t n = std::max<uint32_t>(1, uint32_t(panels.size()));
  const uint32_t columns = std::clamp<uint32_t>(layout.columns, 1, n);
  const uint32_t rows = (n + columns - 1) / columns;
  Image img = Image::make(columns * layout.panel_width, rows * layout.panel_height, 3);
  for (size_t i = 0; i < img.pixels.size(); i += 3) {
    img.pixels[i] = kBackground[0];
    img.pixels[i + 1] = kBackground[1];
    img.pixels[i + 2] = kBackground[2];
  }
  const PlotPanel empty;
  for (uint32_t i = 0; i < n; ++i) {
    const int ox = int((i % columns) * layout.panel_width), oy = int((i / columns) * layout.panel_height);
    draw_panel(img, ox, oy, int(layout.panel_width), int(layout.panel_height), i < panels.size() ? panels[i] : empty);
  }
  return img;
}

}  // namespace pem::cli
