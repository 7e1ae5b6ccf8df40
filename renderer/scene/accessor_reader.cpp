#include "scene/accessor_reader.hpp"

#include <algorithm>
#include <cstring>
#include <string>

#include <tiny_gltf.h>

namespace pem {
namespace {

Error invalid(const std::string& message) { return make_error(ErrorCode::InvalidArgument, message); }

uint64_t component_size(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;  // INT and DOUBLE are not valid glTF 2.0 vertex data
  }
}

uint32_t component_count(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    default: return 0;
  }
}

template <class T>
T load(const uint8_t* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));  // buffer data need not be aligned
  return value;
}

// glTF 2.0 §3.11: normalized signed values map to max(c / (2^(b-1) - 1), -1).
float to_float(const uint8_t* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const float v = load<int8_t>(p);
      return normalized ? std::max(v / 127.0f, -1.0f) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? load<uint8_t>(p) / 255.0f : load<uint8_t>(p);
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      const float v = load<int16_t>(p);
      return normalized ? std::max(v / 32767.0f, -1.0f) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return normalized ? load<uint16_t>(p) / 65535.0f : load<uint16_t>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return normalized ? float(load<uint32_t>(p) / 4294967295.0) : float(load<uint32_t>(p));
    default: return load<float>(p);
  }
}

uint32_t to_index(const uint8_t* p, int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return load<uint8_t>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return load<uint16_t>(p);
    default: return load<uint32_t>(p);
  }
}

struct Span {
  const uint8_t* first = nullptr;  // element 0
  uint64_t stride = 0;
};

// `count` elements of `element` bytes, `stride` apart (0: tightly packed, else the view's
// byteStride wins), from `offset` bytes into buffer view `view_index`, all inside the view
// and the view inside its buffer.
Expected<Span> view_span(const tinygltf::Model& model, int view_index, uint64_t offset, uint64_t count,
                         uint64_t element, bool use_view_stride) {
  if (view_index < 0 || size_t(view_index) >= model.bufferViews.size())
    return invalid("bufferView " + std::to_string(view_index) + " does not exist");
  const tinygltf::BufferView& view = model.bufferViews[size_t(view_index)];
  if (view.buffer < 0 || size_t(view.buffer) >= model.buffers.size())
    return invalid("bufferView " + std::to_string(view_index) + " names buffer " + std::to_string(view.buffer) +
                   ", which does not exist");
  const uint64_t buffer_size = model.buffers[size_t(view.buffer)].data.size();
  if (view.byteOffset > buffer_size || view.byteLength > buffer_size - view.byteOffset)
    return invalid("bufferView " + std::to_string(view_index) + " extends past the end of buffer " +
                   std::to_string(view.buffer));
  uint64_t stride = element;
  if (use_view_stride && view.byteStride != 0) {
    if (view.byteStride < element)
      return invalid("bufferView " + std::to_string(view_index) + " has byteStride " +
                     std::to_string(view.byteStride) + ", less than the element size " + std::to_string(element));
    stride = view.byteStride;
  }
  const uint64_t length = view.byteLength;
  if (count == 0) return Span{};
  if (offset > length || element > length - offset || (count - 1) > (length - offset - element) / stride)
    return invalid(std::to_string(count) + " elements of " + std::to_string(element) + " bytes from offset " +
                   std::to_string(offset) + " do not fit bufferView " + std::to_string(view_index) + " (" +
                   std::to_string(length) + " bytes)");
  const auto& data = model.buffers[size_t(view.buffer)].data;
  return Span{data.data() + view.byteOffset + offset, stride};
}

struct Sparse {
  std::vector<uint32_t> targets;  // element indices replaced
  Span values;
};

Expected<Sparse> sparse_of(const tinygltf::Model& model, const tinygltf::Accessor& accessor, uint64_t element) {
  Sparse sparse;
  if (!accessor.sparse.isSparse) return sparse;
  const auto& s = accessor.sparse;
  if (s.count < 0 || uint64_t(s.count) > accessor.count || s.indices.byteOffset < 0 || s.values.byteOffset < 0)
    return invalid("sparse count or offsets out of range");
  const int index_type = s.indices.componentType;
  if (index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
    return invalid("sparse indices have component type " + std::to_string(index_type));
  const uint64_t index_size = component_size(index_type);
  PEM_TRY(indices, view_span(model, s.indices.bufferView, uint64_t(s.indices.byteOffset), uint64_t(s.count),
                             index_size, false));
  PEM_TRY(values, view_span(model, s.values.bufferView, uint64_t(s.values.byteOffset), uint64_t(s.count), element,
                            false));
  sparse.targets.resize(size_t(s.count));
  for (size_t i = 0; i < sparse.targets.size(); ++i) {
    sparse.targets[i] = to_index(indices.first + i * index_size, index_type);
    if (sparse.targets[i] >= accessor.count)
      return invalid("sparse index " + std::to_string(sparse.targets[i]) + " is out of range (" +
                     std::to_string(accessor.count) + " elements)");
  }
  sparse.values = values;
  return sparse;
}

Expected<const tinygltf::Accessor*> accessor_at(const tinygltf::Model& model, int index) {
  if (index < 0 || size_t(index) >= model.accessors.size())
    return invalid("accessor " + std::to_string(index) + " does not exist");
  return &model.accessors[size_t(index)];
}

}  // namespace

Expected<AccessorData> read_float_accessor(const tinygltf::Model& model, int index) {
  PEM_TRY(accessor, accessor_at(model, index));
  const uint32_t components = component_count(accessor->type);
  const uint64_t size = component_size(accessor->componentType);
  if (components == 0 || size == 0)
    return invalid("accessor " + std::to_string(index) + " has type " + std::to_string(accessor->type) +
                   " / component type " + std::to_string(accessor->componentType) + ", not vertex data");
  const uint64_t element = size * components;
  const int type = accessor->componentType;
  const bool normalized = accessor->normalized;

  // Checked before allocating: with a bufferView the data bound the count; without one
  // the caller has bounded it.
  Span span;
  if (accessor->bufferView >= 0) {
    PEM_TRY(checked, view_span(model, accessor->bufferView, accessor->byteOffset, accessor->count, element, true));
    span = checked;
  }
  AccessorData out{components, accessor->count, std::vector<float>(accessor->count * components, 0.0f)};
  if (accessor->bufferView >= 0) {
    for (size_t i = 0; i < out.count; ++i)
      for (uint32_t c = 0; c < components; ++c)
        out.values[i * components + c] = to_float(span.first + i * span.stride + c * size, type, normalized);
  }
  auto sparse = sparse_of(model, *accessor, element);
  if (!sparse) return invalid("accessor " + std::to_string(index) + ": " + sparse.error().message);
  for (size_t i = 0; i < sparse->targets.size(); ++i)
    for (uint32_t c = 0; c < components; ++c)
      out.values[sparse->targets[i] * components + c] =
          to_float(sparse->values.first + i * element + c * size, type, normalized);
  return out;
}

Expected<std::vector<uint32_t>> read_index_accessor(const tinygltf::Model& model, int index) {
  PEM_TRY(accessor, accessor_at(model, index));
  const int type = accessor->componentType;
  if (accessor->type != TINYGLTF_TYPE_SCALAR ||
      (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
       type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
    return invalid("index accessor " + std::to_string(index) + " is not SCALAR unsigned byte, short or int");
  const uint64_t size = component_size(type);
  Span span;
  if (accessor->bufferView >= 0) {
    PEM_TRY(checked, view_span(model, accessor->bufferView, accessor->byteOffset, accessor->count, size, true));
    span = checked;
  }
  std::vector<uint32_t> out(accessor->count, 0);
  if (accessor->bufferView >= 0)
    for (size_t i = 0; i < out.size(); ++i) out[i] = to_index(span.first + i * span.stride, type);
  auto sparse = sparse_of(model, *accessor, size);
  if (!sparse) return invalid("accessor " + std::to_string(index) + ": " + sparse.error().message);
  for (size_t i = 0; i < sparse->targets.size(); ++i)
    out[sparse->targets[i]] = to_index(sparse->values.first + i * size, type);
  return out;
}

}  // namespace pem
