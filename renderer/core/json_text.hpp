#pragma once
// JSON from outside (requests, manifests, tests files, thresholds): parsed with its nesting
// bounded, since nlohmann's copies and dumps recurse once per level and a document nested
// thousands deep would overflow the stack; every parse failure, overflowing numbers
// included, comes back as an error naming `what`.
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/expected.hpp"

namespace pem {

// Render requests and manifests need 4 levels; 64 leaves room for `x-...` metadata.
inline constexpr int kMaxRequestJsonDepth = 64;

// InvalidArgument "<what>: not valid JSON: ..." or "<what>: nested more than N levels deep".
Expected<nlohmann::json> parse_json(std::string_view text, const std::string& what, int max_depth = kMaxRequestJsonDepth);

}  // namespace pem
