// SPDX-License-Identifier: BSD-3-Clause
// vkvio convert: a ROS bag (or any dataset) to the EuRoC/ASL folder layout, or to a ROS 2 MCAP
// recording when the output ends in .mcap. SIGINT/SIGTERM/SIGHUP
// stop it after the frame in hand: the frames so far are a complete shorter dataset, marked by
// OUTPUT/INTERRUPTED.txt; exit 128 + the signal.
#include <fmt/core.h>

#include <filesystem>
#include <memory>
#include <string>

#include "bag_cli.hpp"
#include "commands.hpp"
#include "progress_line.hpp"
#include "stop_signals.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/io/asl_dataset_writer.hpp"
#include "vkvio/io/checked_file.hpp"
#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/io/mcap_dataset_writer.hpp"
#include "vkvio/io/output_folder.hpp"

namespace vkvio::app {
namespace {

namespace fs = std::filesystem;

/// Beside mav0/ when the conversion was stopped by a signal: says what the folder holds.
constexpr const char* kInterruptedFile = "INTERRUPTED.txt";

struct ConvertOptions {
  std::string input;
  std::string output;
  std::string format = "auto";
  std::string compression = "zstd";
  BagCliOptions bag;
};

/// Thrown from the frame callback when a signal asks to stop: the MCAP writer then removes its
/// temporary (an MCAP file is complete or absent), and the command exits 128 + N.
struct StopRequested {};

/// The whole dataset as one ROS 2 MCAP file (io::write_mcap_dataset writes a hidden temporary and
/// renames it when complete).
void convert_to_mcap(const io::DatasetReader& reader, const ConvertOptions& options) {
  io::McapWriterOptions mcap;
  mcap.compression = io::mcap::compression_from_name(options.compression);
  const StopSignals signals;
  ProgressLine progress(stderr, 100);
  io::McapWriteStats stats;
  try {
    stats = io::write_mcap_dataset(reader, options.output, mcap, [&](std::size_t done, std::size_t total) {
      if (signals.stop_requested()) throw StopRequested{};
      progress.show(done, total, fmt::format("convert: {}/{} frames", done, total));
    });
  } catch (const StopRequested&) {
    progress.done();
    signals.exit_interrupted(
        fmt::format("writing {}: no file written (an MCAP file is complete or absent)", options.output));
  }
  progress.done();
  fmt::print("wrote {}: {} frames x {} cameras, {} IMU samples, {} bytes ({} chunks)\n", options.output, stats.frames,
             reader.info().num_cameras, stats.imu_samples, stats.bytes, options.compression);
}

void run_convert(const ConvertOptions& options) {
  const auto reader =
      io::open_dataset(options.input, io::dataset_format_from_name(options.format), options.bag.to_bag_options());
  const io::DatasetInfo& info = reader->info();
  fmt::print(stderr, "{}: {} cameras, {} frames, {} IMU samples\n", options.input, info.num_cameras, info.num_frames,
             reader->imu().size());
  if (fs::path(options.output).extension() == ".mcap") {
    convert_to_mcap(*reader, options);
    return;
  }
  // Written into a hidden staging folder and moved into place whole: a full disk, an error or a
  // kill never leaves a partial mav0/ under OUTPUT.
  io::OutputFolder out(options.output, "vkvio convert");
  for (const fs::path& stale : out.remove_stale_temporaries({"mav0", kInterruptedFile})) {
    fmt::print(stderr, "warning: {}: removed a temporary left by a vkvio that was stopped while writing\n",
               stale.string());
  }
  std::error_code ec;
  if (fs::exists(out.dir() / "mav0", ec)) {
    throw make_error("{}: already exists; give an empty or new output folder", (out.dir() / "mav0").string());
  }
  out.check_writable();
  const fs::path staging = out.stage_tree();
  const StopSignals signals;
  ProgressLine progress(stderr, 100);
  const io::AslWriteStats stats = io::write_asl_dataset(
      *reader, staging,
      [&](std::size_t done, std::size_t total) {
        progress.show(done, total, fmt::format("convert: {}/{} frames", done, total));
      },
      signals.flag());
  progress.done();
  if (stats.interrupted) {
    io::write_file_checked(staging / kInterruptedFile,
                           fmt::format("vkvio convert {} was stopped by signal {} after {} of {} frames: mav0/ holds "
                                       "those frames (complete, readable) and all IMU samples\n",
                                       options.input, signals.signal_number(), stats.frames, stats.frames_expected));
  }
  out.commit();
  fmt::print("wrote {}/mav0: {} frames x {} cameras, {} IMU samples{}{}\n", options.output, stats.frames,
             info.num_cameras, stats.imu_samples,
             stats.ground_truth_poses > 0 ? fmt::format(", {} ground-truth poses", stats.ground_truth_poses) : "",
             stats.interrupted ? fmt::format(" (interrupted: marked in {})", kInterruptedFile) : "");
  if (stats.interrupted) signals.exit_interrupted(fmt::format("{} of {} frames", stats.frames, stats.frames_expected));
}

}  // namespace

void register_convert_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("convert", "Write a ROS bag (or any dataset) as a EuRoC/ASL folder or a ROS 2 .mcap");
  auto options = std::make_shared<ConvertOptions>();
  cmd->add_option("input", options->input, "ROS 1 .bag, ROS 2 bag folder (metadata.yaml), .mcap, or dataset folder")
      ->required();
  cmd->add_option("output", options->output, "Output folder (gets mav0/), or FILE.mcap")->required();
  cmd->add_option("--compression", options->compression, "MCAP output chunks: zstd, lz4 or none")
      ->capture_default_str();
  cmd->add_option("--format", options->format, "Input layout: auto, ros1-bag, ros2-bag, euroc, tumvi, msd, ...")
      ->capture_default_str();
  options->bag.add_to(cmd);
  cmd->callback([options] { run_convert(*options); });
}

}  // namespace vkvio::app
