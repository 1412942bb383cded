// SPDX-License-Identifier: BSD-3-Clause
#include <fmt/core.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bag_cli.hpp"
#include "commands.hpp"
#include "vkvio/backend/backend_config_json.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/core/input_findings.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/io/dataset_checks.hpp"
#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/io/dataset_summary.hpp"
#include "vkvio/pipeline/run_input_checks.hpp"

namespace vkvio::app {
namespace {

struct InfoOptions {
  std::string dataset;
  std::string calibration;
  std::string config;
  std::string format = "auto";
  bool check_images = false;
  BagCliOptions bag;
};

void run_info(const InfoOptions& options) {
  const auto reader =
      io::open_dataset(options.dataset, io::dataset_format_from_name(options.format), options.bag.to_bag_options());
  fmt::print("{}", io::format_dataset_summary(io::summarize_dataset(*reader)));
  if (options.check_images) {
    io::check_all_image_sizes(*reader);
    fmt::print("{:<14}every image of every camera has its camera's size\n", "images");
  }
  if (!options.calibration.empty()) {
    const camera::Calibration calibration = io::load_calibration(options.calibration);
    io::check_against_calibration(*reader, calibration, options.calibration);
    fmt::print("{:<14}{}: {} cameras, resolutions match\n", "calibration", options.calibration,
               calibration.num_cameras());
    // Exactly the checks `vkvio run` makes before its first frame (its default configs unless
    // --config), and their verdict: an input run refuses is never reported as passing.
    frontend::FrontendConfig frontend_config;
    backend::BackendConfig backend_config;
    if (!options.config.empty()) {
      frontend_config = frontend::load_frontend_config(options.config);
      backend_config = backend::load_backend_config(options.config);
    }
    const pipeline::RunInputs run_checks =
        pipeline::check_run_inputs(*reader, calibration, frontend_config, &backend_config,
                                   pipeline::run_input_options(options.calibration, options.config, false));
    const pipeline::RunInputs track_checks = pipeline::check_run_inputs(
        *reader, calibration, frontend_config, nullptr,
        pipeline::run_input_options(options.calibration, options.config, false, /*needs_imu=*/false));
    for (const std::string& warning : run_checks.findings.warnings(false)) fmt::print(stderr, "warning: {}\n", warning);
    const auto errors_of = [](const pipeline::RunInputs& inputs) {
      std::vector<std::string> errors;
      for (const InputFinding& f : inputs.findings.items()) {
        if (f.level == InputFinding::Level::Error)
          errors.push_back(f.forcible ? f.message + " [--force accepts it]" : f.message);
      }
      return errors;
    };
    const std::vector<std::string> run_errors = errors_of(run_checks);
    const std::vector<std::string> track_errors = errors_of(track_checks);
    fmt::print("{:<14}vkvio track (the frontend alone): {}\n", "checks",
               track_errors.empty()
                   ? std::string("the input checks pass")
                   : fmt::format("refused, {} error(s), the first: {}", track_errors.size(), track_errors.front()));
    if (run_errors.empty()) {
      fmt::print("{:<14}vkvio run: the input checks pass ({} of {} frames inside the IMU's span)\n", "checks",
                 run_checks.covered.size(), reader->info().num_frames);
      return;
    }
    fmt::print("{:<14}vkvio run: refused, {} error(s)\n", "checks", run_errors.size());
    std::string message = run_errors.front();
    for (std::size_t i = 1; i < run_errors.size(); ++i) message += "\nerror: " + run_errors[i];
    throw Error(message);
  }
}

}  // namespace

void register_info_command(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("info", "Describe a dataset: frames, cameras, resolution, rates, IMU and ground truth");
  auto options = std::make_shared<InfoOptions>();
  cmd->add_option("dataset", options->dataset,
                  "Dataset folder (EuRoC/ASL, TUM-VI, MSD, KITTI raw or odometry) or ROS bag (.bag, ROS 2 folder)")
      ->required();
  cmd->add_option(
      "--calib", options->calibration,
      "Calibration to check against the data (camera count, resolution, and every input check of vkvio "
      "run: IMU span, time units, the calibration's physics): Basalt JSON, EuRoC folder, Kalibr YAML, KITTI txt");
  cmd->add_option("--config", options->config,
                  "Config whose checks vkvio run --config would make (default: its defaults)");
  cmd->add_option("--format", options->format,
                  "Dataset layout: auto, euroc, tumvi, msd, kitti-raw, kitti-odometry, ros1-bag, ros2-bag")
      ->capture_default_str();
  cmd->add_flag("--check-images", options->check_images,
                "Also read every image's PNG header and check that each camera's size never changes");
  options->bag.add_to(cmd);
  cmd->callback([options] { run_info(*options); });
}

}  // namespace vkvio::app
