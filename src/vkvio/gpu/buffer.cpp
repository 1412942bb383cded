// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/gpu/buffer.hpp"

#include <utility>

#include "vkvio/gpu/command_recorder.hpp"
#include "vkvio/gpu/context.hpp"
#include "vkvio/gpu/vk_check.hpp"

namespace vkvio::gpu {

Buffer::Buffer(const Context& context, VkDeviceSize size_bytes, MemoryDomain domain, std::string name,
               VkBufferUsageFlags usage)
    : device_(context.device()), size_(size_bytes), domain_(domain), name_(std::move(name)) {
  VKVIO_ENSURE(size_bytes > 0, "buffer '{}' has size 0", name_);
  VkBufferCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
  info.size = size_bytes;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VKVIO_VK_CHECK(vkCreateBuffer(device_, &info, nullptr, &buffer_));

  try {
    VkMemoryRequirements requirements{};
    vkGetBufferMemoryRequirements(device_, buffer_, &requirements);
    uint32_t type = 0;
    const std::string purpose = "buffer '" + name_ + "'";
    switch (domain) {
      case MemoryDomain::DeviceLocal:
        type = context.find_memory_type(requirements.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0,
                                        VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT, purpose.c_str());
        break;
      case MemoryDomain::Upload:
        // Host-cached system memory when there is one: the CPU's memcpy into it runs at cache speed.
        type = context.find_memory_type(
            requirements.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
            VK_MEMORY_PROPERTY_HOST_CACHED_BIT, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, purpose.c_str());
        break;
      case MemoryDomain::Readback:
        // Host-cached is required: uncached (and device-local BAR) memory is catastrophically slow to read.
        type = context.find_memory_type(requirements.memoryTypeBits,
                                        VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_CACHED_BIT,
                                        VK_MEMORY_PROPERTY_HOST_COHERENT_BIT, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT,
                                        (purpose + " (host-cached readback)").c_str());
        break;
    }
    coherent_ = (context.memory_type_flags(type) & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT) != 0;

    VkMemoryAllocateInfo allocate{};
    allocate.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
    allocate.allocationSize = requirements.size;
    allocate.memoryTypeIndex = type;
    VKVIO_VK_CHECK(vkAllocateMemory(device_, &allocate, nullptr, &memory_));
    VKVIO_VK_CHECK(vkBindBufferMemory(device_, buffer_, memory_, 0));
    if (domain != MemoryDomain::DeviceLocal) {
      void* data = nullptr;
      VKVIO_VK_CHECK(vkMapMemory(device_, memory_, 0, VK_WHOLE_SIZE, 0, &data));
      mapped_ = {static_cast<std::byte*>(data), static_cast<std::size_t>(size_bytes)};
    }
  } catch (...) {
    release();
    throw;
  }
}

Buffer::Buffer(Buffer&& other) noexcept { *this = std::move(other); }

Buffer& Buffer::operator=(Buffer&& other) noexcept {
  if (this != &other) {
    release();
    device_ = std::exchange(other.device_, VK_NULL_HANDLE);
    buffer_ = std::exchange(other.buffer_, VK_NULL_HANDLE);
    memory_ = std::exchange(other.memory_, VK_NULL_HANDLE);
    size_ = std::exchange(other.size_, 0);
    domain_ = other.domain_;
    coherent_ = other.coherent_;
    mapped_ = std::exchange(other.mapped_, {});
    name_ = std::move(other.name_);
  }
  return *this;
}

Buffer::~Buffer() { release(); }

void Buffer::release() noexcept {
  if (device_ == VK_NULL_HANDLE) return;
  if (buffer_ != VK_NULL_HANDLE) vkDestroyBuffer(device_, buffer_, nullptr);
  if (memory_ != VK_NULL_HANDLE) vkFreeMemory(device_, memory_, nullptr);  // also unmaps
  buffer_ = VK_NULL_HANDLE;
  memory_ = VK_NULL_HANDLE;
  mapped_ = {};
}

VkMappedMemoryRange Buffer::whole_range() const {
  VkMappedMemoryRange range{};
  range.sType = VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE;
  range.memory = memory_;
  range.offset = 0;
  range.size = VK_WHOLE_SIZE;
  return range;
}

void Buffer::invalidate() const {
  if (coherent_ || mapped_.empty()) return;
  const VkMappedMemoryRange range = whole_range();
  VKVIO_VK_CHECK(vkInvalidateMappedMemoryRanges(device_, 1, &range));
}

void Buffer::flush() const {
  if (coherent_ || mapped_.empty()) return;
  const VkMappedMemoryRange range = whole_range();
  VKVIO_VK_CHECK(vkFlushMappedMemoryRanges(device_, 1, &range));
}

Buffer make_device_buffer(const Context& context, std::span<const std::byte> bytes, std::string name) {
  VKVIO_ENSURE(!bytes.empty(), "device buffer '{}' has no contents", name);
  Buffer staging(context, bytes.size(), MemoryDomain::Upload, name + " staging");
  std::memcpy(staging.mapped().data(), bytes.data(), bytes.size());
  staging.flush();
  Buffer device(context, bytes.size(), MemoryDomain::DeviceLocal, std::move(name));
  CommandRecorder recorder(context);
  recorder.begin();
  recorder.copy(staging, device, bytes.size());
  recorder.transfer_to_compute_barrier();
  recorder.end();
  recorder.submit_and_wait();
  return device;
}

}  // namespace vkvio::gpu
