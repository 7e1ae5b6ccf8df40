#pragma once
// Tangent frames derived from a UV set, for normal-mapped primitives whose file has no
// TANGENT. Per-vertex accumulation of each triangle's UV gradient, weighted by the
// triangle's area, then made orthogonal to the vertex normal (Gram-Schmidt). This is not
// MikkTSpace: it agrees with it on smooth, unmirrored layouts and may differ at UV seams.
#include <cstddef>
#include <cstdint>
#include <span>

#include "scene/scene.hpp"

namespace pem {

// Fills scene.tangents for the vertices [first, first + count) from the triangles
// (absolute indices) and uv0 or uv1 (`texcoord`). The handedness w follows glTF: bitangent
// = cross(normal, tangent) * w points toward decreasing v (up the image), so an unmirrored
// layout gets w = +1. Vertices no usable triangle touches get any unit tangent
// perpendicular to the normal, w = +1.
void generate_tangents(Scene& scene, std::span<const uint32_t> triangles, size_t first, size_t count,
                       uint32_t texcoord);

}  // namespace pem
