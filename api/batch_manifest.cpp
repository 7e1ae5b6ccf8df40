#include "batch_manifest.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "cache/content_hash.hpp"
#include "core/json_text.hpp"

namespace pem::api {
namespace {

using nlohmann::json;

Error item_error(const std::string& field, const std::string& reason) {
  return make_error(ErrorCode::InvalidArgument, "item." + field + ": " + reason);
}

Expected<ImageFormat> format_of_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".png") return ImageFormat::Png;
  if (ext == ".exr") return ImageFormat::Exr;
  return item_error("output", "'" + path.string() + "' must end in .png or .exr");
}

}  // namespace

Expected<BatchOutputField> batch_output_field(const json& item) {
  if (!item.contains("output")) return item_error("output", "is required: the file the render goes to");
  const json& field = item["output"];
  BatchOutputField out;
  out.options = json::object();
  std::string path;
  if (field.is_string()) {
    path = field.get<std::string>();
  } else if (field.is_object()) {
    if (!field.contains("path") || !field["path"].is_string())
      return item_error("output.path", "is required and must be a string");
    path = field["path"].get<std::string>();
    out.options = field;
    out.options.erase("path");
  } else {
    return item_error("output", "must be a path, or an object with a path and output options");
  }
  if (path.empty()) return item_error("output", "must not be empty");
  out.path = path;
  PEM_TRY(format, format_of_extension(out.path));
  const std::string name = format == ImageFormat::Png ? "png" : "exr";
  // A format that is neither is left for the request parser to name.
  const json& given = out.options.contains("format") ? out.options["format"] : json(name);
  if (given != name && (given == "png" || given == "exr"))
    return item_error("output.format", given.dump() + " disagrees with the extension of '" + path + "'");
  if (!out.options.contains("format")) out.options["format"] = name;
  return out;
}

namespace {

std::string written(const json& item, const char* field) {
  return item.contains(field) && item[field].is_string() ? item[field].get<std::string>() : "default";
}

std::string hash_text(const std::string& text) {
  Hasher h;
  h.update(std::as_bytes(std::span(text)));
  return h.finish().hex();
}

Expected<BatchItem> labelled(Expected<BatchItem> item, size_t index, const std::string& label) {
  if (!item.ok()) return make_error(item.error().code, "manifest " + label + ": " + item.error().message);
  item->index = index;
  item->label = label;
  return item;
}

// Two items writing one file would race, and --resume could not tell which made it.
Status check_distinct_outputs(const std::vector<BatchItem>& items) {
  std::map<std::filesystem::path, const BatchItem*> seen;
  for (const BatchItem& item : items) {
    const auto [it, fresh] = seen.emplace(item.output, &item);
    if (!fresh)
      return make_error(ErrorCode::InvalidArgument, "manifest " + item.label + ": output " + item.output.string() +
                                                        " is also " + it->second->label + "'s");
  }
  return ok_status();
}

}  // namespace

Expected<BatchItem> parse_batch_item(const json& item, const std::filesystem::path& folder,
                                     const RequestLimits& limits) {
  if (!item.is_object()) return make_error(ErrorCode::InvalidArgument, "item: must be a JSON object");
  PEM_TRY(output, batch_output_field(item));
  json request_json = item;
  request_json["output"] = output.options;
  BatchItem parsed;
  if (item.contains("view")) {
    if (!item["view"].is_string()) return item_error("view", "must be a string");
    auto view = parse_named_view(item["view"].get<std::string>());
    if (!view.ok()) return item_error("view", view.error().message);
    if (item.contains("camera")) return item_error("view", "cannot be given with a camera");
    parsed.view = *view;
    request_json.erase("view");
  }
  PEM_TRY(request, parse_render_request(request_json, limits));
  const std::filesystem::path base = std::filesystem::absolute(folder);
  parsed.request = resolve_paths(std::move(request), base);
  parsed.output = (base / output.path).lexically_normal();

  // The request as it will run: resolved paths, the view, the format; keys sorted.
  json canonical = request_json;
  canonical["scene"] = parsed.request.scene;
  canonical["probe"] = parsed.request.probe;
  if (parsed.view) canonical["view"] = to_string(*parsed.view);
  parsed.request_hash = hash_text(canonical.dump() + "|pemrender " PEM_VERSION);
  parsed.order_key = written(item, "probe") + "\n" + written(item, "scene");
  return parsed;
}

Expected<std::vector<ManifestEntry>> manifest_entries(const std::string& text) {
  std::vector<ManifestEntry> entries;
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '[') {
    PEM_TRY(array, parse_json(text, "manifest (a JSON array)"));
    if (!array.is_array()) return make_error(ErrorCode::InvalidArgument, "manifest: must be one JSON array");
    for (size_t i = 0; i < array.size(); ++i) entries.push_back({"item " + std::to_string(i), std::move(array[i])});
    return entries;
  }
  std::istringstream lines(text);
  std::string line;
  for (size_t number = 1; std::getline(lines, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string label = "line " + std::to_string(number);
    PEM_TRY(item, parse_json(line, "manifest " + label));
    entries.push_back({label, std::move(item)});
  }
  return entries;
}

Expected<std::vector<BatchItem>> parse_batch_manifest(const std::string& text, const std::filesystem::path& folder,
                                                      const RequestLimits& limits) {
  PEM_TRY(entries, manifest_entries(text));
  std::vector<BatchItem> items;
  for (size_t i = 0; i < entries.size(); ++i) {
    PEM_TRY(item, labelled(parse_batch_item(entries[i].item, folder, limits), i, entries[i].label));
    items.push_back(std::move(item));
  }
  PEM_CHECK(check_distinct_outputs(items));
  return items;
}

Expected<std::vector<BatchItem>> read_batch_manifest(const std::filesystem::path& path, const RequestLimits& limits) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(ErrorCode::NotFound, "cannot open manifest " + path.string());
  std::stringstream text;
  text << in.rdbuf();
  return parse_batch_manifest(text.str(), std::filesystem::absolute(path).parent_path(), limits);
}

}  // namespace pem::api
