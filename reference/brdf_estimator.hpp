#pragma once
// ∫ L_env(ω) V(x, ω) f(v, ω) (n·ω) dω for the glTF BRDF (gltf_brdf.hpp) at a surface point,
// by multiple importance sampling (power heuristic) of the environment and of the BRDF:
// GGX's visible normals for the specular part and the cosine for the diffuse part, chosen
// per sample in proportion to their rough weights (a one-sample mixture).
#include <cstdint>

#include <glm/vec3.hpp>

#include "gltf_brdf.hpp"
#include "lobe_estimator.hpp"
#include "random.hpp"
#include "surface.hpp"

namespace pem::reference {

// `view`: unit, from the point toward the eye. `samples` directions from each strategy.
glm::dvec3 brdf_integral(const Lighting& lighting, const SurfacePoint& point, const GltfSurface& surface,
                         const Direction& view, uint32_t samples, Pcg32& rng);

// The share of BRDF samples drawn from the specular lobe (1 for a pure metal).
double specular_sampling_share(const GltfSurface& surface);

}  // namespace pem::reference
