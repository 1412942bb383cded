// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/vulkan/keep_warm.hpp"

#include <exception>

#include "vkvio/frontend/vulkan/shaders.hpp"

namespace vkvio::frontend::vulkan {

KeepWarm::KeepWarm(const gpu::Context& context, const KeepWarmOptions& options)
    : options_(options),
      pipeline_(context, {shaders::keep_warm(), 1, sizeof(uint32_t), {}}),
      sink_(context, uint64_t{options.workgroups} * 64 * sizeof(uint32_t), gpu::MemoryDomain::DeviceLocal,
            "keep-warm sink"),
      set_(context, pipeline_, {sink_}),
      recorder_(context),
      last_activity_(std::chrono::steady_clock::now()) {
  // Recorded once, submitted many times.
  recorder_.begin(gpu::CommandRecorder::Usage::Reusable);
  recorder_.dispatch(pipeline_, set_, options_.iterations, options_.workgroups);
  recorder_.end();
  thread_ = std::thread([this] { loop(); });
}

KeepWarm::~KeepWarm() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void KeepWarm::frame_begins() {
  const std::lock_guard lock(mutex_);  // a keep-warm submit holds the lock while it uses the queue
  frame_active_ = true;
}

void KeepWarm::frame_ends() {
  {
    const std::lock_guard lock(mutex_);
    frame_active_ = false;
    last_activity_ = std::chrono::steady_clock::now();
  }
  wake_.notify_all();
}

uint64_t KeepWarm::dispatches() const {
  const std::lock_guard lock(mutex_);
  return dispatches_;
}

void KeepWarm::loop() {
  const auto interval = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double, std::milli>(options_.interval_ms));
  std::unique_lock lock(mutex_);
  while (!stop_) {
    // While a frame is on the queue, sleep until it ends (frame_ends() wakes us): a deadline
    // here, already past once the frame outlasts the interval, made this loop spin on a core
    // for the rest of every such frame.
    if (frame_active_) {
      wake_.wait(lock);
      continue;
    }
    // Else until an interval after the last frame or dispatch; a wake-up before it (a frame
    // ended, a spurious one) looks again.
    const auto due = last_activity_ + interval;
    if (std::chrono::steady_clock::now() < due) {
      wake_.wait_until(lock, due);
      continue;
    }
    try {
      recorder_.submit();  // under the lock: no frame submits to the queue meanwhile
      ++dispatches_;
      lock.unlock();
      recorder_.wait();
      lock.lock();
    } catch (const std::exception&) {
      // A lost device shows in the next frame's error; the keep-warm just stops.
      if (!lock.owns_lock()) lock.lock();
      return;
    }
    last_activity_ = std::chrono::steady_clock::now();
  }
}

}  // namespace vkvio::frontend::vulkan
