// SPDX-License-Identifier: BSD-3-Clause
// CPU frontend (all cores) against the Vulkan frontend in the same run, on real EuRoC stereo frames
// and on textured synthetic rigs of other sizes (tiles of the real photos in ../shared/data/textures,
// moving by a few pixels per frame so that tracking does real work). Reports per frame the host
// wall time (mean, std, p50, p99) and the GPU stage times from timestamps; prints a table and writes
// JSON. Reports only: nothing is asserted.
// Back to back (frames submitted one after the other: the GPU stays at its working clock) and paced
// (--pace-ms N: N ms idle between frames, as in a real run, where a GPU that lowers its clock when
// idle runs each frame at whatever clock it dropped to); the first frame apart from the others
// (everything is prepared at construction, so it should cost no more than the others), and the
// dispatches and barriers each frame records. The frames: frontend_bench_frames; the measurement:
// frontend_bench_timing.
#include <fmt/core.h>
#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "frontend_bench_frames.hpp"
#include "frontend_bench_timing.hpp"
#include "vkvio/camera/calibration.hpp"
#include "vkvio/core/frame_set.hpp"
#include "vkvio/frontend/cpu/cpu_frontend.hpp"
// The typed-in EuRoC rig and the pinhole rig, shared with the tests.
#include "../tests/support/test_rigs.hpp"

#if VKVIO_WITH_VULKAN
#include "vkvio/frontend/vulkan/vulkan_frontend.hpp"
#endif

namespace fs = std::filesystem;
using namespace vkvio;
using namespace vkvio::bench;

int main(int argc, char** argv) {
  CLI::App app{"CPU vs Vulkan frontend benchmark"};
  int frames = 400, warmup = 50, cpu_frames = 120, cpu_threads = 0;
  // Work-shape overrides (both frontends): to see how each stage's time scales with its work.
  frontend::FrontendConfig defaults;
  int pyramid_levels = defaults.pyramid_levels, max_iterations = defaults.max_iterations;
  std::string device, variant = "auto", json_path = "frontend_vulkan_bench.json";
  // $VKVIO_SHARED_DIR, else ./shared or ../shared from the working directory.
  std::string shared_dir = "../shared";
  if (const char* env = std::getenv("VKVIO_SHARED_DIR"); env != nullptr && *env != '\0') {
    shared_dir = env;
  } else if (fs::is_directory("shared/data")) {
    shared_dir = "shared";
  }
  std::vector<std::string> only;
  bool skip_cpu = false;
  // 0 = back to back; each value > 0 adds rows paced by that idle gap (ms) between frames.
  std::vector<double> paces_ms = {0};
  int paced_frames = 100;
  bool keep_warm = false, no_prepare = false, no_detect_before_matching = false;
#if VKVIO_WITH_VULKAN
  frontend::vulkan::VulkanTuning tuning;
  bool no_spin_wait = false, no_batch = false, no_direct_level0 = false, no_prerecord = false,
       no_results_to_host = false, no_narrow_8bit = false;
  bool no_in_place = false, no_timestamps = false, as_pipeline = false;
  std::string pyramid_mode = "levels";  // VulkanTuning's default
  std::string fused_tile;               // "WxH", empty: the device's
#endif
  app.add_option("--frames", frames, "measured + warm-up frames per case (Vulkan)");
  app.add_option("--warmup", warmup, "warm-up frames, not measured");
  app.add_option("--cpu-frames", cpu_frames, "frames per case for the CPU frontend (same warm-up)");
  app.add_option("--cpu-threads", cpu_threads, "CPU frontend threads (0 = all cores)");
  app.add_option("--device", device, "Vulkan device index or name substring");
  app.add_option("--vulkan-variant", variant, "subgroup | shared | auto")
      ->check(CLI::IsMember({"subgroup", "shared", "auto"}));
  app.add_option("--json", json_path, "output JSON file");
  app.add_option("--shared-dir", shared_dir, "folder holding data/ (EuRoC frames, textures)");
  app.add_option("--only", only, "run only these cases (names as printed)");
  app.add_flag("--skip-cpu", skip_cpu, "do not run the CPU frontend");
  app.add_option("--levels", pyramid_levels, "reduced pyramid levels (optical_flow_levels)")->check(CLI::Range(0, 6));
  app.add_option("--max-iterations", max_iterations, "Gauss-Newton iterations per level")->check(CLI::Range(1, 20));
  app.add_option("--pace-ms", paces_ms,
                 "idle gap between frames in ms, one row set per value (0 = back to back; e.g. 5, or 50 = 20 Hz)")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--paced-frames", paced_frames, "frames per paced row (the first 10 not measured)")
      ->check(CLI::Range(12, 100000));
  app.add_flag("--gpu-keep-warm", keep_warm,
               "Vulkan: a tiny dispatch every few ms between frames (FrontendConfig::vulkan_keep_warm)");
#if VKVIO_WITH_VULKAN
  app.add_option("--keep-warm-interval-ms", tuning.keep_warm.interval_ms, "keep-warm: idle ms before each dispatch")
      ->check(CLI::Range(0.1, 1000.0));
  app.add_option("--keep-warm-iterations", tuning.keep_warm.iterations,
                 "keep-warm: dependent multiply-adds per invocation (its duration)")
      ->check(CLI::Range(1, 1 << 24));
  app.add_option("--keep-warm-workgroups", tuning.keep_warm.workgroups, "keep-warm: workgroups of 64 invocations")
      ->check(CLI::Range(1, 65535));
#endif
  app.add_flag("--no-prepare", no_prepare, "Vulkan: allocate and record at the first frame, not at construction");
  app.add_flag(
      "--no-detect-before-matching", no_detect_before_matching,
      "Vulkan: the other cameras' non-overlap detection after the matching (one more barrier), not beside cam0's");
#if VKVIO_WITH_VULKAN
  // Each speed switch of the Vulkan frontend can be turned off, to measure what it contributes.
  app.add_option("--spin-wait-ms", tuning.spin_wait_ms, "poll the frame's fence this long before blocking");
  app.add_flag("--no-spin-wait", no_spin_wait, "block on the fence at once (= --spin-wait-ms 0)");
  app.add_flag("--no-batch", no_batch, "one dispatch per camera per stage (not one for all cameras)");
  app.add_flag("--no-direct-level0", no_direct_level0,
               "copy level 0 from the upload buffer into the atlas (+ barrier) instead of reading it in level 1");
  app.add_flag("--direct-level0-16bit", tuning.level0_from_upload_16bit,
               "16-bit level 0 read by the level-1 dispatch too (default: a DMA copy, faster for large 16-bit images)");
  app.add_option("--pyramid", pyramid_mode,
                 "levels: one dispatch and barrier per level; fused: one dispatch builds every level; level1-fused: "
                 "the level-1 dispatch, then one for levels 2.. (the fused ones fall back to levels where they cannot)")
      ->check(CLI::IsMember({"levels", "fused", "level1-fused"}));
  app.add_option("--fused-tile", fused_tile,
                 "WxH: the fused dispatch's tile of its coarsest level (default: the fewest halo reads that fit)");
  app.add_flag("--no-prerecord", no_prerecord, "record every frame's command buffer anew");
  app.add_flag("--no-narrow-8bit", no_narrow_8bit,
               "copy mode: copy 8-bit content as 16-bit pixels (default: written as 8-bit pixels, as in-place8)");
  app.add_flag("--no-timestamps", no_timestamps, "no GPU timestamps (GPU stage columns then read 0)");
  app.add_flag("--as-pipeline", as_pipeline,
               "also a row 'vk pipeline': process() called as the odometry calls it (8-bit content narrowed, "
               "predicted positions, a varying depth guess)");
  app.add_flag("--no-in-place", no_in_place, "skip the second Vulkan run with images decoded in place (zero copy)");
  app.add_flag("--no-results-to-host", no_results_to_host,
               "tracking writes device memory and the final copy carries tracks and matches too");
#endif
  CLI11_PARSE(app, argc, argv);
#if VKVIO_WITH_VULKAN
  if (no_spin_wait) tuning.spin_wait_ms = 0;
  if (no_batch) tuning.batch_cameras = false;
  if (no_direct_level0) tuning.level0_from_upload = false;
  if (no_prerecord) tuning.prerecord = false;
  if (no_results_to_host) tuning.results_to_host = false;
  if (no_narrow_8bit) tuning.narrow_8bit_input = false;
  if (no_timestamps) tuning.gpu_timestamps = false;
  if (no_prepare) tuning.prepare_at_construction = false;
  if (no_detect_before_matching) tuning.detect_before_matching = false;
  if (!fused_tile.empty()) {
    unsigned w = 0, h = 0;
    char x = 0;
    std::istringstream in(fused_tile);
    if (!(in >> w >> x >> h) || x != 'x' || w == 0 || h == 0 || w > 64 || h > 64 || !in.eof()) {
      fmt::print(stderr, "error: --fused-tile '{}': expected WxH with 1 <= W, H <= 64, e.g. 8x8\n", fused_tile);
      return 2;
    }
    tuning.fused_tile_width = w;
    tuning.fused_tile_height = h;
  }
  tuning.pyramid = pyramid_mode == "fused"          ? frontend::vulkan::PyramidMode::Fused
                   : pyramid_mode == "level1-fused" ? frontend::vulkan::PyramidMode::Level1ThenFused
                                                    : frontend::vulkan::PyramidMode::Levels;
#else
  (void)keep_warm;
  (void)no_prepare;
  (void)no_detect_before_matching;
#endif

  const std::vector<Case> cases = {{"euroc_2x752x480", 2, 752, 480, true},
                                   {"synthetic_2x512x512", 2, 512, 512, false},
                                   {"synthetic_2x640x480", 2, 640, 480, false},
                                   {"synthetic_4x640x480", 4, 640, 480, false},
                                   {"synthetic_2x960x960", 2, 960, 960, false},
                                   {"synthetic_2x1440x1080", 2, 1440, 1080, false},
                                   // 4x the pixels of EuRoC and of 2x1440x1080: run only when named in --only.
                                   {"synthetic_2x1504x960", 2, 1504, 960, false},
                                   {"synthetic_2x2880x2160", 2, 2880, 2160, false}};
  const auto named_only = [](const std::string& name) {
    return name == "synthetic_2x1504x960" || name == "synthetic_2x2880x2160";
  };
  try {
    nlohmann::json out;
    out["frames"] = frames;
    out["warmup"] = warmup;
    out["cpu_threads"] = cpu_threads;
    out["pyramid_levels"] = pyramid_levels;
    out["max_iterations"] = max_iterations;
    out["paces_ms"] = paces_ms;
    out["keep_warm"] = keep_warm;
#if VKVIO_WITH_VULKAN
    out["tuning"] = {{"spin_wait_ms", tuning.spin_wait_ms},
                     {"batch_cameras", tuning.batch_cameras},
                     {"level0_from_upload", tuning.level0_from_upload},
                     {"level0_from_upload_16bit", tuning.level0_from_upload_16bit},
                     {"prerecord", tuning.prerecord},
                     {"narrow_8bit_input", tuning.narrow_8bit_input},
                     {"results_to_host", tuning.results_to_host},
                     {"gpu_timestamps", tuning.gpu_timestamps},
                     {"prepare_at_construction", tuning.prepare_at_construction},
                     {"detect_before_matching", tuning.detect_before_matching},
                     {"pyramid", pyramid_mode},
                     {"fused_tile", fused_tile},
                     {"keep_warm_interval_ms", tuning.keep_warm.interval_ms},
                     {"keep_warm_iterations", tuning.keep_warm.iterations},
                     {"keep_warm_workgroups", tuning.keep_warm.workgroups}};
    fmt::print(
        "vulkan tuning: spin wait {} ms | batch cameras {} | level 0 from upload {} (16-bit too: {}) | prerecord {} | "
        "results to host {} | timestamps {} | pyramid {}\n",
        tuning.spin_wait_ms, tuning.batch_cameras, tuning.level0_from_upload, tuning.level0_from_upload_16bit,
        tuning.prerecord, tuning.results_to_host, tuning.gpu_timestamps, pyramid_mode);
    fmt::print(
        "rows: 'vk copy' = process(), images copied into upload memory inside the timed frame (8-bit content as\n"
        "      8-bit pixels unless --no-narrow-8bit); 'vk in-place' =\n"
        "      images already in upload memory (written before the frame, as a decoder would; not timed);\n"
        "      'vk in-place8' = the same with 8-bit pixels (only for 8-bit content; GPU reads half the bytes);\n"
        "      'vk pipeline' (--as-pipeline) = process() as the odometry calls it\n");
#endif
    fmt::print("{:<24} {:>8} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>8}\n", "case / frontend", "points",
               "wall mean", "wall std", "wall p99", "gpu total", "pyramid", "tracking", "detect", "speedup");
    for (const Case& c : cases) {
      if (!only.empty() && std::find(only.begin(), only.end(), c.name) == only.end()) continue;
      if (only.empty() && named_only(c.name)) continue;
      const bool any_paced = std::any_of(paces_ms.begin(), paces_ms.end(), [](double p) { return p > 0; });
      const bool any_back_to_back = std::any_of(paces_ms.begin(), paces_ms.end(), [](double p) { return p <= 0; });
      const std::vector<FrameSet> sequence = make_frames(
          c, shared_dir,
          std::max({any_back_to_back ? frames : 0, skip_cpu ? 0 : cpu_frames, any_paced ? paced_frames : 0}));
      const camera::Calibration calib =
          c.real_euroc ? vkvio::test::euroc_ds_calibration() : vkvio::test::pinhole_rig(c.cameras, c.width, c.height);
      frontend::FrontendConfig config;
      config.num_threads = cpu_threads;
      config.pyramid_levels = pyramid_levels;
      config.max_iterations = max_iterations;
      config.vulkan_keep_warm = keep_warm;
      nlohmann::json jc = {{"cameras", c.cameras}, {"width", c.width}, {"height", c.height}, {"real", c.real_euroc}};
      double cpu_mean = 0;
      if (!skip_cpu) {
        frontend::cpu::CpuFrontend cpu(config, calib);
        const std::vector<FrameSet> part(
            sequence.begin(),
            sequence.begin() + std::min<std::size_t>(sequence.size(), static_cast<std::size_t>(cpu_frames)));
        const Timings t = time_frames(cpu, part, std::min(warmup, cpu_frames / 2), false);
        const Stats wall = stats_of(t.wall);
        cpu_mean = wall.mean;
        jc["cpu"] = timings_json(t);
        fmt::print("{:<24} {:>8.0f} {:>10.3f} {:>10.3f} {:>10.3f} {:>10} {:>10.3f} {:>10.3f} {:>10.3f} {:>8}\n",
                   c.name + " cpu", t.points_per_frame, wall.mean, wall.std, wall.p99, "-", stats_of(t.pyramid).mean,
                   stats_of(t.tracking).mean, stats_of(t.detection).mean, "1.0");
      }
#if VKVIO_WITH_VULKAN
      config.vulkan_variant = variant == "subgroup" ? frontend::VulkanVariant::Subgroup
                              : variant == "shared" ? frontend::VulkanVariant::Shared
                                                    : frontend::VulkanVariant::Auto;
      gpu::ContextOptions options;
      options.device = device;
      // Two input modes, each with a fresh frontend: "copy" (process(): the images are copied into
      // upload memory inside the timed frame) and "in-place" (the images are already in upload
      // memory, written there before the frame as a decoder would: that write is not timed).
      // 8-bit content (EuRoC and the texture mosaics come from 8-bit PNGs): also a third mode, written
      // in place as 8-bit pixels (half the bytes for the GPU to read).
      const bool eight_bit_content = all_eight_bit(sequence);
      for (const double pace_ms : paces_ms) {
        const bool paced = pace_ms > 0;
        const std::string pace_key = paced ? fmt::format("_paced{:g}ms", pace_ms) : "";
        const std::string pace_label = paced ? fmt::format(" @{:g}ms", pace_ms) : "";
        const std::vector<FrameSet> part(sequence.begin(), sequence.begin() + (paced ? paced_frames : frames));
        const int row_warmup = paced ? 10 : warmup;
        for (const int mode : {0, 1, 2, 3}) {
          const bool in_place = mode == 1 || mode == 2, eight_bit = mode == 2, pipeline = mode == 3;
          if (in_place && no_in_place) continue;
          if (pipeline && !as_pipeline) continue;
          if (eight_bit && !eight_bit_content) continue;
          const auto construct_start = std::chrono::steady_clock::now();
          frontend::vulkan::VulkanFrontend vk(config, calib, options, tuning);
          const double construct_ms =
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - construct_start).count();
          if (!out.contains("device")) {
            const gpu::DeviceInfo& info = vk.device_info();
            out["device"] = {{"name", info.name},
                             {"driver", info.driver_name},
                             {"driver_version", info.driver_version_string()},
                             {"driver_info", info.driver_info},
                             {"api_version", info.api_version_string()},
                             {"subgroup_size", info.subgroup_size}};
            fmt::print("device: {} | driver {} {} ({}) | Vulkan {} | subgroup {} | tracking variant {}\n", info.name,
                       info.driver_name, info.driver_version_string(), info.driver_info, info.api_version_string(),
                       info.subgroup_size,
                       vk.reduction() == frontend::vulkan::TrackReduction::Subgroup ? "subgroup" : "shared");
          }
          const Timings t = time_frames(vk, part, row_warmup, true, in_place, eight_bit, pace_ms, pipeline);
          const Stats wall = stats_of(t.wall);
          const std::string key = (eight_bit  ? "vulkan_in_place_8bit"
                                   : in_place ? "vulkan_in_place"
                                   : pipeline ? "vulkan_pipeline"
                                              : "vulkan") +
                                  pace_key;
          jc[key] = timings_json(t);
          jc[key]["pace_ms"] = pace_ms;
          jc[key]["construct_ms"] = construct_ms;
          jc[key]["variant"] = vk.reduction() == frontend::vulkan::TrackReduction::Subgroup ? "subgroup" : "shared";
          jc[key]["input_mode"] = eight_bit  ? "in-place 8-bit (image write into upload memory not timed)"
                                  : in_place ? "in-place (image write into upload memory not timed)"
                                  : pipeline ? "pipeline call (process() as the odometry calls it)"
                                             : "copy (memcpy timed)";
          if (cpu_mean > 0) jc["speedup_wall_mean" + key.substr(6)] = cpu_mean / wall.mean;
          // rest: the frame's host time outside those phases (contract checks, timestamp read-out).
          const double host_phases_ms = stats_of(t.host_inputs).mean + stats_of(t.host_record).mean +
                                        stats_of(t.host_submit_wait).mean + stats_of(t.host_results).mean;
          fmt::print(
              "{:<24} host: inputs {:.3f}  record {:.3f}  submit+wait {:.3f}  results {:.3f}  rest {:.3f} ms "
              "(means){}\n",
              "", stats_of(t.host_inputs).mean, stats_of(t.host_record).mean, stats_of(t.host_submit_wait).mean,
              stats_of(t.host_results).mean, wall.mean - host_phases_ms,
              in_place ? fmt::format("; untimed in-place image write {:.3f}", stats_of(t.in_place_write).mean) : "");
          const auto step = [&](const char* name) { return stats_of(t.host_steps.at(name)).mean; };
          fmt::print(
              "{:<24} host steps: checks {:.3f} images {:.3f} track inputs {:.3f} seeds {:.3f} record {:.3f} submit "
              "{:.3f} wait {:.3f} (GPU {:.3f}) read {:.3f} filter {:.3f} timestamps {:.3f} output {:.3f} | without "
              "wait {:.3f} "
              "ms\n",
              "", step("checks"), step("images"), step("track_inputs"), step("seeds"), step("record"), step("submit"),
              step("wait"), step("gpu"), step("read"), step("filter"), step("timestamps"), step("output"),
              step("without_wait"));
          fmt::print(
              "{:<24} first frame {:.3f} ms (GPU {:.3f}; {:.2f}x the median) | construction {:.1f} ms | {} dispatches, "
              "{} barriers per frame{}\n",
              "", t.first_wall, t.first_gpu_total, wall.p50 > 0 ? t.first_wall / wall.p50 : 0.0, construct_ms,
              t.dispatches, t.barriers,
              keep_warm ? fmt::format(" | {} keep-warm dispatches", t.keep_warm_dispatches) : "");
          fmt::print("{:<24} {:>8.0f} {:>10.3f} {:>10.3f} {:>10.3f} {:>10.3f} {:>10.3f} {:>10.3f} {:>10.3f} {:>8.1f}\n",
                     c.name +
                         (eight_bit  ? " vk in-place8"
                          : in_place ? " vk in-place"
                          : pipeline ? " vk pipeline"
                                     : " vk copy") +
                         pace_label,
                     t.points_per_frame, wall.mean, wall.std, wall.p99, stats_of(t.gpu_total).mean,
                     stats_of(t.pyramid).mean, stats_of(t.tracking).mean, stats_of(t.detection).mean,
                     cpu_mean > 0 ? cpu_mean / wall.mean : 0.0);
        }
      }
#endif
      out["cases"][c.name] = jc;
    }
    std::ofstream(json_path) << out.dump(2) << "\n";
    fmt::print("wrote {}\n", json_path);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
