#pragma once
// The scene's triangles as an Embree 3 scene: one geometry per primitive, every triangle
// hit whichever way it faces. Where alpha cut-outs are on, MASK and BLEND primitives get
// intersection and occlusion filters that let rays pass where the surface is cut out, so
// camera and shadow rays see the same surface.
#include <cstdint>
#include <memory>
#include <optional>

#include <glm/vec3.hpp>

#include "core/expected.hpp"
#include "core/units.hpp"
#include "scene/scene.hpp"

namespace pem::reference {

struct RayHit {
  uint32_t triangle = 0;  // index into Scene::indices / 3
  uint32_t material = 0;
  float u = 0.0f, v = 0.0f;  // barycentric weights of the triangle's second and third vertex
};

class EmbreeScene {
 public:
  // `scene` must be valid (indices, primitives and materials in range) and outlive this.
  static Expected<EmbreeScene> build(const Scene& scene, bool alpha_cutouts);

  std::optional<RayHit> intersect(const glm::dvec3& origin, const Direction& direction) const;
  // Whether anything lies along the ray beyond a tiny distance relative to the scene's
  // size: enough to step over rounding in a start point on the surface, no offset along
  // the normal.
  bool occluded(const glm::dvec3& origin, const Direction& direction) const;

 private:
  struct State;
  std::shared_ptr<const State> state_;
};

}  // namespace pem::reference
