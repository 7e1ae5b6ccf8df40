// A glTF or GLB file with fake sidecar files beside it, imported as `pemrender render`
// and POST /v1/scenes do. The input's first byte picks how it is laid out: the rest is
// the document, or the document and a sidecar buffer split at a given offset.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "scene/gltf_import.hpp"

namespace {

const std::filesystem::path& folder() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("pem-fuzz-gltf-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d / "sub");
    return d;
  }();
  return dir;
}

void write(const std::filesystem::path& path, const uint8_t* data, size_t size) {
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), std::streamsize(size));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 3) return 0;
  const uint8_t layout = data[0];
  const size_t split = std::min<size_t>(size - 1, (size_t(data[1]) << 8 | data[2]) + 3);
  const bool binary = layout & 1;
  const auto document = folder() / (binary ? "scene.glb" : "scene.gltf");
  write(document, data + 3, split - 3);
  // The sidecars a document may name: a buffer, an image, one in a sub-folder.
  write(folder() / "buffer.bin", data + split, size - split);
  write(folder() / "image.png", data + split, (size - split) / 2);
  write(folder() / "sub" / "buffer.bin", data + split, (size - split) / 3);
  pem::SceneLimits limits;
  limits.max_triangles = 1 << 16;
  limits.max_texture_pixels = 1 << 20;
  limits.max_file_bytes = 1 << 22;
  (void)pem::import_gltf(document, limits);
  return 0;
}
