#pragma once
// Reads glTF accessors into plain arrays, bounds-checking every byte against its buffer
// view and buffer, and applying sparse substitutions. Integer components are converted as
// the glTF spec says: normalized ones to [0, 1] / [-1, 1], the others to their value
// (KHR_mesh_quantization).
#include <cstdint>
#include <vector>

#include "core/expected.hpp"

namespace tinygltf {
class Model;
}

namespace pem {

struct AccessorData {
  uint32_t components = 0;    // 1 (SCALAR) to 4 (VEC4)
  size_t count = 0;           // elements
  std::vector<float> values;  // count * components, element after element
};

// A SCALAR or VEC2/3/4 accessor of float, (u)byte or (u)short components (uint also,
// unnormalized). An accessor without a bufferView reads as zeros, as the spec says; its
// count is bounded by nothing in the file, so the caller bounds it first. InvalidArgument (message without context: the caller names the attribute) for bad indices,
// types, strides or ranges.
Expected<AccessorData> read_float_accessor(const tinygltf::Model& model, int accessor);

// A SCALAR accessor of unsigned byte, short or int: index data.
Expected<std::vector<uint32_t>> read_index_accessor(const tinygltf::Model& model, int accessor);

}  // namespace pem
