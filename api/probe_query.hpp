#pragma once
// What a probe holds, for `pemrender probe` and the service's probe routes: statistics,
// median-cut lights, the partition picture and single PEM levels. With a session, the
// decoded probe, its light sets and its PEM stacks come from (and stay in) its caches.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/expected.hpp"
#include "core/units.hpp"
#include "image/image.hpp"
#include "lighting/probe_lighting.hpp"
#include "probe/median_cut.hpp"
#include "render_session.hpp"

namespace pem::api {

struct LightQuery {
  uint32_t lights = 0;  // 0: statistics only
  SplitMethod split = SplitMethod::MedianEnergy;
};

struct ProbeSummary {
  ProbeFileInfo info;             // as decoded
  ProbeReport report;             // what validation changed
  RadiantEnergy energy;           // solid-angle-weighted, of the validated probe
  std::optional<LightSet> lights; // LightQuery::lights > 0
};

Expected<ProbeSummary> probe_summary(const LoadedProbe& probe, const LightQuery& query);
Expected<ProbeSummary> probe_summary(RenderSession& session, const LoadedProbe& probe, const LightQuery& query);

// `pemrender probe info --json`; `file` is the name the caller knows the probe by.
nlohmann::json probe_summary_json(const ProbeSummary& summary, const std::string& file);

// The probe tone-mapped around its mean, region borders in red, light centroids as
// green crosses, as 8-bit PNG bytes.
Expected<std::vector<uint8_t>> partition_png(const LoadedProbe& probe, const LightSet& lights);

struct PemLevelQuery {
  uint32_t lights = 1;
  uint32_t light = 0;  // which light's stack, below `lights`
  uint32_t level = 0;
  PemBuildParams pem;
};

// One level of one light's partial environment map; `lighting` keeps it alive.
struct PemLevelView {
  std::shared_ptr<const ProbeLighting> lighting;
  const PemStack* stack = nullptr;
  const PemLevel* level = nullptr;
  Image image;  // linear radiance, zero outside the footprint
};

// Stacks built as `probe pem` always has (median-energy split), through the session's
// lighting cache.
Expected<PemLevelView> pem_level(RenderSession& session, const LoadedProbe& probe, const PemLevelQuery& query);

}  // namespace pem::api
