#pragma once
// glTF materials and the textures they use, imported on first use so that unused
// materials cost nothing and images are decoded only when a rendered material needs them
// (occlusion maps never: they are ignored).
#include <cstdint>
#include <map>
#include <string>
#include <utility>

#include "core/expected.hpp"
#include "scene/scene.hpp"
#include "scene/texture_decode.hpp"

namespace tinygltf {
class Model;
class Value;
}  // namespace tinygltf

namespace pem {

class MaterialTable {
 public:
  MaterialTable(const tinygltf::Model& model, Scene& scene, uint64_t max_texture_pixels);

  // The index in scene.materials of glTF material `index` (-1: glTF's default material).
  // InvalidArgument for an index or texture reference that does not exist or an image
  // that does not decode; LimitExceeded past max_texture_pixels.
  Expected<uint32_t> material(int index);

 private:
  Expected<Material> convert(int index);
  Expected<TextureRef> texture_ref(int texture, int texcoord, const tinygltf::Value* transform, bool srgb,
                                   const std::string& where);
  Expected<int32_t> texture(int index, bool srgb, const std::string& where);

  const tinygltf::Model& model_;
  Scene& scene_;
  PixelBudget budget_;
  std::map<int, uint32_t> materials_;
  std::map<std::pair<int, bool>, int32_t> textures_;
};

}  // namespace pem
