// A batch manifest (JSON Lines or a JSON list) as `pemrender batch` reads it (all items or
// none) and as POST /v1/batch does (each item on its own, a bad one failing alone).
#include <cstddef>
#include <cstdint>
#include <string>

#include "batch_manifest.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::filesystem::path folder = "/nonexistent/manifest-folder";
  (void)pem::api::parse_batch_manifest(text, folder);
  auto entries = pem::api::manifest_entries(text);
  if (!entries.ok()) return 0;
  for (const auto& entry : *entries) {
    (void)pem::api::batch_output_field(entry.item);
    (void)pem::api::parse_batch_item(entry.item, folder);
  }
  return 0;
}
