#pragma once
// The reflection lobe of spec/conventions.md, ((s + 1)/2π) max(0, a·ω)^s with s = 1/(1 − g)
// about the axis a = r′: a normalised density over the sphere, so it can be sampled exactly.
// Written with 1 − cos α rather than cos α so that s in the billions (g → 1) keeps its
// precision, and s = 1 (g = 0) is the cosine lobe.
#include <glm/vec2.hpp>

#include "core/units.hpp"

namespace pem::reference {

struct Lobe {
  Direction axis{0.0, 1.0, 0.0};
  double exponent = 1.0;  // s >= 1
};

// The lobe at glossiness g in [0, 1): axis r′ = normalize(n(1 − g) + r g) (n where that
// vanishes), s = 1/(1 − g).
Lobe glossy_lobe(const Direction& normal, const Direction& reflected, double g);

struct LobeSample {
  Direction direction{0.0};
  double pdf = 0.0;  // per steradian: the lobe's value there
};

// `xi`: two uniforms in [0, 1).
LobeSample sample_lobe(const Lobe& lobe, const glm::dvec2& xi);

// The lobe's value (its density) in direction `d`.
double lobe_pdf(const Lobe& lobe, const Direction& d);

// Veach's power heuristic (β = 2) for a sample of the strategy with density `own` against
// one other strategy, written so that neither a zero nor a huge density gives NaN.
double power_heuristic(double own, double other);

}  // namespace pem::reference
