#include "device.hpp"

namespace pem::api {

Expected<std::unique_ptr<gpu::Context>> open_device(const DeviceChoice& choice) {
  gpu::ContextOptions options = gpu::context_options_from_environment();
  if (!choice.device_filter.empty()) options.device_filter = choice.device_filter;
  options.log = choice.log;
  return gpu::Context::create(options);
}

}  // namespace pem::api
