#pragma once
// Optional bearer tokens: every /v1 route needs one when a token file is given.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/expected.hpp"

namespace pem::server {

class BearerAuth {
 public:
  // One token a line; blank lines and lines starting with '#' are skipped.
  static Expected<BearerAuth> from_file(const std::filesystem::path& file);
  static BearerAuth open() { return BearerAuth{}; }

  bool required() const { return !tokens_.empty(); }
  // `header` is the Authorization header's value. Each token is compared in time that does
  // not depend on where the strings differ, so timing does not reveal a token's prefix.
  bool allows(std::string_view header) const;

 private:
  std::vector<std::string> tokens_;
};

}  // namespace pem::server
