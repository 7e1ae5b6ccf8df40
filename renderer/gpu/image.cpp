#include "gpu/image.hpp"

#include <string>
#include <utility>

#include "gpu/buffer.hpp"
#include "gpu/vk_result.hpp"

namespace pem::gpu {
namespace {

VkImageAspectFlags aspect_of(VkFormat format) {
  return format == VK_FORMAT_D32_SFLOAT || format == VK_FORMAT_D16_UNORM ? VK_IMAGE_ASPECT_DEPTH_BIT
                                                                        : VK_IMAGE_ASPECT_COLOR_BIT;
}

void transition(VkCommandBuffer cmd, VkImage image, VkImageLayout from, VkImageLayout to, VkImageAspectFlags aspect) {
  VkImageMemoryBarrier barrier{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  barrier.srcAccessMask = VK_ACCESS_MEMORY_WRITE_BIT;
  barrier.dstAccessMask = VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT;
  barrier.oldLayout = from;
  barrier.newLayout = to;
  barrier.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  barrier.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  barrier.image = image;
  barrier.subresourceRange = {aspect, 0, 1, 0, 1};
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, 0, 0, nullptr,
                       0, nullptr, 1, &barrier);
}

}  // namespace

uint32_t format_texel_bytes(VkFormat format) {
  switch (format) {
    case VK_FORMAT_R32G32B32A32_SFLOAT: return 16;
    case VK_FORMAT_R16G16B16A16_SFLOAT: return 8;
    case VK_FORMAT_R32_SFLOAT:
    case VK_FORMAT_D32_SFLOAT:
    case VK_FORMAT_R8G8B8A8_UNORM:
    case VK_FORMAT_R8G8B8A8_SRGB: return 4;
    case VK_FORMAT_R32G32_SFLOAT: return 8;
    case VK_FORMAT_D16_UNORM: return 2;
    default: return 0;
  }
}

Expected<DeviceImage> DeviceImage::create(Context& ctx, uint32_t width, uint32_t height, VkFormat format,
                                          VkImageUsageFlags usage) {
  if (width == 0 || height == 0 || format_texel_bytes(format) == 0)
    return make_error(ErrorCode::Internal, "device image needs a non-zero size and a known format");
  VkImageFormatProperties limits;
  usage |= VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  const VkResult supported = vkGetPhysicalDeviceImageFormatProperties(
      ctx.physical_device(), format, VK_IMAGE_TYPE_2D, VK_IMAGE_TILING_OPTIMAL, usage, 0, &limits);
  if (supported != VK_SUCCESS)
    return make_error(ErrorCode::Unsupported, "the device does not support this image format and usage");
  if (width > limits.maxExtent.width || height > limits.maxExtent.height)
    return make_error(ErrorCode::LimitExceeded, "image of " + std::to_string(width) + "x" + std::to_string(height) +
                                                    " exceeds the device's " + std::to_string(limits.maxExtent.width) +
                                                    "x" + std::to_string(limits.maxExtent.height));
  DeviceImage img;
  img.ctx_ = &ctx;
  img.format_ = format;
  img.width_ = width;
  img.height_ = height;

  VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = format;
  info.extent = {width, height, 1};
  info.mipLevels = 1;
  info.arrayLayers = 1;
  info.samples = VK_SAMPLE_COUNT_1_BIT;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  PEM_VK(vkCreateImage(ctx.device(), &info, nullptr, &img.image_));

  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(ctx.device(), img.image_, &req);
  PEM_TRY(type, ctx.find_memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0));
  VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  alloc.allocationSize = req.size;
  alloc.memoryTypeIndex = type;
  PEM_VK(vkAllocateMemory(ctx.device(), &alloc, nullptr, &img.memory_));
  PEM_VK(vkBindImageMemory(ctx.device(), img.image_, img.memory_, 0));

  VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  view.image = img.image_;
  view.viewType = VK_IMAGE_VIEW_TYPE_2D;
  view.format = format;
  view.subresourceRange = {aspect_of(format), 0, 1, 0, 1};
  PEM_VK(vkCreateImageView(ctx.device(), &view, nullptr, &img.view_));

  const VkImage handle = img.image_;
  PEM_CHECK(ctx.submit_and_wait(
      [&](VkCommandBuffer cmd) {
        transition(cmd, handle, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL, aspect_of(format));
      }));
  return img;
}

DeviceImage& DeviceImage::operator=(DeviceImage&& other) noexcept {
  if (this != &other) {
    reset();
    ctx_ = std::exchange(other.ctx_, nullptr);
    image_ = std::exchange(other.image_, VK_NULL_HANDLE);
    view_ = std::exchange(other.view_, VK_NULL_HANDLE);
    memory_ = std::exchange(other.memory_, VK_NULL_HANDLE);
    format_ = other.format_;
    width_ = other.width_;
    height_ = other.height_;
  }
  return *this;
}

void DeviceImage::reset() {
  if (!ctx_) return;
  vkDestroyImageView(ctx_->device(), view_, nullptr);
  vkDestroyImage(ctx_->device(), image_, nullptr);
  vkFreeMemory(ctx_->device(), memory_, nullptr);
  ctx_ = nullptr;
}

Status DeviceImage::upload(std::span<const std::byte> texels) {
  if (texels.size() != byte_size()) return make_error(ErrorCode::Internal, "image upload of the wrong size");
  PEM_TRY(staging, Buffer::create(*ctx_, byte_size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT));
  PEM_CHECK(staging.upload(texels));
  return ctx_->submit_and_wait([&](VkCommandBuffer cmd) {
    VkBufferImageCopy region{};
    region.imageSubresource = {aspect_of(format_), 0, 0, 1};
    region.imageExtent = {width_, height_, 1};
    transition(cmd, image_, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, aspect_of(format_));
    vkCmdCopyBufferToImage(cmd, staging.handle(), image_, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    transition(cmd, image_, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL, aspect_of(format_));
  });
}

void DeviceImage::record_copy_to(VkCommandBuffer cmd, VkBuffer buffer, VkDeviceSize offset, uint32_t first_row,
                                 uint32_t rows) const {
  VkBufferImageCopy region{};
  region.bufferOffset = offset;
  region.imageSubresource = {aspect_of(format_), 0, 0, 1};
  region.imageOffset = {0, int32_t(first_row), 0};
  region.imageExtent = {width_, rows == 0 ? height_ - first_row : rows, 1};
  transition(cmd, image_, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, aspect_of(format_));
  vkCmdCopyImageToBuffer(cmd, image_, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buffer, 1, &region);
  transition(cmd, image_, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL, aspect_of(format_));
  VkMemoryBarrier copied{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  copied.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  copied.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_HOST_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT,
                       VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_HOST_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                       0, 1, &copied, 0, nullptr, 0, nullptr);
}

Status DeviceImage::download(std::span<std::byte> texels) const {
  if (texels.size() != byte_size()) return make_error(ErrorCode::Internal, "image download of the wrong size");
  PEM_TRY(staging, Buffer::create(*ctx_, byte_size(), VK_BUFFER_USAGE_TRANSFER_DST_BIT));
  PEM_CHECK(ctx_->submit_and_wait([&](VkCommandBuffer cmd) { record_copy_to(cmd, staging.handle()); }));
  return staging.download(texels);
}

}  // namespace pem::gpu
