// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/pipeline/run_session.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>

#include "vkvio/backend/backend_config_json.hpp"
#include "vkvio/core/error.hpp"

namespace vkvio::pipeline {

void load_configs(RunOptions& options, const std::string& config_path, bool lite) {
  if (!config_path.empty()) {
    options.frontend_config = frontend::load_frontend_config(config_path);
    options.backend_config = backend::load_backend_config(config_path);
  }
  if (lite) {
    frontend::apply_lite_preset(options.frontend_config);
    backend::apply_lite_preset(options.backend_config);
  }
}

void run_only_covered_frames(RunOptions& options, const pipeline::RunInputs& inputs) {
  io::FrameStreamOptions frames_to_run;
  frames_to_run.first_frame = options.first_frame;
  frames_to_run.max_frames = options.max_frames;
  inputs.restrict(frames_to_run);
  options.first_frame = frames_to_run.first_frame;
  options.max_frames = frames_to_run.max_frames;
}
namespace {

bool stop_requested(const std::atomic<bool>* stop) { return stop != nullptr && stop->load(); }

/// The feed loop of feed_dataset() over any source of frames.
template <typename NextFrame>
bool feed(const io::DatasetReader& dataset, NextFrame&& next_frame, odometry::Odometry& odometry,
          const std::function<void()>& after_push, pipeline::PlaybackClock* clock, const std::atomic<bool>* stop) {
  const std::vector<ImuSample>& imu = dataset.imu();
  std::size_t next_imu = 0;
  while (!stop_requested(stop)) {
    std::optional<FrameSet> frames = next_frame();
    if (!frames) break;
    const auto available_at = clock ? std::optional(clock->wait_until_due(frames->t_ns)) : std::nullopt;
    while (next_imu < imu.size() && (next_imu == 0 || imu[next_imu - 1].t_ns < frames->t_ns)) {
      odometry.push_imu(imu[next_imu++]);
    }
    if (available_at && clock->realtime()) {
      odometry.push_frame_set(std::move(*frames), *available_at);
    } else {
      odometry.push_frame_set(std::move(*frames));
    }
    if (after_push) after_push();
  }
  const bool stopped = stop_requested(stop);
  if (!stopped) {
    while (next_imu < imu.size()) odometry.push_imu(imu[next_imu++]);
  }
  odometry.finish();
  return !stopped;
}

}  // namespace

std::vector<io::StampedPose> RunResult::trajectory() const {
  std::vector<io::StampedPose> poses;
  for (const odometry::FrameResult& r : frames) {
    if (r.pose) poses.push_back({r.t_ns, r.pose->T_world_imu});
  }
  return poses;
}

std::map<std::string, std::size_t> RunResult::dropped_frames() const {
  std::map<std::string, std::size_t> dropped{{"missing_image", reader_drops.missing_image},
                                             {"decode_error", reader_drops.decode_error},
                                             {"no_imu", 0},
                                             {"out_of_order", 0},
                                             {"realtime", 0}};
  for (const odometry::FrameResult& r : frames) {
    switch (r.status) {
      case odometry::FrameStatus::DroppedMissingImage: ++dropped["missing_image"]; break;
      case odometry::FrameStatus::DroppedNoImu: ++dropped["no_imu"]; break;
      case odometry::FrameStatus::DroppedOutOfOrder: ++dropped["out_of_order"]; break;
      case odometry::FrameStatus::DroppedRealtime: ++dropped["realtime"]; break;
      default: break;
    }
  }
  return dropped;
}

bool feed_dataset(const io::DatasetReader& dataset, io::FrameStream& stream, odometry::Odometry& odometry,
                  const std::function<void()>& after_push, pipeline::PlaybackClock* clock,
                  const std::atomic<bool>* stop) {
  return feed(
      dataset, [&] { return stream.next(); }, odometry, after_push, clock, stop);
}

RunResult run_dataset(const io::DatasetReader& dataset, const camera::Calibration& calib, const RunOptions& options,
                      const RunCallbacks& callbacks) {
  const io::DatasetInfo& info = dataset.info();
  if (dataset.imu().empty()) {
    throw make_error("{}: the dataset has no IMU, and visual-inertial odometry needs one", info.root.string());
  }
  if (info.num_cameras != calib.num_cameras()) {
    throw make_error("{}: the dataset has {} cameras but the calibration has {}", info.root.string(), info.num_cameras,
                     calib.num_cameras());
  }
  options.frontend_config.validate();
  options.backend_config.validate();

  RunResult result;
  result.playback = options.playback;
  result.synchronous = options.synchronous;
  result.reader_drops.missing_image = info.num_dropped_frames;
  // Warnings come from the pipeline threads too: counted under a lock.
  auto warning_mutex = std::make_shared<std::mutex>();
  std::size_t warnings = 0;
  const auto warn = [&, warning_mutex](const std::string& line) {
    std::lock_guard lock(*warning_mutex);
    ++warnings;
    emit_warning(callbacks.on_warning, line);
  };

  odometry::OdometryConfig od_config = odometry::OdometryConfig::from(options.frontend_config, options.backend_config);
  od_config.synchronous = options.synchronous;
  od_config.wait_for_prediction = options.wait_for_prediction;
  od_config.imu_source = info.imu_path.string();
  pipeline::configure_for_playback(od_config, options.playback);
  od_config.on_warning = warn;
  od_config.watchdog_timeout = options.watchdog_timeout;
  od_config.health = options.health;
  result.odometry_config = od_config;
  result.odometry_config.on_warning = {};  // it refers to this call's locals
  const std::unique_ptr<odometry::Odometry> odometry =
      odometry::make_odometry(od_config, options.frontend_config, calib, options.frontend, options.device);
  odometry::Odometry& odo = *odometry;
  result.frontend_name = odo.frontend().name();
  result.device = odo.frontend().device_name();

  const std::size_t num_frames = dataset.frame_timestamps_ns().size();
  const std::size_t first_frame = std::min(num_frames, options.first_frame);
  const std::size_t end_frame = first_frame + std::min(num_frames - first_frame, options.max_frames);
  result.frames_expected = end_frame - first_frame;
  // A frame that cannot be decoded is dropped and the stream goes on after it (FrameStream ends
  // at its first error, so a new one starts at the next frame).
  std::size_t next_index = first_frame;
  std::optional<io::FrameStream> stream;
  const auto next_frame = [&]() -> std::optional<FrameSet> {
    while (next_index < end_frame) {
      if (!stream) {
        io::FrameStreamOptions stream_options;
        stream_options.first_frame = next_index;
        stream_options.max_frames = end_frame - next_index;
        stream_options.decode_threads = options.decode_threads;
        stream.emplace(dataset, stream_options);
      }
      try {
        std::optional<FrameSet> frames = stream->next();
        if (!frames) return std::nullopt;
        next_index = frames->frame_index + 1;
        if (callbacks.on_frame) callbacks.on_frame(*frames);
        return frames;
      } catch (const Error& e) {
        warn(fmt::format("frame #{}: {}: frame dropped", next_index, e.what()));
        ++result.reader_drops.decode_error;
        ++next_index;
        stream.reset();
      }
    }
    return std::nullopt;
  };

  pipeline::PlaybackClock clock(options.playback.realtime_speed);
  const auto started = std::chrono::steady_clock::now();
  const auto collect = [&] {
    for (auto& r : odo.take_results()) {
      result.frames.push_back(std::move(r));
      if (callbacks.on_result) callbacks.on_result(result.frames.back());
    }
  };
  result.interrupted = !feed(dataset, next_frame, odo, collect, &clock, callbacks.stop);
  collect();
  result.frontend_host_steps_ms = odo.frontend().host_step_means_ms();  // feed() joined the threads
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  result.frames_released_late = clock.late_frames();
  result.imu_samples_rejected = odo.num_rejected_imu_samples();
  result.health = summarize_health(result.frames, options.max_vision_gap_s, options.max_vision_start_s);
  std::lock_guard lock(*warning_mutex);
  result.warnings = warnings;
  return result;
}

}  // namespace vkvio::pipeline
