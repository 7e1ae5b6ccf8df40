#pragma once
// How a surface point's material maps onto integrals of the environment, exactly as the
// GPU renderer maps it: a radiance emitted as is, plus up to two lobes, each weighted.
#include <array>
#include <cstddef>

#include <glm/vec3.hpp>

#include "core/units.hpp"
#include "scene/scene.hpp"
#include "reference_tracer.hpp"
#include "gltf_brdf.hpp"
#include "surface.hpp"

namespace pem::reference {

struct WeightedLobe {
  glm::dvec3 weight{0.0};
  Direction normal{0.0, 1.0, 0.0};
  Direction reflected{0.0, 1.0, 0.0};
  double glossiness = 0.0;  // 1: the mirror lookup in `reflected`, not sampled
};

struct SurfaceResponse {
  glm::dvec3 emitted{0.0};  // emission, or an unlit material's base colour
  // The renderer's own model: weighted cos^s lobes (ReferenceModel::Pem, and the overrides).
  std::array<WeightedLobe, 2> lobes;
  size_t lobe_count = 0;
  // A lit metallic-roughness material's inputs to the glTF BRDF (ReferenceModel::Gltf and
  // GltfAveragedDiffuse).
  bool has_gltf = false;
  GltfSurface gltf;
};

// `view`: the unit direction of the ray that hit `point`; `decode` applies to the sRGB
// base colour and emissive textures.
SurfaceResponse surface_response(const Scene& scene, const SurfacePoint& point, const Direction& view,
                                 const ReferenceShading& shading, SrgbDecode decode);

}  // namespace pem::reference
