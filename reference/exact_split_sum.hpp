#pragma once
// The split-sum directional albedo of glTF's GGX specular, computed rather than fitted:
// specular albedo = F0 · scale + bias, with
//   scale = ∫ D V (1 − Fc) cos dl,  bias = ∫ D V Fc cos dl,  Fc = (1 − v·h)⁵,
// V the height-correlated Smith visibility, α = roughness². The same quantities as the
// renderer's analytic fit (specular_albedo_terms), for the material decomposition
// (ReferenceModel::PemExactWeights, docs/materials.md).
#include <glm/vec2.hpp>

namespace pem::reference {

// (scale, bias) at n·v and perceptual roughness, both clamped to [0, 1]; bilinear in a table
// made on first use by stratified visible-normal quadrature (within 5e-4 of converged).
glm::dvec2 exact_split_sum(double n_dot_v, double roughness);

}  // namespace pem::reference
