#pragma once
// One point of the sweep: a case rendered at one setting, timed cold and warm, its host
// memory and its error against the case's reference.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gpu/context.hpp"
#include "quality_case.hpp"
#include "render_request.hpp"
#include "sweep.hpp"

namespace pem::bench {

struct Point {
  bool reference = false;  // the reference tracer, else the PEM renderer
  std::string preset;      // a preset as it is (draft, balanced, high); empty: the point's own knobs
  uint32_t lights = 0, map = 0, samples = 0;
  PemFilter filter = PemFilter::Fast;
  // The tracer's material model, in sweeps of the scenes' own materials: glTF's BRDF
  // converges to the truth, the PEM lobes to the renderer's material model.
  std::optional<api::ReferenceModel> model;
  double cold_s = NAN, warm_s = NAN, error = NAN, error_squashed = NAN, coverage_mismatch = NAN, flip = NAN;
  std::optional<double> noise;
  uint64_t peak_bytes = 0;
  std::string failure;
  ErrorCode failure_code = ErrorCode::Internal;
};

const char* filter_name(PemFilter f);
// The three presets, then every lights x maps x filter of the sweep, then the tracer's
// sample counts (with both material models where `both_models`): the points not yet measured.
std::vector<Point> sweep_points(const Sweep& sweep, bool both_models = false);
const char* model_name(api::ReferenceModel m);
// Cold: a fresh session (probe decode, PEM build, scene upload, shadow maps, shading).
// Warm: the same request again on that session. A failure is kept in the point.
void run_point(gpu::Context& ctx, const Case& c, Point& p);
// "pem 16 lights, 512 maps, fast", "balanced preset", "reference 64 spp" (", pem model").
std::string describe(const Point& p);
nlohmann::json point_json(const Point& p);

}  // namespace pem::bench
