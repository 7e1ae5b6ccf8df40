#include "decomposition_report.hpp"

#include <sstream>

#include "json_file.hpp"
#include "markdown_number.hpp"

namespace pem::bench {
namespace {

using nlohmann::json;

json measured_json(const Measured& m) {
  json j = {{"rel_rmse", finite_or_null(m.error)}, {"seconds", finite_or_null(m.seconds)}};
  if (std::isfinite(m.error_vs_tracer)) j["rel_rmse_vs_tracer"] = m.error_vs_tracer;
  if (m.noise) j["noise_rel_rms"] = *m.noise;
  if (!m.failure.empty()) j["failed"] = m.failure;
  return j;
}

// Shares along the path a → c → d → e, as differences of relRMSE: against the images, the
// shadow maps a − c, the fast filter c − d, the per-region separation d − e; against the
// tracer's frame, the same differences with d itself for the separation.
json shares_json(const std::array<Measured, kVariants.size()>& m, double e) {
  return {{"vs_images", {{"shadow_maps", finite_or_null(m[0].error - m[2].error)},
                         {"fast_filter", finite_or_null(m[2].error - m[3].error)},
                         {"per_region_separation", finite_or_null(m[3].error - e)},
                         {"tracer", finite_or_null(e)}}},
          {"vs_tracer", {{"shadow_maps", finite_or_null(m[0].error_vs_tracer - m[2].error_vs_tracer)},
                         {"fast_filter", finite_or_null(m[2].error_vs_tracer - m[3].error_vs_tracer)},
                         {"per_region_separation", finite_or_null(m[3].error_vs_tracer)}}}};
}

}  // namespace

json decomposition_json(const RunInfo& info, const std::vector<Decomposition>& rows,
                        const DecompositionOptions& options) {
  json cases = json::array();
  for (const Decomposition& c : rows) {
    json presets = json::object();
    for (size_t p = 0; p < kDecomposedPresets.size(); ++p) {
      json variants = json::object();
      for (size_t v = 0; v < kVariants.size(); ++v) variants[kVariants[v].name] = measured_json(c.variants[p][v]);
      variants["shares"] = shares_json(c.variants[p], c.reference.error);
      presets[kDecomposedPresets[p]] = variants;
    }
    cases.push_back({{"name", c.c->name}, {"presets", presets}, {"reference_tracer", measured_json(c.reference)}});
  }
  return {{"date", info.date},
          {"machine", info.machine},
          {"device", info.device},
          {"visibility_samples", options.visibility_samples},
          {"reference_samples", options.reference_samples},
          {"times", "seconds of wall time of one render on a fresh session (probe decode and PEM build included)"},
          {"shares", "relRMSE differences along a -> c -> d -> e. vs_images: shadow_maps = a - c, fast_filter = c - d, "
                     "per_region_separation = d - e, tracer = e; vs_tracer: the same errors measured against e's "
                     "frame, per_region_separation = d (tracer noise included)"},
          {"cases", cases}};
}

std::string decomposition_markdown(const RunInfo& info, const std::vector<Decomposition>& rows,
                                   const DecompositionOptions& options) {
  std::ostringstream md;
  md << "# bench_quality --decompose\n\n"
     << "Date " << info.date << "; machine " << info.machine["host"].get<std::string>() << " ("
     << info.machine["cpu"].get<std::string>() << ", " << info.machine["cores"].get<unsigned>() << " cores); device "
     << info.device["name"].get<std::string>() << ". Error: relative RMSE against the case's reference EXR. (a) the "
     << "preset, (b) exact PEM filter, (c) ray-traced visibility (" << options.visibility_samples
     << " rays per light and pixel), (d) both, (e) the reference tracer (" << options.reference_samples
     << " samples). Shares: shadow maps a − c, fast filter c − d, per-region separation d − e; the columns "
     << "\"vs tracer\" measure (a), (c), (d) against (e)'s frame instead. Times: one render on a fresh session, "
     << "seconds.\n\n"
     << "| case | preset | (a) | (b) | (c) | (d) | (e) | shadow maps | filter | per-region | vs tracer: (a) | (c) | "
        "(d) | times a/b/c/d/e s |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  const auto pct = [](double v) { return fmt("%.2f %%", 100 * v); };
  for (const Decomposition& c : rows)
    for (size_t p = 0; p < kDecomposedPresets.size(); ++p) {
      const auto& m = c.variants[p];
      const double e = c.reference.error;
      md << "| " << c.c->name << " | " << kDecomposedPresets[p];
      for (const Measured& v : m) md << " | " << (v.failure.empty() ? pct(v.error) : "failed: " + v.failure);
      md << " | " << pct(e) << " | " << pct(m[0].error - m[2].error) << " | " << pct(m[2].error - m[3].error) << " | "
         << pct(m[3].error - e) << " | " << pct(m[0].error_vs_tracer) << " | " << pct(m[2].error_vs_tracer) << " | "
         << pct(m[3].error_vs_tracer) << " | ";
      for (const Measured& v : m) md << fmt("%.1f", v.seconds) << "/";
      md << fmt("%.1f", c.reference.seconds) << " |\n";
    }
  return md.str();
}

Status write_decomposition(const RunInfo& info, const std::vector<Decomposition>& rows,
                           const DecompositionOptions& options, const std::filesystem::path& out) {
  PEM_CHECK(write_text(out / "decomposition.json", decomposition_json(info, rows, options).dump(2) + "\n"));
  return write_text(out / "decomposition.md", decomposition_markdown(info, rows, options));
}

}  // namespace pem::bench
