// SPDX-License-Identifier: BSD-3-Clause
// What `vkvio bench` and `vkvio table` share: the runs' table order and the per-camera table. The
// run itself (frontend, feeding, run directory) is the library's vkvio/pipeline.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "vkvio/eval/run_files.hpp"

namespace vkvio::app {

/// Sorts runs by pixels per frame (all cameras), keeping the given order among equals: the rows of
/// the paper's tables run from fewer to more input pixels.
void sort_by_pixels_per_frame(std::vector<eval::RunSummary>& runs);

/// One line per run with its per-camera counts (summary extra "cameras"): "pts/obs/host" per camera.
/// Empty when no run has them.
[[nodiscard]] std::string format_camera_table(const std::vector<eval::RunSummary>& runs);

/// Writes `text` to `path` (replacing it); throws vkvio::Error naming the file when it cannot.
void write_text_file(const std::filesystem::path& path, const std::string& text);

}  // namespace vkvio::app
