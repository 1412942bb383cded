// SPDX-License-Identifier: BSD-3-Clause
// Tiny datasets written by the io tests themselves (a few 16×12 PNGs and short CSV files), so each
// bad-input case can be made by changing one file.
#pragma once

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "vkvio/core/error.hpp"
#include "vkvio/io/png_io.hpp"

namespace vkvio::io::test_fixtures {

namespace fs = std::filesystem;

inline constexpr int64_t kFirstFrameNs = 1'000'000'000'000;
inline constexpr int64_t kFramePeriodNs = 50'000'000;  // 20 Hz
inline constexpr int64_t kImuPeriodNs = 5'000'000;     // 200 Hz

inline void write_text(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

/// Pixel value encodes frame and camera so tests can tell images apart.
inline Image8 fixture_image(int width, int height, std::size_t frame, std::size_t cam) {
  Image8 image(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      image(x, y) = static_cast<uint8_t>(frame * 16 + cam * 4 + static_cast<std::size_t>(x + y) % 4);
  return image;
}

struct AslSpec {
  std::size_t num_frames = 5;
  std::size_t num_cameras = 2;
  int width = 16;
  int height = 12;
  bool imu = true;
  const char* ground_truth_folder = "state_groundtruth_estimate0";  ///< nullptr: none
};

inline int64_t frame_t_ns(std::size_t frame) { return kFirstFrameNs + static_cast<int64_t>(frame) * kFramePeriodNs; }

/// Writes root/mav0/{camK/data/*.png, camK/data.csv, imu0/data.csv, <gt>/data.csv}.
inline void write_asl_dataset(const fs::path& root, const AslSpec& spec = {}) {
  const fs::path mav0 = root / "mav0";
  std::string frame_list = "#timestamp [ns],filename\n";
  for (std::size_t frame = 0; frame < spec.num_frames; ++frame) {
    frame_list += fmt::format("{},{}.png\n", frame_t_ns(frame), frame_t_ns(frame));
  }
  for (std::size_t cam = 0; cam < spec.num_cameras; ++cam) {
    const fs::path dir = mav0 / fmt::format("cam{}", cam);
    fs::create_directories(dir / "data");
    write_text(dir / "data.csv", frame_list);
    for (std::size_t frame = 0; frame < spec.num_frames; ++frame) {
      write_png(dir / "data" / fmt::format("{}.png", frame_t_ns(frame)),
                fixture_image(spec.width, spec.height, frame, cam));
    }
  }
  const int64_t last_ns = frame_t_ns(spec.num_frames - 1);
  if (spec.imu) {
    std::string imu =
        "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
        "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";
    for (int64_t t = kFirstFrameNs; t <= last_ns; t += kImuPeriodNs) imu += fmt::format("{},0.1,0.2,0.3,0,0,9.81\n", t);
    write_text(mav0 / "imu0" / "data.csv", imu);
  }
  if (spec.ground_truth_folder != nullptr) {
    std::string gt = "#timestamp,p_x,p_y,p_z,q_w,q_x,q_y,q_z\n";
    for (std::size_t frame = 0; frame < spec.num_frames; ++frame) {
      gt += fmt::format("{},{},0,0,1,0,0,0\n", frame_t_ns(frame), 0.1 * static_cast<double>(frame));
    }
    write_text(mav0 / spec.ground_truth_folder / "data.csv", gt);
  }
}

/// The message of the vkvio::Error that `call` throws, or a text saying it did not throw.
inline std::string error_text(const std::function<void()>& call) {
  try {
    call();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no vkvio::Error thrown)";
}

/// Passes when `text` contains `needle`; the failure message shows both.
inline ::testing::AssertionResult text_contains(const std::string& text, const std::string& needle) {
  if (text.find(needle) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << needle << "'";
}

}  // namespace vkvio::io::test_fixtures

#define EXPECT_CONTAINS(text, needle) EXPECT_TRUE(::vkvio::io::test_fixtures::text_contains((text), (needle)))
