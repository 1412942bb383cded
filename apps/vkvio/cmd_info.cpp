// SPDX-License-Identifier: BSD-3-Clause
#include <fmt/core.h>

#include <filesystem>
#include <memory>
#include <string>

#include "bag_cli.hpp"
#include "commands.hpp"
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
  std::string format = "auto";
  bool check_images = false;
  BagCliOptions bag;
};

void run_info(const InfoOptions& options) {
  const auto reader = io::open_dataset(options.dataset, io::dataset_format_from_name(options.format),
                                       options.bag.to_bag_options());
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
    // What `vkvio run` would say before its first frame (default config), without running.
    const pipeline::RunInputs inputs = pipeline::require_run_inputs(
        *reader, calibration, frontend::FrontendConfig{}, nullptr,
        pipeline::run_input_options(options.calibration, "", false, !reader->imu().empty()));
    fmt::print("{:<14}the input checks of vkvio run pass ({} of {} frames inside the IMU's span)\n", "checks",
               inputs.covered.size(), reader->info().num_frames);
  }
}

}  // namespace

void register_info_command(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("info", "Describe a dataset: frames, cameras, resolution, rates, IMU and ground truth");
  auto options = std::make_shared<InfoOptions>();
  cmd->add_option("dataset", options->dataset, "Dataset folder (EuRoC/ASL, TUM-VI, MSD, KITTI raw or odometry) or ROS bag (.bag, ROS 2 folder)")
      ->required();
  cmd->add_option("--calib", options->calibration,
                  "Calibration to check against the data (camera count, resolution, and every input check of vkvio "
                  "run: IMU span, time units, the calibration's physics): Basalt JSON, EuRoC folder, Kalibr YAML, KITTI txt");
  cmd->add_option("--format", options->format, "Dataset layout: auto, euroc, tumvi, msd, kitti-raw, kitti-odometry, ros1-bag, ros2-bag")
      ->capture_default_str();
  cmd->add_flag("--check-images", options->check_images,
                "Also read every image's PNG header and check that each camera's size never changes");
  options->bag.add_to(cmd);
  cmd->callback([options] { run_info(*options); });
}

}  // namespace vkvio::app
