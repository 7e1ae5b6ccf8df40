#include "probe_query.hpp"

#include <nlohmann/json.hpp>

#include "pem/pem_stack.hpp"
#include "probe/probe_energy.hpp"

namespace pem::api {
namespace {

nlohmann::json to_json(const glm::dvec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }

ProbeSummary statistics(const LoadedProbe& probe) {
  return {probe.info, probe.report, probe_energy_cpu(probe.image), std::nullopt};
}

size_t light_set_bytes(const LightSet& set) { return sizeof(LightSet) + set.lights.size() * sizeof(Light) + set.note.size(); }

}  // namespace

Expected<ProbeSummary> probe_summary(const LoadedProbe& probe, const LightQuery& query) {
  ProbeSummary summary = statistics(probe);
  if (query.lights == 0) return summary;
  PEM_TRY(set, median_cut(probe.image, MedianCutOptions{query.lights, query.split}));
  summary.lights = std::move(set);
  return summary;
}

Expected<ProbeSummary> probe_summary(RenderSession& session, const LoadedProbe& probe, const LightQuery& query) {
  ProbeSummary summary = statistics(probe);
  if (query.lights == 0) return summary;
  const std::string key = "lights/" + probe.pixel_hash.hex() + "/n=" + std::to_string(query.lights) +
                          "/split=" + std::to_string(int(query.split));
  PEM_TRY(set, session.light_sets().get_or_build(key, [&]() -> Expected<std::pair<std::shared_ptr<const LightSet>, size_t>> {
    PEM_TRY(cut, median_cut(probe.image, MedianCutOptions{query.lights, query.split}));
    const size_t bytes = light_set_bytes(cut);
    return std::pair<std::shared_ptr<const LightSet>, size_t>(std::make_shared<const LightSet>(std::move(cut)), bytes);
  }));
  summary.lights = *set;
  return summary;
}

nlohmann::json probe_summary_json(const ProbeSummary& summary, const std::string& file) {
  const ProbeFileInfo& info = summary.info;
  nlohmann::json out = {{"file", file},
                        {"width", info.width},
                        {"height", info.height},
                        {"peak", info.peak_luminance},
                        {"mean", info.mean_luminance},
                        {"energy", to_json(summary.energy)},
                        {"notes", info.notes},
                        {"non_finite_replaced", summary.report.non_finite},
                        {"negative_clamped", summary.report.negative_clamped}};
  if (!summary.lights) return out;
  nlohmann::json lights = nlohmann::json::array();
  for (const auto& l : summary.lights->lights)
    lights.push_back({{"direction", to_json(l.direction)},
                      {"energy", to_json(l.energy)},
                      {"solid_angle", l.solid_angle},
                      {"angular_radius_deg", l.angular_radius * 180.0 / 3.14159265358979323846},
                      {"rect", {l.rect.x0, l.rect.y0, l.rect.x1, l.rect.y1}}});
  out["lights"] = lights;
  out["lights_requested"] = summary.lights->requested;
  if (!summary.lights->note.empty()) out["lights_note"] = summary.lights->note;
  return out;
}

Expected<PemLevelView> pem_level(RenderSession& session, const LoadedProbe& probe, const PemLevelQuery& query) {
  const ProbeLightingParams params{query.lights, SplitMethod::MedianEnergy, query.pem};
  PEM_TRY(lighting, session.lighting().get(session.gpu(), probe.image, lighting_cache_key(probe.pixel_hash, params), params));
  if (query.light >= lighting->pems.stacks.size())
    return make_error(ErrorCode::InvalidArgument,
                      "the probe gave only " + std::to_string(lighting->pems.stacks.size()) + " lights");
  const PemStack& stack = lighting->pems.stacks[query.light];
  if (query.level >= stack.levels.size())
    return make_error(ErrorCode::InvalidArgument,
                      "level must be below " + std::to_string(stack.levels.size()) + " (levels in the stack)");
  PemLevelView view;
  view.stack = &stack;
  view.level = &stack.levels[query.level];
  view.image = pem_level_image(*view.level);
  view.lighting = std::move(lighting);
  return view;
}

}  // namespace pem::api
