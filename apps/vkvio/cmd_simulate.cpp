// SPDX-License-Identifier: BSD-3-Clause
// vkvio simulate: renders a rig moving through a scene into an EuRoC/ASL sequence (sim/). The
// options are checked before anything is rendered (sim/simulation_checks.hpp); SIGINT/SIGTERM/
// SIGHUP stop it after the frame in hand with the frames so far written and marked, exit 128 + N.
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "stop_signals.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/sim/data_files.hpp"
#include "vkvio/sim/simulation.hpp"

#include <tbb/global_control.h>

namespace vkvio::app {
namespace {

struct SimulateArgs {
  sim::SimulationOptions options;
  std::string out, calib = "basalt_euroc_ds_calib.json", scene = "room", trajectory = "figure8", imu;
  std::string cams;
  int threads = 0;
  std::vector<std::string> drop_images, black, saturated, blind, exposure, imu_gaps;
  std::string drop_frames;
  bool quiet = false;
};

std::vector<int> parse_cams(const std::string& text) {
  std::vector<int> cams;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    try {
      std::size_t used = 0;
      cams.push_back(std::stoi(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw make_error("--cams '{}': '{}' is not a camera index", text, item);
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cams;
}

void run_simulate(SimulateArgs& a) {
  sim::SimulationOptions& o = a.options;
  o.out_dir = a.out;
  o.calibration = sim::resolve_data_file(a.calib, "calib");
  o.scene = sim::resolve_data_file(a.scene, "scenes");
  if (!a.cams.empty()) o.cameras = parse_cams(a.cams);
  if (a.trajectory == "figure8" || a.trajectory == "walk" || a.trajectory == "drive") {
    o.procedural.motion = sim::procedural_motion_from_name(a.trajectory);
  } else {
    o.ground_truth = sim::resolve_data_file(a.trajectory, "trajectories");
  }
  if (!a.imu.empty()) o.imu_file = sim::resolve_data_file(a.imu, "trajectories");
  sim::Faults& f = o.faults;
  if (!a.drop_frames.empty()) f.dropped_frames = sim::FrameSelection::parse(a.drop_frames, "--drop-frames");
  for (const auto& s : a.drop_images) f.dropped_images.push_back(sim::CameraFrames::parse(s, "--drop-image"));
  for (const auto& s : a.black) f.black.push_back(sim::CameraFrames::parse(s, "--black"));
  for (const auto& s : a.saturated) f.saturated.push_back(sim::CameraFrames::parse(s, "--saturate"));
  for (const auto& s : a.blind) f.blind.push_back(sim::BlindCamera::parse(s, "--blind"));
  for (const auto& s : a.exposure) f.exposure.push_back(sim::ExposureChange::parse(s, "--exposure"));
  for (const auto& s : a.imu_gaps) f.imu_gaps.push_back(sim::TimeSpan::parse(s, "--imu-gap"));
  if (a.threads < 0) throw make_error("--threads {}: expected a thread count >= 0 (0: all cores)", a.threads);
  std::unique_ptr<tbb::global_control> limit;
  if (a.threads > 0) {
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  static_cast<std::size_t>(a.threads));
  }
  const StopSignals signals;  // SIGINT/SIGTERM/SIGHUP: the frames so far, marked in sequence.json
  o.stop = signals.flag();
  std::size_t last_percent = 101;
  const sim::SimulationReport r = sim::simulate(o, [&](std::size_t done, std::size_t total) {
    if (a.quiet || total == 0) return;
    const std::size_t percent = 100 * done / total;
    if (percent / 10 != last_percent / 10) {
      fmt::print(stderr, "simulate: {}/{} frames\n", done, total);
      last_percent = percent;
    }
  });
  for (const std::string& line : r.warnings) fmt::print(stderr, "warning: {}\n", line);
  fmt::print("simulate: {} frames, {} IMU samples -> {}{}\n", r.frames, r.imu_samples, a.out,
             r.interrupted ? " (interrupted: the frames so far, \"interrupted\": true in sequence.json)" : "");
  fmt::print(
      "simulate: render {:.1f} ms per frame (all cameras, wall), {:.1f} s in all; nearest object {} at {:.2f} m\n",
      r.render_ms_per_frame, r.total_s, r.nearest_object.empty() ? "-" : r.nearest_object, r.min_clearance_m);
  if (r.interrupted) signals.exit_interrupted(fmt::format("{} frames", r.frames));
}

}  // namespace

void register_simulate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "simulate",
      "Render a camera rig (1-6 cameras, any model) moving through a textured scene, with a synthesised or real IMU, "
      "into an EuRoC/ASL sequence (mav0/camK, imu0, state_groundtruth_estimate0, calib.json, sequence.json)");
  auto a = std::make_shared<SimulateArgs>();
  sim::SimulationOptions& o = a->options;
  cmd->add_option("out", a->out, "Output folder (the sequence)")->required();
  cmd->add_option("--calib", a->calib,
                  "Rig calibration (Basalt JSON, EuRoC folder, Kalibr YAML, KITTI txt) or a file name in data/calib/")
      ->capture_default_str();
  cmd->add_option("--cams", a->cams, "Only these calibration cameras, written as cam0, cam1, ... (e.g. 3,4)");
  cmd->add_option("--scene", a->scene, "Scene JSON, or a name in data/scenes/ (room, hall)")->capture_default_str();
  cmd->add_option("--trajectory", a->trajectory,
                  "figure8, walk, drive (procedural), or a ground-truth file (EuRoC CSV, TUM; a name in "
                  "data/trajectories/ too)")
      ->capture_default_str();
  cmd->add_option("--duration", o.procedural.duration_s, "Procedural: seconds in all, the still start included")
      ->capture_default_str();
  cmd->add_option("--still", o.procedural.still_s, "Procedural: seconds standing still first (static initialisation)")
      ->capture_default_str();
  cmd->add_option("--speed", o.procedural.speed_scale, "Procedural: pace factor of the motion")->capture_default_str();
  cmd->add_option("--t-start", o.t_start_s, "Window start, seconds after the trajectory's first sample")
      ->capture_default_str();
  cmd->add_option("--t-end", o.t_end_s, "Window end, seconds after the trajectory's first sample (-1: to the end)")
      ->capture_default_str();
  cmd->add_option("--cam-rate", o.camera_rate_hz, "Camera frame rate [Hz]")->capture_default_str();
  cmd->add_option("--max-frames", o.max_frames, "Render only the first N frames of the window (0: all)")
      ->capture_default_str();
  cmd->add_option("--imu", a->imu, "A real IMU CSV (EuRoC imu0/data.csv) to copy instead of synthesising one");
  cmd->add_option("--imu-rate", o.imu_rate_hz, "Synthesised IMU rate [Hz] (0: the calibration's imu_update_rate)")
      ->capture_default_str();
  cmd->add_flag("--no-imu-noise{false}", o.imu_noise,
                "Synthesise an exact IMU (no white noise, constant bias = the calibration's)");
  cmd->add_option(
         "--gyro-noise", o.gyro_noise_density,
         "True gyro white noise [rad/s/sqrt(Hz)] when it differs from the calibration's (-1: the calibration's)")
      ->capture_default_str();
  cmd->add_option("--accel-noise", o.accel_noise_density,
                  "True accelerometer white noise [m/s^2/sqrt(Hz)] (-1: the calibration's)")
      ->capture_default_str();
  cmd->add_option("--gyro-walk", o.gyro_bias_walk,
                  "True gyro bias random walk [rad/s^2/sqrt(Hz)] (-1: the calibration's)")
      ->capture_default_str();
  cmd->add_option("--accel-walk", o.accel_bias_walk,
                  "True accelerometer bias random walk [m/s^3/sqrt(Hz)] (-1: the calibration's)")
      ->capture_default_str();
  cmd->add_option("--imu-pad", o.imu_pad_s, "IMU and ground truth before the first and after the last frame [s]")
      ->capture_default_str();
  cmd->add_option("--ss", o.quality.supersample, "N x N rays in every pixel (1: one ray plus the edge pass)")
      ->capture_default_str();
  cmd->add_option("--edge-ss", o.quality.edge_samples,
                  "N x N rays in pixels on silhouettes, face boundaries and the lens rim when --ss is 1 (1: off)")
      ->capture_default_str();
  cmd->add_option("--noise", o.pixel_noise, "Pixel noise sigma [grey levels]")->capture_default_str();
  cmd->add_option("--seed", o.seed, "Seed of the pixel noise, IMU noise and bias walks, timestamp jitter")
      ->capture_default_str();
  cmd->add_option("--clearance", o.clearance_m, "Refuse trajectories whose cameras pass closer to an object [m]")
      ->capture_default_str();
  cmd->add_option("--room-margin", o.room_margin_m, "Refuse trajectories whose cameras pass closer to a wall [m]")
      ->capture_default_str();
  cmd->add_option("--threads", a->threads, "Worker threads (0: all cores)")->capture_default_str();
  cmd->add_flag("--overwrite", o.overwrite, "Replace a sequence already in the output folder");
  cmd->add_flag("--quiet", a->quiet, "No progress lines");
  // Faults.
  cmd->add_option(
         "--drop-frames", a->drop_frames,
         "Fault: frames missing from every camera (no image, no data.csv line). FRAMES (here and below): 0-based "
         "indices of the window's frames, comma separated, A-B a range, A- to the end; e.g. 30,50-52")
      ->group("Faults");
  cmd->add_option("--drop-image", a->drop_images,
                  "Fault: CAM:FRAMES listed in camK/data.csv but the PNG is missing (repeatable), e.g. 1:30")
      ->group("Faults");
  cmd->add_option("--black", a->black, "Fault: CAM:FRAMES all black (repeatable), e.g. 0:40-42")->group("Faults");
  cmd->add_option("--saturate", a->saturated, "Fault: CAM:FRAMES all white (255) (repeatable)")->group("Faults");
  cmd->add_option("--blind", a->blind,
                  "Fault: CAM:FROM_S the camera goes blind (lens covered: dark, sensor noise only) from FROM_S "
                  "seconds after the first frame (repeatable)")
      ->group("Faults");
  cmd->add_option("--exposure", a->exposure,
                  "Fault: FRAMES:GAIN exposure change, radiance x GAIN (repeatable), e.g. 40-60:0.4")
      ->group("Faults");
  cmd->add_option("--motion-blur", o.faults.motion_blur_ms,
                  "Fault: integrate each image over this exposure time [ms] (0: off)")
      ->group("Faults")
      ->capture_default_str();
  cmd->add_option("--blur-samples", o.faults.motion_blur_samples, "Renders averaged per image for --motion-blur")
      ->group("Faults")
      ->capture_default_str();
  cmd->add_option("--imu-gap", a->imu_gaps,
                  "Fault: START_S:DURATION_S no IMU samples there (seconds after the first frame; repeatable)")
      ->group("Faults");
  cmd->add_option("--jitter", o.faults.timestamp_jitter_ms,
                  "Fault: sigma of the error of the written camera timestamps [ms]")
      ->group("Faults")
      ->capture_default_str();
  cmd->add_option("--time-offset", o.faults.time_offset_ms,
                  "Fault: written camera time = capture time + this [ms] (a camera-IMU clock offset)")
      ->group("Faults")
      ->capture_default_str();
  cmd->callback([a, cmd] {
    // The options as given, one "name=value" per line (CLI11's config form), for sequence.json;
    // without the output folder and the thread count, so that the same inputs give the same bytes
    // wherever they go and however many cores make them.
    std::istringstream given(cmd->config_to_str(false, false));
    a->options.command_line.clear();
    for (std::string line; std::getline(given, line);) {
      const bool recorded =
          line.rfind("out=", 0) != 0 && line.rfind("quiet=", 0) != 0 && line.rfind("threads=", 0) != 0;
      if (recorded) a->options.command_line += line + "\n";
    }
    run_simulate(*a);
  });
}

}  // namespace vkvio::app
