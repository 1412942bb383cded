// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/gpu/timestamp_queries.hpp"

#include <algorithm>
#include <utility>

#include "vkvio/gpu/command_recorder.hpp"
#include "vkvio/gpu/context.hpp"
#include "vkvio/gpu/vk_check.hpp"

namespace vkvio::gpu {

TimestampQueries::TimestampQueries(const Context& context, uint32_t count)
    : device_(context.device()), count_(count), ticks_(count, 0), written_(count, false) {
  const DeviceInfo& info = context.info();
  if (!info.timestamps_supported() || count == 0) return;
  const uint32_t bits = info.queue_families[info.compute_queue_family].timestamp_valid_bits;
  valid_mask_ = bits >= 64 ? ~uint64_t{0} : ((uint64_t{1} << bits) - 1);
  period_ns_ = info.timestamp_period_ns;
  VkQueryPoolCreateInfo pool_info{};
  pool_info.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
  pool_info.queryType = VK_QUERY_TYPE_TIMESTAMP;
  pool_info.queryCount = count;
  VKVIO_VK_CHECK(vkCreateQueryPool(device_, &pool_info, nullptr, &pool_));
}

TimestampQueries::TimestampQueries(TimestampQueries&& other) noexcept
    : device_(std::exchange(other.device_, VK_NULL_HANDLE)),
      pool_(std::exchange(other.pool_, VK_NULL_HANDLE)),
      count_(other.count_),
      period_ns_(other.period_ns_),
      valid_mask_(other.valid_mask_),
      ticks_(std::move(other.ticks_)),
      written_(std::move(other.written_)) {}

TimestampQueries::~TimestampQueries() {
  if (pool_ != VK_NULL_HANDLE) vkDestroyQueryPool(device_, pool_, nullptr);
}

void TimestampQueries::reset(CommandRecorder& recorder) {
  std::fill(written_.begin(), written_.end(), false);
  if (pool_ != VK_NULL_HANDLE) vkCmdResetQueryPool(recorder.command_buffer(), pool_, 0, count_);
}

void TimestampQueries::write(CommandRecorder& recorder, uint32_t index) {
  VKVIO_ENSURE(index < count_, "timestamp {} out of range (count {})", index, count_);
  if (pool_ == VK_NULL_HANDLE) return;
  vkCmdWriteTimestamp(recorder.command_buffer(), VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool_, index);
  written_[index] = true;
}

void TimestampQueries::fetch() {
  if (pool_ == VK_NULL_HANDLE) return;
  if (std::all_of(written_.begin(), written_.end(), [](bool w) { return w; })) {  // the usual case: one call
    VKVIO_VK_CHECK(vkGetQueryPoolResults(device_, pool_, 0, count_, count_ * sizeof(uint64_t), ticks_.data(),
                                         sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    return;
  }
  for (uint32_t i = 0; i < count_; ++i) {
    if (!written_[i]) {
      ticks_[i] = 0;
      continue;
    }
    VKVIO_VK_CHECK(vkGetQueryPoolResults(device_, pool_, i, 1, sizeof(uint64_t), &ticks_[i], sizeof(uint64_t),
                                         VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  }
}

double TimestampQueries::elapsed_ms(uint32_t from, uint32_t to) const {
  if (pool_ == VK_NULL_HANDLE || from >= count_ || to >= count_ || !written_[from] || !written_[to]) return 0;
  const uint64_t delta = (ticks_[to] - ticks_[from]) & valid_mask_;
  return static_cast<double>(delta) * period_ns_ * 1e-6;
}

}  // namespace vkvio::gpu
