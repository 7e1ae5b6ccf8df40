#include "json_file.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace pem::bench {

Expected<nlohmann::json> read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return make_error(ErrorCode::NotFound, "cannot open " + path.string());
  std::stringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) return make_error(ErrorCode::Io, "cannot read " + path.string());
  try {
    return nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    return make_error(ErrorCode::InvalidArgument, path.string() + " is not valid JSON: " + e.what());
  }
}

Status write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) return make_error(ErrorCode::Io, "cannot write " + path.string());
  return ok_status();
}

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace pem::bench
