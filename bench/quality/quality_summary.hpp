#pragma once
// What the sweep's points add up to: per case, the tracer's time at the balanced preset's
// error; across the Lambert cases, each configuration's worst error and its front.
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "error_curve.hpp"
#include "quality_case.hpp"
#include "quality_point.hpp"
#include "run_info.hpp"

namespace pem::bench {

// The sweep so far: cases[i]'s points are points[i].
struct Results {
  RunInfo info;
  std::string sweep;
  bool own_materials = false;  // --materials: each case with its scene's materials, its truth traced
  std::vector<const Case*> cases;
  std::vector<std::vector<Point>> points;
};

struct CaseSummary {
  double error = NAN, warm_s = NAN, cold_s = NAN;  // of the balanced preset
  std::optional<TimeAtError> tracer;
  double speedup = NAN;  // tracer time / PEM warm time (a bound unless Interpolated)
};

CaseSummary summarise(const std::vector<Point>& points);
// Geometric mean of the speed-ups where the tracer's curve crosses the preset's error, and
// how many cases that is.
std::pair<double, size_t> geomean_speedup(const std::vector<CaseSummary>& summaries);
std::string kind_name(TimeAtError::Kind k);

// One configuration (a preset, or lights x maps x filter) over every Lambert case: a
// renderer serves every scene with one setting, so the presets are chosen on this front
// (the worst case's error against the summed warm time), not on any one case's.
struct Configuration {
  std::string label, preset;
  double worst = 0, log_sum = 0, geomean = 0, warm_s = 0, cold_s = 0;  // of the errors: worst, Σ log, geometric mean
  size_t cases = 0;
  bool on_front = false;
};

// The configurations measured on every Lambert case, by summed warm time.
std::vector<Configuration> across_lambert_cases(const Results& r);

}  // namespace pem::bench
