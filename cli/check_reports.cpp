#include "check_reports.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "atomic_file.hpp"
#include "image/display_transform.hpp"
#include "image/image_io.hpp"

namespace pem::cli {
namespace {

namespace fs = std::filesystem;

// Escapes text for XML and HTML alike, dropping characters XML 1.0 forbids.
std::string escaped(const std::string& text) {
  std::string out;
  for (unsigned char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        if (c >= 0x20 || c == '\n' || c == '\t') out.push_back(char(c));
    }
  }
  return out;
}

std::string number(double v, const char* format = "%.4f") {
  if (!std::isfinite(v)) return v > 0 ? "inf" : "nan";
  char text[48];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

Status write_text(const fs::path& file, const std::string& text) {
  return api::write_file_atomically(file, std::span(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

std::string metrics_line(const api::DiffReport& d) {
  std::string out = "mean FLIP " + number(d.metrics.flip.mean) + ", relRMSE " + number(100 * d.metrics.rel_rmse, "%.3f") +
                    "%, PSNR " + number(d.metrics.psnr, "%.2f") + " dB";
  if (d.metrics.hdr_flip) out += ", mean HDR-FLIP " + number(d.metrics.hdr_flip->flip.mean);
  return out;
}

// A PNG of any image the report shows: PNG files as they are, EXR through the display.
Status write_display_png(const fs::path& from, const fs::path& to) {
  PEM_TRY(image, read_image(from));
  const bool linear = from.extension() == ".exr" || from.extension() == ".EXR";
  EncodeOptions png;
  png.format = ImageFormat::Png;
  return write_image(to, linear ? to_display(image, DisplayOptions{}) : image, png);
}

}  // namespace

Status write_junit(const fs::path& file, const api::CheckSuite& suite, const std::vector<api::CheckResult>& results) {
  size_t failures = 0, errors = 0;
  double seconds = 0;
  for (const auto& r : results) {
    if (!r.golden_updated && r.outcome == api::CheckOutcome::Fail) ++failures;
    if (r.outcome == api::CheckOutcome::Error) ++errors;
    seconds += r.seconds;
  }
  std::ostringstream x;
  const std::string counts = " tests=\"" + std::to_string(results.size()) + "\" failures=\"" + std::to_string(failures) +
                             "\" errors=\"" + std::to_string(errors) + "\" time=\"" + number(seconds, "%.3f") + "\"";
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x << "<testsuites name=\"pemrender check\"" << counts << ">\n";
  x << "  <testsuite name=\"" << escaped(suite.name) << "\"" << counts << " skipped=\"0\">\n";
  for (const auto& r : results) {
    x << "    <testcase classname=\"" << escaped(suite.name) << "\" name=\"" << escaped(r.name) << "\" time=\""
      << number(r.seconds, "%.3f") << "\"";
    const std::string out = r.diff ? metrics_line(*r.diff) : "";
    const bool failed = !r.golden_updated && r.outcome == api::CheckOutcome::Fail;
    if (!failed && r.outcome != api::CheckOutcome::Error && out.empty()) {
      x << "/>\n";
      continue;
    }
    x << ">\n";
    if (failed) x << "      <failure type=\"threshold\" message=\"" << escaped(r.message) << "\">" << escaped(out) << "</failure>\n";
    if (r.outcome == api::CheckOutcome::Error) x << "      <error type=\"error\" message=\"" << escaped(r.message) << "\"/>\n";
    std::string system_out = out;
    if (r.outcome == api::CheckOutcome::Warn) system_out += "\nwarning: " + r.message;
    if (r.golden_updated) system_out += "\nthe golden was updated from this render";
    if (!system_out.empty()) x << "      <system-out>" << escaped(system_out) << "</system-out>\n";
    x << "    </testcase>\n";
  }
  x << "  </testsuite>\n</testsuites>\n";
  return write_text(file, x.str());
}

Status write_html_report(const fs::path& dir, const api::CheckSuite& suite, const std::vector<api::CheckResult>& results) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return make_error(ErrorCode::Io, "cannot create the report folder " + dir.string() + ": " + ec.message());
  std::ostringstream h;
  h << "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>pemrender check: "
    << escaped(suite.name) << "</title>\n<style>\n"
    << "body{font-family:system-ui,sans-serif;margin:1.5rem;color:#111;background:#fff}\n"
    << "table{border-collapse:collapse}td,th{padding:.25rem .6rem;border-bottom:1px solid #ccc;text-align:left}\n"
    << ".pass{color:#135e13}.warn{color:#7a5200}.fail,.error{color:#a30000;font-weight:bold}\n"
    << "figure{display:inline-block;margin:0 1rem 1rem 0}figure img{max-width:30vw;image-rendering:pixelated}\n"
    << "</style>\n</head>\n<body>\n<h1>pemrender check: " << escaped(suite.name) << "</h1>\n";
  h << "<table>\n<tr><th>test</th><th>result</th><th>mean FLIP</th><th>relRMSE</th><th>time</th><th>why</th></tr>\n";
  for (const auto& r : results) {
    const std::string outcome = api::to_string(r.outcome);
    h << "<tr><td><a href=\"#" << escaped(r.name) << "\">" << escaped(r.name) << "</a></td><td class=\"" << outcome
      << "\">" << outcome << (r.golden_updated ? " (golden updated)" : "") << "</td><td>"
      << (r.diff ? number(r.diff->metrics.flip.mean) : "") << "</td><td>"
      << (r.diff ? number(100 * r.diff->metrics.rel_rmse, "%.3f") + "%" : "") << "</td><td>"
      << number(r.seconds, "%.2f") << " s</td><td>" << escaped(r.message) << "</td></tr>\n";
  }
  h << "</table>\n";
  for (const auto& r : results) {
    if (r.outcome == api::CheckOutcome::Pass) continue;
    const fs::path folder = dir / r.name;
    fs::create_directories(folder, ec);
    if (ec) return make_error(ErrorCode::Io, "cannot create " + folder.string() + ": " + ec.message());
    h << "<section id=\"" << escaped(r.name) << "\">\n<h2>" << escaped(r.name) << ": " << api::to_string(r.outcome)
      << "</h2>\n<p>" << escaped(r.message) << "</p>\n";
    if (r.diff) h << "<p>" << escaped(metrics_line(*r.diff)) << "</p>\n";
    const auto figure = [&](const fs::path& source, const char* file, const char* caption) {
      if (source.empty() || !fs::exists(source, ec) || !write_display_png(source, folder / file).ok()) return;
      h << "<figure><img src=\"" << escaped(r.name) << "/" << file << "\" alt=\"" << caption << " of " << escaped(r.name)
        << "\"><figcaption>" << caption << "</figcaption></figure>\n";
    };
    figure(r.golden, "golden.png", "golden");
    figure(r.output, "test.png", "render");
    if (r.diff) {
      EncodeOptions png;
      png.format = ImageFormat::Png;
      PEM_CHECK(write_image(folder / "heatmap.png", api::diff_heatmap(*r.diff), png));
      h << "<figure><img src=\"" << escaped(r.name) << "/heatmap.png\" alt=\"FLIP heatmap of " << escaped(r.name)
        << "\"><figcaption>FLIP error (0 black to 1 yellow)</figcaption></figure>\n";
    }
    h << "</section>\n";
  }
  h << "</body>\n</html>\n";
  return write_text(dir / "index.html", h.str());
}

}  // namespace pem::cli
