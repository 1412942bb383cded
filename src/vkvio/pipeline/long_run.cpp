// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/pipeline/long_run.hpp"

#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <numeric>
#include <optional>
#include <thread>

#include "vkvio/core/error.hpp"
#include "vkvio/core/process_memory.hpp"
#include "vkvio/eval/trajectory_metrics.hpp"
#include "vkvio/io/frame_stream.hpp"

namespace vkvio::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

double heap_in_use_mb_now() {
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
  const struct mallinfo2 info = ::mallinfo2();
  return static_cast<double>(info.uordblks + info.hblkhd) / (1024.0 * 1024.0);
#else
  return std::numeric_limits<double>::quiet_NaN();
#endif
}

double rss_mb_now() {
  const auto bytes = resident_set_bytes();
  return bytes ? static_cast<double>(*bytes) / (1024.0 * 1024.0) : std::numeric_limits<double>::quiet_NaN();
}

/// Samples memory every `period_s` on its own thread until stopped.
class MemorySampler {
 public:
  MemorySampler(double period_s, Clock::time_point start, const std::atomic<std::size_t>& pushed,
                const std::atomic<std::size_t>& results)
      : period_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s))),
        start_(start),
        pushed_(pushed),
        results_(results),
        thread_([this] { loop(); }) {}
  ~MemorySampler() { (void)stop(); }
  MemorySampler(const MemorySampler&) = delete;
  MemorySampler& operator=(const MemorySampler&) = delete;

  /// Joins the thread and hands over every sample.
  std::vector<MemorySample> stop() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
    return std::move(samples_);
  }

 private:
  void sample_locked() {
    samples_.push_back({seconds_since(start_), pushed_.load(), results_.load(), rss_mb_now(), heap_in_use_mb_now()});
  }
  void loop() {
    std::unique_lock lock(mutex_);
    samples_.reserve(4096);  // grown before the run, so the samples themselves do not move the RSS
    sample_locked();
    // No sample at stop: the input has ended by then and the frame stream's read-ahead has drained,
    // which would read as a drop in memory that no steady state has.
    while (!cv_.wait_for(lock, period_, [this] { return stop_; })) sample_locked();
  }

  Clock::duration period_;
  Clock::time_point start_;
  const std::atomic<std::size_t>& pushed_;
  const std::atomic<std::size_t>& results_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::vector<MemorySample> samples_;
  std::thread thread_;  // last: starts once everything it reads exists
};

/// Collects one lap's poses at a time and measures each lap against its own ground truth.
class LapAccounting {
 public:
  LapAccounting(const io::LoopedDataset& dataset, Clock::time_point start, const LongRunOptions& options,
                std::vector<LapReport>& laps)
      : dataset_(dataset), start_(start), options_(options), laps_(laps) {
    estimate_.poses.reserve(dataset.frames_per_lap());
    ground_truth_.poses.reserve(dataset.frames_per_lap() * 4);
  }

  void add(const odometry::FrameResult& result) {
    const std::size_t lap = dataset_.lap_of(result.t_ns);
    if (lap != current_.lap) finish_lap();
    current_.lap = lap;
    ++current_.frames;
    if (result.status != odometry::FrameStatus::Processed && result.status != odometry::FrameStatus::FrontendOnly)
      ++current_.dropped;
    current_.max_tracked_points =
        std::max(current_.max_tracked_points,
                 std::accumulate(result.tracked_points.begin(), result.tracked_points.end(), std::size_t{0}));
    if (result.pose) {
      ++current_.poses;
      estimate_.poses.push_back({result.t_ns, result.pose->T_world_imu});
      current_.last_position_m = result.pose->T_world_imu.translation();
    }
  }

  /// `rss_mb`: the memory to report for the lap, when it was taken before the lap's last results.
  void finish_lap(std::optional<double> rss_mb = std::nullopt) {
    if (current_.frames == 0) return;
    current_.ate_rmse_m = lap_ate_m(current_.lap);
    current_.elapsed_s = seconds_since(start_);
    current_.rss_mb = rss_mb ? *rss_mb : rss_mb_now();
    laps_.push_back(current_);
    if (options_.on_lap) options_.on_lap(current_);
    current_ = LapReport{};
    estimate_.poses.clear();  // keeps its capacity: the next lap reuses the memory
  }

 private:
  double lap_ate_m(std::size_t lap) {
    const int64_t begin_ns =
        dataset_.frame_timestamps_ns().front() + static_cast<int64_t>(lap) * dataset_.lap_period_ns();
    const int64_t end_ns = begin_ns + dataset_.lap_period_ns();
    ground_truth_.poses.clear();
    const auto& gt = dataset_.ground_truth();
    auto it = std::lower_bound(gt.begin(), gt.end(), begin_ns,
                               [](const io::GroundTruthPose& p, int64_t t_ns) { return p.t_ns < t_ns; });
    for (; it != gt.end() && it->t_ns < end_ns; ++it) ground_truth_.poses.push_back({it->t_ns, it->T_world_imu});
    try {
      return eval::evaluate_trajectory(estimate_, ground_truth_).ate.rmse;
    } catch (const Error&) {
      return std::numeric_limits<double>::quiet_NaN();  // fewer than 2 poses with ground truth
    }
  }

  const io::LoopedDataset& dataset_;
  Clock::time_point start_;
  const LongRunOptions& options_;
  std::vector<LapReport>& laps_;
  LapReport current_;
  io::Trajectory estimate_;
  io::Trajectory ground_truth_;
};

}  // namespace

namespace {

/// Least-squares slope of y over x for the samples taken at or after `after_s` with finite y.
template <typename X, typename Y>
double slope_of(const std::vector<MemorySample>& samples, double after_s, X x_of, Y y_of) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const MemorySample& s : samples) {
    const double y = y_of(s);
    if (s.elapsed_s < after_s || !std::isfinite(y)) continue;
    const double x = x_of(s);
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double denominator = n * sxx - sx * sx;
  if (n < 2 || denominator <= 0) return std::numeric_limits<double>::quiet_NaN();
  return (n * sxy - sx * sy) / denominator;
}

}  // namespace

double LongRunReport::rss_slope_mb_per_hour(double after_s) const {
  return slope_of(
      samples, after_s, [](const MemorySample& s) { return s.elapsed_s / 3600.0; },
      [](const MemorySample& s) { return s.rss_mb; });
}

double LongRunReport::slope_bytes_per_frame(double after_s, bool heap) const {
  return slope_of(
      samples, after_s, [](const MemorySample& s) { return static_cast<double>(s.frames_pushed); },
      [&](const MemorySample& s) { return (heap ? s.heap_in_use_mb : s.rss_mb) * 1024.0 * 1024.0; });
}

LongRunReport run_long(const io::LoopedDataset& dataset, odometry::Odometry& odometry, const LongRunOptions& options) {
  LongRunReport report;
  report.laps.reserve(dataset.laps());
  const Clock::time_point start = Clock::now();
  std::atomic<std::size_t> pushed{0};
  std::atomic<std::size_t> results{0};
  LapAccounting accounting(dataset, start, options, report.laps);
  const auto collect = [&] {
    for (const odometry::FrameResult& result : odometry.take_results()) {
      accounting.add(result);
      ++results;
    }
  };
  {
    MemorySampler sampler(options.sample_period_s, start, pushed, results);
    const std::vector<ImuSample>& imu = dataset.imu();
    std::size_t next_imu = 0;
    io::FrameStream stream(dataset);
    while (auto frames = stream.next()) {
      // The IMU up to and including the first sample at or after the frame, as `vkvio run` feeds it.
      while (next_imu < imu.size() && (next_imu == 0 || imu[next_imu - 1].t_ns < frames->t_ns)) {
        odometry.push_imu(imu[next_imu++]);
      }
      odometry.push_frame_set(std::move(*frames));
      ++pushed;
      collect();
      report.max_in_flight = std::max(report.max_in_flight, pushed.load() - results.load());
    }
    while (next_imu < imu.size()) odometry.push_imu(imu[next_imu++]);
    // Sampling ends with the input: once finish() has joined the threads and freed their memory,
    // the RSS says nothing about the run any more. (The last lap's RSS, taken here, is lowered by
    // the drained read-ahead; compare laps before it.)
    report.samples = sampler.stop();
    const double rss_at_end_mb = rss_mb_now();
    odometry.finish();
    collect();
    accounting.finish_lap(rss_at_end_mb);
    report.wall_s = seconds_since(start);
  }
  return report;
}

}  // namespace vkvio::pipeline
