// SPDX-License-Identifier: BSD-3-Clause
// Every check of a run's inputs before the first frame, in one call: the dataset's own sensors
// (IMU span vs image span, rates that betray wrong time units), the dataset against the
// calibration (camera count, resolution), the calibration's physics, and the configs against the
// rig. `vkvio run`, `bench` and `track` call it right after opening the dataset, so a run that
// cannot work stops with the reason instead of ending "done" with nothing or garbage.
#pragma once

#include <functional>
#include <string>

#include "vkvio/backend/backend_config.hpp"
#include "vkvio/camera/calibration.hpp"
#include "vkvio/core/input_findings.hpp"
#include "vkvio/core/warning_sink.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/io/dataset_checks.hpp"
#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/io/frame_stream.hpp"

namespace vkvio::pipeline {

struct RunInputOptions {
  std::string calibration = "calibration";  ///< the calibration's file, for messages
  std::string config;                       ///< the config's file ("" = built-in defaults)
  bool needs_imu = true;                    ///< false: the frontend alone (`vkvio track`)
  bool force = false;                       ///< forcible errors become warnings (--force)
  /// Gets each warning (one line). Empty: printed to stderr as "warning: …".
  WarningSink on_warning;
};

/// The options of a command line: the files' names, --force, and whether there is a backend.
[[nodiscard]] RunInputOptions run_input_options(std::string calibration, std::string config, bool force,
                                                bool needs_imu = true);

struct RunInputs {
  InputFindings findings;
  io::ImuCoveredFrames covered;  ///< the frames inside the IMU's span (all frames without an IMU check)

  /// Narrows `options` to the covered frames (keeping a later first frame or a smaller count).
  void restrict(io::FrameStreamOptions& options) const;
};

/// Runs every check and returns what it found; throws nothing for bad inputs.
/// `backend_config` null: the frontend alone (no backend checks).
[[nodiscard]] RunInputs check_run_inputs(const io::DatasetReader& dataset, const camera::Calibration& calibration,
                                         const frontend::FrontendConfig& frontend_config,
                                         const backend::BackendConfig* backend_config, const RunInputOptions& options);

/// check_run_inputs, then: throws vkvio::Error with every error left after `options.force`, one
/// per line (the first line is the first error); hands the warnings to `options.on_warning`.
RunInputs require_run_inputs(const io::DatasetReader& dataset, const camera::Calibration& calibration,
                             const frontend::FrontendConfig& frontend_config,
                             const backend::BackendConfig* backend_config, const RunInputOptions& options);

/// What --force accepts, for --help: the checks a user can have a reason to override.
[[nodiscard]] const char* force_help();

}  // namespace vkvio::pipeline
