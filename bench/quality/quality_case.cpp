#include "quality_case.hpp"

#include <algorithm>

#include "image/image_io.hpp"
#include "json_file.hpp"
#include "render_request.hpp"

namespace pem::bench {
namespace {

namespace fs = std::filesystem;

Expected<Case> load_case(const fs::path& file) {
  Case c;
  c.file = file;
  auto read = read_json(file);
  if (!read.ok()) return make_error(read.error().code, "case " + read.error().message);
  nlohmann::json j = std::move(*read);
  if (!j.is_object()) return make_error(ErrorCode::InvalidArgument, "case " + file.string() + " is not a JSON object");
  c.name = j.contains("name") && j["name"].is_string() ? j["name"].get<std::string>() : file.stem().string();
  auto parsed = api::parse_render_request(j);
  if (!parsed.ok())
    return make_error(parsed.error().code, "case " + file.string() + ": " + parsed.error().message);
  std::string image = c.name + ".exr";
  if (j.contains("reference") && j["reference"].is_object() && j["reference"].contains("image") &&
      j["reference"]["image"].is_string())
    image = j["reference"]["image"].get<std::string>();
  c.reference_path = file.parent_path() / image;
  if (!fs::exists(c.reference_path))
    return make_error(ErrorCode::NotFound, "case " + c.name + ": reference image " + c.reference_path.string() + " not found");
  auto ref = read_image(c.reference_path);
  if (!ref.ok()) return make_error(ref.error().code, "case " + c.name + ": reference " + ref.error().message);
  if (ref->channels < 3)
    return make_error(ErrorCode::InvalidArgument, "case " + c.name + ": reference has fewer than 3 channels");
  if (ref->width != parsed->width || ref->height != parsed->height)
    return make_error(ErrorCode::InvalidArgument,
                      "case " + c.name + ": reference " + c.reference_path.string() + " is " +
                          std::to_string(ref->width) + "x" + std::to_string(ref->height) + " but the case renders " +
                          std::to_string(parsed->width) + "x" + std::to_string(parsed->height));
  c.reference = std::move(*ref);
  c.mask = parsed->background == Background::Probe ? api::CompareMask::All : api::CompareMask::Covered;
  c.lambert = parsed->material_override == api::MaterialOverride::Lambert;
  // ROOT/reference/cases/x.json: the scene and probe paths are relative to ROOT.
  c.base = fs::absolute(file).parent_path().parent_path().parent_path();
  c.request = std::move(j);
  return c;
}

}  // namespace

Expected<std::vector<Case>> load_cases(const fs::path& folder, const std::vector<std::string>& only) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    return make_error(ErrorCode::NotFound, "cases folder " + folder.string() + " does not exist");
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder, ec))
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  if (ec) return make_error(ErrorCode::Io, "cannot list " + folder.string() + ": " + ec.message());
  std::sort(files.begin(), files.end());
  std::vector<Case> cases;
  for (const auto& f : files) {
    PEM_TRY(c, load_case(f));
    if (!only.empty() && std::find(only.begin(), only.end(), c.name) == only.end()) continue;
    cases.push_back(std::move(c));
  }
  if (cases.empty())
    return make_error(ErrorCode::NotFound, "no case JSON" + std::string(only.empty() ? "" : " of the names given") +
                                               " in " + folder.string());
  return cases;
}

}  // namespace pem::bench
