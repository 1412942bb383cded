// SPDX-License-Identifier: BSD-3-Clause
// Render speed of `vkvio simulate` (sim/): the EuRoC double-sphere stereo rig along V1_01 in the
// room scene, per stage (scene textures, ray tables, ray casting, exposure, PNG encoding), wall
// time with the given threads. BENCHMARKS.md's figures come from this.
//   simulate_bench [--frames N] [--threads N] [--ss N] [--edge-ss N] [--scene S] [--calib C]
#include <fmt/core.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <memory>

#include "vkvio/io/calibration_io.hpp"
#include "vkvio/io/png_io.hpp"
#include "vkvio/sim/data_files.hpp"
#include "vkvio/sim/renderer.hpp"
#include "vkvio/sim/scene.hpp"
#include "vkvio/sim/trajectory.hpp"

namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }
/// CPU time of the whole process (all threads): on a shared machine the fair measure of work.
double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Render speed of the simulator (EuRoC stereo along V1_01)"};
  int frames = 40, threads = 2;
  vkvio::sim::RenderQuality quality;
  std::string scene_name = "room", calib_name = "basalt_euroc_ds_calib.json", trajectory = "V101_body.csv";
  app.add_option("--frames", frames, "Frames rendered (from 10 s into V1_01, at 20 Hz)")->capture_default_str();
  app.add_option("--threads", threads, "Threads")->capture_default_str();
  app.add_option("--ss", quality.supersample, "Supersampling")->capture_default_str();
  app.add_option("--edge-ss", quality.edge_samples, "Edge supersampling")->capture_default_str();
  app.add_option("--scene", scene_name, "Scene")->capture_default_str();
  app.add_option("--calib", calib_name, "Calibration")->capture_default_str();
  app.add_option("--trajectory", trajectory, "Ground truth")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  namespace sim = vkvio::sim;

  auto t = Clock::now();
  const sim::Scene scene = sim::load_scene(sim::resolve_data_file(scene_name, "scenes"));
  const double scene_ms = ms_since(t);
  const vkvio::camera::Calibration calib = vkvio::io::load_calibration(sim::resolve_data_file(calib_name, "calib"));
  t = Clock::now();
  std::vector<std::unique_ptr<sim::CameraRays>> rays;
  for (std::size_t c = 0; c < calib.num_cameras(); ++c) {
    rays.push_back(
        std::make_unique<sim::CameraRays>(calib.cameras[c], calib.resolution[c].x(), calib.resolution[c].y(), quality));
  }
  const double rays_ms = ms_since(t);
  const sim::PoseSpline spline = sim::spline_from_ground_truth(sim::resolve_data_file(trajectory, "trajectories"));
  double render_ms = 0, expose_ms = 0, png_ms = 0, render_cpu_ms = 0;
  const auto dir = std::filesystem::temp_directory_path() / "vkvio_simulate_bench";
  std::filesystem::create_directories(dir);
  for (int f = 0; f < frames; ++f) {
    const int64_t t_ns = spline.first_knot_ns() + 10'000'000'000 + int64_t{50'000'000} * f;
    const vkvio::SE3d T_world_imu = spline.evaluate(t_ns).T_world_body;
    std::vector<std::vector<float>> radiance(calib.num_cameras());
    t = Clock::now();
    const double cpu0 = cpu_ms();
    tbb::parallel_for(std::size_t{0}, calib.num_cameras(),
                      [&](std::size_t c) { radiance[c] = rays[c]->render(scene, T_world_imu * calib.T_imu_cam[c]); });
    render_ms += ms_since(t);
    render_cpu_ms += cpu_ms() - cpu0;
    std::vector<vkvio::Image8> images(calib.num_cameras());
    t = Clock::now();
    for (std::size_t c = 0; c < calib.num_cameras(); ++c) {
      images[c] = sim::expose(radiance[c], rays[c]->valid_mask(), rays[c]->width(), rays[c]->height(), 1.0f, 2.0f,
                              static_cast<uint64_t>(f * 7 + static_cast<int>(c)));
    }
    expose_ms += ms_since(t);
    t = Clock::now();
    tbb::parallel_for(std::size_t{0}, calib.num_cameras(), [&](std::size_t c) {
      vkvio::io::write_png(dir / fmt::format("cam{}.png", c), images[c],
                           vkvio::io::PngEncoding::fast);  // as vkvio simulate
    });
    png_ms += ms_since(t);
  }
  std::filesystem::remove_all(dir);
  fmt::print("scene {} ({} textures): {:.0f} ms once; ray tables ({} cameras, ss {}): {:.0f} ms once\n", scene.name,
             scene.textures.size(), scene_ms, calib.num_cameras(), quality.supersample, rays_ms);
  fmt::print(
      "per frame ({} cameras, {} frames, {} threads, ss {}, edge-ss {}): ray casting {:.1f} ms, exposure {:.1f} ms, "
      "PNG {:.1f} ms (wall); ray casting {:.1f} ms of CPU time\n",
      calib.num_cameras(), frames, threads, quality.supersample, quality.edge_samples, render_ms / frames,
      expose_ms / frames, png_ms / frames, render_cpu_ms / frames);
  return 0;
}
