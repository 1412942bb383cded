// SPDX-License-Identifier: BSD-3-Clause
// vkvio convert: a ROS bag (or any dataset) to the EuRoC/ASL folder layout, or to a ROS 2 MCAP
// recording when the output ends in .mcap.
#include <fmt/core.h>
#include <unistd.h>

#include <memory>
#include <string>

#include "bag_cli.hpp"
#include "commands.hpp"
#include "vkvio/io/asl_dataset_writer.hpp"
#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/io/mcap_dataset_writer.hpp"

namespace vkvio::app {
namespace {

struct ConvertOptions {
  std::string input;
  std::string output;
  std::string format = "auto";
  std::string compression = "zstd";
  BagCliOptions bag;
};

void run_convert(const ConvertOptions& options) {
  const auto reader =
      io::open_dataset(options.input, io::dataset_format_from_name(options.format), options.bag.to_bag_options());
  const io::DatasetInfo& info = reader->info();
  fmt::print(stderr, "{}: {} cameras, {} frames, {} IMU samples\n", options.input, info.num_cameras, info.num_frames,
             reader->imu().size());
  const bool tty = isatty(STDERR_FILENO) != 0;
  const auto on_frame = [&](std::size_t done, std::size_t total) {
    if (tty && (done % 20 == 0 || done == total)) fmt::print(stderr, "\rconvert: {}/{} frames", done, total);
  };
  if (std::filesystem::path(options.output).extension() == ".mcap") {
    io::McapWriterOptions mcap;
    mcap.compression = io::mcap::compression_from_name(options.compression);
    const io::McapWriteStats stats = io::write_mcap_dataset(*reader, options.output, mcap, on_frame);
    if (tty) fmt::print(stderr, "\n");
    fmt::print("wrote {}: {} frames x {} cameras, {} IMU samples, {} bytes ({} chunks)\n", options.output, stats.frames,
               info.num_cameras, stats.imu_samples, stats.bytes, options.compression);
    return;
  }
  const io::AslWriteStats stats = io::write_asl_dataset(*reader, options.output, on_frame);
  if (tty) fmt::print(stderr, "\n");
  fmt::print("wrote {}/mav0: {} frames x {} cameras, {} IMU samples{}\n", options.output, stats.frames,
             info.num_cameras, stats.imu_samples,
             stats.ground_truth_poses > 0 ? fmt::format(", {} ground-truth poses", stats.ground_truth_poses) : "");
}

}  // namespace

void register_convert_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("convert", "Write a ROS bag (or any dataset) as a EuRoC/ASL folder or a ROS 2 .mcap");
  auto options = std::make_shared<ConvertOptions>();
  cmd->add_option("input", options->input, "ROS 1 .bag, ROS 2 bag folder (metadata.yaml), .mcap, or dataset folder")
      ->required();
  cmd->add_option("output", options->output, "Output folder (gets mav0/), or FILE.mcap")->required();
  cmd->add_option("--compression", options->compression, "MCAP output chunks: zstd, lz4 or none")->capture_default_str();
  cmd->add_option("--format", options->format, "Input layout: auto, ros1-bag, ros2-bag, euroc, tumvi, msd, ...")
      ->capture_default_str();
  options->bag.add_to(cmd);
  cmd->callback([options] { run_convert(*options); });
}

}  // namespace vkvio::app
