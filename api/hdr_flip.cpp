#include "hdr_flip.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "image/display_transform.hpp"

namespace pem::api {
namespace {

// ACES as the authors fit it, (a x^2 + b x + c) / (d x^2 + e x + f) with 0.6 folded into
// the coefficients (their "pre-exposure cancellation"): Narkowicz's curve of 0.6 x. Kept
// in float, as theirs, so the exposure range agrees to the last digit.
constexpr float kAces[6] = {0.6f * 0.6f * 2.51f, 0.6f * 0.03f, 0.0f, 0.6f * 0.6f * 2.43f, 0.6f * 0.59f, 0.14f};

float aces(float x) {
  return std::clamp((x * x * kAces[0] + x * kAces[1] + kAces[2]) / (x * x * kAces[3] + x * kAces[4] + kAces[5]),
                    0.0f, 1.0f);
}

// Where the curve reaches 0.85: the larger root of (a - t d) x^2 + (b - t e) x + (c - t f).
float aces_reaches_085() {
  const float t = 0.85f;
  const float a = kAces[0] - t * kAces[3], b = kAces[1] - t * kAces[4], c = kAces[2] - t * kAces[5];
  const float d1 = -0.5f * (b / a);
  return d1 + std::sqrt(d1 * d1 - c / a);
}

float luminance(const float* rgb) { return 0.2126f * rgb[0] + 0.7152f * rgb[1] + 0.0722f * rgb[2]; }

float upper_median(std::vector<float> values) {
  const auto mid = values.begin() + std::ptrdiff_t(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// One exposure as the display shows it: exposed, tone mapped, clamped, sRGB encoded for ldr_flip.
Image exposed_display(const Image& linear, float stop) {
  const float m = std::pow(2.0f, stop);
  Image out = Image::make(linear.width, linear.height, 3);
  for (size_t i = 0, n = size_t(linear.width) * linear.height; i < n; ++i)
    for (size_t c = 0; c < 3; ++c)
      out.pixels[i * 3 + c] = srgb_encode(aces(linear.pixels[i * linear.channels + c] * m));
  return out;
}

}  // namespace

HdrExposures hdr_flip_exposures(const Image& reference, const PixelMask& mask) {
  std::vector<float> all, positive;
  float y_max = -1e30f;
  for (size_t i = 0; i < mask.size(); ++i) {
    if (!mask[i]) continue;
    const float y = luminance(reference.pixels.data() + i * reference.channels);
    all.push_back(y);
    if (y > 0.0f) positive.push_back(y);
    y_max = std::max(y_max, y);
  }
  if (positive.empty()) return {0.0, 0.0, 2};
  float y_median = upper_median(all);
  if (!(y_median > 0.0f)) y_median = upper_median(positive);
  const float x_max = aces_reaches_085();
  const float start = std::log2(x_max / y_max), stop = std::log2(x_max / y_median);
  return {start, stop, int(std::max(2.0f, std::ceil(stop - start)))};
}

Expected<Image> hdr_flip(const Image& test, const Image& reference, const HdrExposures& exposures, double ppd) {
  PEM_CHECK(check_image_pair(test, reference));
  Image out = Image::make(test.width, test.height, 1);
  const int count = std::max(exposures.count, 1);
  const float step = count > 1 ? float(exposures.stop - exposures.start) / float(count - 1) : 0.0f;
  for (int i = 0; i < count; ++i) {
    const float stop = float(exposures.start) + float(i) * step;
    PEM_TRY(map, ldr_flip(exposed_display(test, stop), exposed_display(reference, stop), ppd));
    for (size_t p = 0; p < out.pixels.size(); ++p) out.pixels[p] = std::max(out.pixels[p], map.pixels[p]);
  }
  return out;
}

}  // namespace pem::api
