#include "gpu/context.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <optional>
#include <cstring>

#include "core/fault_injection.hpp"
#include "gpu/compute_kernel.hpp"
#include "gpu/vk_result.hpp"

namespace pem::gpu {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

VKAPI_ATTR VkBool32 VKAPI_CALL on_validation_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                      VkDebugUtilsMessageTypeFlagsEXT,
                                                      const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                      void* user) {
  const bool error = (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) != 0;
  ValidationMessage message{error ? "error" : "warning", data->pMessage ? data->pMessage : ""};
  if (!ValidationScope::deliver(message)) static_cast<Context*>(user)->add_validation_message(std::move(message));
  return VK_FALSE;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

const char* type_name(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
    default: return "other";
  }
}

// Real GPUs first, then virtual ones, then the CPU rasteriser (lavapipe).
int type_rank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
    default: return 4;
  }
}

bool layer_available(const char* name) {
  uint32_t count = 0;
  vkEnumerateInstanceLayerProperties(&count, nullptr);
  std::vector<VkLayerProperties> layers(count);
  vkEnumerateInstanceLayerProperties(&count, layers.data());
  return std::any_of(layers.begin(), layers.end(),
                     [&](const VkLayerProperties& l) { return std::strcmp(l.layerName, name) == 0; });
}

std::optional<uint32_t> graphics_compute_family(VkPhysicalDevice device) {
  uint32_t count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(device, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(device, &count, families.data());
  for (uint32_t i = 0; i < count; ++i) {
    const VkQueueFlags want = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
    if ((families[i].queueFlags & want) == want) return i;
  }
  return std::nullopt;
}

}  // namespace

ContextOptions context_options_from_environment() {
  ContextOptions options;
  if (const char* v = std::getenv("PEM_VALIDATION")) options.validation = std::strcmp(v, "1") == 0;
  if (const char* d = std::getenv("PEM_DEVICE")) options.device_filter = d;
  return options;
}

Expected<std::unique_ptr<Context>> Context::create(const ContextOptions& options) {
  std::unique_ptr<Context> ctx(new Context());
  ctx->submit_timeout_ = options.submit_timeout;
  ctx->log_ = options.log;

  std::vector<const char*> layers;
  std::vector<const char*> extensions;
  if (options.validation) {
    if (!layer_available(kValidationLayer))
      return make_error(ErrorCode::Gpu, std::string("validation requested (PEM_VALIDATION=1) but ") + kValidationLayer +
                                            " is not installed (Debian package vulkan-validationlayers)");
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }

  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "pemrender";
  app.pEngineName = "pemrender";
  app.apiVersion = VK_API_VERSION_1_1;

  VkDebugUtilsMessengerCreateInfoEXT messenger_info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  messenger_info.messageSeverity =
      VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messenger_info.pfnUserCallback = on_validation_message;
  messenger_info.pUserData = ctx.get();

  VkInstanceCreateInfo instance_info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  instance_info.pApplicationInfo = &app;
  instance_info.enabledLayerCount = uint32_t(layers.size());
  instance_info.ppEnabledLayerNames = layers.data();
  instance_info.enabledExtensionCount = uint32_t(extensions.size());
  instance_info.ppEnabledExtensionNames = extensions.data();
  // Chained so that messages from instance creation itself are captured too.
  if (options.validation) instance_info.pNext = &messenger_info;
  PEM_VK(vkCreateInstance(&instance_info, nullptr, &ctx->instance_));

  if (options.validation) {
    auto create_messenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(ctx->instance_, "vkCreateDebugUtilsMessengerEXT"));
    if (!create_messenger) return make_error(ErrorCode::Gpu, "vkCreateDebugUtilsMessengerEXT is unavailable");
    PEM_VK(create_messenger(ctx->instance_, &messenger_info, nullptr, &ctx->messenger_));
  }

  uint32_t device_count = 0;
  PEM_VK(vkEnumeratePhysicalDevices(ctx->instance_, &device_count, nullptr));
  std::vector<VkPhysicalDevice> devices(device_count);
  PEM_VK(vkEnumeratePhysicalDevices(ctx->instance_, &device_count, devices.data()));
  if (devices.empty())
    return make_error(ErrorCode::Gpu, "no Vulkan device found (install mesa-vulkan-drivers for lavapipe)");

  std::string seen;
  int best_rank = 1 << 30;
  for (VkPhysicalDevice candidate : devices) {
    VkPhysicalDeviceProperties props;
    vkGetPhysicalDeviceProperties(candidate, &props);
    seen += std::string(seen.empty() ? "" : ", ") + props.deviceName;
    if (!options.device_filter.empty() &&
        lower(props.deviceName).find(lower(options.device_filter)) == std::string::npos)
      continue;
    if (props.apiVersion < VK_API_VERSION_1_1 || !graphics_compute_family(candidate)) continue;
    const int rank = type_rank(props.deviceType);
    if (rank < best_rank) {
      best_rank = rank;
      ctx->physical_ = candidate;
    }
  }
  if (ctx->physical_ == VK_NULL_HANDLE) {
    const std::string what = options.device_filter.empty()
                                 ? "no Vulkan 1.1 device with a graphics+compute queue"
                                 : "no Vulkan device matches '" + options.device_filter + "'";
    return make_error(ErrorCode::Gpu, what + " (devices: " + seen + ")");
  }

  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(ctx->physical_, &props);
  ctx->info_.name = props.deviceName;
  ctx->info_.type = type_name(props.deviceType);
  ctx->info_.api_version = props.apiVersion;
  ctx->info_.max_storage_buffer_range = props.limits.maxStorageBufferRange;
  if (options.max_storage_buffer_range > 0)
    ctx->info_.max_storage_buffer_range = std::min(ctx->info_.max_storage_buffer_range, options.max_storage_buffer_range);
  ctx->info_.max_compute_workgroup_invocations = props.limits.maxComputeWorkGroupInvocations;
  VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
  VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
  if (props.apiVersion >= VK_API_VERSION_1_2) props2.pNext = &driver;
  vkGetPhysicalDeviceProperties2(ctx->physical_, &props2);
  ctx->info_.driver = std::string(driver.driverName) + (driver.driverInfo[0] ? std::string(" ") + driver.driverInfo : "");
  vkGetPhysicalDeviceMemoryProperties(ctx->physical_, &ctx->memory_);
  ctx->queue_family_ = *graphics_compute_family(ctx->physical_);

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue_info.queueFamilyIndex = ctx->queue_family_;
  queue_info.queueCount = 1;
  queue_info.pQueuePriorities = &priority;
  VkDeviceCreateInfo device_info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  device_info.queueCreateInfoCount = 1;
  device_info.pQueueCreateInfos = &queue_info;
  PEM_VK(vkCreateDevice(ctx->physical_, &device_info, nullptr, &ctx->device_));
  vkGetDeviceQueue(ctx->device_, ctx->queue_family_, 0, &ctx->queue_);

  VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pool_info.queueFamilyIndex = ctx->queue_family_;
  PEM_VK(vkCreateCommandPool(ctx->device_, &pool_info, nullptr, &ctx->command_pool_));
  return ctx;
}

Context::~Context() {
  kernels_.clear();
  if (device_) {
    vkDeviceWaitIdle(device_);
    vkDestroyCommandPool(device_, command_pool_, nullptr);
    vkDestroyDevice(device_, nullptr);
  }
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
  }
  if (instance_) vkDestroyInstance(instance_, nullptr);
  // Messages raised while tearing down (leaked objects) have no one left to read them.
  if (!log_) return;
  for (const auto& m : messages_)
    log_(m.severity == "error" ? LogLevel::Error : LogLevel::Warning, "Vulkan validation " + m.severity + ": " + m.text);
}

Status Context::submit_and_wait(const std::function<void(VkCommandBuffer)>& record) {
  std::lock_guard lock(queue_mutex_);
  VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  alloc.commandPool = command_pool_;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  PEM_VK(vkAllocateCommandBuffers(device_, &alloc, &cmd));
  VkFence fence = VK_NULL_HANDLE;
  const auto cleanup = [&] {
    if (fence) vkDestroyFence(device_, fence, nullptr);
    vkFreeCommandBuffers(device_, command_pool_, 1, &cmd);
  };

  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VkResult result = vkBeginCommandBuffer(cmd, &begin);
  if (result == VK_SUCCESS) {
    record(cmd);
    result = vkEndCommandBuffer(cmd);
  }
  VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  if (result == VK_SUCCESS) result = vkCreateFence(device_, &fence_info, nullptr, &fence);
  if (result == VK_SUCCESS) {
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    result = vkQueueSubmit(queue_, 1, &submit, fence);
  }
  if (result == VK_SUCCESS) {
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(submit_timeout_).count();
    result = vkWaitForFences(device_, 1, &fence, VK_TRUE, uint64_t(ns));
    // Injected after the work really finished, so the caller's resources are idle as after a real fault.
    if (result == VK_SUCCESS && inject_fault(Fault::DeviceLost)) result = VK_ERROR_DEVICE_LOST;
    if (result == VK_SUCCESS && inject_fault(Fault::FenceTimeout)) result = VK_TIMEOUT;
    if (result == VK_TIMEOUT) {
      // The work may still be running: wait it out before freeing what it uses.
      vkQueueWaitIdle(queue_);
      cleanup();
      return make_error(ErrorCode::Timeout, "GPU work did not finish within " +
                                                std::to_string(submit_timeout_.count()) + " ms");
    }
  }
  cleanup();
  if (result != VK_SUCCESS) return vk_error(result, "GPU submission");
  return ok_status();
}

Expected<uint32_t> Context::find_memory_type(uint32_t type_bits, VkMemoryPropertyFlags required,
                                             VkMemoryPropertyFlags preferred) const {
  for (const VkMemoryPropertyFlags want : {required | preferred, required}) {
    for (uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
      if ((type_bits & (1u << i)) && (memory_.memoryTypes[i].propertyFlags & want) == want) return i;
    }
  }
  return make_error(ErrorCode::Gpu, "no Vulkan memory type with the required properties");
}

std::vector<ValidationMessage> Context::take_validation_messages() {
  std::lock_guard lock(messages_mutex_);
  return std::exchange(messages_, {});
}

void Context::add_validation_message(ValidationMessage message) {
  std::lock_guard lock(messages_mutex_);
  messages_.push_back(std::move(message));
}

Expected<std::shared_ptr<const ComputeKernel>> Context::kernel(std::span<const uint32_t> spirv, uint32_t buffer_count,
                                                                uint32_t push_constant_bytes) {
  const auto key = std::make_tuple(spirv.data(), spirv.size(), buffer_count, push_constant_bytes);
  std::lock_guard lock(kernels_mutex_);
  if (auto found = kernels_.find(key); found != kernels_.end()) return found->second;
  PEM_TRY(made, ComputeKernel::create(*this, spirv, buffer_count, push_constant_bytes));
  auto kept = std::make_shared<const ComputeKernel>(std::move(made));
  kernels_.emplace(key, kept);
  return kept;
}

}  // namespace pem::gpu
