// SPDX-License-Identifier: BSD-3-Clause
// What bench/backend_replay reports about a replay: per-frame statistics, the phases of a frame,
// the slowest frames, and each phase's serial part from the timings at several thread counts.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

#include "vkvio/backend/sqrt_vio_estimator.hpp"
#include "vkvio/io/trajectory_io.hpp"

namespace vkvio::bench {

/// Mean, median, p99 and max of a sample.
struct Stat {
  double mean = 0, median = 0, p99 = 0, max = 0;
  static Stat of(std::vector<double> v);
};

/// What kind of frame it was, to explain the slow ones.
struct FrameKind {
  bool keyframe = false;
  bool marginalized_keyframe = false;
  int iterations = 0;
  int marginalized_landmarks = 0;
  int landmarks = 0;     ///< in the window after the frame
  int observations = 0;  ///< of those landmarks
};

struct RunResult {
  std::vector<double> add_frame_ms;           ///< frames after the warm-up
  std::vector<double> cpu_ms;                 ///< process CPU time of those add_frame calls
  std::vector<double> phase_sum_ms;           ///< per phase, summed over those frames
  std::vector<std::vector<double>> phase_ms;  ///< per frame, per phase (the last one: untimed rest)
  std::vector<FrameKind> kinds;               ///< per frame
  std::vector<io::StampedPose> poses;
  std::vector<backend::PoseEstimate> states;  ///< every frame's estimate (velocity, biases), for --states
  double iterations = 0;
  double landmarks = 0;
  double observations = 0;
  int failures = 0;
};

/// Phase names and their values of one frame, in print order.
std::vector<std::pair<const char*, double>> phases_of(const backend::FramePhaseTimes& t);

/// phases_of()'s names plus "other" (add_frame's time outside every timed phase).
std::vector<std::string> phase_names();

/// Prints and returns what the frames at or above the p99 of add_frame spend their time on.
nlohmann::json print_slowest_frames(const RunResult& run, const std::vector<std::string>& names, double p99_ms);

/// Every frame after the warm-up as one CSV row: wall and CPU ms, its kind, window size, phases.
/// Staged and renamed: never half-written.
void write_frames_csv(const std::string& path, const RunResult& run, const std::vector<std::string>& names);

/// Prints and returns each phase's serial part at every thread count after the first (which must
/// be 1): `means` are (threads, per-phase means), `totals` the frame means.
nlohmann::json print_serial_shares(const std::vector<std::pair<int, std::vector<double>>>& means,
                                   const std::vector<double>& totals);

}  // namespace vkvio::bench
