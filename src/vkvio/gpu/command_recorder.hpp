// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <vulkan/vulkan.h>

#include <chrono>
#include <cstdint>
#include <span>

namespace vkvio::gpu {

class Buffer;
class ComputePipeline;
class Context;
class DescriptorSet;

/// A command pool, one primary command buffer and one fence: everything one frame needs to record
/// its work, submit it once and wait once.
class CommandRecorder {
 public:
  explicit CommandRecorder(const Context& context);
  CommandRecorder(CommandRecorder&& other) noexcept;
  CommandRecorder& operator=(CommandRecorder&&) = delete;
  CommandRecorder(const CommandRecorder&) = delete;
  CommandRecorder& operator=(const CommandRecorder&) = delete;
  ~CommandRecorder();

  /// Resets the pool (the previous submission must be finished) and begins recording. A reusable
  /// recording may be submitted any number of times (one at a time); a one-time one once.
  enum class Usage { OneTime, Reusable };
  void begin(Usage usage = Usage::OneTime);
  void dispatch(const ComputePipeline& pipeline, const DescriptorSet& set, std::span<const std::byte> push_constants,
                uint32_t groups_x, uint32_t groups_y = 1, uint32_t groups_z = 1);
  template <typename Push>
  void dispatch(const ComputePipeline& pipeline, const DescriptorSet& set, const Push& push, uint32_t groups_x,
                uint32_t groups_y = 1, uint32_t groups_z = 1) {
    dispatch(pipeline, set, std::as_bytes(std::span<const Push>(&push, 1)), groups_x, groups_y, groups_z);
  }
  /// The workgroup counts read at execution from `arguments` at `offset` (a VkDispatchIndirectCommand
  /// in a buffer with VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT; a zero count dispatches nothing).
  void dispatch_indirect(const ComputePipeline& pipeline, const DescriptorSet& set,
                         std::span<const std::byte> push_constants, const Buffer& arguments, VkDeviceSize offset);
  template <typename Push>
  void dispatch_indirect(const ComputePipeline& pipeline, const DescriptorSet& set, const Push& push,
                         const Buffer& arguments, VkDeviceSize offset) {
    dispatch_indirect(pipeline, set, std::as_bytes(std::span<const Push>(&push, 1)), arguments, offset);
  }
  /// Compute writes → later compute reads/writes.
  void compute_barrier();
  /// Transfer writes → compute reads (after uploads and fills).
  void transfer_to_compute_barrier();
  /// Transfer writes → later transfer reads/writes (a copy over a fill).
  void transfer_barrier();
  /// Compute writes → transfer reads (before copying results into a readback buffer).
  void compute_to_transfer_barrier();
  /// Transfer and compute writes → host reads (after the last copy into a readback buffer).
  void to_host_barrier();
  void copy(const Buffer& source, const Buffer& destination, VkDeviceSize size_bytes, VkDeviceSize source_offset = 0,
            VkDeviceSize destination_offset = 0);
  /// Several regions in one copy command.
  void copy_regions(const Buffer& source, const Buffer& destination, std::span<const VkBufferCopy> regions);
  /// Fills `size_bytes` (a multiple of 4) from `offset` with the 32-bit `value`.
  void fill(const Buffer& buffer, uint32_t value, VkDeviceSize offset = 0, VkDeviceSize size_bytes = VK_WHOLE_SIZE);
  void end();
  /// Submits the recorded buffer once; `wait()` waits on the fence: it first polls the fence for up
  /// to the spin limit (set_spin_wait), then blocks. Polling costs a core but avoids the wake-up
  /// latency of a blocking wait, which dominated short frames (and their spread) on an H100.
  void submit();
  void wait();
  /// How long wait() polls before blocking; 0 (the default) blocks at once.
  void set_spin_wait(std::chrono::nanoseconds limit) { spin_limit_ = limit; }
  void submit_and_wait() {
    submit();
    wait();
  }

  [[nodiscard]] VkCommandBuffer command_buffer() const { return command_buffer_; }
  /// What the recording since begin() holds: dispatches (direct and indirect) and pipeline barriers,
  /// the chain a frame pays for on a GPU at low clock (reported by the frontend benchmark).
  [[nodiscard]] uint32_t recorded_dispatches() const { return recorded_dispatches_; }
  [[nodiscard]] uint32_t recorded_barriers() const { return recorded_barriers_; }

 private:
  void bind(const ComputePipeline& pipeline, const DescriptorSet& set, std::span<const std::byte> push_constants);
  void memory_barrier(VkPipelineStageFlags source_stage, VkAccessFlags source_access,
                      VkPipelineStageFlags destination_stage, VkAccessFlags destination_access);
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkCommandBuffer command_buffer_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  bool in_flight_ = false;
  std::chrono::nanoseconds spin_limit_{0};
  uint32_t recorded_dispatches_ = 0;
  uint32_t recorded_barriers_ = 0;
};

}  // namespace vkvio::gpu
