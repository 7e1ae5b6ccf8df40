#pragma once
// Value types that say what they hold. Radiance is linear, in the probe's units;
// glossiness g is in [0, 1] (0 = Lambert, 1 = mirror), per spec/conventions.md.
#include <glm/vec3.hpp>

namespace pem {

using Radiance = glm::vec3;           // linear RGB radiance, probe units
using Direction = glm::dvec3;         // unit vector in glTF world space (+Y up)
using RadiantEnergy = glm::dvec3;     // solid-angle-weighted integral of radiance (RGB)

struct Glossiness {
  double value = 0.0;
};

struct Degrees {
  double value = 0.0;
};

// Rec. 709 luminance of linear RGB.
inline double luminance(const glm::dvec3& rgb) { return 0.2126 * rgb.r + 0.7152 * rgb.g + 0.0722 * rgb.b; }

}  // namespace pem
