// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstring>
#include <span>
#include <string>

namespace vkvio::gpu {

class Context;

/// Where a buffer's memory lives, named for its purpose.
enum class MemoryDomain {
  DeviceLocal,  ///< working data, never mapped
  Upload,       ///< host-visible + coherent, written by the CPU, read once by the GPU (a copy source)
  Readback,     ///< host-visible + HOST_CACHED, written by the GPU, read by the CPU. Never device-local
                ///< host-visible memory: on an H100 reading 360 KB from that took 2.7 s.
};

/// A VkBuffer with its own VkDeviceMemory. Host domains stay mapped for the buffer's lifetime.
class Buffer {
 public:
  static constexpr VkBufferUsageFlags kDefaultUsage =
      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;

  Buffer() = default;
  Buffer(const Context& context, VkDeviceSize size_bytes, MemoryDomain domain, std::string name,
         VkBufferUsageFlags usage = kDefaultUsage);
  Buffer(Buffer&& other) noexcept;
  Buffer& operator=(Buffer&& other) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;
  ~Buffer();

  [[nodiscard]] VkBuffer handle() const { return buffer_; }
  [[nodiscard]] VkDeviceSize size() const { return size_; }
  [[nodiscard]] MemoryDomain domain() const { return domain_; }
  [[nodiscard]] const std::string& name() const { return name_; }
  /// The persistent mapping; empty for DeviceLocal.
  [[nodiscard]] std::span<std::byte> mapped() const { return mapped_; }
  template <typename T>
  [[nodiscard]] std::span<T> mapped_as() const {
    return {reinterpret_cast<T*>(mapped_.data()), mapped_.size() / sizeof(T)};
  }
  /// Makes GPU writes visible to the host (a no-op for coherent memory). Call after the fence wait.
  void invalidate() const;
  /// Makes host writes visible to the GPU (a no-op for coherent memory). Call before the submit.
  void flush() const;

 private:
  void release() noexcept;
  [[nodiscard]] VkMappedMemoryRange whole_range() const;
  VkDevice device_ = VK_NULL_HANDLE;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  MemoryDomain domain_ = MemoryDomain::DeviceLocal;
  bool coherent_ = true;
  std::span<std::byte> mapped_;
  std::string name_;
};

/// A device-local buffer holding `bytes`, uploaded through a staging buffer with one submit and
/// wait (for constant tables read by every workgroup: set up once, never per frame).
Buffer make_device_buffer(const Context& context, std::span<const std::byte> bytes, std::string name);

}  // namespace vkvio::gpu
