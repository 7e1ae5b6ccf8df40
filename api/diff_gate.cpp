#include "diff_gate.hpp"

#include <cstdio>
#include <string>
#include <vector>

namespace pem::api {
namespace {

bool within(double v, double lo, double hi) { return v >= lo && v <= hi; }  // false for NaN

Status out_of_range(const std::string& what, double v, const char* range) {
  return make_error(ErrorCode::InvalidArgument, what + " " + std::to_string(v) + " is outside " + range);
}

// A measured value to four decimals, and a threshold as it was given.
std::string measured(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4f", v);
  return text;
}

std::string given(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

}  // namespace

Status validate_diff_thresholds(const DiffThresholds& t) {
  if (t.fail_mean && !within(*t.fail_mean, 0, 1)) return out_of_range("the fail threshold", *t.fail_mean, "[0, 1]");
  if (t.warn_mean && !within(*t.warn_mean, 0, 1)) return out_of_range("the warn threshold", *t.warn_mean, "[0, 1]");
  if (t.fail_percent && !within(*t.fail_percent, 0, 100))
    return out_of_range("the fail percent", *t.fail_percent, "[0, 100]");
  if (!within(t.pixel_threshold, 0, 1)) return out_of_range("the pixel threshold", t.pixel_threshold, "[0, 1]");
  for (const auto& gate : t.percentiles) {
    if (!within(gate.percentile, 0, 100) || gate.percentile == 0)
      return out_of_range("the percentile", gate.percentile, "(0, 100]");
    if (!within(gate.max_flip, 0, 1)) return out_of_range("the percentile threshold", gate.max_flip, "[0, 1]");
  }
  return ok_status();
}

const FlipStats& gated_flip(const DiffMetrics& metrics) {
  return metrics.hdr_flip ? metrics.hdr_flip->flip : metrics.flip;
}

void judge_diff(DiffReport& report) {
  const DiffThresholds& t = report.options.thresholds;
  const FlipStats& flip = gated_flip(report.metrics);
  const std::string name = report.metrics.hdr_flip ? "HDR-FLIP" : "FLIP";
  std::vector<std::string> failures, warnings;
  if (t.fail_mean && flip.mean > *t.fail_mean)
    failures.push_back("mean " + name + " " + measured(flip.mean) + " exceeds the fail threshold " +
                       given(*t.fail_mean));
  for (const auto& gate : t.percentiles)
    for (const auto& p : flip.percentiles)
      if (p.percentile == gate.percentile && p.value > gate.max_flip)
        failures.push_back("P" + given(gate.percentile) + " " + name + " " + measured(p.value) + " exceeds " +
                           given(gate.max_flip));
  if (t.fail_percent && flip.percent_above > *t.fail_percent)
    failures.push_back(measured(flip.percent_above) + "% of pixels have " + name + " above " +
                       given(t.pixel_threshold) + ", more than " + given(*t.fail_percent) + "%");
  if (t.warn_mean && flip.mean > *t.warn_mean)
    warnings.push_back("mean " + name + " " + measured(flip.mean) + " exceeds the warn threshold " +
                       given(*t.warn_mean));
  report.verdict = !failures.empty() ? DiffVerdict::Fail : !warnings.empty() ? DiffVerdict::Warn : DiffVerdict::Pass;
  report.reasons = std::move(failures);
  report.reasons.insert(report.reasons.end(), warnings.begin(), warnings.end());
}

}  // namespace pem::api
