#pragma once
// Device buffers with their memory, and the staging copies that move data between
// host and device. On unified-memory devices (lavapipe) the staging step is skipped.
#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/expected.hpp"
#include "gpu/context.hpp"

namespace pem::gpu {

class Buffer {
 public:
  // Device-local storage buffer that is also a transfer source and destination.
  static Expected<Buffer> create(Context& ctx, VkDeviceSize size,
                                 VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  Buffer() = default;
  Buffer(Buffer&& other) noexcept { *this = std::move(other); }
  Buffer& operator=(Buffer&& other) noexcept;
  ~Buffer() { reset(); }

  VkBuffer handle() const { return buffer_; }
  VkDeviceSize size() const { return size_; }

  Status upload(std::span<const std::byte> bytes, VkDeviceSize offset = 0);
  Status download(std::span<std::byte> bytes, VkDeviceSize offset = 0) const;

  template <class T>
  Status upload(std::span<const T> values) { return upload(std::as_bytes(values)); }
  template <class T>
  Expected<std::vector<T>> download_as(size_t count) const {
    std::vector<T> values(count);
    PEM_CHECK(download(std::as_writable_bytes(std::span<T>(values))));
    return values;
  }

 private:
  // Host-visible memory is written and read directly.
  static Expected<Buffer> create_with(Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage,
                                      VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred);
  void reset();

  Context* ctx_ = nullptr;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  void* mapped_ = nullptr;  // non-null when the memory is host-visible and coherent
};

// A new buffer holding `values`. Vulkan buffers cannot be empty, so no values still
// give a small buffer, which shaders bound to it never read.
template <class T>
Expected<Buffer> upload_buffer(Context& ctx, std::span<const T> values,
                               VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT) {
  PEM_TRY(buffer, Buffer::create(ctx, std::max<VkDeviceSize>(values.size_bytes(), 16), usage));
  PEM_CHECK(buffer.upload(values));
  return buffer;
}

}  // namespace pem::gpu
