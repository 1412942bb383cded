// SPDX-License-Identifier: BSD-3-Clause
// `vkvio bench DATASET... --calib C...`: each dataset with the CPU and then the Vulkan frontend (and
// optionally every frontend with the lite preset) in one process, one after the other; prints the paper's
// runtime table and writes a run directory per run plus bench.json. SIGINT/SIGTERM/SIGHUP end the
// run in hand with its frames so far (marked interrupted), skip the rest, write the table of what
// ran, note it in failed.txt and exit 128 + the signal.
#include <fmt/core.h>

#include <algorithm>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "bag_cli.hpp"
#include "bench_dask.hpp"
#include "commands.hpp"
#include "progress_line.hpp"
#include "run_tables.hpp"
#include "stop_signals.hpp"
#include "vkvio/backend/backend_config_json.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/eval/bench_table.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/frontend/frontend_factory.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/io/output_folder.hpp"
#include "vkvio/pipeline/run_input_checks.hpp"
#include "vkvio/pipeline/run_output.hpp"
#include "vkvio/pipeline/run_session.hpp"

namespace vkvio::app {
namespace {

struct BenchArgs {
  std::vector<std::string> datasets;
  std::vector<std::string> calibs;
  std::string config;
  bool lite = false;
  std::string out;
  std::vector<std::string> frontends{"cpu", "vulkan"};
  std::size_t max_frames = 0;
  bool threaded = false;
  bool wait_for_prediction = false;
  std::size_t decode_threads = 0;
  std::string device;
  bool gpu_keep_warm = false;
  bool force = false;
  bool frontend_steps = false;  ///< print the frontend's host steps after each run
  std::string dask;             ///< a Dask scheduler address, "local" or "local:N": the runs as Dask tasks
  BagCliOptions bag;
};

struct BenchCase {
  std::string frontend;
  bool lite = false;
};

/// One dataset through the whole pipeline (vkvio/pipeline), frames decoded ahead on a background thread.
eval::RunSummary run_case(const BenchArgs& args, const io::DatasetReader& dataset, const camera::Calibration& calib,
                          const std::string& dataset_name, const BenchCase& c, const std::filesystem::path& run_dir,
                          const pipeline::RunInputs& inputs, const StopSignals& signals) {
  pipeline::RunOptions options;
  options.frontend = c.frontend;
  // --device picks the GPU of the GPU frontends' runs; the CPU baseline's runs beside them take none.
  if (c.frontend != "cpu") options.device = args.device;
  pipeline::load_configs(options, args.config, c.lite);
  if (args.gpu_keep_warm) options.frontend_config.vulkan_keep_warm = true;
  // Synchronous by default: the paper's Table III has E2E = FE + BE and FPS = 1000 / E2E, i.e.
  // per-frame processing time. Threaded, E2E is the latency from entering the pipeline with at
  // most 2 frames in it (pipeline/playback.hpp), a different quantity.
  options.synchronous = !args.threaded;
  options.wait_for_prediction = args.wait_for_prediction;
  options.decode_threads = args.decode_threads;
  if (args.max_frames > 0) options.max_frames = args.max_frames;
  pipeline::run_only_covered_frames(options, inputs);
  // A bench re-run replaces its own run directories.
  io::OutputFolder run_folder = pipeline::prepare_run_directory(run_dir, /*overwrite=*/true);
  for (const std::string& line : run_folder.warnings()) fmt::print(stderr, "warning: {}\n", line);

  std::size_t done = 0;
  const std::size_t total = std::min(options.max_frames, dataset.info().num_frames);
  ProgressLine progress(stderr, 200);
  pipeline::RunCallbacks callbacks;
  callbacks.on_result = [&](const odometry::FrameResult&) {
    ++done;
    progress.show(done, total,
                  fmt::format("  {} {}{}: {}/{} frames", dataset_name, c.frontend, c.lite ? " lite" : "", done, total));
  };
  callbacks.stop = signals.flag();  // a signal ends this run with the frames so far, marked
  const pipeline::RunResult result = pipeline::run_dataset(dataset, calib, options, callbacks);
  progress.done();
  if (args.frontend_steps && !result.frontend_host_steps_ms.empty()) {
    std::string steps;
    for (const auto& [name, ms] : result.frontend_host_steps_ms) steps += fmt::format(" {} {:.4f}", name, ms);
    fmt::print("  {} {}{}: frontend host steps, mean ms per frame:{}\n", dataset_name, c.frontend,
               c.lite ? " lite" : "", steps);
  }

  pipeline::RunDescription description;
  description.dataset_name = dataset_name;
  description.preset = c.lite ? "lite" : "default";
  description.extra = {{"config", args.config},
                       {"threaded", args.threaded},
                       {"prediction_wait", args.threaded && args.wait_for_prediction}};
  return pipeline::write_run_directory(run_folder, result, dataset, calib, description);
}

void run_bench(const BenchArgs& args) {
  if (args.calibs.size() != 1 && args.calibs.size() != args.datasets.size()) {
    throw make_error("--calib: give one calibration for all datasets or one per dataset ({} datasets, {} calibrations)",
                     args.datasets.size(), args.calibs.size());
  }
  const auto available = frontend::frontend_kinds();
  std::vector<BenchCase> cases;
  for (const std::string& kind : args.frontends) {
    if (std::find(available.begin(), available.end(), kind) == available.end()) {
      fmt::print(stderr, "warning: frontend '{}' is not in this build; its runs are skipped\n", kind);
      continue;
    }
    cases.push_back({kind, false});
  }
  if (args.lite) {
    // The lite preset (a small computer's configuration) with every frontend asked for: with the CPU
    // frontend it is the stand-in for a computer without a usable GPU.
    const std::size_t plain = cases.size();
    for (std::size_t i = 0; i < plain; ++i) cases.push_back({cases[i].frontend, true});
  }
  if (cases.empty())
    throw make_error("no frontend to run (asked for {}; this build has none of them)", args.frontends.size());

  // The bench folder is locked for the whole bench (each run folder in it too, by its run).
  io::OutputFolder bench_folder(args.out, "vkvio bench");
  for (const std::filesystem::path& stale :
       bench_folder.remove_stale_temporaries({"bench.json", "table.txt", "cameras.txt", "failed.txt"})) {
    fmt::print(stderr, "warning: {}: removed a temporary left by a vkvio that was stopped while writing\n",
               stale.string());
  }
  bench_folder.check_writable();
  const StopSignals signals;
  std::vector<eval::RunSummary> summaries;
  // A run that fails (a GPU lacking a limit, a dataset the backend cannot start on) is reported and
  // the others go on: a table of the runs that worked, and the failures, beat no table at all.
  std::vector<std::string> failures;
  for (std::size_t d = 0; d < args.datasets.size(); ++d) {
    if (signals.stop_requested()) break;
    const auto dataset = io::open_dataset(args.datasets[d], io::DatasetFormat::Auto, args.bag.to_bag_options());
    const std::string& calib_path = args.calibs.size() == 1 ? args.calibs[0] : args.calibs[d];
    const camera::Calibration calib = io::load_calibration(calib_path);
    const backend::BackendConfig be_config =
        args.config.empty() ? backend::BackendConfig{} : backend::load_backend_config(args.config);
    const pipeline::RunInputs inputs = pipeline::require_run_inputs(
        *dataset, calib, args.config.empty() ? frontend::FrontendConfig{} : frontend::load_frontend_config(args.config),
        &be_config, pipeline::run_input_options(calib_path, args.config, args.force));
    std::string name = std::filesystem::path(args.datasets[d]).lexically_normal().filename().string();
    if (name.empty())
      name = std::filesystem::path(args.datasets[d]).lexically_normal().parent_path().filename().string();
    for (const BenchCase& c : cases) {
      if (signals.stop_requested()) break;
      const std::string run_name = fmt::format("{}_{}{}", name, c.frontend, c.lite ? "_lite" : "");
      fmt::print(stderr, "running {} ...\n", run_name);
      try {
        summaries.push_back(
            run_case(args, *dataset, calib, name, c, std::filesystem::path(args.out) / run_name, inputs, signals));
      } catch (const Error& e) {
        fmt::print(stderr, "error: run {} failed: {}\n", run_name, e.what());
        failures.push_back(fmt::format("{}: {}", run_name, e.what()));
      }
    }
  }
  if (summaries.empty() && signals.stop_requested()) signals.exit_interrupted("no complete run");
  if (summaries.empty()) throw make_error("every run failed; the first: {}", failures.front());
  sort_by_pixels_per_frame(summaries);
  const auto rows = eval::make_bench_rows(summaries);
  fmt::print("{}", eval::format_bench_table(rows));
  const std::string cameras = format_camera_table(summaries);
  fmt::print("{}", cameras);
  std::string failed_lines;
  for (const std::string& f : failures) failed_lines += fmt::format("failed: {}\n", f);
  if (signals.stop_requested()) {
    failed_lines += fmt::format(
        "interrupted: stopped by signal {} after {} runs; the last one's summary.json says "
        "\"interrupted\": true\n",
        signals.signal_number(), summaries.size());
  }
  fmt::print("{}", failed_lines);
  eval::write_bench_outputs(args.out, rows);
  write_text_file(std::filesystem::path(args.out) / "cameras.txt", cameras);
  write_text_file(std::filesystem::path(args.out) / "failed.txt", failed_lines);
  fmt::print("wrote {} runs, bench.json, table.txt and cameras.txt to {}\n", summaries.size(), args.out);
  if (signals.stop_requested())
    signals.exit_interrupted(fmt::format("{} runs (marked in failed.txt)", summaries.size()));
  if (!failures.empty()) {
    throw make_error("{} of {} runs failed (listed in {}): {}", failures.size(), failures.size() + summaries.size(),
                     (std::filesystem::path(args.out) / "failed.txt").string(), failures.front());
  }
}

/// vkvio.batch's arguments for the same runs (python/vkvio/batch.py main()).
std::vector<std::string> dask_batch_args(const BenchArgs& args) {
  std::vector<std::string> out;
  // "local" / "local:N" start a local cluster; anything else ("localhost:8786" too) is an address.
  if (args.dask.rfind("local:", 0) == 0) {
    out = {"--workers", args.dask.substr(6)};
  } else if (args.dask != "local") {
    out = {"--scheduler", args.dask};
  }
  out.insert(out.end(), args.datasets.begin(), args.datasets.end());
  for (const std::string& c : args.calibs) out.insert(out.end(), {"--calib", c});
  std::string frontends;
  for (const std::string& f : args.frontends) frontends += (frontends.empty() ? "" : ",") + f;
  out.insert(out.end(), {"--out", args.out, "--frontends", frontends, "--max-frames", std::to_string(args.max_frames)});
  if (!args.config.empty()) out.insert(out.end(), {"--config", args.config});
  if (!args.device.empty()) out.insert(out.end(), {"--device", args.device});
  if (args.lite) out.emplace_back("--lite");
  if (args.threaded) out.emplace_back("--threaded");
  if (args.wait_for_prediction) out.emplace_back("--prediction-wait");
  if (args.decode_threads > 0) out.insert(out.end(), {"--decode-threads", std::to_string(args.decode_threads)});
  if (args.force) out.emplace_back("--force");
  return out;
}

}  // namespace

void register_bench_command(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  auto* cmd =
      app.add_subcommand("bench", "Each dataset with the CPU then the Vulkan frontend; the paper's runtime table");
  cmd->add_option("DATASET", args->datasets,
                  "datasets: folders (EuRoC/ASL, TUM-VI, MSD, KITTI) or ROS bags (.bag file, ROS 2 folder)")
      ->required()
      ->check(CLI::ExistingPath);
  cmd->add_option("--calib", args->calibs, "calibration (one for all datasets, or one per dataset)")
      ->required()
      ->check(CLI::ExistingPath);
  cmd->add_option("--config", args->config, "Basalt-style config JSON (optical_flow_* and vio_* keys)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--lite", args->lite, "also run every frontend with the lite preset");
  cmd->add_option("--frontends", args->frontends, "frontends to compare, baseline first")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--max-frames", args->max_frames, "process at most this many frames per run (0: all)");
  cmd->add_option("--device", args->device, "Vulkan device: index or part of its name (default: the best one)");
  cmd->add_flag("--gpu-keep-warm", args->gpu_keep_warm,
                "Vulkan frontend: a tiny dispatch every 2 ms between frames keeps an idling GPU at its "
                "working clock (costs power; clocks are never changed; docs/vulkan_frontend.md)");
  cmd->add_flag("--force", args->force, pipeline::force_help());
  cmd->add_flag("--frontend-steps", args->frontend_steps,
                "print each run's frontend host steps (Vulkan: checks, images, ..., wait, ...), mean ms per frame: "
                "what its FE is made of (not with --dask)");
  cmd->add_flag("--threaded", args->threaded,
                "frontend and backend on their own threads, 2 frames in flight (E2E then includes the wait for the "
                "other frame); default: one after the other per frame");
  cmd->add_flag("--prediction-wait", args->wait_for_prediction, pipeline::prediction_wait_help());
  cmd->add_option("--decode-threads", args->decode_threads, pipeline::decode_threads_help())->capture_default_str();
  cmd->add_option("--out", args->out, "output folder: one run directory per run, bench.json, table.txt")->required();
  cmd->add_option("--dask", args->dask,
                  "run each (dataset, frontend, preset) as a Dask task: a scheduler address (tcp://host:8786), or "
                  "local / local:N for N local workers (python/vkvio/batch.py; docs/scale.md)");
  args->bag.add_to(cmd);
  cmd->callback([args] {
    if (!args->dask.empty() && args->frontend_steps) {
      fmt::print(stderr,
                 "warning: --frontend-steps: not with --dask (each run is a Dask task); no steps are printed\n");
    }
    if (!args->dask.empty()) exec_bench_on_dask(dask_batch_args(*args));
    run_bench(*args);
  });
}

}  // namespace vkvio::app
