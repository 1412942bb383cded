// SPDX-License-Identifier: BSD-3-Clause
// A long run: a recording played N times in a row (io::LoopedDataset) through the whole pipeline
// (CPU frontend + backend, threaded, as fast as possible with 2 frames in flight, as `vkvio run`),
// with resident memory sampled every few seconds and the ATE of every lap. Reports the RSS slope
// after warm-up (MiB/hour), the most frames ever in flight, and the spread of the per-lap ATE;
// writes memory.csv and laps.csv. Reports only; never asserts. Figures: BENCHMARKS.md.
#include <fmt/format.h>
#include <fmt/os.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <vector>

#include "vkvio/backend/backend_config_json.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/frontend/frontend_factory.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/io/dataset_checks.hpp"
#include "vkvio/pipeline/long_run.hpp"
#include "vkvio/pipeline/playback.hpp"

namespace {

namespace fs = std::filesystem;
using namespace vkvio;

double median_of(std::vector<double> values) {
  if (values.empty()) return std::nan("");
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2), values.end());
  return values[values.size() / 2];
}

int run(int argc, char** argv) {
  CLI::App app{"long run: a looped recording through the pipeline with memory sampled"};
  fs::path dataset_path, calib_path, config_path, out_dir = "long_run";
  std::size_t laps = 3;
  double sample_s = 5.0;
  std::size_t warmup_laps = 2;
  app.add_option("dataset", dataset_path, "dataset folder (EuRoC/ASL layout)")->required();
  app.add_option("--calib", calib_path, "calibration")->required();
  app.add_option("--config", config_path, "Basalt config JSON");
  app.add_option("--laps", laps, "times the recording is played")->capture_default_str();
  app.add_option("--sample-s", sample_s, "seconds between memory samples")->capture_default_str();
  app.add_option("--warmup-laps", warmup_laps, "laps left out of the RSS slope")->capture_default_str();
  app.add_option("--out", out_dir, "folder for memory.csv and laps.csv")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  const camera::Calibration calib = io::load_calibration(calib_path);
  frontend::FrontendConfig fe_config;
  backend::BackendConfig be_config;
  if (!config_path.empty()) {
    fe_config = frontend::load_frontend_config(config_path);
    be_config = backend::load_backend_config(config_path);
  }
  const io::LoopedDataset dataset(io::open_dataset(dataset_path), laps);
  io::check_against_calibration(dataset, calib);

  odometry::OdometryConfig config = odometry::OdometryConfig::from(fe_config, be_config);
  config.imu_source = dataset.info().imu_path.string();
  pipeline::configure_for_playback(config, pipeline::PlaybackOptions{});
  std::atomic<std::size_t> warnings{0};
  config.on_warning = [&](const std::string& line) {
    if (warnings++ < 10) fmt::print(stderr, "warning: {}\n", line);
  };
  const std::unique_ptr<odometry::Odometry> pipeline = odometry::make_odometry(config, fe_config, calib, "cpu");
  odometry::Odometry& odometry = *pipeline;

  fmt::print("{} laps of {} frames ({:.2f} s each, {:.1f} min of input), memory every {} s\n", laps,
             dataset.frames_per_lap(), static_cast<double>(dataset.lap_period_ns()) * 1e-9,
             static_cast<double>(dataset.lap_period_ns()) * 1e-9 * static_cast<double>(laps) / 60.0, sample_s);
  pipeline::LongRunOptions options;
  options.sample_period_s = sample_s;
  options.on_lap = [&](const pipeline::LapReport& lap) {
    if (lap.lap % 25 == 0 || lap.lap + 1 == laps) {
      fmt::print("lap {:4d}  {:7.1f} s  RSS {:7.1f} MiB  ATE {:.4f} m  poses {}/{}  points {}\n", lap.lap,
                 lap.elapsed_s, lap.rss_mb, lap.ate_rmse_m, lap.poses, lap.frames, lap.max_tracked_points);
      std::fflush(stdout);
    }
  };
  const pipeline::LongRunReport report = pipeline::run_long(dataset, odometry, options);

  fs::create_directories(out_dir);
  {
    auto memory = fmt::output_file((out_dir / "memory.csv").string());
    memory.print("elapsed_s,frames_pushed,results,rss_mib,heap_in_use_mib\n");
    for (const auto& s : report.samples) {
      memory.print("{:.3f},{},{},{:.3f},{:.3f}\n", s.elapsed_s, s.frames_pushed, s.results, s.rss_mb, s.heap_in_use_mb);
    }
    auto lap_file = fmt::output_file((out_dir / "laps.csv").string());
    lap_file.print(
        "lap,frames,poses,dropped,ate_rmse_m,last_x_m,last_y_m,last_z_m,elapsed_s,rss_mib,max_tracked_points\n");
    for (const auto& l : report.laps) {
      lap_file.print("{},{},{},{},{:.6f},{:.6f},{:.6f},{:.6f},{:.3f},{:.3f},{}\n", l.lap, l.frames, l.poses, l.dropped,
                     l.ate_rmse_m, l.last_position_m.x(), l.last_position_m.y(), l.last_position_m.z(), l.elapsed_s,
                     l.rss_mb, l.max_tracked_points);
    }
  }

  // Warm-up: until the warm-up laps are done (window full, allocator pools grown).
  const double warmup_s = report.laps.size() > warmup_laps ? report.laps[warmup_laps - 1].elapsed_s : 0.0;
  std::vector<double> ate;
  std::size_t dropped = 0, poses = 0, frames = 0;
  for (const auto& l : report.laps) {
    if (l.lap >= warmup_laps && std::isfinite(l.ate_rmse_m)) ate.push_back(l.ate_rmse_m);
    dropped += l.dropped;
    poses += l.poses;
    frames += l.frames;
  }
  double rss_after_warmup = std::nan(""), rss_max = 0.0;
  for (const auto& s : report.samples) {
    if (s.elapsed_s >= warmup_s && std::isnan(rss_after_warmup)) rss_after_warmup = s.rss_mb;
    rss_max = std::max(rss_max, s.rss_mb);
  }
  const auto [ate_min, ate_max] =
      ate.empty() ? std::pair(std::nan(""), std::nan(""))
                  : std::pair(*std::min_element(ate.begin(), ate.end()), *std::max_element(ate.begin(), ate.end()));
  fmt::print("\nwall {:.1f} s for {} frames ({:.1f} fps), {} poses, {} dropped, {} warnings\n", report.wall_s, frames,
             static_cast<double>(frames) / report.wall_s, poses, dropped, warnings.load());
  fmt::print("RSS after warm-up ({} laps, {:.0f} s) {:.1f} MiB, at the end {:.1f} MiB, max {:.1f} MiB\n", warmup_laps,
             warmup_s, rss_after_warmup, report.samples.empty() ? std::nan("") : report.samples.back().rss_mb, rss_max);
  fmt::print("RSS slope after warm-up: {:.2f} MiB/hour ({} samples)\n", report.rss_slope_mb_per_hour(warmup_s),
             report.samples.size());
  fmt::print("slope after warm-up against frames: RSS {:.0f} B/frame, heap in use {:.0f} B/frame\n",
             report.slope_bytes_per_frame(warmup_s, false), report.slope_bytes_per_frame(warmup_s, true));
  fmt::print("frames in flight: at most {}\n", report.max_in_flight);
  if (report.laps.size() > warmup_laps) {
    std::size_t points_max = 0;
    for (std::size_t i = warmup_laps; i < report.laps.size(); ++i) {
      points_max = std::max(points_max, report.laps[i].max_tracked_points);
    }
    fmt::print("tracked points (all cameras, most in a frame): lap {} {}, last lap {}, max after warm-up {}\n",
               warmup_laps, report.laps[warmup_laps].max_tracked_points, report.laps.back().max_tracked_points,
               points_max);
  }
  fmt::print("ATE per lap after warm-up: min {:.5f} m, median {:.5f} m, max {:.5f} m ({} laps)\n", ate_min,
             median_of(ate), ate_max, ate.size());
  if (!report.laps.empty()) {
    const auto& first = report.laps.front().last_position_m;
    const auto& last = report.laps.back().last_position_m;
    fmt::print("last position lap 0 ({:.4f}, {:.4f}, {:.4f}) m, last lap ({:.4f}, {:.4f}, {:.4f}) m\n", first.x(),
               first.y(), first.z(), last.x(), last.y(), last.z());
  }
  fmt::print("wrote {} and {}\n", (out_dir / "memory.csv").string(), (out_dir / "laps.csv").string());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "long_run_bench: {}\n", e.what());
    return 1;
  }
}
