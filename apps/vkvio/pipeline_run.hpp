// SPDX-License-Identifier: BSD-3-Clause
// What `vkvio run` and `vkvio bench` share: building the frontend, feeding a recorded dataset
// through the pipeline as a live sensor would, turning results into frames.csv records, and the
// per-camera counts that show every camera of a rig contributes.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vkvio/camera/calibration.hpp"
#include "vkvio/eval/run_files.hpp"
#include "vkvio/frontend/frontend.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/io/frame_stream.hpp"
#include "vkvio/odometry/odometry.hpp"
#include "vkvio/odometry/playback.hpp"

namespace vkvio::app {

/// The host CPU's model name (/proc/cpuinfo), "unknown CPU" when it says none.
[[nodiscard]] std::string cpu_model();

/// `kind` "cpu" or "vulkan" (or any other kind of frontend::make_frontend); `device` picks the
/// Vulkan device by index or name part (empty: the best). `device_out` gets the CPU model or the
/// GPU's name. Throws vkvio::Error for a device given to a CPU frontend or a missing Vulkan build.
[[nodiscard]] std::unique_ptr<frontend::Frontend> make_app_frontend(const std::string& kind, const std::string& device,
                                                                    const frontend::FrontendConfig& config,
                                                                    const camera::Calibration& calib,
                                                                    std::string& device_out);

/// Hands the backend's average landmark depth to the CPU or Vulkan frontend before each frame
/// (OdometryConfig::apply_depth_guess: the depth of the cross-camera matching guess and of the
/// non-overlap masks, spec E.1).
void use_backend_depth_guess(odometry::OdometryConfig& config);

/// Pushes every frame of `stream` into `odometry` with the IMU before it up to and including the
/// first sample at or after the frame (the backend integrates up to the frame's time and Basalt's
/// selection needs the sample past it), then the rest of the IMU, and finishes the pipeline.
/// `after_push` runs after each frame (progress, collecting results). With a realtime `clock`, each
/// frame (and the IMU before it) is released at its timestamp and E2E counts from then.
void feed_dataset(const io::DatasetReader& dataset, io::FrameStream& stream, odometry::Odometry& odometry,
                  const std::function<void()>& after_push = {}, odometry::PlaybackClock* clock = nullptr);

/// The frontend tracked the frame (it gets a line in frames.csv).
[[nodiscard]] bool was_tracked(const odometry::FrameResult& r);
/// frames.csv record; backend_ms and e2e_ms are NaN where the backend did not run (odometry/frame_records.hpp).
[[nodiscard]] eval::FrameRecord to_record(const odometry::FrameResult& r);

/// summary.json's "cameras" (extra): per camera, the mean over tracked frames of the points the
/// frontend delivered, and over frames with a pose the mean of the backend window's observations
/// made by that camera and of the landmarks it hosts.
[[nodiscard]] nlohmann::json per_camera_counts(const std::vector<odometry::FrameResult>& results,
                                               std::size_t num_cameras);

/// Sorts runs by pixels per frame (all cameras), keeping the given order among equals: the rows of
/// the paper's tables run from fewer to more input pixels.
void sort_by_pixels_per_frame(std::vector<eval::RunSummary>& runs);

/// One line per run with its per-camera counts (summary extra "cameras"): "pts/obs/host" per camera.
/// Empty when no run has them.
[[nodiscard]] std::string format_camera_table(const std::vector<eval::RunSummary>& runs);

/// Writes `text` to `path` (replacing it); throws vkvio::Error naming the file when it cannot.
void write_text_file(const std::filesystem::path& path, const std::string& text);

}  // namespace vkvio::app
