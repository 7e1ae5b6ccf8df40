#pragma once
// A 3x5-pixel bitmap font (digits, A-Z, a few signs) for labelling plots without a font
// library. Lower-case letters are drawn as capitals; unknown characters as blanks.
#include <array>
#include <string>

#include "image/image.hpp"

namespace pem::cli {

using Rgb = std::array<float, 3>;

// Width in pixels of `text` at `scale` (each glyph 3 x 5 cells of scale x scale pixels,
// one cell apart).
int text_width(const std::string& text, int scale);
inline int text_height(int scale) { return 5 * scale; }

// Draws `text` with its top-left corner at (x, y); pixels outside the image are skipped.
void draw_text(Image& image, int x, int y, const std::string& text, int scale, const Rgb& colour);

// Sets one pixel when it lies inside the image (3 or 4 channels; alpha left as is).
void put_pixel(Image& image, int x, int y, const Rgb& colour);

}  // namespace pem::cli
