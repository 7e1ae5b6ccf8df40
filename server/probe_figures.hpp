#pragma once
// The figures a client sees for a probe: peak and solid-angle-weighted mean luminance,
// RGB radiant energy, and the hash of its pixels that keys its PEM stacks.
#include <array>
#include <string>

#include "render_session.hpp"

namespace pem::server {

struct ProbeFigures {
  double peak = 0.0, mean = 0.0;
  std::array<double, 3> energy{};
  std::string pixel_hash;
};

ProbeFigures probe_figures(const api::LoadedProbe& probe);

}  // namespace pem::server
