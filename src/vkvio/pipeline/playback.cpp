// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/pipeline/playback.hpp"

#include <fmt/core.h>

#include <cmath>
#include <thread>

#include "vkvio/core/error.hpp"

namespace vkvio::pipeline {

void PlaybackOptions::validate() const {
  if (!std::isfinite(realtime_speed) || realtime_speed < 0.0) {
    throw make_error("playback: realtime speed {} is invalid (expected 0 for as fast as possible, or > 0)",
                     realtime_speed);
  }
}

void configure_for_playback(odometry::OdometryConfig& config, const PlaybackOptions& playback) {
  playback.validate();
  config.max_frames_in_flight = playback.realtime() || config.synchronous ? 0 : playback.max_frames_in_flight;
  // A frontend that waits for the previous frame's backend gains nothing from a second frame in
  // the pipeline but the wait for it in its E2E.
  if (config.wait_for_prediction && config.max_frames_in_flight > 1) config.max_frames_in_flight = 1;
}

PlaybackClock::PlaybackClock(double realtime_speed) : speed_(realtime_speed) {
  PlaybackOptions{.realtime_speed = realtime_speed}.validate();
}

std::chrono::steady_clock::time_point PlaybackClock::wait_until_due(int64_t t_ns) {
  const auto now = std::chrono::steady_clock::now();
  if (speed_ <= 0.0) return now;
  if (!first_t_ns_) {
    first_t_ns_ = t_ns;
    first_due_ = now;
    return now;
  }
  const double offset_ns = static_cast<double>(t_ns - *first_t_ns_) / speed_;
  const auto due = first_due_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double, std::nano>(offset_ns));
  if (now < due) {
    std::this_thread::sleep_until(due);
  } else if (now - due > std::chrono::milliseconds(1)) {
    ++late_frames_;
  }
  return due;
}

std::string playback_mode_name(const odometry::OdometryConfig& config, const PlaybackOptions& playback) {
  const char* threads = config.synchronous           ? "synchronous"
                        : config.wait_for_prediction ? "threaded, the frontend waiting for the backend"
                                                     : "threaded";
  if (playback.realtime()) return fmt::format("realtime x{:g}, {}", playback.realtime_speed, threads);
  if (config.synchronous || config.max_frames_in_flight == 0) return fmt::format("as fast as possible, {}", threads);
  return fmt::format("as fast as possible, {}, {} frame{} in flight", threads, config.max_frames_in_flight,
                     config.max_frames_in_flight == 1 ? "" : "s");
}

nlohmann::json timing_definition(const odometry::OdometryConfig& config, const PlaybackOptions& playback) {
  std::string e2e;
  if (playback.realtime()) {
    e2e = fmt::format(
        "host wall-clock from the frame's release at its sensor timestamp (played x{:g}) to its result: the latency a "
        "live system sees, waiting in the queues included",
        playback.realtime_speed);
  } else if (config.synchronous) {
    e2e =
        "host wall-clock from push to result with the frontend then the backend on one thread: FE + BE + "
        "bookkeeping, the paper's per-frame time";
  } else if (config.max_frames_in_flight > 0) {
    const std::size_t n = config.max_frames_in_flight;
    e2e = fmt::format(
        "host wall-clock from the frame entering the pipeline to its result, with at most {} frame{} in the pipeline "
        "(the producer waits outside it before that): frontend, backend{}",
        n, n == 1 ? "" : "s",
        n == 1   ? ""
        : n == 2 ? " and the wait for the other frame"
                 : " and the wait for the others");
  } else {
    e2e = "host wall-clock from push to result, including the time the frame sat in full queues";
  }
  return {{"mode", playback_mode_name(config, playback)},
          {"realtime_speed", playback.realtime_speed},
          {"max_frames_in_flight", config.max_frames_in_flight},
          {"wait_for_prediction", !config.synchronous && config.wait_for_prediction},
          {"frontend", "host wall-clock of Frontend::process() per frame (every frame the frontend tracked)"},
          {"backend", "host wall-clock of VioEstimator::add_frame() per frame the backend processed"},
          {"e2e", e2e + " (frames the backend processed)"}};
}

const char* prediction_wait_help() {
  return "threaded: each frame's frontend waits for the previous frame's backend, for the synchronous mode's IMU "
         "prediction and depth guess (no frontend beside the backend); default: it takes the newest the backend has "
         "(usually two frames old) and runs beside the backend";
}

const char* decode_threads_help() {
  return "threads decoding frames ahead of the pipeline (0 = one per 4 cores, 1 to 4)";
}

std::string format_timing_summary(const std::string& dataset, std::size_t frames, std::size_t poses,
                                  const eval::RunTiming& timing, const odometry::OdometryConfig& config,
                                  const PlaybackOptions& playback) {
  const auto stats = [](const eval::TimingStats& s) {
    return s.count == 0 ? std::string("-") : fmt::format("{:.2f} ± {:.2f} ms (p99 {:.2f})", s.mean, s.std, s.p99);
  };
  return fmt::format("{}: {} frames, {} poses, {:.1f} FPS; FE {}, BE {}, E2E {}\nE2E ({}): {}\n", dataset, frames,
                     poses, timing.fps, stats(timing.frontend_ms), stats(timing.backend_ms), stats(timing.e2e_ms),
                     playback_mode_name(config, playback),
                     timing_definition(config, playback)["e2e"].get<std::string>());
}

}  // namespace vkvio::pipeline
