// SPDX-License-Identifier: BSD-3-Clause
// `vkvio run DATASET --calib C --out DIR`: the whole VIO on a recorded dataset, written as a run
// directory (trajectory, per-frame timing, summary with ATE/RTE; docs/file_formats.md). The run
// itself is vkvio/pipeline; this is its command line. Exit status: 0 done; 1 error; 2 the run
// finished but vision contributed nothing for too long (unless --allow-degraded); 130/143/129
// stopped by SIGINT/SIGTERM/SIGHUP (the frames so far are written, summary.json says
// "interrupted": true).
#include <fmt/core.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "bag_cli.hpp"
#include "commands.hpp"
#include "stop_signals.hpp"
#include "view_cli.hpp"
#include "vkvio/backend/backend_config_json.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/pipeline/playback.hpp"
#include "vkvio/pipeline/run_input_checks.hpp"
#include "vkvio/pipeline/run_output.hpp"
#include "vkvio/pipeline/run_progress.hpp"
#include "vkvio/pipeline/run_session.hpp"
#include "vkvio/viewer/live_view.hpp"
#include "vkvio/viewer/run_mcap_export.hpp"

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
  bool gpu_keep_warm = false;
  bool sync = false;
  bool wait_for_prediction = false;
  std::size_t decode_threads = 0;
  bool force = false;
  std::size_t max_frames = std::numeric_limits<std::size_t>::max();
  std::string out;
  int threads = 0;
  double watchdog_s = 60.0;
  bool overwrite = false;
  bool allow_degraded = false;
  pipeline::PlaybackOptions playback;
  BagCliOptions bag;
  std::vector<std::string> export_to;  ///< --export FORMAT FILE
  bool covariance = false;
  bool view_requested = false;
  std::vector<std::string> view;  ///< --view [PORT] (empty: the default port)
  std::string view_host = "127.0.0.1";
  double view_linger_s = 0.0;
};

/// --view [PORT]: started before the run, so that a port in use fails before any work.
std::unique_ptr<viewer::LiveView> make_live_view(const RunArgs& args, const camera::Calibration& calib,
                                                 const io::DatasetReader& dataset) {
  if (!args.view_requested) return nullptr;
  if (!(args.view_linger_s >= 0.0) || args.view_linger_s > 1e6) {
    throw make_error("--view-linger {}: expected seconds >= 0", args.view_linger_s);
  }
  viewer::LiveViewOptions options;
  options.transport.host = args.view_host;
  options.transport.port = parse_port("--view", args.view.empty() ? "" : args.view.front());
  options.transport.web_root = viewer::default_web_root();
  auto view = std::make_unique<viewer::LiveView>(calib, dataset.ground_truth(), options);
  view->start();
  fmt::print(stderr, "viewer: {} (Foxglove Studio: ws://{}:{})\n", view->url(), args.view_host, view->port());
  return view;
}

/// --export mcap FILE: opened before the run, so that a bad path fails before any work.
std::unique_ptr<viewer::RunMcapExporter> make_exporter(const RunArgs& args, const camera::Calibration& calib) {
  if (args.export_to.empty()) return nullptr;
  if (args.export_to.size() != 2 || args.export_to[0] != "mcap") {
    throw make_error("--export {}: expected --export mcap FILE", fmt::join(args.export_to, " "));
  }
  if (fs::exists(args.export_to[1]) && !args.overwrite) {
    throw make_error("--export: {} already exists (--overwrite replaces it)", args.export_to[1]);
  }
  return std::make_unique<viewer::RunMcapExporter>(args.export_to[1], calib);
}

pipeline::RunOptions run_options(const RunArgs& args) {
  if (args.preset != "default" && args.preset != "lite") {
    throw make_error("--preset {}: expected default or lite", args.preset);
  }
  if (args.threads < 0) throw make_error("--threads {}: expected a thread count >= 0 (0 = all cores)", args.threads);
  if (args.max_frames == 0)
    throw make_error("--max-frames 0: expected a frame count >= 1 (leave it out for every frame)");
  if (!(args.playback.realtime_speed >= 0.0) || !std::isfinite(args.playback.realtime_speed)) {
    throw make_error("--realtime {}: expected 0 (as fast as possible) or a speed factor > 0",
                     args.playback.realtime_speed);
  }
  pipeline::RunOptions options;
  options.frontend = args.frontend;
  options.device = args.device;
  pipeline::load_configs(options, args.config, args.preset == "lite");
  if (args.gpu_keep_warm) options.frontend_config.vulkan_keep_warm = true;
  if (args.threads > 0) options.frontend_config.num_threads = args.threads;
  options.synchronous = args.sync;
  options.wait_for_prediction = args.wait_for_prediction;
  options.decode_threads = args.decode_threads;
  options.playback = args.playback;
  options.max_frames = args.max_frames;
  if (!(args.watchdog_s >= 0.0) || args.watchdog_s > 1e6) {
    throw make_error("--watchdog {}: expected seconds >= 0 (0 = off)", args.watchdog_s);
  }
  options.watchdog_timeout = std::chrono::milliseconds(static_cast<int64_t>(args.watchdog_s * 1000.0));
  return options;
}

void run(const RunArgs& args) {
  pipeline::RunOptions options = run_options(args);
  const camera::Calibration calib = io::load_calibration(args.calib);
  const auto dataset = io::open_dataset(args.dataset, io::DatasetFormat::Auto, args.bag.to_bag_options());
  const pipeline::RunInputs inputs =
      pipeline::require_run_inputs(*dataset, calib, options.frontend_config, &options.backend_config,
                                   pipeline::run_input_options(args.calib, args.config, args.force));
  pipeline::run_only_covered_frames(options, inputs);
  const std::unique_ptr<viewer::RunMcapExporter> exporter = make_exporter(args, calib);
  const std::unique_ptr<viewer::LiveView> view = make_live_view(args, calib, *dataset);
  options.backend_config.report_landmarks = exporter != nullptr || view != nullptr;
  options.backend_config.compute_covariance = args.covariance;
  const fs::path out = args.out;
  // Before any frame: a bad --out fails at once; the folder stays locked until the run is written.
  io::OutputFolder out_folder = pipeline::prepare_run_directory(out, args.overwrite);
  for (const std::string& line : out_folder.warnings()) fmt::print(stderr, "warning: {}\n", line);

  pipeline::RunProgress progress(std::min(options.max_frames, dataset->info().num_frames), stderr,
                                 isatty(STDERR_FILENO) != 0);
  std::mutex print_mutex;  // warnings come from the pipeline threads too
  pipeline::RunCallbacks callbacks;
  callbacks.on_warning = [&](const std::string& line) {
    std::lock_guard lock(print_mutex);
    progress.clear();
    fmt::print(stderr, "warning: {}\n", line);
  };
  callbacks.on_result = [&](const odometry::FrameResult& r) {
    std::lock_guard lock(print_mutex);
    progress.record(r);
    progress.show();
  };
  const StopSignals signals;
  callbacks.stop = signals.flag();
  if (view) view->attach(callbacks);
  const pipeline::RunResult result = pipeline::run_dataset(*dataset, calib, options, callbacks);
  progress.done();

  pipeline::RunDescription description;
  description.dataset_name = pipeline::dataset_name_of(args.dataset);
  description.preset = args.preset;
  description.extra = {{"calibration", args.calib}, {"config", args.config}};
  const eval::RunSummary summary = pipeline::write_run_directory(out_folder, result, *dataset, calib, description);
  if (summary.accuracy.is_object() && summary.accuracy.contains("error")) {
    fmt::print(stderr, "warning: no ATE/RTE: {}\n", summary.accuracy["error"].get<std::string>());
  }

  fmt::print("{}", pipeline::format_timing_summary(summary.dataset, result.frames.size(),
                                                   summary.extra["poses"].get<std::size_t>(), summary.timing,
                                                   result.odometry_config, result.playback));
  if (summary.ate_rmse_m) {
    fmt::print("ATE {:.4f} m (SE(3)-aligned RMSE){}\n", *summary.ate_rmse_m,
               summary.rte_rmse_m ? fmt::format(", RTE {:.4f} m (delta 6 frames)", *summary.rte_rmse_m) : "");
  }
  std::string dropped;
  std::size_t num_dropped = 0;
  for (const auto& [reason, n] : result.dropped_frames()) {
    if (n == 0) continue;
    dropped += fmt::format("{}{} {}", dropped.empty() ? "" : ", ", reason, n);
    num_dropped += n;
  }
  if (num_dropped > 0) fmt::print(stderr, "warning: {} frames dropped ({})\n", num_dropped, dropped);
  fmt::print("{}\n", pipeline::format_health_line(result.health));
  fmt::print("wrote {}{}\n", out.string(), result.interrupted ? " (interrupted: the frames so far)" : "");
  if (exporter) {
    viewer::export_run(*exporter, result.frames, *dataset);
    fmt::print("wrote {} ({} messages)\n", args.export_to[1], exporter->message_count());
  }

  if (view) {
    if (args.view_linger_s > 0 && !signals.stop_requested()) {
      fmt::print(stderr, "viewer: serving the final state for {} s at {} (Ctrl-C ends)\n", args.view_linger_s,
                 view->url());
      view->linger(std::chrono::duration<double>(args.view_linger_s), signals.flag());
    }
    view->stop();
    if (view->dropped() > 0) fmt::print(stderr, "viewer: {} view messages dropped to keep pace\n", view->dropped());
  }

  if (result.interrupted) {
    signals.exit_interrupted(fmt::format("{} of {} frames", result.frames.size(), result.frames_expected));
  }
  if (result.health.vision_failed) {
    if (!args.allow_degraded) {
      fmt::print(stderr, "error: {} (--allow-degraded accepts such a run)\n", result.health.failure);
      throw ExitStatus{2};
    }
    fmt::print(stderr,
               "warning: ******** {} ******** the run is accepted only because of --allow-degraded: do not trust this "
               "trajectory where vision was lost\n",
               result.health.failure);
  }
}

}  // namespace

void register_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "Run visual-inertial odometry on a dataset and write a run directory");
  cmd->add_option("dataset", args->dataset,
                  "dataset folder (EuRoC/ASL, TUM-VI, MSD, KITTI) or ROS bag (.bag file, ROS 2 folder)")
      ->required();
  cmd->add_option("--calib", args->calib, "calibration (Basalt JSON, EuRoC sensor.yaml, ...)")->required();
  cmd->add_option("--config", args->config, "Basalt config JSON (config.optical_flow_* and config.vio_* keys)");
  cmd->add_option("--preset", args->preset,
                  "default or lite (FAST min threshold 20, 82 px cells, 3 iterations, 6 keyframes)")
      ->capture_default_str();
  cmd->add_option("--frontend", args->frontend, "cpu or vulkan")->capture_default_str();
  cmd->add_option("--device", args->device, "Vulkan device: index or part of its name (default: the best one)");
  cmd->add_flag("--gpu-keep-warm", args->gpu_keep_warm,
                "Vulkan frontend: a tiny dispatch every 2 ms between frames keeps an idling GPU at its "
                "working clock (costs power; clocks are never changed; docs/vulkan_frontend.md)");
  cmd->add_flag("--sync", args->sync, "frontend and backend on one thread: the same output bit for bit on every run");
  cmd->add_flag("--prediction-wait", args->wait_for_prediction, pipeline::prediction_wait_help());
  cmd->add_option("--decode-threads", args->decode_threads, pipeline::decode_threads_help())->capture_default_str();
  cmd->add_option("--max-frames", args->max_frames, "stop after this many frames");
  cmd->add_flag("--force", args->force, pipeline::force_help());
  cmd->add_option("--realtime", args->playback.realtime_speed,
                  "release frames at their timestamps, SPEED times the recorded rate (E2E = live latency); 0 = as fast "
                  "as possible")
      ->capture_default_str();
  cmd->add_option("--in-flight", args->playback.max_frames_in_flight,
                  "as fast as possible, threaded: frames between entering the pipeline and their pose (0 = no limit; "
                  "E2E then includes queue waits)")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "frontend threads (0 = all cores)")->capture_default_str();
  cmd->add_option(
         "--watchdog", args->watchdog_s,
         "seconds without progress in the pipeline before the run stops with an error naming the stuck stage (0 = off)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "run directory to write (trajectory.txt/.csv, frames.csv, summary.json)")
      ->required();
  cmd->add_flag("--overwrite", args->overwrite, "replace the files of an earlier run in --out (default: refuse)");
  cmd->add_flag(
      "--allow-degraded", args->allow_degraded,
      "exit 0 (with a loud warning) when vision contributed nothing for more than 1 s or no frame got a pose");
  args->bag.add_to(cmd);
  cmd->add_option("--export", args->export_to,
                  "also write the run as FORMAT to FILE: mcap (ROS 2 odometry, tf, path, landmarks, cam0 with tracks, "
                  "timing; docs/mcap_export.md)")
      ->expected(2);
  cmd->add_flag("--covariance", args->covariance,
                "the backend computes the newest state's covariance every frame (Odometry messages, Python results; "
                "costs about one more linearisation per frame)");
  auto* view =
      cmd->add_option("--view", args->view,
                      "serve a live view of the run on PORT (default 8765): a web page at http://127.0.0.1:PORT/ "
                      "and the Foxglove WebSocket protocol (docs/viewer.md)")
          ->expected(0, 1);
  cmd->add_option("--view-host", args->view_host,
                  "address the viewer listens on (default loopback only; 0.0.0.0 lets other machines connect)");
  cmd->add_option("--view-linger", args->view_linger_s,
                  "with --view: keep serving the final state this many seconds after the run (Ctrl-C ends it)");
  cmd->callback([args, view] {
    args->view_requested = view->count() > 0;
    run(*args);
  });
}

}  // namespace vkvio::app
