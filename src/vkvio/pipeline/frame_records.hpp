// SPDX-License-Identifier: BSD-3-Clause
// Pipeline results as the per-frame timing records of a run directory (eval::FrameRecord), with
// one rule for `vkvio run` and `vkvio bench` so that their FE/BE/E2E statistics mean the same.
#pragma once

#include <vector>

#include "vkvio/eval/run_files.hpp"
#include "vkvio/odometry/odometry.hpp"

namespace vkvio::pipeline {

/// True for frames the backend ran on (processed, or failed and reset).
[[nodiscard]] bool backend_ran(const odometry::FrameResult& result);
/// True for frames the frontend tracked (dropped frames have no timing to report).
[[nodiscard]] bool frontend_ran(const odometry::FrameResult& result);

/// FE and its stages always; BE and E2E only when the backend ran, NaN otherwise (a frame the
/// backend skipped has no pose, so no frame-to-pose latency: counting its frontend-only time would
/// pull E2E below BE).
[[nodiscard]] eval::FrameRecord to_frame_record(const odometry::FrameResult& result);
/// The records of the frames the frontend tracked, in result order.
[[nodiscard]] std::vector<eval::FrameRecord> timed_records(const std::vector<odometry::FrameResult>& results);

}  // namespace vkvio::pipeline
