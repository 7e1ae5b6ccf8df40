// bench_quality: error against time and memory for a sweep of PEM settings and
// reference-tracer sample counts on the reference cases (quality.json, quality.md), or
// the error decomposition (decomposition.json, decomposition.md). docs/quality.md.
#include <cstdio>
#include <string>
#include <vector>

#include "decomposition.hpp"
#include "decomposition_report.hpp"
#include "device.hpp"
#include "gpu/context.hpp"
#include "gpu/validation_scope.hpp"
#include "material_truth.hpp"
#include "quality_case.hpp"
#include "quality_options.hpp"
#include "quality_point.hpp"
#include "quality_report.hpp"
#include "run_info.hpp"
#include "status_map.hpp"

namespace {

using namespace pem;
using namespace pem::bench;

int fail(const Error& error) {
  std::fprintf(stderr, "bench_quality: %s\n", error.message.c_str());
  return api::exit_code(error.code);
}

// The first of the run's failures: every point is still measured, and the run then exits
// with this one's code.
struct FirstFailure {
  bool failed = false;
  Error error{};
  void note(ErrorCode code, const std::string& message) {
    if (!failed) error = make_error(code, message);
    failed = true;
  }
};

// Validation messages are bugs: printed, and the run fails with an internal error. Each
// render's messages reach the run's scope; what no scope took is the context's.
Status check_validation(gpu::Context& ctx, gpu::ValidationScope& scope) {
  auto messages = scope.take();
  for (auto& m : ctx.take_validation_messages()) messages.push_back(std::move(m));
  for (const auto& m : messages)
    std::fprintf(stderr, "bench_quality: Vulkan validation %s: %s\n", m.severity.c_str(), m.text.c_str());
  if (messages.empty()) return ok_status();
  return make_error(ErrorCode::Internal, std::to_string(messages.size()) + " Vulkan validation message(s)");
}

int run_sweep(gpu::Context& ctx, const QualityOptions& options, std::vector<Case>& cases) {
  gpu::ValidationScope validation;
  Results results;
  results.info = current_run_info(ctx);
  results.sweep = options.sweep.name;
  results.own_materials = options.materials;
  FirstFailure first;
  for (Case& c : cases) {
    if (options.materials) {
      if (auto traced = use_own_materials(c, options.truth_samples, options.out); !traced.ok()) return fail(traced.error());
      std::fprintf(stderr, "bench_quality: %s: truth, glTF tracer at %u spp: %.1f s, noise %.3f%%\n", c.name.c_str(),
                   c.truth->samples, c.truth->seconds, 100 * c.truth->noise_rel_rms);
    }
    std::vector<Point> points = sweep_points(options.sweep, options.materials);
    for (auto& p : points) {
      run_point(ctx, c, p);
      if (p.failure.empty()) {
        std::fprintf(stderr, "bench_quality: %s: %s: error %.3f%% (x/(1+x) %.3f%%), cold %.2f s, warm %.3f s, peak +%.0f MiB\n",
                     c.name.c_str(), describe(p).c_str(), 100 * p.error, 100 * p.error_squashed, p.cold_s, p.warm_s,
                     double(p.peak_bytes) / (1024.0 * 1024.0));
        continue;
      }
      std::fprintf(stderr, "bench_quality: %s: %s: failed: %s\n", c.name.c_str(), describe(p).c_str(), p.failure.c_str());
      first.note(p.failure_code, c.name + ": " + describe(p) + ": " + p.failure);
    }
    results.cases.push_back(&c);
    results.points.push_back(std::move(points));
    // Written after every case, so a long sweep that is stopped keeps what it measured.
    if (auto written = write_results(results, options.out); !written.ok()) return fail(written.error());
  }
  if (auto checked = check_validation(ctx, validation); !checked.ok()) return fail(checked.error());
  std::fprintf(stderr, "bench_quality: wrote %s/quality.json, quality.md\n", options.out.string().c_str());
  if (first.failed) {
    first.error.message = "some points failed (see quality.md); first: " + first.error.message;
    return fail(first.error);
  }
  return 0;
}

int run_decomposition(gpu::Context& ctx, const QualityOptions& options, const std::vector<Case>& cases) {
  gpu::ValidationScope validation;
  const RunInfo info = current_run_info(ctx);
  std::vector<Decomposition> rows;
  FirstFailure first;
  for (const Case& c : cases) {
    const auto report = [&](const std::string& what, const Measured& m) {
      if (m.failure.empty()) {
        std::fprintf(stderr, "bench_quality: %s: %s: error %.3f%%, %.2f s\n", c.name.c_str(), what.c_str(),
                     100 * m.error, m.seconds);
        return;
      }
      std::fprintf(stderr, "bench_quality: %s: %s: failed: %s\n", c.name.c_str(), what.c_str(), m.failure.c_str());
      first.note(m.failure_code, c.name + ": " + what + ": " + m.failure);
    };
    rows.push_back(decompose_case(ctx, c, options.decomposition, report));
    // Written after every case, so a long run that is stopped keeps what it measured.
    if (auto written = write_decomposition(info, rows, options.decomposition, options.out); !written.ok())
      return fail(written.error());
  }
  if (auto checked = check_validation(ctx, validation); !checked.ok()) return fail(checked.error());
  std::fprintf(stderr, "bench_quality: wrote %s/decomposition.json, decomposition.md\n", options.out.string().c_str());
  if (first.failed) {
    first.error.message = "some renders failed (see decomposition.md); first: " + first.error.message;
    return fail(first.error);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const ParsedOptions parsed = parse_quality_options(argc, argv);
  if (parsed.exit_code) return *parsed.exit_code;
  const QualityOptions& options = parsed.options;
  auto cases = load_cases(options.cases, options.only);
  if (!cases.ok()) return fail(cases.error());
  std::error_code ec;
  std::filesystem::create_directories(options.out, ec);
  if (ec) return fail(make_error(ErrorCode::Io, "cannot create " + options.out.string() + ": " + ec.message()));

  auto ctx = api::open_device({options.device, [](LogLevel, std::string_view text) {
                                 std::fprintf(stderr, "bench_quality: %.*s\n", int(text.size()), text.data());
                               }});
  if (!ctx.ok()) return fail(ctx.error());
  std::fprintf(stderr, "bench_quality: device %s (%s)\n", (*ctx)->info().name.c_str(), (*ctx)->info().type.c_str());
  return options.decompose ? run_decomposition(**ctx, options, *cases) : run_sweep(**ctx, options, *cases);
}
