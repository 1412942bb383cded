// SPDX-License-Identifier: BSD-3-Clause
// Progress of a long run on stderr: one line rewritten in place on a terminal (5 times a second),
// a plain line every 10 s elsewhere (a log file gets a few hundred bytes a minute, not a flood),
// the first one after 1 s so that a log shows soon that the run is under way.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdio>

#include "vkvio/odometry/odometry.hpp"

namespace vkvio::pipeline {

class RunProgress {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::chrono::milliseconds kTerminalInterval{200};
  static constexpr std::chrono::seconds kLogInterval{10};
  static constexpr std::chrono::seconds kFirstLogInterval{1};

  /// `total` frames expected; `terminal`: `out` is a terminal (in-place line), else a log.
  RunProgress(std::size_t total, std::FILE* out, bool terminal, Clock::time_point started = Clock::now());
  /// Counts one published result into the running means.
  void record(const odometry::FrameResult& result);
  /// Prints the progress if its interval has passed since the last line (always at the last frame).
  void show(Clock::time_point now = Clock::now());
  /// Terminal: clears the line before other output (a warning); it comes back with the next show().
  void clear();
  /// Ends the progress line (terminal) before the run's summary.
  void done();

 private:
  std::size_t total_;
  std::FILE* out_;
  bool terminal_;
  Clock::time_point started_;
  Clock::time_point last_shown_;
  bool shown_ = false;     ///< a terminal line is on screen
  bool any_line_ = false;  ///< printed at least once
  std::size_t done_ = 0;
  std::size_t backend_frames_ = 0;
  double frontend_ms_sum_ = 0.0;
  double backend_ms_sum_ = 0.0;
  int landmarks_ = 0;
};

}  // namespace vkvio::pipeline
