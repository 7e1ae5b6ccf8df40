#include "probe_figures.hpp"

#include "probe_query.hpp"

namespace pem::server {

ProbeFigures probe_figures(const api::LoadedProbe& probe) {
  const auto summary = api::probe_summary(probe, api::LightQuery{});
  ProbeFigures f;
  f.peak = probe.info.peak_luminance;
  f.mean = probe.info.mean_luminance;
  if (summary.ok()) f.energy = {summary->energy.x, summary->energy.y, summary->energy.z};
  f.pixel_hash = probe.pixel_hash.hex();
  return f;
}

}  // namespace pem::server
