// SPDX-License-Identifier: BSD-3-Clause
// `vkvio simulate` as a library call: renders a rig moving through a scene and writes an
// EuRoC/ASL sequence (mav0/camK, imu0, state_groundtruth_estimate0, calib.json, sequence.json).
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "vkvio/sim/faults.hpp"
#include "vkvio/sim/renderer.hpp"
#include "vkvio/sim/trajectory.hpp"

namespace vkvio::sim {

struct SimulationOptions {
  std::filesystem::path out_dir;
  std::filesystem::path calibration;  ///< any format io::load_calibration reads
  std::filesystem::path scene;
  std::vector<int> cameras;  ///< subset of the calibration's cameras (empty: all)

  // Trajectory: a ground-truth file, or a procedural motion.
  std::filesystem::path ground_truth;  ///< EuRoC CSV or TUM; empty: procedural
  ProceduralOptions procedural;
  double t_start_s = 0.0;  ///< window start after the trajectory's first sample
  double t_end_s = -1.0;   ///< window end after the first sample; −1 = to the end

  double camera_rate_hz = 20.0;
  int max_frames = 0;  ///< 0: all

  // IMU: synthesised (rate, noise from the calibration) or copied from a real file.
  std::filesystem::path imu_file;
  double imu_rate_hz = 0.0;  ///< 0: the calibration's imu_update_rate
  bool imu_noise = true;
  /// The true sensor's noise when it differs from what the calibration tells the estimator
  /// (densities as in Basalt's fields; < 0: the calibration's). calib.json keeps the calibration's.
  double gyro_noise_density = -1.0, accel_noise_density = -1.0;
  double gyro_bias_walk = -1.0, accel_bias_walk = -1.0;
  double imu_pad_s = 0.1;  ///< IMU and ground truth before the first and after the last frame

  RenderQuality quality;
  double pixel_noise = 2.0;  ///< grey-level σ
  uint64_t seed = 1;
  double clearance_m = 0.25;    ///< camera centres at least this far from every object
  double room_margin_m = 0.25;  ///< and from every wall
  Faults faults;
  std::string command_line;  ///< recorded in sequence.json
  bool overwrite = false;
  /// Set (by a signal handler) to stop after the frame in hand: the frames so far are written as
  /// a complete, shorter sequence with "interrupted": true in sequence.json.
  const std::atomic<bool>* stop = nullptr;
};

struct SimulationReport {
  std::size_t frames = 0;
  std::size_t imu_samples = 0;
  double render_ms_per_frame = 0.0;  ///< wall time to ray-cast all cameras of a frame
  double total_s = 0.0;              ///< wall time of the whole run
  double min_clearance_m = 0.0;
  std::string nearest_object;
  bool interrupted = false;           ///< `stop` ended it early
  std::vector<std::string> warnings;  ///< for the user (temporaries of a killed run removed)
};

/// Progress callback: (frames done, frames in all).
using SimulationProgress = std::function<void(std::size_t, std::size_t)>;

/// Throws vkvio::Error naming the file / option on bad input, or the camera, time and object
/// when the trajectory passes through the scene.
SimulationReport simulate(const SimulationOptions& options, const SimulationProgress& progress = {});

}  // namespace vkvio::sim
