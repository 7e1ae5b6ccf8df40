#include "image/display_transform.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/common.hpp>

namespace pem {
namespace {

// Stands in for +Inf: far above any display white, yet small enough that x * x stays
// finite in float, so every curve saturates instead of computing Inf / Inf.
constexpr float kBrightest = 1e15f;

// Negative light cannot be shown (and ACES would turn x < -0.012 into white); NaN fails
// the comparison and becomes 0.
float sanitize(float v) { return v > 0.0f ? std::min(v, kBrightest) : 0.0f; }

// Krzysztof Narkowicz, "ACES Filmic Tone Mapping Curve" (2015), applied to the exposed
// value as is (no extra 0.6 pre-scale).
float aces_narkowicz(float x) {
  constexpr float a = 2.51f, b = 0.03f, c = 2.43f, d = 0.59f, e = 0.14f;
  return std::clamp((x * (a * x + b)) / (x * (c * x + d) + e), 0.0f, 1.0f);
}

// Khronos PBR Neutral, line for line as its reference GLSL (KhronosGroup/ToneMapping).
glm::vec3 pbr_neutral(glm::vec3 color) {
  constexpr float start_compression = 0.8f - 0.04f;
  constexpr float desaturation = 0.15f;
  const float x = std::min(color.r, std::min(color.g, color.b));
  const float offset = x < 0.08f ? x - 6.25f * x * x : 0.04f;
  color -= offset;
  const float peak = std::max(color.r, std::max(color.g, color.b));
  if (peak < start_compression) return color;
  constexpr float d = 1.0f - start_compression;
  const float new_peak = 1.0f - d * d / (peak + d - start_compression);
  color *= new_peak / peak;
  const float g = 1.0f - 1.0f / (desaturation * (peak - new_peak) + 1.0f);
  return glm::mix(color, glm::vec3(new_peak), g);
}

}  // namespace

float srgb_encode(float linear) {
  // The breakpoint is compared in float, as a shader would; the curve is evaluated in double.
  if (linear <= 0.0031308f) return float(12.92 * linear);
  return float(1.055 * std::pow(double(linear), 1.0 / 2.4) - 0.055);
}

float srgb_decode(float encoded) {
  if (encoded <= 0.04045f) return float(encoded / 12.92);
  return float(std::pow((encoded + 0.055) / 1.055, 2.4));
}

glm::vec3 tone_map(glm::vec3 rgb, ToneCurve tone) {
  rgb = {sanitize(rgb.r), sanitize(rgb.g), sanitize(rgb.b)};
  switch (tone) {
    case ToneCurve::Linear: return glm::min(rgb, glm::vec3(1.0f));
    case ToneCurve::Aces: return {aces_narkowicz(rgb.r), aces_narkowicz(rgb.g), aces_narkowicz(rgb.b)};
    case ToneCurve::Neutral: return glm::clamp(pbr_neutral(rgb), 0.0f, 1.0f);
  }
  return glm::vec3(0.0f);
}

Image to_display(const Image& linear, const DisplayOptions& options) {
  Image out = Image::make(linear.width, linear.height, linear.channels);
  const uint32_t colour = linear.channels >= 3 ? 3 : 1;
  for (size_t t = 0; t < size_t(linear.width) * linear.height; ++t) {
    const float* in = linear.pixels.data() + t * linear.channels;
    float* px = out.pixels.data() + t * linear.channels;
    const glm::vec3 rgb = colour == 3 ? glm::vec3(in[0], in[1], in[2]) : glm::vec3(in[0]);
    const glm::vec3 mapped = tone_map(rgb * options.exposure, options.tone);
    for (uint32_t c = 0; c < colour; ++c) px[c] = srgb_encode(mapped[int(c)]);
    for (uint32_t c = colour; c < linear.channels; ++c) px[c] = in[c] > 0.0f ? std::min(in[c], 1.0f) : 0.0f;
  }
  return out;
}

Expected<ToneCurve> parse_tone_curve(std::string_view name) {
  for (ToneCurve tone : {ToneCurve::Linear, ToneCurve::Aces, ToneCurve::Neutral})
    if (name == to_string(tone)) return tone;
  return make_error(ErrorCode::InvalidArgument,
                    "unknown tone curve '" + std::string(name) + "' (expected linear, aces or neutral)");
}

const char* to_string(ToneCurve tone) {
  switch (tone) {
    case ToneCurve::Linear: return "linear";
    case ToneCurve::Aces: return "aces";
    case ToneCurve::Neutral: return "neutral";
  }
  return "unknown";
}

}  // namespace pem
