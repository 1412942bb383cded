// SPDX-License-Identifier: BSD-3-Clause
// The progress of a long command on stderr: one line rewritten in place on a terminal (at most 5
// times a second), and elsewhere (a pipe, a log file) a plain line every N frames and at the end,
// so that a log holds a few readable lines instead of carriage returns.
#pragma once

#include <fmt/core.h>
#include <unistd.h>

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <string>

namespace vkvio::app {

class ProgressLine {
 public:
  ProgressLine(std::FILE* out, std::size_t every_frames)
      : out_(out), terminal_(isatty(fileno(out)) != 0), every_frames_(every_frames == 0 ? 1 : every_frames) {}
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  ~ProgressLine() { done(); }

  /// `text` describes the state after `done` of `total` frames.
  void show(std::size_t done, std::size_t total, const std::string& text) {
    const bool last = done == total;
    if (terminal_) {
      const auto now = std::chrono::steady_clock::now();
      if (!last && shown_ && now - last_shown_ < std::chrono::milliseconds(200)) return;
      last_shown_ = now;
      fmt::print(out_, "\r{}   ", text);
      std::fflush(out_);
      shown_ = true;
      return;
    }
    if (last || done % every_frames_ == 0) fmt::print(out_, "{}\n", text);
  }
  /// Ends the in-place line before other output.
  void done() {
    if (terminal_ && shown_) fmt::print(out_, "\n");
    shown_ = false;
  }

 private:
  std::FILE* out_;
  bool terminal_;
  std::size_t every_frames_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point last_shown_{};
};

}  // namespace vkvio::app
