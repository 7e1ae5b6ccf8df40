#include "upload_folder.hpp"

#include <atomic>
#include <fstream>
#include <sstream>

#include <unistd.h>

namespace pem::server {

std::filesystem::path staging_path(const std::filesystem::path& final_path) {
  static std::atomic<uint64_t> counter{0};
  return final_path.parent_path() / (".staging-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" +
                                     final_path.filename().string());
}

Status open_upload_folder(const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) return make_error(ErrorCode::Io, "cannot create " + folder.string() + ": " + ec.message());
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec))
    if (entry.path().filename().string().rfind(".staging-", 0) == 0) std::filesystem::remove_all(entry.path(), ec);
  return ok_status();
}

Status write_file_atomically(const std::filesystem::path& path, std::span<const uint8_t> bytes) {
  const std::filesystem::path temp = staging_path(path);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(temp, ec);
      return make_error(ErrorCode::Io, "cannot write " + temp.string());
    }
  }
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    std::filesystem::remove(temp, ec);
    return make_error(ErrorCode::Io, "cannot rename into " + path.string());
  }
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
  return write_file_atomically(folder / (id + ".json"), std::span(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

}  // namespace pem::server
