#pragma once
// The headless Vulkan context: instance (no surface extensions), one physical device,
// one graphics+compute queue, and the validation messages the layer reported.
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/expected.hpp"
#include "core/log.hpp"
#include "gpu/validation_scope.hpp"

namespace pem::gpu {

class ComputeKernel;

struct ContextOptions {
  bool validation = false;     // enable VK_LAYER_KHRONOS_validation and capture its messages
  std::string device_filter;   // case-insensitive substring of the device name; empty = best
  std::chrono::milliseconds submit_timeout{60000};
  // Caps the storage range the renderer plans with (0: the device's own), so the paths that
  // split data over several buffers can be exercised with small inputs.
  VkDeviceSize max_storage_buffer_range = 0;
  // Where the context reports what it cannot return: validation messages still held when
  // it is destroyed. Empty: they are dropped.
  LogSink log;
};

// Reads PEM_VALIDATION=1 and PEM_DEVICE=<name substring> from the environment.
ContextOptions context_options_from_environment();

struct DeviceInfo {
  std::string name;
  std::string type;  // "discrete", "integrated", "virtual", "cpu", "other"
  uint32_t api_version = 0;
  std::string driver;
  VkDeviceSize max_storage_buffer_range = 0;
  uint32_t max_compute_workgroup_invocations = 0;
};

class Context {
 public:
  static Expected<std::unique_ptr<Context>> create(const ContextOptions& options);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkDevice device() const { return device_; }
  VkPhysicalDevice physical_device() const { return physical_; }
  uint32_t queue_family() const { return queue_family_; }
  const DeviceInfo& info() const { return info_; }
  bool validation_enabled() const { return messenger_ != VK_NULL_HANDLE; }

  // Records commands with `record`, submits them and waits for the fence. A timeout
  // or a lost device is returned as an error; the caller's resources stay valid.
  Status submit_and_wait(const std::function<void(VkCommandBuffer)>& record);

  Expected<uint32_t> find_memory_type(uint32_t type_bits, VkMemoryPropertyFlags required,
                                      VkMemoryPropertyFlags preferred) const;

  // Messages raised outside any ValidationScope (validation_scope.hpp), and those of
  // scopes that closed with no enclosing one.
  std::vector<ValidationMessage> take_validation_messages();
  void add_validation_message(ValidationMessage message);

  // The compute kernel of an embedded shader, compiled on first use and kept while the
  // context lives: on a software rasteriser compiling the shading kernel costs as much as
  // a small frame. `spirv` must outlive the context (the embedded shaders are static).
  Expected<std::shared_ptr<const ComputeKernel>> kernel(std::span<const uint32_t> spirv, uint32_t buffer_count,
                                                        uint32_t push_constant_bytes);

 private:
  Context() = default;

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  uint32_t queue_family_ = 0;
  VkCommandPool command_pool_ = VK_NULL_HANDLE;
  VkPhysicalDeviceMemoryProperties memory_{};
  DeviceInfo info_;
  std::chrono::milliseconds submit_timeout_{60000};
  LogSink log_;

  std::mutex queue_mutex_;
  std::mutex messages_mutex_;
  std::vector<ValidationMessage> messages_;
  std::mutex kernels_mutex_;
  std::map<std::tuple<const uint32_t*, size_t, uint32_t, uint32_t>, std::shared_ptr<const ComputeKernel>> kernels_;
};

}  // namespace pem::gpu
