#pragma once
// Push-constant blocks are written as float[4] rows (a std430 vec4 each).
#include <glm/vec3.hpp>

namespace pem::gpu {

inline void store_vec4(float (&dst)[4], const glm::dvec3& xyz, double w) {
  dst[0] = float(xyz.x);
  dst[1] = float(xyz.y);
  dst[2] = float(xyz.z);
  dst[3] = float(w);
}

}  // namespace pem::gpu
