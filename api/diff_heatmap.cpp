#include <algorithm>
#include <string_view>

#include "image_diff.hpp"
#include "magma.hpp"

namespace pem::api {
namespace {

// 3x5 glyphs for the legend's labels, '#' lit; '.' is one column wide.
struct Glyph {
  char c;
  int width;
  const char* rows[5];
};
constexpr Glyph kGlyphs[] = {
    {'0', 3, {"###", "#.#", "#.#", "#.#", "###"}},
    {'1', 3, {".#.", "##.", ".#.", ".#.", "###"}},
    {'5', 3, {"###", "#..", "###", "..#", "###"}},
    {'.', 1, {".", ".", ".", ".", "#"}},
};

const Glyph& glyph(char c) {
  for (const auto& g : kGlyphs)
    if (g.c == c) return g;
  return kGlyphs[0];
}

int text_width(std::string_view text) {
  int w = 0;
  for (char c : text) w += glyph(c).width + 1;
  return std::max(w - 1, 0);
}

void set_rgb(Image& img, int x, int y, glm::vec3 c) {
  if (x < 0 || y < 0 || uint32_t(x) >= img.width || uint32_t(y) >= img.height) return;
  float* p = img.at(uint32_t(x), uint32_t(y));
  p[0] = c.r;
  p[1] = c.g;
  p[2] = c.b;
}

void draw_text(Image& img, std::string_view text, int left, int top) {
  for (char c : text) {
    const Glyph& g = glyph(c);
    for (int row = 0; row < 5; ++row)
      for (int col = 0; col < g.width; ++col)
        if (g.rows[row][col] == '#') set_rgb(img, left + col, top + row, glm::vec3(0.0f));
    left += g.width + 1;
  }
}

// The strip: a magma bar from 0 (left) to 1 (right) over the image's width less a
// margin, with 0, 0.5 and 1 written under its ends and middle, on white.
constexpr int kMargin = 2, kBarTop = 3, kBarHeight = 8, kTextTop = kBarTop + kBarHeight + 3;
static_assert(kTextTop + 5 + 1 <= int(kHeatmapLegendHeight));

void draw_legend(Image& img, uint32_t top) {
  const int w = int(img.width), y0 = int(top);
  for (int y = y0; y < int(img.height); ++y)
    for (int x = 0; x < w; ++x) set_rgb(img, x, y, glm::vec3(1.0f));
  const int left = kMargin, right = std::max(w - 1 - kMargin, left + 1);
  for (int x = left; x <= right; ++x) {
    const glm::vec3 c = magma(float(x - left) / float(right - left));
    for (int y = 0; y < kBarHeight; ++y) set_rgb(img, x, y0 + kBarTop + y, c);
  }
  const int text_y = y0 + kTextTop;
  draw_text(img, "0", left, text_y);
  draw_text(img, "1", right - text_width("1") + 1, text_y);
  // The middle label only where it cannot touch the end ones.
  if (w >= 3 * text_width("0.5")) draw_text(img, "0.5", (left + right + 1 - text_width("0.5")) / 2, text_y);
}

}  // namespace

Image diff_heatmap(const DiffReport& report) {
  const Image& map = report.flip_map;
  Image out = Image::make(map.width, map.height + kHeatmapLegendHeight, 3);
  for (uint32_t y = 0; y < map.height; ++y)
    for (uint32_t x = 0; x < map.width; ++x) set_rgb(out, int(x), int(y), magma(map.at(x, y)[0]));
  draw_legend(out, map.height);
  return out;
}

}  // namespace pem::api
