// SPDX-License-Identifier: BSD-3-Clause
// `vkvio view RUN_DIR|FILE.mcap`: a finished run shown on the viewer's page and to Foxglove
// Studio as if it were running, at its recorded pace times `rate`. A run directory is played
// through LiveView (trajectory, ground truth, timing; a run directory has no images or
// landmarks); an MCAP file, e.g. one of `vkvio run --export mcap`, is played message by message
// on its own topics (docs/viewer.md).
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <string>

#include "vkvio/core/warning_sink.hpp"
#include "vkvio/viewer/live_view.hpp"

namespace vkvio::viewer {

struct ReplayOptions {
  LiveViewOptions view;
  double rate = 1.0;         ///< 1 = the recorded pace; 0 = as fast as possible
  bool exit_at_end = false;  ///< else the last state stays served until `stop`
  const std::atomic<bool>* stop = nullptr;
  /// "viewer: http://127.0.0.1:8765/ ..." lines for the user.
  std::function<void(const std::string&)> on_status;
  WarningSink on_warning;
};

/// Reads `input` whole first, so that a file that is not a run directory or MCAP (or one without
/// a single message) is a vkvio::Error naming it before anything listens; a damaged MCAP is a
/// warning saying where it stops, and what comes before the damage is played. Returns when the
/// replay ends (exit_at_end) or `stop` is set.
void replay(const std::filesystem::path& input, const ReplayOptions& options);

}  // namespace vkvio::viewer
