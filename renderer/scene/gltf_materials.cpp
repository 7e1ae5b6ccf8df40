#include "scene/gltf_materials.hpp"

#include <cmath>
#include <span>

#include <tiny_gltf.h>

namespace pem {
namespace {

Error invalid(const std::string& message) { return make_error(ErrorCode::InvalidArgument, message); }

const tinygltf::Value* find_extension(const tinygltf::ExtensionMap& extensions, const char* name) {
  const auto it = extensions.find(name);
  return it == extensions.end() ? nullptr : &it->second;
}

// A number member of a JSON object, or `fallback` when absent or not a number.
double number(const tinygltf::Value& object, const char* key, double fallback) {
  if (!object.IsObject() || !object.Has(key) || !object.Get(key).IsNumber()) return fallback;
  return object.Get(key).GetNumberAsDouble();
}

glm::vec2 vec2_member(const tinygltf::Value& object, const char* key, glm::vec2 fallback) {
  if (!object.IsObject() || !object.Has(key)) return fallback;
  const tinygltf::Value& array = object.Get(key);
  if (!array.IsArray() || array.ArrayLen() != 2 || !array.Get(0).IsNumber() || !array.Get(1).IsNumber())
    return fallback;
  return {float(array.Get(0).GetNumberAsDouble()), float(array.Get(1).GetNumberAsDouble())};
}

Sampler::Filter filter_of(int gl_filter) {
  switch (gl_filter) {
    case TINYGLTF_TEXTURE_FILTER_NEAREST:
    case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST:
    case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR: return Sampler::Filter::Nearest;
    default: return Sampler::Filter::Linear;  // also where the file leaves it undefined
  }
}

Sampler::Wrap wrap_of(int gl_wrap) {
  switch (gl_wrap) {
    case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return Sampler::Wrap::Clamp;
    case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return Sampler::Wrap::Mirror;
    default: return Sampler::Wrap::Repeat;
  }
}

// The encoded bytes of an image: kept by the loader for URIs, else its bufferView.
Expected<std::span<const uint8_t>> image_bytes(const tinygltf::Model& model, const tinygltf::Image& image) {
  if (image.bufferView < 0) return std::span<const uint8_t>(image.image);
  if (size_t(image.bufferView) >= model.bufferViews.size()) return invalid("its bufferView does not exist");
  const tinygltf::BufferView& view = model.bufferViews[size_t(image.bufferView)];
  if (view.buffer < 0 || size_t(view.buffer) >= model.buffers.size()) return invalid("its buffer does not exist");
  const auto& data = model.buffers[size_t(view.buffer)].data;
  if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset)
    return invalid("its bufferView extends past the end of its buffer");
  return std::span<const uint8_t>(data.data() + view.byteOffset, view.byteLength);
}

// KHR_texture_transform on a textureInfo: T(offset) · R(rotation) · S(scale), applied as
// uv' = M · (u, v, 1); `texcoord` takes the extension's override.
glm::mat3 texture_transform(const tinygltf::Value& extension, uint32_t& texcoord) {
  const glm::vec2 offset = vec2_member(extension, "offset", glm::vec2(0.0f));
  const glm::vec2 scale = vec2_member(extension, "scale", glm::vec2(1.0f));
  const float rotation = float(number(extension, "rotation", 0.0));
  if (extension.IsObject() && extension.Has("texCoord") && extension.Get("texCoord").IsInt() &&
      extension.Get("texCoord").GetNumberAsInt() >= 0)
    texcoord = uint32_t(extension.Get("texCoord").GetNumberAsInt());
  // glm, like the extension's GLSL, takes matrices column by column.
  const float c = std::cos(rotation), s = std::sin(rotation);
  const glm::mat3 translate(1, 0, 0, 0, 1, 0, offset.x, offset.y, 1);
  const glm::mat3 rotate(c, -s, 0, s, c, 0, 0, 0, 1);
  const glm::mat3 scaled(scale.x, 0, 0, 0, scale.y, 0, 0, 0, 1);
  return translate * rotate * scaled;
}

}  // namespace

MaterialTable::MaterialTable(const tinygltf::Model& model, Scene& scene, uint64_t max_texture_pixels)
    : model_(model), scene_(scene), budget_{max_texture_pixels, 0} {}

Expected<uint32_t> MaterialTable::material(int index) {
  if (const auto it = materials_.find(index); it != materials_.end()) return it->second;
  if (index < -1 || index >= int(model_.materials.size()))
    return invalid("material " + std::to_string(index) + " does not exist");
  PEM_TRY(converted, convert(index));
  scene_.materials.push_back(std::move(converted));
  const auto slot = uint32_t(scene_.materials.size() - 1);
  materials_[index] = slot;
  return slot;
}

Expected<Material> MaterialTable::convert(int index) {
  Material out;
  if (index < 0) {
    out.name = "glTF default material";  // white, metallic 1, roughness 1 (spec §3.9.6)
    return out;
  }
  const tinygltf::Material& in = model_.materials[size_t(index)];
  const std::string where = "material " + std::to_string(index) + (in.name.empty() ? "" : " '" + in.name + "'");
  out.name = in.name;
  const auto& pbr = in.pbrMetallicRoughness;
  if (pbr.baseColorFactor.size() == 4)
    out.base_color_factor = glm::vec4(float(pbr.baseColorFactor[0]), float(pbr.baseColorFactor[1]),
                                      float(pbr.baseColorFactor[2]), float(pbr.baseColorFactor[3]));
  out.metallic_factor = float(pbr.metallicFactor);
  out.roughness_factor = float(pbr.roughnessFactor);
  if (in.emissiveFactor.size() == 3)
    out.emissive_factor = glm::vec3(float(in.emissiveFactor[0]), float(in.emissiveFactor[1]),
                                    float(in.emissiveFactor[2]));
  if (const tinygltf::Value* strength = find_extension(in.extensions, "KHR_materials_emissive_strength"))
    out.emissive_factor *= float(number(*strength, "emissiveStrength", 1.0));
  out.unlit = find_extension(in.extensions, "KHR_materials_unlit") != nullptr;
  out.alpha_mode = in.alphaMode == "MASK" ? AlphaMode::Mask : in.alphaMode == "BLEND" ? AlphaMode::Blend : AlphaMode::Opaque;
  out.alpha_cutoff = float(in.alphaCutoff);
  out.double_sided = in.doubleSided;
  out.normal_scale = float(in.normalTexture.scale);

  constexpr const char* kTransform = "KHR_texture_transform";
  PEM_TRY(base, texture_ref(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                            find_extension(pbr.baseColorTexture.extensions, kTransform), true, where + " baseColorTexture"));
  PEM_TRY(mr, texture_ref(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
                          find_extension(pbr.metallicRoughnessTexture.extensions, kTransform), false,
                          where + " metallicRoughnessTexture"));
  PEM_TRY(normal, texture_ref(in.normalTexture.index, in.normalTexture.texCoord,
                              find_extension(in.normalTexture.extensions, kTransform), false, where + " normalTexture"));
  PEM_TRY(emissive, texture_ref(in.emissiveTexture.index, in.emissiveTexture.texCoord,
                                find_extension(in.emissiveTexture.extensions, kTransform), true,
                                where + " emissiveTexture"));
  out.base_color_texture = base;
  out.metallic_roughness_texture = mr;
  out.normal_texture = normal;
  out.emissive_texture = emissive;
  return out;
}

Expected<TextureRef> MaterialTable::texture_ref(int texture_index, int texcoord, const tinygltf::Value* transform,
                                                bool srgb, const std::string& where) {
  TextureRef ref;
  if (texture_index < 0) return ref;
  ref.texcoord = texcoord > 0 ? uint32_t(texcoord) : 0;
  if (transform) ref.uv_transform = texture_transform(*transform, ref.texcoord);
  if (ref.texcoord > 1) {
    scene_.warnings.push_back(where + ": TEXCOORD_" + std::to_string(ref.texcoord) +
                              " is not kept; TEXCOORD_0 is used instead");
    ref.texcoord = 0;
  }
  PEM_TRY(slot, texture(texture_index, srgb, where));
  ref.texture = slot;
  return ref;
}

Expected<int32_t> MaterialTable::texture(int index, bool srgb, const std::string& where) {
  if (const auto it = textures_.find({index, srgb}); it != textures_.end()) return it->second;
  if (size_t(index) >= model_.textures.size()) return invalid(where + ": texture " + std::to_string(index) + " does not exist");
  const tinygltf::Texture& in = model_.textures[size_t(index)];
  if (in.source < 0) {
    // Only an extension (KTX2, WebP, ...) gives this texture an image; none is supported.
    scene_.warnings.push_back(where + ": texture " + std::to_string(index) + " has no PNG/JPEG source; ignored");
    return textures_[{index, srgb}] = -1;
  }
  if (size_t(in.source) >= model_.images.size())
    return invalid(where + ": image " + std::to_string(in.source) + " does not exist");
  if (in.sampler >= 0 && size_t(in.sampler) >= model_.samplers.size())
    return invalid(where + ": sampler " + std::to_string(in.sampler) + " does not exist");

  const tinygltf::Image& image = model_.images[size_t(in.source)];
  // tinygltf keeps the URI of external images only.
  const std::string name = "image " + std::to_string(in.source) + (image.uri.empty() ? "" : " '" + image.uri + "'");
  auto bytes = image_bytes(model_, image);
  if (!bytes) return invalid(where + ": " + name + ": " + bytes.error().message);
  PEM_TRY(decoded, decode_rgba8(*bytes, name, budget_));

  Texture out{decoded.width, decoded.height, std::move(decoded.rgba8), srgb, Sampler{}};
  if (in.sampler >= 0) {
    const tinygltf::Sampler& sampler = model_.samplers[size_t(in.sampler)];
    out.sampler = Sampler{filter_of(sampler.magFilter), filter_of(sampler.minFilter), wrap_of(sampler.wrapS),
                          wrap_of(sampler.wrapT)};
  }
  scene_.textures.push_back(std::move(out));
  return textures_[{index, srgb}] = int32_t(scene_.textures.size() - 1);
}

}  // namespace pem
