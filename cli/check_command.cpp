#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "check_reports.hpp"
#include "check_suite.hpp"
#include "device.hpp"
#include "render_session.hpp"
#include "shell.hpp"

namespace pem::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kCheckFooter =
    "TESTS.json: {\"thresholds\": {...}, \"tests\": [{\"name\", \"request\", \"golden\",\n"
    "\"thresholds\", \"mask_alpha\"}]}; a test's thresholds override the file's key by key\n"
    "(the keys of `pemrender diff`: fail, warn, fail_percent, pixel_threshold,\n"
    "percentiles; docs/check.md). Paths resolve against the file's folder and must stay\n"
    "under --root. Each test is rendered in one session, in the golden's format, and\n"
    "diffed with it. Exit: 0 all pass, 1 some warned, 2 some failed or could not render;\n"
    "a bad tests file exits as a usage (64) or missing-file (66) error.";

struct Options {
  std::string tests;
  std::string root;
  std::string output_dir;
  std::string junit;
  std::string report;
  std::string device;
  bool update = false;
  bool update_failing = false;
  bool json = false;
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("TESTS", o.tests, "the tests file (JSON)")->required();
  app.add_option("--root", o.root, "paths in the tests file must stay under this folder (default: the file's)");
  app.add_option("--output-dir", o.output_dir, "keep the renders here, as <test>.png|exr (default: a temporary folder)");
  auto* update = app.add_flag("--update", o.update, "make every render its test's new golden");
  app.add_flag("--update-failing", o.update_failing, "make the render the new golden of each failing test only")
      ->excludes(update);
  app.add_option("--junit", o.junit, "write a JUnit XML report for CI systems");
  app.add_option("--report", o.report, "write an HTML page with golden, render and heatmap of each test that did not pass");
  app.add_flag("--json", o.json, "print the results as JSON instead of the table");
  app.add_option("--device", o.device, "Vulkan device name substring (else PEM_DEVICE)");
  app.footer(kCheckFooter);
}

std::string cell(double v, const char* format) {
  char text[32];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

void print_row(const api::CheckResult& r) {
  std::string outcome = api::to_string(r.outcome);
  if (r.golden_updated) outcome += "→updated";
  const std::string flip = r.diff ? cell(r.diff->metrics.flip.mean, "%.4f") : "-";
  std::string p99 = "-";
  if (r.diff)
    for (const auto& p : r.diff->metrics.flip.percentiles)
      if (p.percentile == 99) p99 = cell(p.value, "%.4f");
  const std::string rel = r.diff ? cell(100 * r.diff->metrics.rel_rmse, "%.3f%%") : "-";
  std::printf("%-28s %-15s %9s %9s %9s %7.2fs  %s\n", r.name.c_str(), outcome.c_str(), flip.c_str(), p99.c_str(),
              rel.c_str(), r.seconds, r.message.c_str());
  std::fflush(stdout);
}

nlohmann::json results_json(const std::vector<api::CheckResult>& results) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : results) {
    nlohmann::json j{{"name", r.name},       {"outcome", api::to_string(r.outcome)}, {"message", r.message},
                     {"golden", r.golden},   {"golden_updated", r.golden_updated},   {"seconds", r.seconds},
                     {"validation", r.validation}};
    j["output"] = r.output.empty() ? nlohmann::json() : nlohmann::json(r.output.string());
    j["diff"] = r.diff ? api::diff_report_json(*r.diff) : nlohmann::json();
    out.push_back(std::move(j));
  }
  return out;
}

int exit_code(const std::vector<api::CheckResult>& results) {
  int code = 0;
  for (const auto& r : results) {
    if (r.golden_updated) continue;
    if (r.outcome == api::CheckOutcome::Fail || r.outcome == api::CheckOutcome::Error) return 2;
    if (r.outcome == api::CheckOutcome::Warn) code = 1;
  }
  return code;
}

}  // namespace

int check_command(const Args& args) {
  CLI::App app{"Render tests and compare each with its golden image.", "pemrender check"};
  Options o;
  add_options(app, o);
  if (auto done = parse_command_line(app, args)) return *done;
  const fs::path file = fs::absolute(o.tests);
  auto suite = api::read_check_suite(file, o.root.empty() ? file.parent_path() : fs::absolute(o.root));
  if (!suite.ok()) return fail(suite.error());

  api::CheckOptions options;
  options.update = o.update ? api::GoldenUpdate::All : o.update_failing ? api::GoldenUpdate::Failing : api::GoldenUpdate::None;
  const bool temporary_output = o.output_dir.empty();
  options.output_dir = temporary_output ? fs::temp_directory_path() / ("pemrender-check-" + std::to_string(::getpid()))
                                        : fs::path(o.output_dir);

  auto ctx = api::open_device({o.device, stderr_log()});
  if (!ctx.ok()) return fail(ctx.error());
  auto session = api::RenderSession::create(**ctx);
  if (!session.ok()) return fail(session.error());

  if (!o.json) std::printf("%-28s %-15s %9s %9s %9s %8s  %s\n", "TEST", "RESULT", "MEAN FLIP", "P99 FLIP", "relRMSE", "TIME", "");
  const auto results = api::run_check_suite(**session, *suite, options, [&](const api::CheckResult& r) {
    for (const auto& v : r.validation) std::fprintf(stderr, "pemrender: %s: Vulkan validation %s\n", r.name.c_str(), v.c_str());
    if (!o.json) print_row(r);
  });

  int code = exit_code(results);
  if (!o.junit.empty())
    if (auto written = write_junit(o.junit, *suite, results); !written.ok()) code = fail(written.error());
  if (!o.report.empty())
    if (auto written = write_html_report(o.report, *suite, results); !written.ok()) code = fail(written.error());
  if (temporary_output) {
    std::error_code ec;
    fs::remove_all(options.output_dir, ec);
  }
  if (o.json) {
    std::puts(results_json(results).dump(2).c_str());
  } else {
    size_t counts[4] = {};
    size_t updated = 0;
    for (const auto& r : results) ++counts[int(r.outcome)], updated += r.golden_updated;
    std::printf("%zu tests: %zu passed, %zu warned, %zu failed, %zu errors", results.size(), counts[0], counts[1],
                counts[2], counts[3]);
    if (updated) std::printf("; %zu goldens updated", updated);
    std::printf("\n");
  }
  return code;
}

}  // namespace pem::cli
