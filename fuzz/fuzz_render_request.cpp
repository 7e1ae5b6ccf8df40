// Render-request JSON as the command line and POST /v1/renders parse it.
#include <cstddef>
#include <cstdint>
#include <string>

#include "render_request.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  (void)pem::api::parse_render_request_text(text);
  return 0;
}
