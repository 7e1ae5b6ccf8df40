#include "batch_output.hpp"

#include <map>
#include <set>
#include <string>

#include "atomic_file.hpp"
#include "image/image_io.hpp"

namespace pem::api {
namespace {

namespace fs = std::filesystem;

bool newer_than(fs::file_time_type output_time, const std::string& input) {
  if (input == "default") return true;
  std::error_code ec;
  const auto input_time = fs::last_write_time(input, ec);
  return !ec && output_time > input_time;
}

}  // namespace

bool output_up_to_date(const BatchItem& item) {
  std::error_code ec;
  const auto output_time = fs::last_write_time(item.output, ec);
  if (ec || !newer_than(output_time, item.request.scene) || !newer_than(output_time, item.request.probe)) return false;
  const auto stored = read_image_text(item.output, kRequestHashText);
  return stored.ok() && *stored == item.request_hash;
}

Status write_output_atomically(const fs::path& output, std::span<const uint8_t> bytes) {
  std::error_code ec;
  fs::create_directories(output.parent_path(), ec);
  if (ec) return make_error(ErrorCode::Io, "cannot create the folder " + output.parent_path().string() + ": " + ec.message());
  return write_file_atomically(output, bytes);
}

size_t remove_partial_outputs(const std::vector<BatchItem>& items) {
  std::map<fs::path, std::set<std::string>> names_by_folder;
  for (const BatchItem& item : items) names_by_folder[item.output.parent_path()].insert(item.output.filename().string());
  size_t removed = 0;
  for (const auto& [folder, names] : names_by_folder) {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(folder, ec)) {
      const auto staged = staged_for(entry.path().filename().string());
      if (!staged || !names.count(*staged)) continue;
      if (fs::remove(entry.path(), ec)) ++removed;
    }
  }
  return removed;
}

}  // namespace pem::api
