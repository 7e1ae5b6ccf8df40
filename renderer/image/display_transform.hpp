#pragma once
// Linear radiance -> display values in [0, 1] for PNG output (spec/conventions.md):
// exposure (a multiplier), a named tone curve, then the exact piecewise sRGB encoding.
#include <string_view>

#include <glm/vec3.hpp>

#include "core/expected.hpp"
#include "image/image.hpp"

namespace pem {

enum class ToneCurve {
  Linear,   // clamp to [0, 1]
  Aces,     // Narkowicz 2015 fit of the ACES RRT + ODT
  Neutral,  // Khronos PBR Neutral
};

struct DisplayOptions {
  float exposure = 1.0f;
  ToneCurve tone = ToneCurve::Neutral;
};

// The sRGB transfer function, exactly: 12.92 x for x <= 0.0031308, else 1.055 x^(1/2.4) - 0.055.
float srgb_encode(float linear);
// Its inverse: x / 12.92 for x <= 0.04045, else ((x + 0.055) / 1.055)^2.4.
float srgb_decode(float encoded);

// One linear RGB value (already multiplied by exposure) through a tone curve, into [0, 1].
// Negative values count as 0, NaN as 0 and +Inf as brighter than any finite value.
glm::vec3 tone_map(glm::vec3 rgb, ToneCurve tone);

// Exposure, tone curve and sRGB encoding for every pixel; finite results in [0, 1].
// Channels 0-2 are colour (a 1- or 2-channel image is grey); a following channel (alpha)
// is only clamped to [0, 1].
Image to_display(const Image& linear, const DisplayOptions& options);

// "linear", "aces", "neutral"; anything else is an InvalidArgument error naming it.
Expected<ToneCurve> parse_tone_curve(std::string_view name);
const char* to_string(ToneCurve tone);

}  // namespace pem
