#pragma once
// Turns a VkResult into an Error value: device loss and memory exhaustion get their
// own codes so callers can tell them apart from bugs.
#include <string_view>

#include <vulkan/vulkan.h>

#include "core/expected.hpp"

namespace pem::gpu {

const char* vk_result_name(VkResult result);
Error vk_error(VkResult result, std::string_view what);

}  // namespace pem::gpu

// Returns an Error from the enclosing function when a Vulkan call fails.
#define PEM_VK(call)                                                         \
  do {                                                                       \
    const VkResult pem_vk_result_ = (call);                                  \
    if (pem_vk_result_ != VK_SUCCESS) return ::pem::gpu::vk_error(pem_vk_result_, #call); \
  } while (0)
