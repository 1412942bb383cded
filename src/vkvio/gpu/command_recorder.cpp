// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/gpu/command_recorder.hpp"

#include <utility>

#include "vkvio/gpu/buffer.hpp"
#include "vkvio/gpu/compute_pipeline.hpp"
#include "vkvio/gpu/context.hpp"
#include "vkvio/gpu/vk_check.hpp"

namespace vkvio::gpu {

CommandRecorder::CommandRecorder(const Context& context) : device_(context.device()), queue_(context.queue()) {
  VkCommandPoolCreateInfo pool_info{};
  pool_info.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
  pool_info.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
  pool_info.queueFamilyIndex = context.queue_family();
  VKVIO_VK_CHECK(vkCreateCommandPool(device_, &pool_info, nullptr, &pool_));

  VkCommandBufferAllocateInfo allocate{};
  allocate.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
  allocate.commandPool = pool_;
  allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  allocate.commandBufferCount = 1;
  VkFenceCreateInfo fence_info{};
  fence_info.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
  try {
    VKVIO_VK_CHECK(vkAllocateCommandBuffers(device_, &allocate, &command_buffer_));
    VKVIO_VK_CHECK(vkCreateFence(device_, &fence_info, nullptr, &fence_));
  } catch (...) {
    vkDestroyCommandPool(device_, pool_, nullptr);
    throw;
  }
}

CommandRecorder::CommandRecorder(CommandRecorder&& other) noexcept
    : device_(std::exchange(other.device_, VK_NULL_HANDLE)),
      queue_(other.queue_),
      pool_(std::exchange(other.pool_, VK_NULL_HANDLE)),
      command_buffer_(std::exchange(other.command_buffer_, VK_NULL_HANDLE)),
      fence_(std::exchange(other.fence_, VK_NULL_HANDLE)),
      in_flight_(std::exchange(other.in_flight_, false)),
      spin_limit_(other.spin_limit_),
      recorded_dispatches_(other.recorded_dispatches_),
      recorded_barriers_(other.recorded_barriers_) {}

CommandRecorder::~CommandRecorder() {
  if (device_ == VK_NULL_HANDLE) return;
  if (in_flight_) vkWaitForFences(device_, 1, &fence_, VK_TRUE, UINT64_MAX);
  vkDestroyFence(device_, fence_, nullptr);
  vkDestroyCommandPool(device_, pool_, nullptr);  // frees the command buffer
}

void CommandRecorder::begin(Usage usage) {
  VKVIO_ENSURE(!in_flight_, "begin() while the previous submission is still in flight");
  recorded_dispatches_ = 0;
  recorded_barriers_ = 0;
  VKVIO_VK_CHECK(vkResetCommandPool(device_, pool_, 0));
  VkCommandBufferBeginInfo info{};
  info.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
  info.flags = usage == Usage::OneTime ? VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT : 0;
  VKVIO_VK_CHECK(vkBeginCommandBuffer(command_buffer_, &info));
}

void CommandRecorder::bind(const ComputePipeline& pipeline, const DescriptorSet& set,
                           std::span<const std::byte> push_constants) {
  VKVIO_ENSURE(push_constants.size() == pipeline.push_constant_bytes(), "pipeline '{}' takes {} push bytes, {} given",
               pipeline.name(), pipeline.push_constant_bytes(), push_constants.size());
  vkCmdBindPipeline(command_buffer_, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.handle());
  VkDescriptorSet handle = set.handle();
  vkCmdBindDescriptorSets(command_buffer_, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.layout(), 0, 1, &handle, 0,
                          nullptr);
  if (!push_constants.empty()) {
    vkCmdPushConstants(command_buffer_, pipeline.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0,
                       static_cast<uint32_t>(push_constants.size()), push_constants.data());
  }
}

void CommandRecorder::dispatch(const ComputePipeline& pipeline, const DescriptorSet& set,
                               std::span<const std::byte> push_constants, uint32_t groups_x, uint32_t groups_y,
                               uint32_t groups_z) {
  if (groups_x == 0 || groups_y == 0 || groups_z == 0) return;
  bind(pipeline, set, push_constants);
  vkCmdDispatch(command_buffer_, groups_x, groups_y, groups_z);
  ++recorded_dispatches_;
}

void CommandRecorder::dispatch_indirect(const ComputePipeline& pipeline, const DescriptorSet& set,
                                        std::span<const std::byte> push_constants, const Buffer& arguments,
                                        VkDeviceSize offset) {
  bind(pipeline, set, push_constants);
  vkCmdDispatchIndirect(command_buffer_, arguments.handle(), offset);
  ++recorded_dispatches_;
}

void CommandRecorder::memory_barrier(VkPipelineStageFlags source_stage, VkAccessFlags source_access,
                                     VkPipelineStageFlags destination_stage, VkAccessFlags destination_access) {
  VkMemoryBarrier barrier{};
  barrier.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
  barrier.srcAccessMask = source_access;
  barrier.dstAccessMask = destination_access;
  vkCmdPipelineBarrier(command_buffer_, source_stage, destination_stage, 0, 1, &barrier, 0, nullptr, 0, nullptr);
  ++recorded_barriers_;
}

void CommandRecorder::compute_barrier() {
  memory_barrier(VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                 VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
}

void CommandRecorder::transfer_to_compute_barrier() {
  memory_barrier(VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                 VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
}

void CommandRecorder::transfer_barrier() {
  memory_barrier(VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                 VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT);
}

void CommandRecorder::compute_to_transfer_barrier() {
  memory_barrier(VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                 VK_ACCESS_TRANSFER_READ_BIT);
}

void CommandRecorder::to_host_barrier() {
  memory_barrier(VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                 VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                 VK_ACCESS_HOST_READ_BIT);
}

void CommandRecorder::copy(const Buffer& source, const Buffer& destination, VkDeviceSize size_bytes,
                           VkDeviceSize source_offset, VkDeviceSize destination_offset) {
  if (size_bytes == 0) return;
  VkBufferCopy region{source_offset, destination_offset, size_bytes};
  vkCmdCopyBuffer(command_buffer_, source.handle(), destination.handle(), 1, &region);
}

void CommandRecorder::copy_regions(const Buffer& source, const Buffer& destination,
                                   std::span<const VkBufferCopy> regions) {
  if (regions.empty()) return;
  vkCmdCopyBuffer(command_buffer_, source.handle(), destination.handle(), static_cast<uint32_t>(regions.size()),
                  regions.data());
}

void CommandRecorder::fill(const Buffer& buffer, uint32_t value, VkDeviceSize offset, VkDeviceSize size_bytes) {
  vkCmdFillBuffer(command_buffer_, buffer.handle(), offset, size_bytes, value);
}

void CommandRecorder::end() { VKVIO_VK_CHECK(vkEndCommandBuffer(command_buffer_)); }

void CommandRecorder::submit() {
  VKVIO_ENSURE(!in_flight_, "submit() twice without wait()");
  VKVIO_VK_CHECK(vkResetFences(device_, 1, &fence_));
  VkSubmitInfo info{};
  info.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
  info.commandBufferCount = 1;
  info.pCommandBuffers = &command_buffer_;
  VKVIO_VK_CHECK(vkQueueSubmit(queue_, 1, &info, fence_));
  in_flight_ = true;
}

void CommandRecorder::wait() {
  if (!in_flight_) return;
  if (spin_limit_.count() > 0) {
    const auto deadline = std::chrono::steady_clock::now() + spin_limit_;
    do {
      const VkResult status = vkGetFenceStatus(device_, fence_);
      if (status == VK_SUCCESS) {
        in_flight_ = false;
        return;
      }
      if (status != VK_NOT_READY) throw_vk_error("vkGetFenceStatus", status);  // device lost and the like
    } while (std::chrono::steady_clock::now() < deadline);
  }
  VKVIO_VK_CHECK(vkWaitForFences(device_, 1, &fence_, VK_TRUE, UINT64_MAX));
  in_flight_ = false;
}

}  // namespace vkvio::gpu
