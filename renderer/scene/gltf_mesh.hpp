#pragma once
// One glTF mesh primitive, instanced by one node, appended to the flat world-space scene:
// modes converted to triangle lists, attributes decoded, positions/normals/tangents moved
// to world space, winding flipped under mirroring transforms, missing normals made flat.
#include <cstdint>
#include <map>
#include <string>

#include <glm/mat4x4.hpp>

#include "core/expected.hpp"
#include "scene/accessor_reader.hpp"
#include "scene/scene.hpp"

namespace tinygltf {
class Model;
struct Primitive;
}  // namespace tinygltf

namespace pem {

// Decoded vertex accessors, shared by every instance and primitive that uses them.
class AccessorCache {
 public:
  explicit AccessorCache(const tinygltf::Model& model) : model_(model) {}
  Expected<const AccessorData*> get(int accessor);

 private:
  const tinygltf::Model& model_;
  std::map<int, AccessorData> decoded_;
};

// What a primitive adds to the scene, from the accessors' counts alone (no data read),
// so limits are enforced before anything large is allocated.
struct PrimitiveSize {
  uint64_t triangles = 0;
  uint64_t vertices = 0;  // the more of those decoded and those emitted
};
Expected<PrimitiveSize> primitive_size(const tinygltf::Model& model, const tinygltf::Primitive& primitive);

struct PrimitiveInstance {
  const tinygltf::Primitive* primitive = nullptr;
  glm::dmat4 world{1.0};
  uint32_t material = 0;       // index into scene.materials
  std::string where;           // "mesh 'name' (2) primitive 0", for messages
};

// Appends the instance's triangles and vertices to `scene` (a Primitive entry included).
// InvalidArgument, naming `where`, for non-finite positions, out-of-range indices or
// malformed attributes. Modes other than triangles are skipped with a warning.
Status append_primitive(const tinygltf::Model& model, const PrimitiveInstance& instance, AccessorCache& cache,
                        Scene& scene);

}  // namespace pem
