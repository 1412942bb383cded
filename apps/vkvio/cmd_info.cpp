// SPDX-License-Identifier: BSD-3-Clause
#include <fmt/core.h>

#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/io/dataset_checks.hpp"
#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/io/dataset_summary.hpp"
#include "vkvio/io/kitti_calibration.hpp"

namespace vkvio::app {
namespace {

struct InfoOptions {
  std::string dataset;
  std::string calibration;
  std::string format = "auto";
  bool check_images = false;
};

camera::Calibration load_any_calibration(const std::filesystem::path& path) {
  // KITTI ships its own text format; Basalt's JSON calibrations need the camera module's reader.
  if (path.extension() == ".txt") return io::load_kitti_calibration(path);
  throw vkvio::make_error("{}: only KITTI calib_cam_to_cam.txt / calib.txt calibrations are supported yet",
                          path.string());
}

void run_info(const InfoOptions& options) {
  const auto reader = io::open_dataset(options.dataset, io::dataset_format_from_name(options.format));
  fmt::print("{}", io::format_dataset_summary(io::summarize_dataset(*reader)));
  if (options.check_images) {
    io::check_all_image_sizes(*reader);
    fmt::print("{:<14}every image of every camera has its camera's size\n", "images");
  }
  if (!options.calibration.empty()) {
    const camera::Calibration calibration = load_any_calibration(options.calibration);
    io::check_against_calibration(*reader, calibration, options.calibration);
    fmt::print("{:<14}{}: {} cameras, resolutions match\n", "calibration", options.calibration,
               calibration.num_cameras());
  }
}

}  // namespace

void register_info_command(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("info", "Describe a dataset: frames, cameras, resolution, rates, IMU and ground truth");
  auto options = std::make_shared<InfoOptions>();
  cmd->add_option("dataset", options->dataset, "Dataset folder (EuRoC/ASL, TUM-VI, MSD, KITTI raw or odometry)")
      ->required();
  cmd->add_option("--calib", options->calibration, "Calibration to check against the data (camera count, resolution)");
  cmd->add_option("--format", options->format, "Dataset layout: auto, euroc, tumvi, msd, kitti-raw, kitti-odometry")
      ->capture_default_str();
  cmd->add_flag("--check-images", options->check_images,
                "Also read every image's PNG header and check that each camera's size never changes");
  cmd->callback([options] { run_info(*options); });
}

}  // namespace vkvio::app
