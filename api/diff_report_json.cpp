#include <cmath>

#include <nlohmann/json.hpp>

#include "image_diff.hpp"

namespace pem::api {
namespace {

using nlohmann::json;

json optional(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json flip_json(const FlipStats& s) {
  json percentiles = json::array();
  for (const auto& p : s.percentiles) percentiles.push_back({{"percentile", p.percentile}, {"value", p.value}});
  return {{"mean", s.mean}, {"max", s.max}, {"percent_above", s.percent_above}, {"percentiles", percentiles}};
}

// The same keys parse_diff_thresholds reads, so a report's thresholds can be fed back.
json thresholds_json(const DiffThresholds& t) {
  json gates = json::array();
  for (const auto& g : t.percentiles) gates.push_back({{"percentile", g.percentile}, {"max", g.max_flip}});
  return {{"fail", optional(t.fail_mean)},
          {"warn", optional(t.warn_mean)},
          {"fail_percent", optional(t.fail_percent)},
          {"pixel_threshold", t.pixel_threshold},
          {"percentiles", gates}};
}

}  // namespace

json diff_report_json(const DiffReport& r) {
  const DiffMetrics& m = r.metrics;
  json metrics = {{"rmse", m.rmse},
                  {"rel_rmse", m.rel_rmse},
                  {"psnr", std::isfinite(m.psnr) ? json(m.psnr) : json(nullptr)},
                  {"max_abs_error", m.max_abs_error},
                  {"flip", flip_json(m.flip)}};
  if (m.hdr_flip) {
    const HdrExposures& e = m.hdr_flip->exposures;
    metrics["hdr_flip"] = flip_json(m.hdr_flip->flip);
    metrics["hdr_flip"]["exposures"] = {{"start", e.start}, {"stop", e.stop}, {"count", e.count}};
  }
  return {{"verdict", to_string(r.verdict)},
          {"reasons", r.reasons},
          {"kind", r.kind == DiffInputKind::Hdr ? "hdr" : "ldr"},
          {"gated_on", m.hdr_flip ? "hdr_flip" : "flip"},
          {"width", r.flip_map.width},
          {"height", r.flip_map.height},
          {"pixels", r.pixels},
          {"metrics", metrics},
          {"worst_pixel", {{"x", r.worst.x}, {"y", r.worst.y}, {"value", r.worst.value}}},
          {"ppd", r.options.ppd},
          {"mask_alpha", r.options.mask_alpha},
          {"thresholds", thresholds_json(r.options.thresholds)}};
}

const char* to_string(DiffVerdict verdict) {
  switch (verdict) {
    case DiffVerdict::Pass: return "pass";
    case DiffVerdict::Warn: return "warn";
    case DiffVerdict::Fail: return "fail";
  }
  return "fail";
}

}  // namespace pem::api
