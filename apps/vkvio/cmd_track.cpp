// SPDX-License-Identifier: BSD-3-Clause
// `vkvio track`: runs a frontend alone over a dataset and writes its keypoints, per-frame stage
// times and a summary (points per camera, track lengths, stage mean ± std), optionally PNGs
// with the tracks drawn.
#include <fmt/core.h>
#include <fmt/os.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "track_drawing.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/frontend/frontend_factory.hpp"
#include "vkvio/frontend/track_statistics.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/io/frame_stream.hpp"
#include "vkvio/pipeline/run_input_checks.hpp"

namespace vkvio::app {
namespace {

struct TrackOptions {
  std::string dataset;
  std::string calib;
  std::string config;
  std::string preset;
  std::string frontend = "cpu";
  std::string device;          // Vulkan device index or name substring
  std::string vulkan_variant;  // subgroup | shared | auto; "" keeps the config's
  std::string out;
  int threads = -1;  // -1: keep the config's num_threads
  std::size_t max_frames = 0;
  int draw = 0;
  bool force = false;
};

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
  const std::filesystem::path out_dir(opt.out);
  std::filesystem::create_directories(out_dir);
  const auto reader = io::open_dataset(opt.dataset);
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
  if (opt.vulkan_variant == "subgroup") config.vulkan_variant = frontend::VulkanVariant::Subgroup;
  if (opt.vulkan_variant == "shared") config.vulkan_variant = frontend::VulkanVariant::Shared;
  if (opt.vulkan_variant == "auto") config.vulkan_variant = frontend::VulkanVariant::Auto;
  config.validate();
  const pipeline::RunInputs inputs = pipeline::require_run_inputs(
      *reader, calib, config, nullptr, pipeline::run_input_options(opt.calib, opt.config, opt.force, /*needs_imu=*/false));
  const auto frontend = frontend::make_frontend(opt.frontend, config, calib, opt.device);

  io::FrameStreamOptions stream_options;
  if (opt.max_frames > 0) stream_options.max_frames = opt.max_frames;
  inputs.restrict(stream_options);
  io::FrameStream stream(*reader, stream_options);
  const std::size_t total = stream.size();
  const std::size_t draw_step = opt.draw > 0 ? std::max<std::size_t>(1, total / static_cast<std::size_t>(opt.draw)) : 0;

  std::ofstream keypoints_csv(out_dir / "keypoints.csv");
  std::ofstream timing_csv(out_dir / "timing.csv");
  if (!keypoints_csv || !timing_csv) throw make_error("{}: cannot write keypoints.csv / timing.csv", out_dir.string());
  keypoints_csv << "t_ns,frame,cam,id,x,y,score\n";
  timing_csv << "frame,t_ns,pyramid_ms,tracking_ms,detection_ms,matching_ms,total_ms\n";

  frontend::TrackStatistics stats;
  TrackDrawer drawer;
  RunningStat pyramid, tracking, detection, matching, total_ms;
  int drawn = 0;
  std::vector<std::string> drawings;
  auto last_print = std::chrono::steady_clock::now();
  fmt::print(stderr, "track: {} frames of {} with the {} frontend ({} threads)\n", total, opt.dataset,
             frontend->name(), config.num_threads == 0 ? std::string("all") : std::to_string(config.num_threads));
  std::size_t count = 0;
  while (std::optional<FrameSet> frame = stream.next()) {
    const FrameObservations obs = frontend->process(*frame);
    const FrontendStageTimes& t = frontend->last_times();
    for (std::size_t cam = 0; cam < obs.cams.size(); ++cam) {
      for (const Keypoint& kp : obs.cams[cam]) {
        keypoints_csv << fmt::format("{},{},{},{},{:.4f},{:.4f},{}\n", obs.t_ns, obs.frame_index, cam, kp.id, kp.px.x(),
                                     kp.px.y(), kp.score);
      }
    }
    timing_csv << fmt::format("{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f}\n", obs.frame_index, obs.t_ns, t.pyramid_ms,
                              t.tracking_ms, t.detection_ms, t.matching_ms, t.total_ms);
    pyramid.add(t.pyramid_ms);
    tracking.add(t.tracking_ms);
    detection.add(t.detection_ms);
    matching.add(t.matching_ms);
    total_ms.add(t.total_ms);
    stats.add(obs);
    drawer.update(obs);
    if (draw_step > 0 && drawn < opt.draw && count % draw_step == draw_step - 1) {
      const auto path = out_dir / fmt::format("track_{:06d}.png", obs.frame_index);
      drawer.draw(*frame, obs, path);
      drawings.push_back(path.filename().string());
      ++drawn;
    }
    ++count;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_print > std::chrono::seconds(1) || count == total) {
      fmt::print(stderr, "\rframe {}/{}: cam0 {} points, {:.2f} ms per frame (mean)   ", count, total,
                 obs.cams.empty() ? 0 : obs.cams[0].size(), total_ms.mean);
      last_print = now;
    }
  }
  fmt::print(stderr, "\n");

  nlohmann::json summary;
  summary["dataset"] = opt.dataset;
  summary["calibration"] = opt.calib;
  summary["frontend"] = frontend->name();
  summary["num_threads"] = config.num_threads;
  summary["frames"] = count;
  auto stage = [](const RunningStat& s) { return nlohmann::json{{"mean_ms", s.mean}, {"std_ms", s.stddev()}}; };
  summary["stages"] = {{"pyramid", stage(pyramid)},     {"tracking", stage(tracking)}, {"detection", stage(detection)},
                       {"matching", stage(matching)}, {"total", stage(total_ms)}};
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
  std::ofstream(out_dir / "summary.json") << summary.dump(2) << "\n";
  fmt::print("stage ms per frame (mean ± std): pyramid {:.3f} ± {:.3f}, tracking {:.3f} ± {:.3f}, detection {:.3f} ± "
             "{:.3f}, matching {:.3f} ± {:.3f}, total {:.3f} ± {:.3f}\n",
             pyramid.mean, pyramid.stddev(), tracking.mean, tracking.stddev(), detection.mean, detection.stddev(),
             matching.mean, matching.stddev(), total_ms.mean, total_ms.stddev());
  fmt::print("wrote {}\n", out_dir.string());
}

}  // namespace

void register_track_command(CLI::App& app) {
  auto opt = std::make_shared<TrackOptions>();
  auto* cmd = app.add_subcommand("track", "Run the frontend alone over a dataset: keypoints, stage times, track statistics");
  cmd->add_option("dataset", opt->dataset, "Dataset folder (EuRoC/ASL, TUM-VI, MSD, KITTI)")->required();
  cmd->add_option("--calib", opt->calib, "Calibration: Basalt JSON, EuRoC folder, Kalibr YAML or KITTI calib_cam_to_cam.txt")->required();
  cmd->add_option("--config", opt->config, "Basalt config JSON (config.optical_flow_* keys)");
  cmd->add_option("--preset", opt->preset, "Preset applied after the config: lite");
  cmd->add_option("--frontend", opt->frontend, "Frontend implementation: cpu or vulkan (when built with Vulkan)")
      ->capture_default_str();
  cmd->add_option("--device", opt->device, "Vulkan frontend: device index or name substring (see `vkvio devices`)");
  cmd->add_option("--vulkan-variant", opt->vulkan_variant, "Vulkan tracking reduction: subgroup, shared or auto")
      ->check(CLI::IsMember({"subgroup", "shared", "auto"}));
  cmd->add_option("--threads", opt->threads, "Worker threads (0 = all cores, 1 = single thread)");
  cmd->add_option("--max-frames", opt->max_frames, "Process at most this many frames");
  cmd->add_flag("--force", opt->force, pipeline::force_help());
  cmd->add_option("--out", opt->out, "Output folder")->required();
  cmd->add_option("--draw", opt->draw, "Write this many PNGs with the tracks drawn, spread over the run");
  cmd->callback([opt] { run_track(*opt); });
}

}  // namespace vkvio::app
