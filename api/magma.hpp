#pragma once
// The magma colour map, as FLIP shows its error maps.
#include <glm/vec3.hpp>

namespace pem::api {

// The display-encoded sRGB colour of a value in [0, 1] (clamped; NaN as 0).
glm::vec3 magma(float value);

}  // namespace pem::api
