#pragma once
// Normals derived from the triangles themselves, for primitives whose file gives none or
// gives unusable ones. Triangles are counter-clockwise seen from the front.
#include <cstddef>
#include <cstdint>
#include <span>

#include <glm/vec3.hpp>

#include "scene/scene.hpp"

namespace pem {

// The unit normal of the front (counter-clockwise) side; +Y for a zero-area triangle, which
// no ray hits, so that no NaN reaches the GPU.
glm::vec3 face_normal(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c);

// For each vertex in [first, first + count) whose normal is zero-length or not finite:
// the area-weighted mean of the normals of the triangles (absolute indices) that use it,
// else +Y. The others are normalised. Returns how many were replaced.
size_t repair_normals(Scene& scene, std::span<const uint32_t> triangles, size_t first, size_t count);

}  // namespace pem
