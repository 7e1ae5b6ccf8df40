#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "image/image_io.hpp"
#include "image_diff.hpp"
#include "shell.hpp"

namespace pem::cli {
namespace {

constexpr const char* kFooter =
    "PNG (8/16-bit) images are decoded from sRGB to linear and judged by LDR-FLIP; EXR\n"
    "images are compared as linear HDR and judged by HDR-FLIP (the authors' exposure\n"
    "range from the reference, ACES, the largest LDR-FLIP over the exposures). RMSE, PSNR\n"
    "(peak 1) and the largest error are over linear RGB.\n"
    "\n"
    "Default gate, from wgpu's CI: mean FLIP <= 0.05 and P99 <= 0.37. Peers for other\n"
    "bounds: model-viewer's fidelity check fails below -22 dB of its RMS colour distance;\n"
    "idiff's documented example is -fail 0.004 -failpercent 10 -hardfail 0.25 (on pixel\n"
    "values, not FLIP). --pixel-threshold defaults to wgpu's 0.37, so --fail-percent 1\n"
    "is wgpu's P99 gate. A value equal to its threshold passes; FLIP lies in [0, 1], so\n"
    "--fail 1 turns the mean gate off. --percentile replaces the default P99 gate.\n"
    "\n"
    "Exit codes, as idiff's: 0 pass, 1 warn, 2 fail, 3 the images differ in size, 4 an\n"
    "image is missing or unreadable; 64 for bad usage. docs/diff.md has the details.";

struct Options {
  std::vector<std::string> images;
  std::optional<double> fail, warn, fail_percent, pixel_threshold;
  std::vector<std::string> percentiles;
  bool mask_alpha = false;
  bool json = false;
  double ppd = api::kFlipDefaultPpd;
  std::string heatmap, flip_map;
};

// "Q:T" with two numbers: the Q-th percentile of FLIP must not exceed T.
std::optional<nlohmann::json> percentile_gate(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) return std::nullopt;
  try {
    size_t q_end = 0, t_end = 0;
    const double q = std::stod(text.substr(0, colon), &q_end);
    const double t = std::stod(text.substr(colon + 1), &t_end);
    if (q_end != colon || t_end != text.size() - colon - 1) return std::nullopt;
    return nlohmann::json{{"percentile", q}, {"max", t}};
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::string png_only(const std::string& v) {
  const auto ext = std::filesystem::path(v).extension().string();
  return ext == ".png" || ext == ".PNG" ? std::string() : v + ": the image is written as .png";
}

void add_options(CLI::App& app, Options& o) {
  app.add_option("TEST REFERENCE", o.images, "the render and the reference image")->required()->expected(2);
  app.add_option("--fail", o.fail, "fail when the mean FLIP exceeds T (default 0.05)");
  app.add_option("--warn", o.warn, "warn when the mean FLIP exceeds T (default: no warning)");
  app.add_option("--fail-percent", o.fail_percent,
                 "fail when more than P % of pixels have FLIP above --pixel-threshold");
  app.add_option("--pixel-threshold", o.pixel_threshold, "the per-pixel FLIP of --fail-percent (default 0.37)");
  app.add_option("--percentile", o.percentiles, "Q:T: fail when the Q-th percentile of FLIP exceeds T (repeatable)")
      ->check([](const std::string& v) { return percentile_gate(v) ? std::string() : v + ": expected Q:T"; });
  app.add_flag("--mask-alpha", o.mask_alpha, "leave out the pixels whose reference alpha is 0");
  app.add_option("--ppd", o.ppd, "the observer's pixels per degree (default 67.02)")
      ->check(CLI::Range(api::kFlipMinPpd, api::kFlipMaxPpd));
  app.add_option("--heatmap", o.heatmap, "write the FLIP error in magma with a 0-1 legend strip as PNG")
      ->check(png_only);
  app.add_option("--flip-map", o.flip_map, "write the per-pixel FLIP error as 8-bit grey PNG")->check(png_only);
  app.add_flag("--json", o.json, "print the report as JSON instead of text");
  app.footer(kFooter);
}

// Flags are folded into the thresholds' JSON, so one parser checks them and check's files alike.
Expected<api::DiffThresholds> thresholds_from(const Options& o) {
  nlohmann::json j = nlohmann::json::object();
  if (o.fail) j["fail"] = *o.fail;
  if (o.warn) j["warn"] = *o.warn;
  if (o.fail_percent) j["fail_percent"] = *o.fail_percent;
  if (o.pixel_threshold) j["pixel_threshold"] = *o.pixel_threshold;
  if (!o.percentiles.empty()) {
    j["percentiles"] = nlohmann::json::array();
    for (const auto& p : o.percentiles) j["percentiles"].push_back(*percentile_gate(p));
  }
  return api::parse_diff_thresholds(j);
}

void print_flip(const char* name, const api::FlipStats& s) {
  std::printf("  %-8s mean %.4f", name, s.mean);
  for (const auto& p : s.percentiles) std::printf("  P%g %.4f", p.percentile, p.value);
  std::printf("  max %.4f\n", s.max);
}

std::string gate_text(const api::DiffThresholds& t) {
  std::string text;
  const auto add = [&text](const std::string& part) { text += (text.empty() ? "" : ", ") + part; };
  const auto num = [](double v) {
    char s[32];
    std::snprintf(s, sizeof s, "%g", v);
    return std::string(s);
  };
  if (t.fail_mean) add("fail if mean > " + num(*t.fail_mean));
  for (const auto& g : t.percentiles) add("fail if P" + num(g.percentile) + " > " + num(g.max_flip));
  if (t.fail_percent)
    add("fail if more than " + num(*t.fail_percent) + "% of pixels > " + num(t.pixel_threshold));
  if (t.warn_mean) add("warn if mean > " + num(*t.warn_mean));
  return text.empty() ? "none" : text;
}

void print_report(const api::DiffReport& r, const Options& o) {
  const auto& m = r.metrics;
  std::string verdict = api::to_string(r.verdict);
  for (char& c : verdict) c = char(std::toupper(static_cast<unsigned char>(c)));
  std::printf("%s  %s against %s\n", verdict.c_str(), o.images[0].c_str(), o.images[1].c_str());
  std::printf("  %ux%u %s, %zu pixels compared%s\n", r.flip_map.width, r.flip_map.height,
              r.kind == api::DiffInputKind::Hdr ? "HDR" : "LDR", r.pixels, o.mask_alpha ? " (alpha mask)" : "");
  std::printf("  RMSE %.6f  relRMSE %.4f%%  PSNR ", m.rmse, 100.0 * m.rel_rmse);
  if (std::isfinite(m.psnr)) std::printf("%.2f dB", m.psnr);
  else std::printf("inf");
  std::printf("  max error %.6f at (%u, %u)\n", m.max_abs_error, r.worst.x, r.worst.y);
  print_flip("FLIP", m.flip);
  if (m.hdr_flip) {
    print_flip("HDR-FLIP", m.hdr_flip->flip);
    const auto& e = m.hdr_flip->exposures;
    std::printf("  HDR-FLIP exposures %.4f to %.4f stops, %d of them\n", e.start, e.stop, e.count);
  }
  std::printf("  %.2f pixels per degree; gate on %s: %s\n", r.options.ppd, m.hdr_flip ? "HDR-FLIP" : "FLIP",
              gate_text(r.options.thresholds).c_str());
  for (const auto& reason : r.reasons) std::printf("  - %s\n", reason.c_str());
}

Status write_png(const std::string& path, const Image& image) {
  EncodeOptions png;
  png.format = ImageFormat::Png;
  return write_image(path, image, png);
}

}  // namespace

// A CI gate over a render and its reference, with idiff's exit codes.
int diff_command(const Args& args) {
  CLI::App app{"Compare a render with a reference image and judge the difference.", "pemrender diff"};
  Options o;
  add_options(app, o);
  if (auto done = parse_command_line(app, args)) return *done;
  auto thresholds = thresholds_from(o);
  if (!thresholds) return fail(thresholds.error());
  const api::DiffOptions options{o.mask_alpha, o.ppd, *thresholds};
  auto report = api::diff_files(o.images[0], o.images[1], options);
  if (!report) {
    std::fprintf(stderr, "pemrender: %s\n", report.error().message.c_str());
    return api::diff_exit_code(report.error());
  }
  if (!o.heatmap.empty())
    if (auto written = write_png(o.heatmap, api::diff_heatmap(*report)); !written) return fail(written.error());
  if (!o.flip_map.empty())
    if (auto written = write_png(o.flip_map, report->flip_map); !written) return fail(written.error());
  if (o.json)
    std::printf("%s\n", api::diff_report_json(*report).dump(2).c_str());
  else
    print_report(*report, o);
  return api::diff_exit_code(report->verdict);
}

}  // namespace pem::cli
