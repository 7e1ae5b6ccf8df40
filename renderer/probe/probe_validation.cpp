#include "probe/probe_validation.hpp"

#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>
#include <utility>

namespace pem {
namespace {

Status check_shape(const Image& probe, const ProbeLimits& limits) {
  const auto size = std::to_string(probe.width) + "x" + std::to_string(probe.height);
  if (probe.empty()) return make_error(ErrorCode::InvalidArgument, "probe is empty (" + size + ")");
  if (probe.channels != 3 && probe.channels != 4)
    return make_error(ErrorCode::InvalidArgument,
                      "probe has " + std::to_string(probe.channels) + " channels; 3 (RGB) or 4 (RGBA) are accepted");
  if (probe.pixels.size() != std::size_t(probe.width) * probe.height * probe.channels)
    return make_error(ErrorCode::InvalidArgument, "probe pixel buffer does not match its size " + size);
  if (probe.width != 2 * uint64_t(probe.height))
    return make_error(ErrorCode::InvalidArgument,
                      "probe is " + size + "; an equirectangular probe must have width == 2 x height");
  if (probe.width > limits.max_width)
    return make_error(ErrorCode::LimitExceeded, "probe is " + size + "; width exceeds the limit max_width = " +
                                                    std::to_string(limits.max_width));
  if (probe.height > limits.max_height)
    return make_error(ErrorCode::LimitExceeded, "probe is " + size + "; height exceeds the limit max_height = " +
                                                    std::to_string(limits.max_height));
  return ok_status();
}

struct BadValue {
  uint32_t x = 0, y = 0, channel = 0;
  float value = 0;
};

std::string describe_non_finite(const BadValue& first, uint64_t count) {
  static const char* const names[] = {"R", "G", "B"};
  std::ostringstream out;
  out << "probe has " << count << " non-finite value" << (count == 1 ? "" : "s") << " (NaN or Inf); first at texel (x="
      << first.x << ", y=" << first.y << ") channel " << first.channel << " (" << names[first.channel]
      << ") = " << first.value << "; set sanitize_non_finite to replace them with 0";
  return out.str();
}

// Copies RGB out, replacing non-finite values (when allowed) and clamping negatives.
Expected<Image> clean_rgb(const Image& probe, bool sanitize, ProbeReport& report) {
  Image rgb = Image::make(probe.width, probe.height, 3);
  BadValue first;
  for (uint32_t y = 0; y < probe.height; ++y)
    for (uint32_t x = 0; x < probe.width; ++x)
      for (uint32_t c = 0; c < 3; ++c) {
        float v = probe.at(x, y)[c];
        if (!std::isfinite(v)) {
          if (report.non_finite++ == 0) first = {x, y, c, v};
          v = 0.0f;
        } else if (v < 0.0f) {
          ++report.negative_clamped;
          v = 0.0f;
        }
        rgb.at(x, y)[c] = v;
      }
  if (report.non_finite > 0 && !sanitize)
    return make_error(ErrorCode::InvalidArgument, describe_non_finite(first, report.non_finite));
  return rgb;
}

}  // namespace

Expected<ValidatedProbe> validate_probe(Image probe, const ProbeValidationOptions& options) {
  PEM_CHECK(check_shape(probe, options.limits));
  if (!std::isfinite(options.rotation.value))
    return make_error(ErrorCode::InvalidArgument, "probe rotation is not finite");
  ProbeReport report;
  report.alpha_dropped = probe.channels == 4;
  PEM_TRY(rgb, clean_rgb(probe, options.sanitize_non_finite, report));
  probe = Image{};  // the input is no longer needed; free it before rotating
  RotatedProbe rotated = rotate_probe(std::move(rgb), options.rotation);
  report.rotation = rotated.resampling;
  return ValidatedProbe{std::move(rotated.image), report};
}

}  // namespace pem
