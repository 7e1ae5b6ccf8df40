#pragma once
// The gate every probe passes before it is used: shape and size checks, non-finite and
// negative texels dealt with, alpha dropped, and the requested rotation baked in.
#include <cstdint>

#include "core/expected.hpp"
#include "core/units.hpp"
#include "image/image.hpp"
#include "probe/probe_rotation.hpp"

namespace pem {

struct ProbeLimits {
  uint32_t max_width = 8192;
  uint32_t max_height = 4096;
};

struct ProbeValidationOptions {
  ProbeLimits limits;
  bool sanitize_non_finite = false;  // replace NaN/Inf by 0 instead of failing
  Degrees rotation{0};               // probe_rotation_deg of spec/conventions.md
};

// What validation changed. Counts are of RGB channel values, not texels.
struct ProbeReport {
  uint64_t non_finite = 0;        // NaN/Inf values replaced by 0 (sanitize_non_finite)
  uint64_t negative_clamped = 0;  // values below 0 set to 0
  bool alpha_dropped = false;     // the input had 4 channels
  RotationResampling rotation = RotationResampling::None;
};

struct ValidatedProbe {
  Image image;  // RGB, finite, >= 0, width == 2 * height, rotated
  ProbeReport report;
};

// Errors: InvalidArgument for a zero size, a channel count other than 3 or 4, a pixel
// buffer that does not match the size, width != 2 * height, a non-finite rotation, or
// NaN/Inf values when sanitize_non_finite is off (naming the first and the count);
// LimitExceeded for a width or height over `limits`.
Expected<ValidatedProbe> validate_probe(Image probe, const ProbeValidationOptions& options);

}  // namespace pem
