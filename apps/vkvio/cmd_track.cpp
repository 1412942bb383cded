// SPDX-License-Identifier: BSD-3-Clause
// `vkvio track`: runs a frontend alone over a dataset and writes its keypoints, per-frame stage
// times and a summary (points per camera, track lengths, stage mean ± std), optionally PNGs
// with the tracks drawn. The outputs are staged and renamed into place when complete
// (io::OutputFolder); SIGINT/SIGTERM/SIGHUP stop it after the frame in hand, write the frames so
// far with "interrupted": true in summary.json, and exit 128 + the signal.
#include <fmt/core.h>
#include <fmt/os.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "bag_cli.hpp"
#include "commands.hpp"
#include "progress_line.hpp"
#include "stop_signals.hpp"
#include "track_drawing.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/frontend/frontend_factory.hpp"
#include "vkvio/frontend/track_statistics.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/io/checked_file.hpp"
#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/io/frame_stream.hpp"
#include "vkvio/io/output_folder.hpp"
#include "vkvio/pipeline/run_input_checks.hpp"

namespace vkvio::app {
namespace {

namespace fs = std::filesystem;

struct TrackOptions {
  std::string dataset;
  std::string calib;
  std::string config;
  std::string preset;
  std::string frontend = "cpu";
  std::string device;          // Vulkan device index or name substring
  std::string vulkan_variant;  // subgroup | shared | auto; "" keeps the config's
  bool gpu_keep_warm = false;
  std::string out;
  int threads = -1;  // -1: keep the config's num_threads
  std::size_t max_frames = 0;
  int draw = 0;
  bool force = false;
  BagCliOptions bag;
};

/// The files a track folder holds (the drawings besides).
const std::vector<std::string>& track_file_names() {
  static const std::vector<std::string> names{"keypoints.csv", "timing.csv", "summary.json"};
  return names;
}

/// Mean and standard deviation, accumulated in one pass (Welford).
struct RunningStat {
  std::size_t n = 0;
  double mean = 0, m2 = 0;
  void add(double x) {
    ++n;
    const double d = x - mean;
    mean += d / static_cast<double>(n);
    m2 += d * (x - mean);
  }
  [[nodiscard]] double stddev() const { return n > 1 ? std::sqrt(m2 / static_cast<double>(n - 1)) : 0.0; }
};

void run_track(const TrackOptions& opt) {
  if (opt.draw < 0) throw make_error("--draw {}: expected a number of drawings >= 0", opt.draw);
  if (opt.threads < -1) {
    throw make_error("--threads {}: expected a thread count >= 0 (0 = all cores; leave it out for the config's)",
                     opt.threads);
  }
  const auto reader = io::open_dataset(opt.dataset, io::DatasetFormat::Auto, opt.bag.to_bag_options());
  const camera::Calibration calib = io::load_calibration(opt.calib);
  if (calib.num_cameras() != reader->info().num_cameras) {
    throw make_error("{}: {} cameras, but dataset {} has {}", opt.calib, calib.num_cameras(), opt.dataset,
                     reader->info().num_cameras);
  }
  frontend::FrontendConfig config;
  if (!opt.config.empty()) config = frontend::load_frontend_config(opt.config);
  if (opt.preset == "lite") {
    frontend::apply_lite_preset(config);
  } else if (!opt.preset.empty()) {
    throw make_error("--preset {}: unknown preset (expected: lite)", opt.preset);
  }
  if (opt.threads >= 0) config.num_threads = opt.threads;
  if (!opt.device.empty()) config.vulkan_device = opt.device;
  if (opt.gpu_keep_warm) config.vulkan_keep_warm = true;
  if (opt.vulkan_variant == "subgroup") config.vulkan_variant = frontend::VulkanVariant::Subgroup;
  if (opt.vulkan_variant == "shared") config.vulkan_variant = frontend::VulkanVariant::Shared;
  if (opt.vulkan_variant == "auto") config.vulkan_variant = frontend::VulkanVariant::Auto;
  config.validate();
  const pipeline::RunInputs inputs =
      pipeline::require_run_inputs(*reader, calib, config, nullptr,
                                   pipeline::run_input_options(opt.calib, opt.config, opt.force, /*needs_imu=*/false));
  const auto frontend = frontend::make_frontend(opt.frontend, config, calib, opt.device);

  // Locked and checked before the first frame; every file staged until the end.
  io::OutputFolder out(opt.out, "vkvio track");
  for (const fs::path& stale : out.remove_stale_temporaries(track_file_names())) {
    fmt::print(stderr, "warning: {}: removed a temporary left by a vkvio that was stopped while writing\n",
               stale.string());
  }
  out.check_writable();
  for (const std::string& line : out.warnings()) fmt::print(stderr, "warning: {}\n", line);

  io::FrameStreamOptions stream_options;
  if (opt.max_frames > 0) stream_options.max_frames = opt.max_frames;
  inputs.restrict(stream_options);
  io::FrameStream stream(*reader, stream_options);
  const std::size_t total = stream.size();
  const std::size_t draw_step = opt.draw > 0 ? std::max<std::size_t>(1, total / static_cast<std::size_t>(opt.draw)) : 0;

  io::CheckedFile keypoints_csv(out.stage("keypoints.csv"));
  io::CheckedFile timing_csv(out.stage("timing.csv"));
  keypoints_csv.write("t_ns,frame,cam,id,x,y,score\n");
  timing_csv.write("frame,t_ns,pyramid_ms,tracking_ms,detection_ms,matching_ms,total_ms\n");

  frontend::TrackStatistics stats;
  TrackDrawer drawer;
  RunningStat pyramid, tracking, detection, matching, total_ms;
  int drawn = 0;
  std::vector<std::string> drawings;
  fmt::print(stderr, "track: {} frames of {} with the {} frontend ({} threads)\n", total, opt.dataset, frontend->name(),
             config.num_threads == 0 ? std::string("all") : std::to_string(config.num_threads));
  const StopSignals signals;
  ProgressLine progress(stderr, 100);
  std::size_t count = 0;
  while (!signals.stop_requested()) {
    std::optional<FrameSet> frame = stream.next();
    if (!frame) break;
    const FrameObservations obs = frontend->process(*frame);
    const FrontendStageTimes& t = frontend->last_times();
    std::string lines;
    for (std::size_t cam = 0; cam < obs.cams.size(); ++cam) {
      for (const Keypoint& kp : obs.cams[cam]) {
        lines += fmt::format("{},{},{},{},{:.4f},{:.4f},{}\n", obs.t_ns, obs.frame_index, cam, kp.id, kp.px.x(),
                             kp.px.y(), kp.score);
      }
    }
    keypoints_csv.write(lines);
    timing_csv.write(fmt::format("{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f}\n", obs.frame_index, obs.t_ns, t.pyramid_ms,
                                 t.tracking_ms, t.detection_ms, t.matching_ms, t.total_ms));
    pyramid.add(t.pyramid_ms);
    tracking.add(t.tracking_ms);
    detection.add(t.detection_ms);
    matching.add(t.matching_ms);
    total_ms.add(t.total_ms);
    stats.add(obs);
    drawer.update(obs);
    if (draw_step > 0 && drawn < opt.draw && count % draw_step == draw_step - 1) {
      const std::string name = fmt::format("track_{:06d}.png", obs.frame_index);
      drawer.draw(*frame, obs, out.stage(name));
      drawings.push_back(name);
      ++drawn;
    }
    ++count;
    progress.show(count, total,
                  fmt::format("frame {}/{}: cam0 {} points, {:.2f} ms per frame (mean)", count, total,
                              obs.cams.empty() ? 0 : obs.cams[0].size(), total_ms.mean));
  }
  progress.done();
  keypoints_csv.close();
  timing_csv.close();

  nlohmann::json summary;
  summary["dataset"] = opt.dataset;
  summary["calibration"] = opt.calib;
  summary["frontend"] = frontend->name();
  summary["num_threads"] = config.num_threads;
  summary["frames"] = count;
  summary["frames_expected"] = total;
  summary["interrupted"] = signals.stop_requested();
  auto stage = [](const RunningStat& s) { return nlohmann::json{{"mean_ms", s.mean}, {"std_ms", s.stddev()}}; };
  summary["stages"] = {{"pyramid", stage(pyramid)},
                       {"tracking", stage(tracking)},
                       {"detection", stage(detection)},
                       {"matching", stage(matching)},
                       {"total", stage(total_ms)}};
  nlohmann::json cams = nlohmann::json::array();
  for (std::size_t cam = 0; cam < stats.num_cameras(); ++cam) {
    const std::vector<int> points = stats.points_per_frame(cam);
    const std::vector<int> lengths = stats.track_lengths(cam);
    std::map<int, int> histogram;
    for (int length : lengths) ++histogram[length];
    nlohmann::json hist = nlohmann::json::object();
    for (const auto& [length, n] : histogram) hist[std::to_string(length)] = n;
    double mean_points = 0;
    for (int p : points) mean_points += p;
    mean_points = points.empty() ? 0 : mean_points / static_cast<double>(points.size());
    const double survival = frontend::median(stats.survival(cam));
    cams.push_back({{"cam", cam},
                    {"points_per_frame", points},
                    {"mean_points_per_frame", mean_points},
                    {"survival_median", survival},
                    {"num_tracks", lengths.size()},
                    {"track_length_median", frontend::median(std::vector<double>(lengths.begin(), lengths.end()))},
                    {"track_length_histogram", hist}});
    fmt::print("cam{}: {:.1f} points per frame, survival median {:.3f}, {} tracks\n", cam, mean_points, survival,
               lengths.size());
  }
  summary["cameras"] = cams;
  summary["drawings"] = drawings;
  io::write_file_checked(out.stage("summary.json"), summary.dump(2) + "\n");
  out.commit();  // summary.json last: it says the rest is complete
  fmt::print(
      "stage ms per frame (mean ± std): pyramid {:.3f} ± {:.3f}, tracking {:.3f} ± {:.3f}, detection {:.3f} ± "
      "{:.3f}, matching {:.3f} ± {:.3f}, total {:.3f} ± {:.3f}\n",
      pyramid.mean, pyramid.stddev(), tracking.mean, tracking.stddev(), detection.mean, detection.stddev(),
      matching.mean, matching.stddev(), total_ms.mean, total_ms.stddev());
  fmt::print("wrote {}{}\n", out.dir().string(), signals.stop_requested() ? " (interrupted: the frames so far)" : "");
  if (signals.stop_requested()) signals.exit_interrupted(fmt::format("{} of {} frames", count, total));
}

}  // namespace

void register_track_command(CLI::App& app) {
  auto opt = std::make_shared<TrackOptions>();
  auto* cmd =
      app.add_subcommand("track", "Run the frontend alone over a dataset: keypoints, stage times, track statistics");
  cmd->add_option("dataset", opt->dataset,
                  "Dataset folder (EuRoC/ASL, TUM-VI, MSD, KITTI) or ROS bag (.bag file, ROS 2 folder)")
      ->required();
  cmd->add_option("--calib", opt->calib,
                  "Calibration: Basalt JSON, EuRoC folder, Kalibr YAML or KITTI calib_cam_to_cam.txt")
      ->required();
  cmd->add_option("--config", opt->config, "Basalt config JSON (config.optical_flow_* keys)");
  cmd->add_option("--preset", opt->preset, "Preset applied after the config: lite");
  cmd->add_option("--frontend", opt->frontend, "Frontend implementation: cpu or vulkan (when built with Vulkan)")
      ->capture_default_str();
  cmd->add_option("--device", opt->device, "Vulkan frontend: device index or name substring (see `vkvio devices`)");
  cmd->add_flag("--gpu-keep-warm", opt->gpu_keep_warm,
                "Vulkan frontend: a tiny dispatch every 2 ms between frames keeps an idling GPU at its "
                "working clock (costs power; clocks are never changed; docs/vulkan_frontend.md)");
  cmd->add_option("--vulkan-variant", opt->vulkan_variant, "Vulkan tracking reduction: subgroup, shared or auto")
      ->check(CLI::IsMember({"subgroup", "shared", "auto"}));
  cmd->add_option("--threads", opt->threads, "Worker threads (0 = all cores, 1 = single thread)");
  cmd->add_option("--max-frames", opt->max_frames, "Process at most this many frames");
  cmd->add_flag("--force", opt->force, pipeline::force_help());
  cmd->add_option("--out", opt->out, "Output folder")->required();
  cmd->add_option("--draw", opt->draw, "Write this many PNGs with the tracks drawn, spread over the run");
  opt->bag.add_to(cmd);
  cmd->callback([opt] { run_track(*opt); });
}

}  // namespace vkvio::app
