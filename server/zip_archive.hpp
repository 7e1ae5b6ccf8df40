#pragma once
// A zip archive of stored (uncompressed) entries, for a batch's outputs: PNG and EXR are
// compressed already, so deflating them again would cost time for a few percent.
#include <cstdint>
#include <string>
#include <vector>

#include "core/expected.hpp"

namespace pem::server {

struct ZipEntry {
  std::string name;   // a relative path with '/' separators
  std::string bytes;
};

// LimitExceeded past the classic format's limits (65535 entries, 4 GiB), which a batch
// under the service's result budget never reaches; InvalidArgument for an empty,
// absolute or '..' name.
Expected<std::string> zip_stored(const std::vector<ZipEntry>& entries);

}  // namespace pem::server
