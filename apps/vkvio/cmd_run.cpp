// SPDX-License-Identifier: BSD-3-Clause
// `vkvio run DATASET --calib C --out DIR`: the whole VIO on a recorded dataset, written as a run
// directory (trajectory, per-frame timing, summary with ATE/RTE; docs/file_formats.md).
#include <fmt/core.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "pipeline_run.hpp"
#include "vkvio/backend/backend_config_json.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/core/version.hpp"
#include "vkvio/eval/run_files.hpp"
#include "vkvio/eval/trajectory_metrics.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/io/frame_stream.hpp"
#include "vkvio/io/trajectory_io.hpp"
#include "vkvio/odometry/odometry.hpp"
#include "vkvio/odometry/playback.hpp"
#include "vkvio/odometry/run_input_checks.hpp"
#include "vkvio/odometry/run_progress.hpp"

namespace vkvio::app {
namespace {

namespace fs = std::filesystem;

struct RunArgs {
  std::string dataset;
  std::string calib;
  std::string config;
  std::string preset = "default";
  std::string frontend = "cpu";
  std::string device;
  bool sync = false;
  bool force = false;
  std::size_t max_frames = std::numeric_limits<std::size_t>::max();
  std::string out;
  int threads = 0;
  odometry::PlaybackOptions playback;
};

/// "V1_01_easy/mav0" → "V1_01_easy"; otherwise the folder's own name.
std::string dataset_name(const fs::path& root) {
  fs::path p = fs::absolute(root).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  if (p.filename() == "mav0") p = p.parent_path();
  return p.filename().string();
}

void run(const RunArgs& args) {
  if (args.preset != "default" && args.preset != "lite") {
    throw make_error("--preset {}: expected default or lite", args.preset);
  }
  const camera::Calibration calib = io::load_calibration(args.calib);
  frontend::FrontendConfig fe_config;
  backend::BackendConfig be_config;
  if (!args.config.empty()) {
    fe_config = frontend::load_frontend_config(args.config);
    be_config = backend::load_backend_config(args.config);
  }
  if (args.preset == "lite") {
    frontend::apply_lite_preset(fe_config);
    backend::apply_lite_preset(be_config);
  }
  if (args.threads > 0) fe_config.num_threads = args.threads;
  fe_config.validate();
  be_config.validate();

  const auto dataset = io::open_dataset(args.dataset);
  const io::DatasetInfo& info = dataset->info();
  const odometry::RunInputs inputs = odometry::require_run_inputs(
      *dataset, calib, fe_config, &be_config, odometry::run_input_options(args.calib, args.config, args.force));
  if (dataset->imu().empty()) {
    throw make_error("{}: the dataset has no IMU, and visual-inertial odometry needs one", args.dataset);
  }
  if (info.num_cameras != calib.num_cameras()) {
    throw make_error("{}: the dataset has {} cameras but the calibration {} has {}", args.dataset, info.num_cameras,
                     args.calib, calib.num_cameras());
  }

  std::string device;
  auto fe = make_app_frontend(args.frontend, args.device, fe_config, calib, device);
  const std::string frontend_name = fe->name();

  odometry::RunProgress progress(std::min(args.max_frames, info.num_frames), stderr, isatty(STDERR_FILENO) != 0);
  std::mutex print_mutex;  // warnings come from the pipeline threads too
  std::size_t num_warnings = 0;
  odometry::OdometryConfig od_config = odometry::OdometryConfig::from(fe_config, be_config);
  od_config.synchronous = args.sync;
  od_config.imu_source = info.imu_path.string();
  odometry::configure_for_playback(od_config, args.playback);
  od_config.on_warning = [&](const std::string& line) {
    std::lock_guard lock(print_mutex);
    progress.clear();
    fmt::print(stderr, "warning: {}\n", line);
    ++num_warnings;
  };
  use_backend_depth_guess(od_config);
  odometry::Odometry odo(od_config, std::move(fe), calib);

  const fs::path out = args.out;
  fs::create_directories(out);

  io::FrameStreamOptions stream_options;
  stream_options.max_frames = args.max_frames;
  inputs.restrict(stream_options);
  io::FrameStream stream(*dataset, stream_options);
  std::vector<odometry::FrameResult> results;
  odometry::PlaybackClock clock(args.playback.realtime_speed);
  const auto started = std::chrono::steady_clock::now();
  const auto collect = [&] {
    const std::size_t before = results.size();
    for (auto& r : odo.take_results()) results.push_back(std::move(r));
    std::lock_guard lock(print_mutex);
    for (std::size_t i = before; i < results.size(); ++i) progress.record(results[i]);
    progress.show();
  };
  feed_dataset(*dataset, stream, odo, collect, &clock);
  collect();
  const double wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  progress.done();

  std::vector<io::StampedPose> poses;
  std::vector<eval::FrameRecord> records;
  nlohmann::json status_counts = nlohmann::json::object();
  for (const auto& r : results) {
    status_counts[odometry::frame_status_name(r.status)] = status_counts.value(odometry::frame_status_name(r.status), 0) + 1;
    if (r.pose) poses.push_back({r.t_ns, r.pose->T_world_imu});
    if (was_tracked(r)) records.push_back(to_record(r));
  }
  io::write_trajectory(out / "trajectory.txt", poses, io::TrajectoryFormat::Tum);
  io::write_trajectory(out / "trajectory.csv", poses, io::TrajectoryFormat::Euroc);
  eval::write_frames_csv(out / "frames.csv", records);

  eval::RunSummary summary;
  summary.dataset = dataset_name(args.dataset);
  summary.frontend = frontend_name;
  summary.preset = args.preset;
  summary.device = device;
  for (const auto& res : calib.resolution) summary.pixels_per_frame += static_cast<int64_t>(res.x()) * res.y();
  summary.timing = eval::summarize_timing(records, wall_time_s);
  if (!dataset->ground_truth().empty()) {
    std::vector<io::StampedPose> gt;
    for (const auto& g : dataset->ground_truth()) gt.push_back({g.t_ns, g.T_world_imu});
    io::write_trajectory(out / "groundtruth.csv", gt, io::TrajectoryFormat::Euroc);
    io::Trajectory estimate{poses, io::TrajectoryTimeBase::Nanoseconds};
    io::Trajectory ground_truth{gt, io::TrajectoryTimeBase::Nanoseconds};
    try {
      const eval::TrajectoryEvaluation evaluation = eval::evaluate_trajectory(estimate, ground_truth);
      summary.ate_rmse_m = evaluation.ate.rmse;
      if (evaluation.rte.count > 0) summary.rte_rmse_m = evaluation.rte.rmse;
      summary.accuracy = eval::to_json(evaluation);
    } catch (const Error& e) {
      fmt::print(stderr, "warning: no ATE/RTE: {}\n", e.what());
      ++num_warnings;
    }
  }
  summary.extra = {{"vkvio_version", std::string(version())},
                   {"calibration", args.calib},
                   {"config", args.config},
                   {"synchronous", args.sync},
                   {"frames_pushed", results.size()},
                   {"poses", poses.size()},
                   {"frame_status", status_counts},
                   {"imu_samples_rejected", odo.num_rejected_imu_samples()},
                   {"cameras", per_camera_counts(results, calib.num_cameras())},
                   {"warnings", num_warnings},
                   {"timing_definition", odometry::timing_definition(od_config, args.playback)},
                   {"frames_released_late", clock.late_frames()}};
  eval::write_run_summary(out / "summary.json", summary);

  fmt::print("{}", odometry::format_timing_summary(summary.dataset, results.size(), poses.size(), summary.timing,
                                                  od_config, args.playback));
  if (summary.ate_rmse_m) {
    fmt::print("ATE {:.4f} m (SE(3)-aligned RMSE){}\n", *summary.ate_rmse_m,
               summary.rte_rmse_m ? fmt::format(", RTE {:.4f} m (delta 6 frames)", *summary.rte_rmse_m) : "");
  }
  fmt::print("wrote {}\n", out.string());
}

}  // namespace

void register_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "Run visual-inertial odometry on a dataset and write a run directory");
  cmd->add_option("dataset", args->dataset, "dataset folder (EuRoC/ASL, TUM-VI or MSD layout)")->required();
  cmd->add_option("--calib", args->calib, "calibration (Basalt JSON, EuRoC sensor.yaml, ...)")->required();
  cmd->add_option("--config", args->config, "Basalt config JSON (config.optical_flow_* and config.vio_* keys)");
  cmd->add_option("--preset", args->preset, "default or lite (FAST min threshold 20, 82 px cells, 3 iterations, 6 keyframes)")
      ->capture_default_str();
  cmd->add_option("--frontend", args->frontend, "cpu or vulkan")->capture_default_str();
  cmd->add_option("--device", args->device, "Vulkan device: index or part of its name (default: the best one)");
  cmd->add_flag("--sync", args->sync, "frontend and backend on one thread: the same output bit for bit on every run");
  cmd->add_option("--max-frames", args->max_frames, "stop after this many frames");
  cmd->add_flag("--force", args->force, odometry::force_help());
  cmd->add_option("--realtime", args->playback.realtime_speed,
                  "release frames at their timestamps, SPEED times the recorded rate (E2E = live latency); 0 = as fast as possible")
      ->capture_default_str();
  cmd->add_option("--in-flight", args->playback.max_frames_in_flight,
                  "as fast as possible, threaded: frames between entering the pipeline and their pose (0 = no limit; "
                  "E2E then includes queue waits)")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "frontend threads (0 = all cores)")->capture_default_str();
  cmd->add_option("--out", args->out, "run directory to write (trajectory.txt/.csv, frames.csv, summary.json)")->required();
  cmd->callback([args] { run(*args); });
}

}  // namespace vkvio::app
