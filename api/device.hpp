#pragma once
// Opening the Vulkan device, the same way for every shell: the command line, the service
// and the benches.
#include <memory>
#include <string>

#include "core/expected.hpp"
#include "core/log.hpp"
#include "gpu/context.hpp"

namespace pem::api {

struct DeviceChoice {
  std::string device_filter;  // name substring; empty: PEM_DEVICE, else the best device
  LogSink log;                // what the context cannot return (gpu::ContextOptions::log)
};

// PEM_VALIDATION=1 turns on the validation layer; PEM_DEVICE picks a device unless
// `choice` names one.
Expected<std::unique_ptr<gpu::Context>> open_device(const DeviceChoice& choice);

}  // namespace pem::api
