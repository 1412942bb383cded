// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <vector>

namespace vkvio::gpu {

class CommandRecorder;
class Context;

/// A pool of GPU timestamps written between passes; elapsed times use the device's timestampPeriod.
/// On a device without timestamps every write is a no-op and every elapsed time is 0.
class TimestampQueries {
 public:
  TimestampQueries(const Context& context, uint32_t count);
  TimestampQueries(TimestampQueries&& other) noexcept;
  TimestampQueries& operator=(TimestampQueries&&) = delete;
  TimestampQueries(const TimestampQueries&) = delete;
  TimestampQueries& operator=(const TimestampQueries&) = delete;
  ~TimestampQueries();

  [[nodiscard]] bool supported() const { return pool_ != VK_NULL_HANDLE; }
  /// Records the reset of all queries (once per frame, before the first write).
  void reset(CommandRecorder& recorder);
  /// Records a timestamp when all earlier commands have finished.
  void write(CommandRecorder& recorder, uint32_t index);
  /// Reads all results (after the fence wait); unwritten queries read as 0.
  void fetch();
  /// Milliseconds between timestamps `from` and `to` of the last fetch.
  [[nodiscard]] double elapsed_ms(uint32_t from, uint32_t to) const;

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueryPool pool_ = VK_NULL_HANDLE;
  uint32_t count_ = 0;
  double period_ns_ = 0;
  uint64_t valid_mask_ = 0;
  std::vector<uint64_t> ticks_;
  std::vector<bool> written_;
};

}  // namespace vkvio::gpu
