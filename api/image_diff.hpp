#pragma once
// A render against a reference as a CI gate: error metrics, perceptual FLIP statistics,
// a verdict against thresholds, and the reasons for it. Shared by `pemrender diff`,
// `pemrender check` and the service's POST /v1/diff. docs/diff.md has the metrics, the
// defaults' sources and the exit codes.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/expected.hpp"
#include "flip.hpp"
#include "hdr_flip.hpp"
#include "image/image.hpp"

namespace pem::api {

enum class DiffVerdict { Pass, Warn, Fail };  // exit 0, 1, 2

// The Q-th percentile (0 < Q <= 100) of the per-pixel FLIP error must not exceed max_flip.
struct PercentileGate {
  double percentile = 99;
  double max_flip = 0.37;
};

// The gate. Absent thresholds are not checked. Defaults: wgpu's CI (mean FLIP <= 0.05,
// 99th percentile <= 0.37); pixel_threshold is that percentile's threshold, so
// fail_percent = 1 is the same bound as wgpu's P99 gate.
struct DiffThresholds {
  std::optional<double> fail_mean = 0.05;  // fail when mean FLIP > this
  std::optional<double> warn_mean;         // warn when mean FLIP > this
  std::optional<double> fail_percent;      // fail when over this % of pixels have FLIP > pixel_threshold
  double pixel_threshold = 0.37;
  // Each failed gate fails. One default PercentileGate, P99 <= 0.37 (a count, not a
  // braced list: GCC 12 misreads an initializer_list here as maybe uninitialised).
  std::vector<PercentileGate> percentiles = std::vector<PercentileGate>(1);
};

// Thresholds from JSON, every key optional (absent keys keep the defaults; null turns
// an optional threshold off):
//   {"fail": 0.05, "warn": 0.02, "fail_percent": 1, "pixel_threshold": 0.37,
//    "percentiles": [{"percentile": 99, "max": 0.37}]}
// InvalidArgument for unknown keys (named), wrong types or values out of range.
Expected<DiffThresholds> parse_diff_thresholds(const nlohmann::json& json);

struct DiffOptions {
  bool mask_alpha = false;  // leave out pixels whose reference alpha is 0
  double ppd = kFlipDefaultPpd;
  DiffThresholds thresholds;
};

// PNG (and other 8/16-bit files) are decoded from sRGB to linear and compared as LDR;
// EXR (and Radiance .hdr) is compared as linear HDR.
enum class DiffInputKind { Ldr, Hdr };

struct FlipPercentile {
  double percentile = 0;  // Q in (0, 100]
  double value = 0;
};

// Statistics of one FLIP map over the compared pixels.
struct FlipStats {
  double mean = 0;
  double max = 0;
  double percent_above = 0;  // % of pixels with FLIP > thresholds.pixel_threshold
  std::vector<FlipPercentile> percentiles;  // 50, 90, 95, 99 and the gates', ascending
};

struct HdrFlipStats {
  FlipStats flip;
  HdrExposures exposures;  // from the reference (hdr_flip.hpp)
};

struct DiffMetrics {
  double rmse = 0;           // over RGB of the compared pixels, linear values
  double rel_rmse = 0;       // rmse / mean reference value (0 when that mean is 0)
  double psnr = 0;           // dB for a peak of 1, as idiff; +infinity for identical images
  double max_abs_error = 0;  // largest |test - reference| of any RGB channel
  FlipStats flip;            // LDR-FLIP: PNG pairs as decoded, EXR pairs through the neutral display
  std::optional<HdrFlipStats> hdr_flip;  // EXR pairs
};

// The pixel and channel value of max_abs_error (the first one in row order).
struct WorstPixel {
  uint32_t x = 0;
  uint32_t y = 0;
  double value = 0;
};

struct DiffReport {
  DiffInputKind kind = DiffInputKind::Ldr;
  DiffOptions options;  // as used, thresholds included
  DiffMetrics metrics;
  size_t pixels = 0;    // pixels compared
  WorstPixel worst;
  DiffVerdict verdict = DiffVerdict::Pass;
  std::vector<std::string> reasons;  // each threshold crossed, in words
  // The gated FLIP error of every pixel (1 channel): HDR-FLIP for EXR pairs, else LDR-FLIP.
  Image flip_map;
};

// Both images linear, 3 or 4 channels. The gate judges HDR-FLIP for Hdr pairs, LDR-FLIP
// otherwise. SizeMismatch when the sizes differ; InvalidArgument for fewer than 3
// channels, mask_alpha without reference alpha, a ppd outside flip.hpp's range or
// thresholds out of range.
Expected<DiffReport> diff_images(const Image& test, const Image& reference, DiffInputKind kind,
                                 const DiffOptions& options);

// Reads both files and diffs them; the kind from their format (OpenEXR and Radiance
// are Hdr, others Ldr; mixed kinds are Unsupported). Grey files compare as RGB. An
// input that is missing is NotFound, one that cannot be read or decoded Io; each
// message names the file.
Expected<DiffReport> diff_files(const std::filesystem::path& test, const std::filesystem::path& reference,
                                const DiffOptions& options);

// The rows diff_heatmap adds under the map for its legend.
inline constexpr uint32_t kHeatmapLegendHeight = 20;

// The flip map in FLIP's magma colour map (every pixel, compared or not), with a legend
// strip under it (0 to 1, labelled): display-encoded RGB ready to write as PNG.
Image diff_heatmap(const DiffReport& report);

// Every metric, the verdict, the reasons, the worst pixel and the thresholds used
// (docs/diff.md has the format). An infinite PSNR is null.
nlohmann::json diff_report_json(const DiffReport& report);

// idiff's exit codes: 0 pass, 1 warn, 2 fail; errors: 3 size mismatch, 4 unreadable
// input (NotFound, Io); any other error its exit code from status_map.
int diff_exit_code(DiffVerdict verdict);
int diff_exit_code(const Error& error);
int diff_exit_code(const Expected<DiffReport>& result);

const char* to_string(DiffVerdict verdict);  // "pass", "warn", "fail"

}  // namespace pem::api
