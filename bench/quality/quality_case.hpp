#pragma once
// The reference cases bench_quality renders: a render request JSON with its reference EXR
// beside it, laid out as ../shared is (ROOT/reference/cases/NAME.json, scene and probe
// paths relative to ROOT).
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/expected.hpp"
#include "image/image.hpp"
#include "image_metrics.hpp"

namespace pem::bench {

// A case's truth when it is rendered with its scene's own materials (material_truth.hpp).
struct TracedTruth {
  uint32_t samples = 0, seed = 0;
  double noise_rel_rms = NAN, seconds = NAN;
};

struct Case {
  std::string name;
  std::filesystem::path file;
  std::filesystem::path base;  // what scene and probe paths are relative to
  std::filesystem::path reference_path;
  nlohmann::json request;  // the case as read
  Image reference;
  api::CompareMask mask = api::CompareMask::Covered;
  bool lambert = false;  // the Lambert override: the cases the error targets speak of
  // Set by --materials: the override dropped, `reference` the glTF tracer's image.
  std::optional<TracedTruth> truth;
};

// Every case JSON in `folder`, in name order; only those named in `only` unless it is
// empty. NotFound when the folder, a reference image or every named case is missing.
Expected<std::vector<Case>> load_cases(const std::filesystem::path& folder, const std::vector<std::string>& only);

}  // namespace pem::bench
