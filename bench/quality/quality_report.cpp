#include "quality_report.hpp"

#include <sstream>

#include "json_file.hpp"
#include "markdown_number.hpp"

namespace pem::bench {

using nlohmann::json;

json results_json(const Results& r) {
  json cases = json::array();
  std::vector<CaseSummary> summaries;
  for (size_t i = 0; i < r.points.size(); ++i) {
    const Case& c = *r.cases[i];
    json points = json::array();
    for (const auto& p : r.points[i]) points.push_back(point_json(p));
    const CaseSummary s = summarise(r.points[i]);
    summaries.push_back(s);
    json summary = {{"balanced_rel_rmse", finite_or_null(s.error)},
                    {"balanced_warm_s", finite_or_null(s.warm_s)},
                    {"balanced_cold_s", finite_or_null(s.cold_s)}};
    if (s.tracer) {
      summary["tracer_time_s"] = s.tracer->time;
      summary["tracer_time_kind"] = kind_name(s.tracer->kind);
      summary["speedup"] = finite_or_null(s.speedup);
    }
    json row = {{"name", c.name},
                {"file", c.file.string()},
                {"reference", c.reference_path.string()},
                {"width", c.reference.width},
                {"height", c.reference.height},
                {"error_pixels", c.mask == api::CompareMask::All ? "all" : "covered (reference alpha > 0.99)"},
                {"points", points},
                {"summary", summary}};
    if (c.truth)
      row["truth"] = {{"renderer", "reference tracer, glTF 2.0 BRDF"},
                      {"samples", c.truth->samples},
                      {"seed", c.truth->seed},
                      {"noise_rel_rms", finite_or_null(c.truth->noise_rel_rms)},
                      {"seconds", finite_or_null(c.truth->seconds)}};
    cases.push_back(row);
  }
  const auto [geomean, n] = geomean_speedup(summaries);
  json across = json::array();
  for (const auto& c : across_lambert_cases(r)) {
    json row = {{"configuration", c.label},
                {"worst_rel_rmse", c.worst},
                {"geomean_rel_rmse", c.geomean},
                {"warm_s_sum", c.warm_s},
                {"cold_s_sum", c.cold_s},
                {"on_front", c.on_front}};
    if (!c.preset.empty()) row["preset"] = c.preset;
    across.push_back(row);
  }
  return {{"date", r.info.date},
          {"machine", r.info.machine},
          {"device", r.info.device},
          {"sweep", r.sweep},
          {"materials", r.own_materials ? "the scenes' own, against the glTF tracer" : "as each case asks"},
          {"times", "seconds of wall time; cold = fresh RenderSession + first render, warm = the same request again "
                    "on that session; speed-ups compare PEM warm with reference-tracer warm"},
          {"memory", r.info.memory_method},
          {"cases", cases},
          {"across_lambert_cases", across},
          {"summary", {{"speedup_geomean", finite_or_null(geomean)}, {"speedup_cases", n}}}};
}

namespace {

std::string renderer_label(const Point& p) {
  if (p.reference) {
    if (!p.model) return "reference";
    return *p.model == api::ReferenceModel::Pem ? "reference, PEM lobes" : "reference, glTF BRDF";
  }
  return p.preset.empty() ? "PEM" : "PEM " + p.preset + " preset";
}

// The presets of every case against its traced truth, the table the material goal reads.
void presets_against_truth(std::ostringstream& md, const Results& r) {
  md << "## The presets against the glTF tracer\n\n"
     << "| case | truth noise | draft | balanced | high | balanced x/(1+x) | high x/(1+x) | balanced FLIP |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < r.points.size(); ++i) {
    const Case& c = *r.cases[i];
    const auto preset = [&](const char* name) -> const Point* {
      for (const auto& p : r.points[i])
        if (p.preset == name && p.failure.empty()) return &p;
      return nullptr;
    };
    const auto pct = [](const Point* p, double Point::*field) {
      return p ? fmt("%.2f %%", 100 * (p->*field)) : std::string("–");
    };
    const Point *draft = preset("draft"), *balanced = preset("balanced"), *high = preset("high");
    md << "| " << c.name << " | " << (c.truth ? fmt("%.2f %%", 100 * c.truth->noise_rel_rms) : "–") << " | "
       << pct(draft, &Point::error) << " | " << pct(balanced, &Point::error) << " | " << pct(high, &Point::error)
       << " | " << pct(balanced, &Point::error_squashed) << " | " << pct(high, &Point::error_squashed) << " | "
       << (balanced ? fmt("%.4f", balanced->flip) : "–") << " |\n";
  }
  md << "\n";
}

}  // namespace

std::string results_markdown(const Results& r) {
  std::ostringstream md;
  md << "# bench_quality (" << r.sweep << " sweep" << (r.own_materials ? ", the scenes' own materials" : "") << ")\n\n"
     << "Date " << r.info.date << "; machine " << r.info.machine["host"].get<std::string>() << " ("
     << r.info.machine["cpu"].get<std::string>() << ", " << r.info.machine["cores"].get<unsigned>() << " cores); device "
     << r.info.device["name"].get<std::string>() << " (" << r.info.device["type"].get<std::string>() << ").\n\n"
     << (r.own_materials
             ? "Error: relative RMSE against the case's truth, the reference tracer integrating glTF's BRDF with the "
               "scene's own materials at many samples and a seed of its own (OUT/truth/), over covered pixels or all "
               "pixels where the background is the probe; the tracer's points run both material models, glTF's BRDF "
               "(which converges to the truth) and the PEM lobes (which converge to the renderer's material model). "
             : "Error: relative RMSE against the case's reference EXR (covered pixels, or all pixels where the "
               "background is the probe). ")
     << "x/(1+x): the same of every value squashed so, which a few blinding highlights do not dominate. FLIP: mean LDR-FLIP over the same pixels, both images shown with the "
        "neutral tone curve, 67 pixels per degree. Cold: a fresh session and the first render (probe decode, PEM build, shadow "
        "maps, shading); warm: the same request again on that session. Memory: " << r.info.memory_method << ".\n\n";
  std::vector<CaseSummary> summaries;
  for (size_t i = 0; i < r.points.size(); ++i) {
    const Case& c = *r.cases[i];
    md << "## " << c.name << "\n\n";
    if (c.truth)
      md << "Truth: the glTF tracer at " << c.truth->samples << " samples, seed " << c.truth->seed << ", noise "
         << fmt("%.2f %%", 100 * c.truth->noise_rel_rms) << ", " << fmt("%.0f s", c.truth->seconds) << ".\n\n";
    md << "| renderer | lights | maps | filter | samples | error | x/(1+x) error | FLIP | cold s | warm s | peak MiB |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& p : r.points[i]) {
      const bool knobs = !p.reference && p.preset.empty();
      md << "| " << renderer_label(p) << " | "
         << (knobs ? std::to_string(p.lights) : "") << " | " << (knobs ? std::to_string(p.map) : "") << " | "
         << (knobs ? filter_name(p.filter) : "") << " | "
         << (p.reference ? std::to_string(p.samples) : "") << " | ";
      if (!p.failure.empty()) {
        md << "failed: " << p.failure << " | | | | | |\n";
        continue;
      }
      md << fmt("%.2f %%", 100 * p.error) << " | " << fmt("%.2f %%", 100 * p.error_squashed) << " | "
         << fmt("%.4f", p.flip) << " | " << fmt("%.2f", p.cold_s) << " | "
         << fmt("%.3f", p.warm_s) << " | " << fmt("%.0f", double(p.peak_bytes) / (1024.0 * 1024.0)) << " |\n";
    }
    md << "\n";
    summaries.push_back(summarise(r.points[i]));
  }
  if (r.own_materials) presets_against_truth(md, r);
  md << "## Summary: the balanced preset against the reference tracer at the same error\n\n"
     << "| case | balanced error | PEM warm s | tracer s at that error | speed-up |\n|---|---|---|---|---|\n";
  for (size_t i = 0; i < summaries.size(); ++i) {
    const auto& s = summaries[i];
    md << "| " << r.cases[i]->name << " | " << fmt("%.2f %%", 100 * s.error) << " | " << fmt("%.3f", s.warm_s) << " | ";
    if (!s.tracer) {
      md << "– | – |\n";
      continue;
    }
    switch (s.tracer->kind) {
      case TimeAtError::Kind::Interpolated:
        md << fmt("%.2f", s.tracer->time) << " | " << fmt("%.1f×", s.speedup) << " |\n";
        break;
      case TimeAtError::Kind::AtMost:
        md << "≤ " << fmt("%.2f", s.tracer->time) << " (fewest samples already lower) | ≤ " << fmt("%.1f×", s.speedup)
           << " |\n";
        break;
      case TimeAtError::Kind::NotReached:
        md << "not reached (> " << fmt("%.2f", s.tracer->time) << ") | > " << fmt("%.1f×", s.speedup) << " |\n";
        break;
    }
  }
  const auto [geomean, n] = geomean_speedup(summaries);
  md << "\nGeometric mean of the speed-ups over the " << n << " case(s) where the tracer's error–time curve "
     << "crosses the balanced error (log–log interpolation): " << fmt("%.1f×", geomean) << ".\n";
  const auto across = across_lambert_cases(r);
  if (!across.empty()) {
    md << "\n## Across the Lambert cases: one configuration for every scene\n\n"
       << "Each PEM configuration measured on every Lambert case: its worst and geometric-mean error over them, and "
          "its warm and cold times summed over them. Front (●): no other configuration has both a lower worst error "
          "and a lower summed warm time.\n\n"
       << "| configuration | worst error | geometric mean error | warm s, summed | cold s, summed | front |\n"
       << "|---|---|---|---|---|---|\n";
    for (const auto& c : across)
      md << "| " << (c.preset.empty() ? c.label : "**" + c.label + "**") << " | " << fmt("%.2f %%", 100 * c.worst)
         << " | " << fmt("%.2f %%", 100 * c.geomean) << " | " << fmt("%.3f", c.warm_s)
         << " | " << fmt("%.2f", c.cold_s) << " | " << (c.on_front ? "●" : "") << " |\n";
  }
  return md.str();
}

Status write_results(const Results& r, const std::filesystem::path& out) {
  PEM_CHECK(write_text(out / "quality.json", results_json(r).dump(2) + "\n"));
  return write_text(out / "quality.md", results_markdown(r));
}

}  // namespace pem::bench
