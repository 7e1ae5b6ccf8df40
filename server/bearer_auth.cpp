#include "bearer_auth.hpp"

#include <algorithm>
#include <fstream>

namespace pem::server {
namespace {

bool equal_constant_time(std::string_view a, std::string_view b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  const size_t n = std::max(a.size(), b.size());
  for (size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff = static_cast<unsigned char>(diff | (x ^ y));
  }
  return diff == 0;
}

std::string trimmed(const std::string& line) {
  const auto first = line.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  const auto last = line.find_last_not_of(" \t\r");
  return line.substr(first, last - first + 1);
}

}  // namespace

Expected<BearerAuth> BearerAuth::from_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return make_error(ErrorCode::NotFound, "cannot open token file " + file.string());
  BearerAuth auth;
  for (std::string line; std::getline(in, line);) {
    const std::string token = trimmed(line);
    if (!token.empty() && token[0] != '#') auth.tokens_.push_back(token);
  }
  if (auth.tokens_.empty()) return make_error(ErrorCode::InvalidArgument, "token file " + file.string() + " holds no token");
  return auth;
}

bool BearerAuth::allows(std::string_view header) const {
  if (tokens_.empty()) return true;
  constexpr std::string_view scheme = "Bearer ";
  if (header.size() < scheme.size() || header.substr(0, scheme.size()) != scheme) return false;
  const std::string_view presented = header.substr(scheme.size());
  bool any = false;
  for (const std::string& token : tokens_) any |= equal_constant_time(presented, token);
  return any;
}

}  // namespace pem::server
