// SPDX-License-Identifier: BSD-3-Clause
// Feeds vkvio::odometry::Odometry from the program's own loop, as a live camera driver would: a
// "driver" delivers IMU samples and frame sets in time order (here it replays an EuRoC/ASL folder
// or ROS bag through the library's reader), the program pushes each one as it arrives and prints
// every pose as soon as the pipeline has it.
//
//   live_odometry [--frontend cpu|vulkan] DATASET CALIB.json [MAX_FRAMES]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

// The public API only (docs/integration.md); the install test checks that.
#include "vkvio/calibration.hpp"
#include "vkvio/dataset.hpp"
#include "vkvio/error.hpp"
#include "vkvio/frontend.hpp"
#include "vkvio/odometry.hpp"

namespace {

void print_ready(vkvio::odometry::Odometry& odometry, std::size_t& poses) {
  for (const vkvio::odometry::FrameResult& r : odometry.take_results()) {
    if (!r.pose) continue;
    const auto& p = r.pose->T_world_imu.translation();
    std::printf("pose %zu t_ns %lld  p = [%.4f %.4f %.4f]  landmarks %d\n", r.frame_index,
                static_cast<long long>(r.t_ns), p.x(), p.y(), p.z(), r.num_landmarks);
    ++poses;
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string frontend_kind = "cpu";
  if (argc > 2 && std::string_view(argv[1]) == "--frontend") {
    frontend_kind = argv[2];
    argc -= 2;
    argv += 2;
  }
  if (argc < 3) {
    std::fprintf(stderr, "usage: live_odometry [--frontend cpu|vulkan] DATASET CALIB [MAX_FRAMES]\n");
    return 2;
  }
  try {
    const vkvio::camera::Calibration calib = vkvio::io::load_calibration(argv[2]);
    const auto driver = vkvio::io::open_dataset(argv[1]);  // stands in for the camera + IMU driver
    const std::size_t max_frames = argc > 3 ? std::strtoul(argv[3], nullptr, 10) : driver->info().num_frames;

    const vkvio::frontend::FrontendConfig frontend_config;  // Basalt's defaults
    const vkvio::backend::BackendConfig backend_config;
    vkvio::odometry::OdometryConfig config = vkvio::odometry::OdometryConfig::from(frontend_config, backend_config);
    // The wiring `vkvio run` uses too (frontend kind "cpu" or "vulkan", optionally a device).
    const auto pipeline = vkvio::odometry::make_odometry(config, frontend_config, calib, frontend_kind);
    vkvio::odometry::Odometry& odometry = *pipeline;

    // The driver's loop: every IMU sample up to the frame's time (and the first one past it, which
    // the backend needs to integrate up to the frame), then the frame.
    const auto& imu = driver->imu();
    std::size_t next_imu = 0;
    std::size_t poses = 0;
    const std::size_t frames = std::min(max_frames, driver->info().num_frames);
    for (std::size_t i = 0; i < frames; ++i) {
      vkvio::FrameSet frame = driver->load_frame(i);
      while (next_imu < imu.size() && (next_imu == 0 || imu[next_imu - 1].t_ns < frame.t_ns)) {
        odometry.push_imu(imu[next_imu++]);
      }
      odometry.push_frame_set(std::move(frame));
      print_ready(odometry, poses);
    }
    while (next_imu < imu.size()) odometry.push_imu(imu[next_imu++]);
    odometry.finish();
    print_ready(odometry, poses);
    std::printf("%zu frames, %zu poses\n", frames, poses);
    return poses > 0 ? 0 : 1;
  } catch (const vkvio::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
