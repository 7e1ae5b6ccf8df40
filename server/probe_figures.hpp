#pragma once
// The figures a client sees for a probe: peak and solid-angle-weighted mean luminance
// (Rec. 709 Y), RGB radiant energy, and the hash of its pixels that keys its PEM stacks.
#include <array>
#include <string>

#include "image/image.hpp"

namespace pem::server {

struct ProbeFigures {
  double peak = 0.0, mean = 0.0;
  std::array<double, 3> energy{};
  std::string pixel_hash;
};

ProbeFigures probe_figures(const Image& validated_probe);

}  // namespace pem::server
