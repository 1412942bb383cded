// SPDX-License-Identifier: BSD-3-Clause
// One run of the whole VIO over a recorded dataset, as `vkvio run`, `vkvio bench`, the Python
// package and an embedding program do it: frames decoded ahead, fed with their IMU into
// odometry::Odometry at the playback clock's pace, results collected in frame order. No
// command-line types: a caller stops it with a flag and follows it with callbacks.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "vkvio/backend/backend_config.hpp"
#include "vkvio/camera/calibration.hpp"
#include "vkvio/core/warning_sink.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/io/frame_stream.hpp"
#include "vkvio/io/trajectory_io.hpp"
#include "vkvio/odometry/odometry.hpp"
#include "vkvio/pipeline/playback.hpp"
#include "vkvio/pipeline/run_health.hpp"
#include "vkvio/pipeline/run_input_checks.hpp"

namespace vkvio::pipeline {

struct RunOptions {
  std::string frontend = "cpu";  ///< frontend::make_frontend kind, or "vulkan"
  std::string device;            ///< Vulkan device index or name part; empty: the best
  frontend::FrontendConfig frontend_config;
  backend::BackendConfig backend_config;
  bool synchronous = false;  ///< frontend and backend on the caller's thread: bit-identical runs
  /// Threaded: frame k+1's frontend waits for frame k's backend (OdometryConfig::wait_for_prediction).
  bool wait_for_prediction = false;
  /// Threads decoding frames ahead (io::FrameStreamOptions::decode_threads); 0 = automatic.
  std::size_t decode_threads = 0;
  pipeline::PlaybackOptions playback;
  /// Frames before this index are not run (e.g. those before the IMU starts:
  /// pipeline::RunInputs::restrict decides both numbers).
  std::size_t first_frame = 0;
  std::size_t max_frames = std::numeric_limits<std::size_t>::max();  ///< at most this many from first_frame
  /// No progress for this long while the run waits on the pipeline: a vkvio::Error naming the
  /// stage (OdometryConfig::watchdog_timeout); 0 = wait forever.
  std::chrono::milliseconds watchdog_timeout{60'000};
  /// When a frame is degraded or lost, and when lost vision re-initialises the estimator.
  odometry::HealthConfig health;
  /// A longer sensor-time span without any frame vision contributed to fails the run's health
  /// (RunHealth::vision_failed).
  double max_vision_gap_s = 1.0;
  /// A longer time before vision first contributes fails it too (a rig without stereo overlap
  /// has no landmark before it has moved).
  double max_vision_start_s = 5.0;
};

/// The frontend and backend configs of a Basalt config JSON (the defaults when `config_path` is
/// empty), with the lite preset on top when `lite`: what `vkvio run` and `vkvio bench` both do.
void load_configs(RunOptions& options, const std::string& config_path, bool lite);

/// Narrows `options` (first_frame, max_frames) to the frames the input checks found inside the
/// IMU's span (pipeline::RunInputs::restrict).
void run_only_covered_frames(RunOptions& options, const pipeline::RunInputs& inputs);

struct RunCallbacks {
  /// Every warning, one line without prefix; called from the pipeline's threads too. Empty:
  /// stderr "warning: ...".
  WarningSink on_warning;
  /// Each result as it comes out, in frame order, on the caller's thread (progress displays).
  std::function<void(const odometry::FrameResult&)> on_result;
  /// Each decoded frame just before it enters the pipeline, on the caller's thread (the live
  /// viewer keeps camera 0's image to draw the frame's tracks on when its result comes).
  std::function<void(const FrameSet&)> on_frame;
  /// Set (e.g. by a signal handler) to stop feeding: what is in the pipeline is finished and the
  /// run returns with `interrupted` set. Read between frames.
  const std::atomic<bool>* stop = nullptr;
};

/// Frames the reader could not hand over, by reason (the pipeline's own drops are FrameStatus).
struct ReaderDrops {
  std::size_t missing_image = 0;  ///< listed, but a camera's image file is missing (skipped by the reader)
  std::size_t decode_error = 0;   ///< an image could not be decoded (corrupt or truncated file)
};

struct RunResult {
  std::vector<odometry::FrameResult> frames;  ///< one per frame pushed, in frame order
  std::size_t frames_expected = 0;            ///< frames the run would push without stop or errors
  double wall_time_s = 0.0;                   ///< first frame in to last result out
  std::string frontend_name;
  std::string device;  ///< CPU model or GPU name
  /// The frontend's host steps, mean ms per frame (frontend::Frontend::host_step_means_ms; Vulkan).
  std::vector<std::pair<std::string, double>> frontend_host_steps_ms;
  odometry::OdometryConfig odometry_config;  ///< as the pipeline ran (timing definitions)
  pipeline::PlaybackOptions playback;
  bool synchronous = false;
  std::size_t frames_released_late = 0;
  std::size_t imu_samples_rejected = 0;
  std::size_t warnings = 0;
  ReaderDrops reader_drops;
  bool interrupted = false;  ///< stopped through RunCallbacks::stop
  RunHealth health;          ///< the frames' health added up

  /// Frames dropped, by reason: the reader's (missing_image, decode_error) and the pipeline's
  /// (missing_image, no_imu, out_of_order, realtime) together.
  [[nodiscard]] std::map<std::string, std::size_t> dropped_frames() const;

  /// The estimated T_world_imu of every frame with a pose, in time order.
  [[nodiscard]] std::vector<io::StampedPose> trajectory() const;
};

/// Pushes every frame of `stream` into `odometry` with the IMU before it up to and including the
/// first sample at or after the frame (the backend integrates up to the frame's time and Basalt's
/// selection needs the sample past it), then the rest of the IMU, and finishes the pipeline.
/// `after_push` runs after each frame. With a realtime `clock`, each frame (and the IMU before it)
/// is released at its timestamp and E2E counts from then. Returns false when `stop` ended it early
/// (the pipeline is finished then too, without the IMU after the last frame).
bool feed_dataset(const io::DatasetReader& dataset, io::FrameStream& stream, odometry::Odometry& odometry,
                  const std::function<void()>& after_push = {}, pipeline::PlaybackClock* clock = nullptr,
                  const std::atomic<bool>* stop = nullptr);

/// The whole run. Throws vkvio::Error for a dataset without IMU, a camera count that does not
/// match the calibration, a bad config, and whatever stopped the pipeline (its message names it).
[[nodiscard]] RunResult run_dataset(const io::DatasetReader& dataset, const camera::Calibration& calib,
                                    const RunOptions& options, const RunCallbacks& callbacks = {});

}  // namespace vkvio::pipeline
