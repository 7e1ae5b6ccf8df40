#include "scene/uri_policy.hpp"

#include <cctype>

namespace pem {
namespace {

Error refused(const std::string& uri, const std::string& why) {
  return make_error(ErrorCode::InvalidArgument, "URI '" + uri + "' refused: " + why);
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// RFC 3986 scheme: ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":" before any '/'.
std::string_view scheme_of(std::string_view uri) {
  if (uri.empty() || !std::isalpha(static_cast<unsigned char>(uri[0]))) return {};
  for (size_t i = 1; i < uri.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(uri[i]);
    if (c == ':') return uri.substr(0, i);
    if (!std::isalnum(c) && c != '+' && c != '-' && c != '.') return {};
  }
  return {};
}

}  // namespace

bool is_data_uri(std::string_view uri) {
  const std::string_view scheme = scheme_of(uri);
  return scheme.size() == 4 && std::tolower(static_cast<unsigned char>(scheme[0])) == 'd' &&
         std::tolower(static_cast<unsigned char>(scheme[1])) == 'a' &&
         std::tolower(static_cast<unsigned char>(scheme[2])) == 't' &&
         std::tolower(static_cast<unsigned char>(scheme[3])) == 'a';
}

Expected<std::filesystem::path> resolve_relative_uri(const std::string& uri) {
  if (uri.empty()) return refused(uri, "it is empty");
  const std::string_view scheme = scheme_of(uri);
  if (!scheme.empty())
    return refused(uri, "URL scheme '" + std::string(scheme) + ":' is not allowed (only data: URIs and relative paths)");

  std::string decoded;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '+') {
      decoded += ' ';
    } else if (uri[i] == '%') {
      const int high = i + 2 < uri.size() ? hex_value(uri[i + 1]) : -1;
      const int low = i + 2 < uri.size() ? hex_value(uri[i + 2]) : -1;
      if (high < 0 || low < 0) return refused(uri, "malformed %-escape");
      decoded += static_cast<char>(high * 16 + low);
      i += 2;
    } else {
      decoded += uri[i];
    }
  }
  if (decoded.find('\0') != std::string::npos) return refused(uri, "it encodes a NUL character");
  if (decoded[0] == '/' || decoded[0] == '\\') return refused(uri, "absolute paths are not allowed");

  // Walk the segments ('\\' counts as a separator too): a ".." may not climb above the folder.
  int depth = 0;
  size_t start = 0;
  while (start <= decoded.size()) {
    const size_t end = decoded.find_first_of("/\\", start);
    const std::string_view segment =
        std::string_view(decoded).substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (segment == "..") {
      if (--depth < 0) return refused(uri, "it leaves the glTF file's folder");
    } else if (!segment.empty() && segment != ".") {
      ++depth;
    }
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return std::filesystem::path(decoded).lexically_normal();
}

bool is_inside_folder(const std::filesystem::path& path, const std::filesystem::path& folder) {
  std::error_code ec, folder_ec;
  const std::filesystem::path resolved = std::filesystem::weakly_canonical(path, ec);
  const std::filesystem::path resolved_folder = std::filesystem::weakly_canonical(folder, folder_ec);
  if (ec || folder_ec) return false;
  const std::filesystem::path relative = resolved.lexically_relative(resolved_folder);
  if (relative.empty() || relative.is_absolute()) return false;
  const auto first = relative.begin();
  return *first != ".." && *first != ".";
}

}  // namespace pem
