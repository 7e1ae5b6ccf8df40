#include "scene/gltf_preflight.hpp"

#include <array>
#include <cstring>
#include <fstream>
#include <string>

#include "scene/uri_policy.hpp"

namespace pem {
namespace {

using nlohmann::json;

constexpr std::array<const char*, 4> kSupportedRequired = {
    "KHR_texture_transform", "KHR_materials_emissive_strength", "KHR_materials_unlit", "KHR_mesh_quantization"};
constexpr const char* kDraco = "KHR_draco_mesh_compression";

uint32_t read_u32(const std::vector<uint8_t>& bytes, size_t at) {
  uint32_t value = 0;
  std::memcpy(&value, bytes.data() + at, 4);  // GLB is little-endian, as is every target here
  return value;
}

std::optional<uint64_t> unsigned_member(const json& object, const char* key) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number_integer() || it->get<int64_t>() < 0) return std::nullopt;
  return it->get<uint64_t>();
}

Status check_extensions(const json& document) {
  const auto required = document.find("extensionsRequired");
  if (required == document.end() || !required->is_array()) return ok_status();
  std::string missing;
  bool draco = false;
  for (const json& name : *required) {
    if (!name.is_string() || is_supported_required_extension(name.get<std::string>())) continue;
    if (name.get<std::string>() == kDraco)
      draco = true;
    else
      missing += (missing.empty() ? "" : ", ") + name.get<std::string>();
  }
  if (missing.empty() && !draco) return ok_status();
  std::string message;
  if (!missing.empty()) message = "the glTF file requires extensions pemrender does not support: " + missing;
  if (draco)
    message += (message.empty() ? "" : "; ") + std::string(kDraco) +
               " is not supported (Draco-compressed meshes); export without Draco";
  return make_error(ErrorCode::Unsupported, message);
}

// An external file must exist inside the folder and fit the per-file size limit.
Status check_external(const std::string& what, const std::string& uri, const std::filesystem::path& folder,
                      uint64_t max_file_bytes) {
  auto relative = resolve_relative_uri(uri);
  if (!relative) return make_error(relative.error().code, what + ": " + relative.error().message);
  const std::filesystem::path path = folder / *relative;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    return make_error(ErrorCode::NotFound, what + ": '" + uri + "' not found in " + folder.string());
  if (!is_inside_folder(path, folder))
    return make_error(ErrorCode::InvalidArgument,
                      what + ": URI '" + uri + "' refused: a symbolic link takes it outside the glTF file's folder");
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) return make_error(ErrorCode::Io, what + ": cannot stat '" + uri + "': " + ec.message());
  if (size > max_file_bytes)
    return make_error(ErrorCode::LimitExceeded, what + ": '" + uri + "' is " + std::to_string(size) +
                                                    " bytes, more than max_file_bytes = " +
                                                    std::to_string(max_file_bytes));
  return ok_status();
}

Status check_uris(const json& document, const char* array, const char* what, const std::filesystem::path& folder,
                  uint64_t max_file_bytes) {
  const auto items = document.find(array);
  if (items == document.end() || !items->is_array()) return ok_status();
  for (size_t i = 0; i < items->size(); ++i) {
    const json& item = (*items)[i];
    if (!item.is_object()) continue;
    const auto uri = item.find("uri");
    if (uri == item.end() || !uri->is_string() || is_data_uri(uri->get<std::string>())) continue;
    PEM_CHECK(check_external(std::string(what) + " " + std::to_string(i), uri->get<std::string>(), folder,
                             max_file_bytes));
  }
  return ok_status();
}

// tinygltf hands an image's bufferView bytes to the image loader without checking that the
// view lies inside its buffer, so that is checked here against the declared byteLength
// (which tinygltf does check against the data it loads).
Status check_image_views(const json& document) {
  const auto images = document.find("images");
  if (images == document.end() || !images->is_array()) return ok_status();
  const json empty = json::array();
  const json& views = document.contains("bufferViews") ? document["bufferViews"] : empty;
  const json& buffers = document.contains("buffers") ? document["buffers"] : empty;
  for (size_t i = 0; i < images->size(); ++i) {
    const json& image = (*images)[i];
    if (!image.is_object() || !image.contains("bufferView")) continue;
    const Error bad = make_error(ErrorCode::InvalidArgument,
                                 "image " + std::to_string(i) + ": its bufferView does not lie inside a buffer");
    const auto view_index = unsigned_member(image, "bufferView");
    if (!view_index || !views.is_array() || *view_index >= views.size() || !views[*view_index].is_object())
      return bad;
    const json& view = views[*view_index];
    const auto buffer_index = unsigned_member(view, "buffer");
    const auto length = unsigned_member(view, "byteLength");
    const auto offset = view.contains("byteOffset") ? unsigned_member(view, "byteOffset") : uint64_t(0);
    if (!buffer_index || !length || !offset || !buffers.is_array() || *buffer_index >= buffers.size() ||
        !buffers[*buffer_index].is_object())
      return bad;
    const auto buffer_length = unsigned_member(buffers[*buffer_index], "byteLength");
    if (!buffer_length || *offset > *buffer_length || *length > *buffer_length - *offset) return bad;
  }
  return ok_status();
}

}  // namespace

bool is_supported_required_extension(const std::string& name) {
  for (const char* supported : kSupportedRequired)
    if (name == supported) return true;
  return false;
}

Expected<GltfFile> read_gltf_file(const std::filesystem::path& file, uint64_t max_file_bytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (!std::filesystem::exists(status)) return make_error(ErrorCode::NotFound, "glTF file not found: " + file.string());
  if (!std::filesystem::is_regular_file(status))
    return make_error(ErrorCode::InvalidArgument, "not a regular file: " + file.string());
  const uint64_t size = std::filesystem::file_size(file, ec);
  if (ec) return make_error(ErrorCode::Io, "cannot stat " + file.string() + ": " + ec.message());
  if (size > max_file_bytes)
    return make_error(ErrorCode::LimitExceeded, file.string() + " is " + std::to_string(size) +
                                                    " bytes, more than max_file_bytes = " +
                                                    std::to_string(max_file_bytes));
  GltfFile out;
  out.path = file;
  out.folder = std::filesystem::absolute(file, ec).lexically_normal().parent_path();
  if (ec) return make_error(ErrorCode::Io, "cannot resolve " + file.string() + ": " + ec.message());
  out.bytes.resize(size);
  std::ifstream in(file, std::ios::binary);
  if (!in || !in.read(reinterpret_cast<char*>(out.bytes.data()), std::streamsize(size)))
    return make_error(ErrorCode::Io, "cannot read " + file.string());
  out.binary = size >= 4 && std::memcmp(out.bytes.data(), "glTF", 4) == 0;
  return out;
}

Status check_glb_container(const std::vector<uint8_t>& bytes) {
  const auto bad = [](const std::string& why) { return make_error(ErrorCode::InvalidArgument, "GLB container: " + why); };
  if (bytes.size() < 12) return bad("shorter than its 12-byte header");
  const uint32_t version = read_u32(bytes, 4);
  if (version != 2)
    return make_error(ErrorCode::Unsupported, "GLB container version " + std::to_string(version) + ": only version 2 can be read");
  const uint64_t length = read_u32(bytes, 8);
  if (length != bytes.size())
    return bad("the header declares " + std::to_string(length) + " bytes, the file has " + std::to_string(bytes.size()));
  uint64_t at = 12;
  for (int chunk = 0; at < length; ++chunk) {
    if (length - at < 8) return bad("chunk " + std::to_string(chunk) + " has no room for its 8-byte header");
    const uint64_t size = read_u32(bytes, size_t(at));
    if (size > length - at - 8)
      return bad("chunk " + std::to_string(chunk) + " declares " + std::to_string(size) + " bytes, past the file's end");
    if (chunk == 0 && read_u32(bytes, size_t(at) + 4) != 0x4E4F534Au) return bad("the first chunk is not JSON");
    at += 8 + size;
  }
  if (at == 12) return bad("no JSON chunk");
  return ok_status();
}

std::optional<json> gltf_json(const GltfFile& file) {
  const uint8_t* first = file.bytes.data();
  const uint8_t* last = first + file.bytes.size();
  if (file.binary) {
    // 12-byte header, then chunk 0 (length, type "JSON", payload).
    if (file.bytes.size() < 20 || read_u32(file.bytes, 16) != 0x4E4F534Au) return std::nullopt;
    const uint64_t length = read_u32(file.bytes, 12);
    if (length > file.bytes.size() - 20) return std::nullopt;
    first += 20;
    last = first + length;
  }
  json document = json::parse(first, last, nullptr, /*allow_exceptions=*/false);
  if (document.is_discarded() || !document.is_object()) return std::nullopt;
  return document;
}

namespace {

// tinygltf converts `extras` and extensions recursively, one stack frame per level: a
// document nested thousands deep would overflow the stack. Measured without recursion.
Status check_depth(const json& document) {
  std::vector<std::pair<const json*, size_t>> pending{{&document, 1}};
  while (!pending.empty()) {
    const auto [value, depth] = pending.back();
    pending.pop_back();
    if (depth > kMaxGltfJsonDepth)
      return make_error(ErrorCode::InvalidArgument, "the JSON is nested more than " + std::to_string(kMaxGltfJsonDepth) +
                                                        " levels deep");
    if (value->is_structured())
      for (const auto& child : *value) pending.push_back({&child, depth + 1});
  }
  return ok_status();
}

// glTF 1.0 files parse as JSON but mean something else: refused rather than misread.
Status check_version(const json& document) {
  const auto asset = document.find("asset");
  if (asset == document.end() || !asset->is_object()) return ok_status();  // tinygltf names it
  const auto version = asset->find("version");
  if (version == asset->end() || !version->is_string()) return ok_status();
  const std::string v = version->get<std::string>();
  if (v.rfind("2.", 0) != 0)
    return make_error(ErrorCode::Unsupported, "asset.version is \"" + v + "\": only glTF 2.x files can be read");
  return ok_status();
}

}  // namespace

Status preflight_gltf(const json& document, const std::filesystem::path& folder, uint64_t max_file_bytes) {
  PEM_CHECK(check_depth(document));
  PEM_CHECK(check_version(document));
  PEM_CHECK(check_extensions(document));
  PEM_CHECK(check_uris(document, "buffers", "buffer", folder, max_file_bytes));
  PEM_CHECK(check_uris(document, "images", "image", folder, max_file_bytes));
  return check_image_views(document);
}

}  // namespace pem
