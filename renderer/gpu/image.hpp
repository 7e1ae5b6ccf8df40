#pragma once
// A 2D device image (render targets, shadow maps, sampled textures) with staged upload
// and readback. Between operations the image rests in VK_IMAGE_LAYOUT_GENERAL, so passes
// can read and write it without tracking layouts across files; copies use the transfer layouts.
#include <cstdint>
#include <span>

#include <vulkan/vulkan.h>

#include "core/expected.hpp"
#include "gpu/context.hpp"

namespace pem::gpu {

uint32_t format_texel_bytes(VkFormat format);  // 0 for formats this class does not handle

class DeviceImage {
 public:
  static Expected<DeviceImage> create(Context& ctx, uint32_t width, uint32_t height, VkFormat format,
                                      VkImageUsageFlags usage);
  DeviceImage() = default;
  DeviceImage(DeviceImage&& other) noexcept { *this = std::move(other); }
  DeviceImage& operator=(DeviceImage&& other) noexcept;
  ~DeviceImage() { reset(); }

  VkImage handle() const { return image_; }
  VkImageView view() const { return view_; }
  VkFormat format() const { return format_; }
  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }
  VkDeviceSize byte_size() const { return VkDeviceSize(width_) * height_ * format_texel_bytes(format_); }

  // Tightly packed rows, row 0 first; sizes must match byte_size().
  Status upload(std::span<const std::byte> texels);
  Status download(std::span<std::byte> texels) const;
  // Records a copy of every texel into `buffer` (tightly packed rows) for compute passes.
  // Rows first_row .. first_row + rows - 1 (rows 0: to the last), tightly packed.
  void record_copy_to(VkCommandBuffer cmd, VkBuffer buffer, VkDeviceSize offset = 0, uint32_t first_row = 0,
                      uint32_t rows = 0) const;

 private:
  void reset();

  Context* ctx_ = nullptr;
  VkImage image_ = VK_NULL_HANDLE;
  VkImageView view_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkFormat format_ = VK_FORMAT_UNDEFINED;
  uint32_t width_ = 0;
  uint32_t height_ = 0;
};

}  // namespace pem::gpu
