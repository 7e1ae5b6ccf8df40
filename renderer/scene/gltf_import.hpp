#pragma once
// glTF 2.0 import (.gltf with external or data: buffers and images, .glb) into a flat
// world-space Scene. What is refused, and why:
//  - extensionsRequired naming anything but KHR_texture_transform, KHR_materials_emissive_strength,
//    KHR_materials_unlit, KHR_mesh_quantization: Unsupported, all named (Draco explained);
//  - URIs other than data: or a relative path inside the glTF file's folder (absolute paths,
//    `..` escapes after percent-decoding, http: and other schemes): InvalidArgument naming the
//    URI, before anything is read;
//  - NaN/infinite positions, out-of-range indices, accessors outside their buffers,
//    malformed JSON or GLB: InvalidArgument naming the mesh/primitive or with tinygltf's message;
//  - a missing file: NotFound; more than a SceneLimits value: LimitExceeded naming it.
// What is approximated, with a warning in Scene::warnings: POINTS/LINES primitives are
// skipped; skins and morph targets render the rest pose; animations are ignored;
// orthographic cameras are ignored; occlusion maps are ignored.
#include <cstdint>
#include <filesystem>

#include "core/expected.hpp"
#include "scene/scene.hpp"

namespace pem {

struct SceneLimits {
  uint64_t max_triangles = 20'000'000;  // vertices may number at most 3 × this
  uint64_t max_texture_pixels = 64 * 1024 * 1024;  // all decoded textures together
  uint64_t max_file_bytes = 1ull << 30;  // the glTF/GLB file and each file it references
};

// The scene the file selects (`scene`, else scene 0, else every root node when the file
// has no scenes), with node transforms applied through the hierarchy.
Expected<Scene> import_gltf(const std::filesystem::path& file, const SceneLimits& limits = {});

}  // namespace pem
