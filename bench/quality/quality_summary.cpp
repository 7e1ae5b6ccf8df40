#include "quality_summary.hpp"

#include <algorithm>

#include "pareto_front.hpp"

namespace pem::bench {
namespace {

// The tracer's points in order of samples, at their warm times: those that converge to the
// truth (glTF's BRDF where the sweep has both material models).
std::vector<TimeError> tracer_curve(const std::vector<Point>& points) {
  std::vector<const Point*> ref;
  for (const auto& p : points)
    if (p.reference && (!p.model || *p.model == api::ReferenceModel::Gltf) && p.failure.empty() && std::isfinite(p.error))
      ref.push_back(&p);
  std::sort(ref.begin(), ref.end(), [](const Point* a, const Point* b) { return a->samples < b->samples; });
  std::vector<TimeError> curve;
  for (const Point* p : ref) curve.push_back({p->warm_s, p->error});
  return curve;
}

}  // namespace

CaseSummary summarise(const std::vector<Point>& points) {
  CaseSummary s;
  for (const auto& p : points)
    if (p.preset == "balanced" && p.failure.empty()) {
      s.error = p.error;
      s.warm_s = p.warm_s;
      s.cold_s = p.cold_s;
    }
  if (!std::isfinite(s.error)) return s;
  s.tracer = time_at_error(tracer_curve(points), s.error);
  if (s.tracer && s.warm_s > 0) s.speedup = s.tracer->time / s.warm_s;
  return s;
}

std::pair<double, size_t> geomean_speedup(const std::vector<CaseSummary>& summaries) {
  double log_sum = 0;
  size_t n = 0;
  for (const auto& s : summaries)
    if (s.tracer && s.tracer->kind == TimeAtError::Kind::Interpolated && std::isfinite(s.speedup) && s.speedup > 0) {
      log_sum += std::log(s.speedup);
      ++n;
    }
  return {n ? std::exp(log_sum / double(n)) : NAN, n};
}

std::string kind_name(TimeAtError::Kind k) {
  switch (k) {
    case TimeAtError::Kind::Interpolated: return "interpolated";
    case TimeAtError::Kind::AtMost: return "at_most";
    case TimeAtError::Kind::NotReached: return "not_reached";
  }
  return "";
}

std::vector<Configuration> across_lambert_cases(const Results& r) {
  std::vector<Configuration> rows;
  size_t lambert_cases = 0;
  for (size_t i = 0; i < r.points.size(); ++i) {
    if (!r.cases[i]->lambert) continue;
    ++lambert_cases;
    for (const Point& p : r.points[i]) {
      if (p.reference || !p.failure.empty() || !(p.error > 0)) continue;
      const std::string label = !p.preset.empty() ? p.preset + " preset"
                                                  : std::to_string(p.lights) + " lights, " + std::to_string(p.map) +
                                                        "² maps, " + filter_name(p.filter);
      auto row = std::find_if(rows.begin(), rows.end(), [&](const Configuration& c) { return c.label == label; });
      if (row == rows.end()) row = rows.insert(rows.end(), Configuration{label, p.preset});
      row->worst = std::max(row->worst, p.error);
      row->log_sum += std::log(p.error);
      row->warm_s += p.warm_s;
      row->cold_s += p.cold_s;
      ++row->cases;
    }
  }
  std::erase_if(rows, [&](const Configuration& c) { return c.cases != lambert_cases || lambert_cases == 0; });
  for (auto& c : rows) c.geomean = std::exp(c.log_sum / double(c.cases));
  std::sort(rows.begin(), rows.end(), [](const Configuration& a, const Configuration& b) { return a.warm_s < b.warm_s; });
  std::vector<TimeError> front_points;
  for (const auto& c : rows) front_points.push_back({c.warm_s, c.worst});
  for (size_t i : pareto_front(front_points)) rows[i].on_front = true;
  return rows;
}

}  // namespace pem::bench
