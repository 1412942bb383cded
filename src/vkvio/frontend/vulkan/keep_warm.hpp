// SPDX-License-Identifier: BSD-3-Clause
// An optional keep-warm for the Vulkan frontend (FrontendConfig::vulkan_keep_warm,
// `--gpu-keep-warm`): between frames, a background thread submits a tiny dispatch every few
// milliseconds on the frontend's queue, so that a GPU that lowers its clock when idle (a data-centre
// card between 20 Hz frames idles at ~400 MHz) runs the next frame at its working clock. It never
// submits while a frame is in flight (the frame would wait behind it) and never changes clock
// settings: a user who may lock clocks (`nvidia-smi -lgc`, `jetson_clocks`) gets the same effect
// without it. Off by default; it costs power (measured by bench/device/run_frontend_clock.sh).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

#include "vkvio/frontend/vulkan/vulkan_tuning.hpp"
#include "vkvio/gpu/buffer.hpp"
#include "vkvio/gpu/command_recorder.hpp"
#include "vkvio/gpu/compute_pipeline.hpp"
#include "vkvio/gpu/context.hpp"

namespace vkvio::frontend::vulkan {

class KeepWarm {
 public:
  /// Starts the thread; `context` must outlive this object.
  KeepWarm(const gpu::Context& context, const KeepWarmOptions& options);
  KeepWarm(const KeepWarm&) = delete;
  KeepWarm& operator=(const KeepWarm&) = delete;
  /// Stops the thread and waits for its last dispatch.
  ~KeepWarm();

  /// Around every frame's submissions (the queue is the frame's alone in between): frame_begins()
  /// waits for a keep-warm submit in progress, frame_ends() lets the thread resume after an interval.
  void frame_begins();
  void frame_ends();
  /// Keep-warm dispatches submitted so far (for the benchmark).
  [[nodiscard]] uint64_t dispatches() const;

 private:
  void loop();

  KeepWarmOptions options_;
  gpu::ComputePipeline pipeline_;
  gpu::Buffer sink_;
  gpu::DescriptorSet set_;
  gpu::CommandRecorder recorder_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool frame_active_ = false;
  bool stop_ = false;
  uint64_t dispatches_ = 0;
  std::chrono::steady_clock::time_point last_activity_;
  std::thread thread_;  ///< last: started when everything it uses exists
};

}  // namespace vkvio::frontend::vulkan
