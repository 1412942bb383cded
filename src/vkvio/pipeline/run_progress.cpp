// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/pipeline/run_progress.hpp"

#include <fmt/core.h>

#include <algorithm>

#include "vkvio/pipeline/frame_records.hpp"

namespace vkvio::pipeline {

RunProgress::RunProgress(std::size_t total, std::FILE* out, bool terminal, Clock::time_point started)
    : total_(total), out_(out), terminal_(terminal), started_(started), last_shown_(started) {}

void RunProgress::record(const odometry::FrameResult& result) {
  ++done_;
  frontend_ms_sum_ += result.frontend_times.total_ms;
  if (backend_ran(result)) {
    backend_ms_sum_ += result.backend_ms;
    ++backend_frames_;
  }
  landmarks_ = result.num_landmarks;
}

void RunProgress::show(Clock::time_point now) {
  if (done_ == 0) return;
  const auto interval =
      terminal_ ? Clock::duration(kTerminalInterval) : Clock::duration(any_line_ ? kLogInterval : kFirstLogInterval);
  const bool last = done_ >= total_;
  if (!last && now - last_shown_ < interval) return;
  // A log gets no line for a run that ends before the first interval: the summary says it all.
  if (last && !terminal_ && !any_line_) return;
  last_shown_ = now;
  const double elapsed_s = std::max(std::chrono::duration<double>(now - started_).count(), 1e-9);
  const std::string line =
      fmt::format("[{}/{}] {:.1f} FPS  FE {:.2f} ms  BE {:.2f} ms  {} landmarks", done_, total_,
                  static_cast<double>(done_) / elapsed_s, frontend_ms_sum_ / static_cast<double>(done_),
                  backend_frames_ > 0 ? backend_ms_sum_ / static_cast<double>(backend_frames_) : 0.0, landmarks_);
  if (terminal_) {
    fmt::print(out_, "\r\033[K{}", line);
    shown_ = true;
  } else {
    fmt::print(out_, "progress {}\n", line);
  }
  std::fflush(out_);
  any_line_ = true;
}

void RunProgress::clear() {
  if (terminal_ && shown_) fmt::print(out_, "\r\033[K");
  shown_ = false;
}

void RunProgress::done() {
  if (terminal_ && shown_) fmt::print(out_, "\n");
  shown_ = false;
}

}  // namespace vkvio::pipeline
