#include "upload_folder.hpp"

#include <fstream>
#include <sstream>

namespace pem::server {

Status open_upload_folder(const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) return make_error(ErrorCode::Io, "cannot create " + folder.string() + ": " + ec.message());
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec))
    if (api::staged_for(entry.path().filename().string())) std::filesystem::remove_all(entry.path(), ec);
  return ok_status();
}

Expected<std::string> read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(ErrorCode::NotFound, "cannot open " + path.string());
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

bool is_content_id(const std::string& id) {
  if (id.size() != 32) return false;
  for (char c : id)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  return true;
}

std::vector<std::pair<std::string, nlohmann::json>> read_records(const std::filesystem::path& folder) {
  std::vector<std::pair<std::string, nlohmann::json>> out;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const auto& path = entry.path();
    if (path.extension() != ".json" || !is_content_id(path.stem().string())) continue;
    auto text = read_text_file(path);
    if (!text.ok()) continue;
    auto json = nlohmann::json::parse(*text, nullptr, false);
    if (json.is_object() && json.value("id", "") == path.stem().string()) out.emplace_back(path.stem().string(), json);
  }
  return out;
}

Status write_record(const std::filesystem::path& folder, const std::string& id, const nlohmann::json& record) {
  const std::string text = record.dump();
  return api::write_file_atomically(folder / (id + ".json"), std::span(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

}  // namespace pem::server
