// SPDX-License-Identifier: BSD-3-Clause
// A small EuRoC-layout recording written by a test itself (no ../shared needed): a static,
// textured scene seen by the EuRoC rig of data/calib (752x480 stereo) at 20 Hz, and an IMU at rest
// at 200 Hz. Enough for the whole pipeline to run (frontend points, an initialised estimator,
// poses) in tests of the run's plumbing: signals, outputs, dropped frames.
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "vkvio/core/image.hpp"
#include "vkvio/io/png_io.hpp"

namespace vkvio::test {

struct SyntheticRecordingSpec {
  std::size_t num_frames = 40;
  int64_t first_frame_ns = 1'000'000'000'000;
  int64_t frame_period_ns = 50'000'000;  ///< 20 Hz
  int64_t imu_period_ns = 5'000'000;     ///< 200 Hz
  /// IMU span relative to the first and last frame (negative: before).
  int64_t imu_start_offset_ns = -100'000'000;
  int64_t imu_end_offset_ns = 100'000'000;
};

/// The calibration the recording is made for (in the repository, not ../shared).
inline std::filesystem::path synthetic_recording_calibration() {
  return std::filesystem::path(VKVIO_SOURCE_DIR) / "data" / "calib" / "basalt_euroc_ds_calib.json";
}

inline int64_t synthetic_frame_t_ns(const SyntheticRecordingSpec& spec, std::size_t frame) {
  return spec.first_frame_ns + static_cast<int64_t>(frame) * spec.frame_period_ns;
}

/// Blocks of random grey with a fine ramp inside: corners everywhere for FAST, texture for KLT.
inline Image8 synthetic_scene(int width, int height, int shift_px, unsigned seed) {
  constexpr int kBlockPx = 12;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> grey(20, 235);
  const int blocks_x = width / kBlockPx + 2, blocks_y = height / kBlockPx + 2;
  std::vector<int> block(static_cast<std::size_t>(blocks_x * blocks_y));
  for (int& b : block) b = grey(rng);
  Image8 image(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const int sx = x + shift_px;
      const int bx = std::clamp(sx / kBlockPx, 0, blocks_x - 1), by = std::clamp(y / kBlockPx, 0, blocks_y - 1);
      image(x, y) =
          static_cast<uint8_t>(std::clamp(block[static_cast<std::size_t>(by * blocks_x + bx)] + (sx + y) % 7, 0, 255));
    }
  }
  return image;
}

/// Writes root/mav0/{cam0,cam1}/{data.csv,data/*.png} and root/mav0/imu0/data.csv.
inline void write_synthetic_recording(const std::filesystem::path& root, const SyntheticRecordingSpec& spec = {}) {
  namespace fs = std::filesystem;
  const fs::path mav0 = root / "mav0";
  for (int cam = 0; cam < 2; ++cam) {
    const fs::path dir = mav0 / fmt::format("cam{}", cam);
    fs::create_directories(dir / "data");
    // The right camera sees the scene a few pixels shifted, as a stereo pair does.
    const fs::path first = dir / "data" / "scene.png";
    io::write_png(first, synthetic_scene(752, 480, cam == 0 ? 0 : 6, 7));
    std::ofstream list(dir / "data.csv");
    list << "#timestamp [ns],filename\n";
    for (std::size_t f = 0; f < spec.num_frames; ++f) {
      const std::string name = fmt::format("{}.png", synthetic_frame_t_ns(spec, f));
      fs::copy_file(first, dir / "data" / name, fs::copy_options::overwrite_existing);
      list << synthetic_frame_t_ns(spec, f) << "," << name << "\n";
    }
    fs::remove(first);
  }
  fs::create_directories(mav0 / "imu0");
  std::ofstream imu(mav0 / "imu0" / "data.csv");
  imu << "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
         "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";
  const int64_t imu_from = spec.first_frame_ns + spec.imu_start_offset_ns;
  const int64_t imu_to = synthetic_frame_t_ns(spec, spec.num_frames - 1) + spec.imu_end_offset_ns;
  for (int64_t t = imu_from; t <= imu_to; t += spec.imu_period_ns) imu << t << ",0,0,0,9.81,0,0\n";
}

}  // namespace vkvio::test
