#include "scene_views.hpp"

#include <algorithm>
#include <map>
#include <string>

namespace pem::api {
namespace {

bool is_scene_file(const std::filesystem::directory_entry& entry) {
  const std::string ext = entry.path().extension().string();
  return entry.is_regular_file() && (ext == ".gltf" || ext == ".glb" || ext == ".GLTF" || ext == ".GLB");
}

Expected<std::vector<std::filesystem::path>> scene_files(const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::directory_iterator it(folder, ec);
  if (ec) return make_error(ErrorCode::NotFound, "cannot list the scenes folder " + folder.string() + ": " + ec.message());
  std::vector<std::filesystem::path> files;
  for (const auto& entry : it)
    if (is_scene_file(entry)) files.push_back(entry.path());
  if (files.empty()) return make_error(ErrorCode::InvalidArgument, "no .gltf or .glb files in " + folder.string());
  std::sort(files.begin(), files.end());
  std::map<std::string, std::filesystem::path> stems;
  for (const auto& f : files)
    if (const auto [it2, fresh] = stems.emplace(f.stem().string(), f); !fresh)
      return make_error(ErrorCode::InvalidArgument, "scenes " + it2->second.filename().string() + " and " +
                                                        f.filename().string() + " would write the same outputs");
  return files;
}

}  // namespace

Expected<std::vector<BatchItem>> scene_view_items(const SceneViews& spec, const RequestLimits& limits) {
  PEM_TRY(files, scene_files(spec.scenes));
  nlohmann::json output = spec.request.contains("output") ? spec.request["output"] : nlohmann::json::object();
  const std::string extension = output.is_object() && output.value("format", "png") == "exr" ? ".exr" : ".png";
  const std::string probe = spec.request.value("probe", "default");
  std::vector<BatchItem> items;
  for (const auto& file : files)
    for (const NamedView view : spec.views) {
      const std::string name = file.stem().string() + "-" + to_string(view);
      nlohmann::json item = spec.request;
      item["scene"] = std::filesystem::absolute(file).string();
      item["view"] = to_string(view);
      item["output"] = output;
      if (item["output"].is_object()) item["output"]["path"] = (spec.out_dir / (name + extension)).string();
      auto parsed = parse_batch_item(item, std::filesystem::current_path(), limits);
      if (!parsed.ok()) return make_error(parsed.error().code, name + ": " + parsed.error().message);
      parsed->index = items.size();
      parsed->label = name;
      // The file's name, not its path, so shards agree wherever the folder is mounted.
      parsed->order_key = probe + "\n" + file.filename().string();
      items.push_back(std::move(*parsed));
    }
  return items;
}

}  // namespace pem::api
