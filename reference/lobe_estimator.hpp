#pragma once
// One material term's integral ∫ L_env(ω) V(x, ω) lobe(ω) dω at a surface point, by
// multiple importance sampling of the environment and of the lobe (power heuristic).
// g = 1 is the mirror: L_env(r) V(r), exactly, without sampling.
#include <cstdint>

#include <glm/vec3.hpp>

#include "embree_scene.hpp"
#include "env_sampler.hpp"
#include "material_response.hpp"
#include "random.hpp"
#include "surface.hpp"

namespace pem::reference {

struct Lighting {
  const EmbreeScene* geometry = nullptr;
  const EnvironmentSampler* environment = nullptr;
};

// `samples` directions from each strategy. `rng` seeds the scrambles of the sample sequences.
glm::dvec3 lobe_integral(const Lighting& lighting, const SurfacePoint& point, const WeightedLobe& lobe,
                         uint32_t samples, Pcg32& rng);

}  // namespace pem::reference
