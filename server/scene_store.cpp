#include "scene_store.hpp"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "cache/content_hash.hpp"
#include "resource_json.hpp"
#include "scene_inputs.hpp"
#include "scene/gltf_import.hpp"
#include "scene/gltf_preflight.hpp"
#include "scene/uri_policy.hpp"
#include "upload_folder.hpp"

namespace pem::server {
namespace {

bool is_main_name(const std::string& name) {
  const auto ext = std::filesystem::path(name).extension().string();
  std::string lower(ext);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return lower == ".gltf" || lower == ".glb";
}

Expected<const ScenePart*> main_part(const std::vector<ScenePart>& parts) {
  const ScenePart* main = nullptr;
  for (const ScenePart& p : parts) {
    if (!is_main_name(p.name)) continue;
    if (main) return make_error(ErrorCode::InvalidArgument, "two glTF files in one scene: " + main->name + " and " + p.name);
    main = &p;
  }
  if (!main) return make_error(ErrorCode::InvalidArgument, "no part named *.gltf or *.glb");
  return main;
}

// Hash of every part's name and bytes in name order, so the order of upload does not matter.
std::string scene_id(const std::vector<ScenePart>& parts) {
  std::vector<const ScenePart*> sorted;
  for (const ScenePart& p : parts) sorted.push_back(&p);
  std::sort(sorted.begin(), sorted.end(), [](auto* a, auto* b) { return a->name < b->name; });
  Hasher h;
  for (const ScenePart* p : sorted) {
    h.update_scalar(uint64_t(p->name.size()));
    h.update(std::as_bytes(std::span(p->name)));
    h.update_scalar(uint64_t(p->bytes.size()));
    h.update(std::as_bytes(std::span(p->bytes)));
  }
  return h.finish().hex();
}

Status write_parts(const std::filesystem::path& folder, const std::vector<ScenePart>& parts) {
  for (const ScenePart& p : parts) {
    auto relative = resolve_relative_uri(p.name);
    if (!relative.ok()) return make_error(ErrorCode::InvalidArgument, "part \"" + p.name + "\": " + relative.error().message);
    const std::filesystem::path path = (folder / *relative).lexically_normal();
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec || !is_inside_folder(path, folder))
      return make_error(ErrorCode::InvalidArgument, "part \"" + p.name + "\" does not name a file inside the scene");
    PEM_CHECK(api::write_file_atomically(path, std::span(reinterpret_cast<const uint8_t*>(p.bytes.data()), p.bytes.size())));
  }
  return ok_status();
}

std::vector<std::string> extensions_used(const std::filesystem::path& file, uint64_t max_bytes) {
  std::vector<std::string> out;
  auto read = read_gltf_file(file, max_bytes);
  if (!read.ok()) return out;
  const auto json = gltf_json(*read);
  if (!json || !json->contains("extensionsUsed") || !(*json)["extensionsUsed"].is_array()) return out;
  for (const auto& e : (*json)["extensionsUsed"])
    if (e.is_string()) out.push_back(e.get<std::string>());
  return out;
}

nlohmann::json to_json(const SceneRecord& r) {
  nlohmann::json j = {{"id", r.id},
                      {"triangles", r.triangles},
                      {"materials", r.materials},
                      {"bounds", {{"min", r.bounds_min}, {"max", r.bounds_max}}},
                      {"extensions_used", r.extensions_used},
                      {"warnings", r.warnings},
                      {"file", r.file.filename().string()}};
  if (r.view) j["view"] = camera_json(*r.view);
  return j;
}

glm::dvec3 vec3_of(const nlohmann::json& j) {
  const auto a = j.get<std::array<double, 3>>();
  return {a[0], a[1], a[2]};
}

std::shared_ptr<const SceneRecord> from_json(const nlohmann::json& j, const std::filesystem::path& folder) {
  auto r = std::make_shared<SceneRecord>();
  r->id = j.at("id").get<std::string>();
  r->triangles = j.at("triangles").get<uint64_t>();
  r->materials = j.at("materials").get<uint64_t>();
  r->bounds_min = j.at("bounds").at("min").get<std::array<double, 3>>();
  r->bounds_max = j.at("bounds").at("max").get<std::array<double, 3>>();
  r->extensions_used = j.at("extensions_used").get<std::vector<std::string>>();
  r->warnings = j.at("warnings").get<std::vector<std::string>>();
  r->file = folder / r->id / j.at("file").get<std::string>();
  if (j.contains("view")) {
    const auto& v = j.at("view");
    r->view = Camera{vec3_of(v.at("position")), vec3_of(v.at("target")), vec3_of(v.at("up")),
                     v.at("yfov_deg").get<double>()};
  }
  return r;
}

}  // namespace

Expected<std::unique_ptr<SceneStore>> SceneStore::open(const std::filesystem::path& folder) {
  PEM_CHECK(open_upload_folder(folder));
  std::unique_ptr<SceneStore> store(new SceneStore(folder));
  store->records_.load(folder, [&](const nlohmann::json& json) { return from_json(json, folder); });
  return store;
}

Expected<StoredScene> SceneStore::put(const std::vector<ScenePart>& parts, const ServiceLimits& limits) {
  PEM_TRY(main, main_part(parts));
  const std::string id = scene_id(parts);
  if (auto known = find(id)) return StoredScene{known, false};

  const std::filesystem::path final_folder = folder_ / id;
  const std::filesystem::path staging = api::staging_path(final_folder);
  std::error_code ec;
  std::filesystem::create_directories(staging, ec);
  if (ec) return make_error(ErrorCode::Io, "cannot create " + staging.string());
  auto cleanup = [&] { std::filesystem::remove_all(staging, ec); };

  if (auto written = write_parts(staging, parts); !written.ok()) {
    cleanup();
    return written.error();
  }
  const std::filesystem::path main_file = staging / *resolve_relative_uri(main->name);
  SceneLimits scene_limits;
  scene_limits.max_triangles = limits.scene_triangles;
  scene_limits.max_texture_pixels = limits.texture_pixels;
  scene_limits.max_file_bytes = limits.body_bytes;
  auto scene = import_gltf(main_file, scene_limits);
  if (!scene.ok()) {
    cleanup();
    return scene.error();
  }

  auto record = std::make_shared<SceneRecord>();
  record->id = id;
  record->triangles = scene->triangle_count();
  record->materials = scene->materials.size();
  for (int i = 0; i < 3; ++i) {
    record->bounds_min[size_t(i)] = scene->bounds.empty() ? 0.0 : double(scene->bounds.min[i]);
    record->bounds_max[size_t(i)] = scene->bounds.empty() ? 0.0 : double(scene->bounds.max[i]);
  }
  record->extensions_used = extensions_used(main_file, limits.body_bytes);
  record->warnings = scene->warnings;
  record->view = api::view_camera(std::nullopt, *scene);
  record->file = final_folder / main_file.lexically_relative(staging);

  std::filesystem::rename(staging, final_folder, ec);
  if (ec && !std::filesystem::is_directory(final_folder)) {
    cleanup();
    return make_error(ErrorCode::Io, "cannot move the scene into " + final_folder.string());
  }
  if (ec) cleanup();  // another upload of the same bytes got there first
  PEM_CHECK(write_record(folder_, id, to_json(*record)));
  const auto [kept, inserted] = records_.insert(id, std::move(record));
  return StoredScene{kept, inserted};
}

std::shared_ptr<const SceneRecord> SceneStore::find(const std::string& id) const { return records_.find(id); }

bool SceneStore::remove(const std::string& id) {
  if (!records_.erase(id)) return false;
  std::error_code ec;
  std::filesystem::remove(folder_ / (id + ".json"), ec);
  std::filesystem::remove_all(folder_ / id, ec);
  return true;
}

}  // namespace pem::server
