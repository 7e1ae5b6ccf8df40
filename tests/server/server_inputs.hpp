#pragma once
// Small inputs the service tests upload: a probe made in memory and a glTF scene of two
// quads (a ground and a raised panel that shadows it) with its buffer as a separate file.
#include <cstring>
#include <string>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "image/image_io.hpp"
#include "test_inputs.hpp"

namespace pem::testing {

inline std::string bytes_of(const std::vector<uint8_t>& v) { return std::string(v.begin(), v.end()); }

// A 64 × 32 EXR probe with a sun; `seed` changes its sky so tests can make distinct probes.
inline std::string small_probe_exr(float sky = 0.2f) {
  Image probe = sun_probe(64, Direction{glm::normalize(glm::dvec3(0.3, 1.0, 0.2))});
  for (size_t i = 0; i < probe.pixels.size(); ++i) probe.pixels[i] += sky;
  auto bytes = encode_image(probe, {ImageFormat::Exr});
  return bytes.ok() ? bytes_of(*bytes) : std::string();
}

inline std::string two_quads_bin() {
  const float positions[] = {-2, 0, -2, 2, 0, -2, 2, 0, 2, -2, 0, 2,            // ground
                             -0.5f, 1, -0.5f, 0.5f, 1, -0.5f, 0.5f, 1, 0.5f, -0.5f, 1, 0.5f};  // panel
  const uint16_t indices[] = {0, 2, 1, 0, 3, 2, 4, 6, 5, 4, 7, 6};
  std::string bin(sizeof positions + sizeof indices, '\0');
  std::memcpy(bin.data(), positions, sizeof positions);
  std::memcpy(bin.data() + sizeof positions, indices, sizeof indices);
  return bin;
}

inline std::string two_quads_gltf(const std::string& bin_uri = "quads.bin") {
  const size_t positions = 8 * 3 * sizeof(float), indices = 12 * sizeof(uint16_t);
  nlohmann::json doc = {
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}}}}}},
      {"buffers", {{{"uri", bin_uri}, {"byteLength", positions + indices}}}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", positions}},
        {{"buffer", 0}, {"byteOffset", positions}, {"byteLength", indices}}}},
      {"accessors",
       {{{"bufferView", 0}, {"componentType", 5126}, {"count", 8}, {"type", "VEC3"},
         {"min", {-2, 0, -2}}, {"max", {2, 1, 2}}},
        {{"bufferView", 1}, {"componentType", 5123}, {"count", 12}, {"type", "SCALAR"}}}},
  };
  return doc.dump();
}

inline httplib::MultipartFormDataItems two_quads_parts(const std::string& bin_uri = "quads.bin") {
  return {{"scene.gltf", two_quads_gltf(bin_uri), "scene.gltf", "model/gltf+json"},
          {bin_uri, two_quads_bin(), "quads.bin", "application/octet-stream"}};
}

}  // namespace pem::testing
