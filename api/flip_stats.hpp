#pragma once
// Statistics of a FLIP error map over the compared pixels, for the diff report and gate.
#include <vector>

#include "image/image.hpp"
#include "image_diff.hpp"
#include "image_pair.hpp"

namespace pem::api {

// The percentiles every report holds; the gates' are added to them.
inline constexpr double kReportedPercentiles[] = {50, 90, 95, 99};

// Percentiles interpolate linearly between the sorted values (rank q/100 * (n - 1), as
// numpy's default), so P100 is the maximum. All zero for an empty mask.
FlipStats flip_stats(const Image& map, const PixelMask& mask, const DiffThresholds& thresholds);

}  // namespace pem::api
