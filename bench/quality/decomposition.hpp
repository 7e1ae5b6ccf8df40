#pragma once
// The error decomposition (docs/quality.md): each approximation swapped for its exact term
// in turn, at one preset. (a) as is, (b) the exact lobe for the fast filter, (c) ray-traced
// per-region visibility for the shadow maps, (d) both; what (d) still misses is the
// per-region separation Σ_i VIS_i · PEM_i, against (e), the tracer's full integral.
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "gpu/context.hpp"
#include "quality_case.hpp"

namespace pem::bench {

struct Variant {
  const char* name;
  bool exact_filter, ray_traced;
};
constexpr std::array<Variant, 4> kVariants{{{"preset", false, false},
                                            {"exact_filter", true, false},
                                            {"ray_traced", false, true},
                                            {"exact_filter_ray_traced", true, true}}};
constexpr std::array<const char*, 2> kDecomposedPresets{"balanced", "high"};

struct DecompositionOptions {
  uint32_t visibility_samples = 64;   // rays per light and pixel for (c) and (d)
  uint32_t reference_samples = 1024;  // the tracer's samples for (e)
};

struct Measured {
  double error = NAN, seconds = NAN;
  double error_vs_tracer = NAN;  // against (e)'s frame: the exact integral under the conventions
  std::optional<double> noise;
  std::string failure;
  ErrorCode failure_code = ErrorCode::Internal;
};

struct Decomposition {
  const Case* c = nullptr;
  std::array<std::array<Measured, kVariants.size()>, kDecomposedPresets.size()> variants;  // [preset][variant]
  Measured reference;
};

// Every variant at both presets and the tracer, each one render on a fresh session (so
// every time includes probe decode and PEM build); `report` hears of each as it is measured.
Decomposition decompose_case(gpu::Context& ctx, const Case& c, const DecompositionOptions& options,
                             const std::function<void(const std::string& what, const Measured&)>& report);

}  // namespace pem::bench
