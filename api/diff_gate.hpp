#pragma once
// The gate of a diff: which thresholds are well formed, and the verdict they give.
#include "core/expected.hpp"
#include "image_diff.hpp"

namespace pem::api {

// InvalidArgument naming the first threshold out of range: FLIP values in [0, 1],
// percents in [0, 100], percentiles in (0, 100].
Status validate_diff_thresholds(const DiffThresholds& thresholds);

// The FLIP statistics the gate judges: HDR-FLIP's for HDR pairs, else LDR-FLIP's.
const FlipStats& gated_flip(const DiffMetrics& metrics);

// Sets report.verdict and report.reasons from report.metrics and report.options.thresholds:
// any fail threshold crossed fails, else any warn threshold warns. A value equal to its
// threshold passes it.
void judge_diff(DiffReport& report);

}  // namespace pem::api
