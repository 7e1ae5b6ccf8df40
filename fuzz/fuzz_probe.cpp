// Probe bytes as the service receives them: decoded (Radiance or OpenEXR, by the bytes'
// magic and the hint) and validated, as POST /v1/probes does.
#include <cstddef>
#include <cstdint>
#include <span>

#include "image/image_io.hpp"
#include "session_probes.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const uint8_t> bytes(data, size);
  for (const char* hint : {"hdr", "exr"}) {
    auto decoded = pem::read_probe_memory(bytes, hint);
    if (decoded.ok()) (void)pem::api::make_loaded_probe(std::move(*decoded), /*sanitize=*/size % 2 == 0);
  }
  return 0;
}
