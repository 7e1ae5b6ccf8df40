#include "gpu/buffer.hpp"

#include <cstring>
#include <string>
#include <utility>

#include "gpu/vk_result.hpp"

namespace pem::gpu {

Expected<Buffer> Buffer::create(Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage) {
  usage |= VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  // Prefer memory that is both device-local and mappable (unified memory, ReBAR).
  auto mappable = create_with(ctx, size, usage, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT,
                              VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
  return mappable;
}

Expected<Buffer> Buffer::create_with(Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage,
                                     VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred) {
  if (size == 0) return make_error(ErrorCode::Internal, "zero-sized GPU buffer requested");
  if ((usage & VK_BUFFER_USAGE_STORAGE_BUFFER_BIT) && size > ctx.info().max_storage_buffer_range)
    return make_error(ErrorCode::LimitExceeded, "a storage buffer of " + std::to_string(size) +
                                                    " bytes exceeds the device's limit of " +
                                                    std::to_string(ctx.info().max_storage_buffer_range));
  Buffer b;
  b.ctx_ = &ctx;
  b.size_ = size;
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = size;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  PEM_VK(vkCreateBuffer(ctx.device(), &info, nullptr, &b.buffer_));
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(ctx.device(), b.buffer_, &req);
  PEM_TRY(type, ctx.find_memory_type(req.memoryTypeBits, required, preferred));
  VkPhysicalDeviceMemoryProperties props;
  vkGetPhysicalDeviceMemoryProperties(ctx.physical_device(), &props);
  // Checked here because asking for more than a heap holds is invalid usage, not an error code.
  const VkDeviceSize heap = props.memoryHeaps[props.memoryTypes[type].heapIndex].size;
  if (req.size > heap)
    return make_error(ErrorCode::OutOfMemory, "a GPU buffer of " + std::to_string(req.size) +
                                                  " bytes is larger than the device memory heap (" +
                                                  std::to_string(heap) + " bytes)");
  VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  alloc.allocationSize = req.size;
  alloc.memoryTypeIndex = type;
  PEM_VK(vkAllocateMemory(ctx.device(), &alloc, nullptr, &b.memory_));
  PEM_VK(vkBindBufferMemory(ctx.device(), b.buffer_, b.memory_, 0));

  const VkMemoryPropertyFlags host = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  if ((props.memoryTypes[type].propertyFlags & host) == host)
    PEM_VK(vkMapMemory(ctx.device(), b.memory_, 0, VK_WHOLE_SIZE, 0, &b.mapped_));
  return b;
}

Buffer& Buffer::operator=(Buffer&& other) noexcept {
  if (this != &other) {
    reset();
    ctx_ = std::exchange(other.ctx_, nullptr);
    buffer_ = std::exchange(other.buffer_, VK_NULL_HANDLE);
    memory_ = std::exchange(other.memory_, VK_NULL_HANDLE);
    size_ = std::exchange(other.size_, 0);
    mapped_ = std::exchange(other.mapped_, nullptr);
  }
  return *this;
}

void Buffer::reset() {
  if (!ctx_) return;
  if (mapped_) vkUnmapMemory(ctx_->device(), memory_);
  if (buffer_) vkDestroyBuffer(ctx_->device(), buffer_, nullptr);
  if (memory_) vkFreeMemory(ctx_->device(), memory_, nullptr);
  ctx_ = nullptr;
  buffer_ = VK_NULL_HANDLE;
  memory_ = VK_NULL_HANDLE;
  mapped_ = nullptr;
}

Status Buffer::upload(std::span<const std::byte> bytes, VkDeviceSize offset) {
  if (offset + bytes.size() > size_) return make_error(ErrorCode::Internal, "upload past the end of a GPU buffer");
  if (bytes.empty()) return ok_status();
  if (mapped_) {
    std::memcpy(static_cast<std::byte*>(mapped_) + offset, bytes.data(), bytes.size());
    return ok_status();
  }
  PEM_TRY(staging, create_with(*ctx_, bytes.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                               VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT, 0));
  std::memcpy(staging.mapped_, bytes.data(), bytes.size());
  return ctx_->submit_and_wait([&](VkCommandBuffer cmd) {
    const VkBufferCopy region{0, offset, bytes.size()};
    vkCmdCopyBuffer(cmd, staging.buffer_, buffer_, 1, &region);
  });
}

Status Buffer::download(std::span<std::byte> bytes, VkDeviceSize offset) const {
  if (offset + bytes.size() > size_) return make_error(ErrorCode::Internal, "download past the end of a GPU buffer");
  if (bytes.empty()) return ok_status();
  if (mapped_) {
    std::memcpy(bytes.data(), static_cast<const std::byte*>(mapped_) + offset, bytes.size());
    return ok_status();
  }
  PEM_TRY(staging, create_with(*ctx_, bytes.size(), VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                               VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                               VK_MEMORY_PROPERTY_HOST_CACHED_BIT));
  PEM_CHECK(ctx_->submit_and_wait([&](VkCommandBuffer cmd) {
    const VkBufferCopy region{offset, 0, bytes.size()};
    vkCmdCopyBuffer(cmd, buffer_, staging.buffer_, 1, &region);
  }));
  std::memcpy(bytes.data(), staging.mapped_, bytes.size());
  return ok_status();
}

}  // namespace pem::gpu
